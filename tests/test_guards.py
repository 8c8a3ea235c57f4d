"""Each guard made to trip on purpose: the run stops with what tripped, where, and keeps its
partial result marked incomplete (exit status 3)."""
import json
import os

import pytest

from conftest import SCRIPTS, run_yade

SCENE = os.path.join(SCRIPTS, "lebc_shear.py")
ARGS = ["N=150", "phi=0.6", "strain_end=0.2", "window_start=0.1", "window_end=0.2",
        "sample_strain=0.01", "checkpoint_strain=0"]


@pytest.mark.parametrize("extra,fault,words", [
    ([], "nan@0.05", ["guard: NaN or infinite value", "shear, gamma*t = 0.05"]),
    ([], "kick@0.05", ["guard: fluctuation kinetic energy", "exceeds max_ke_factor=1000"]),
    (["max_overlap=0.002"], None, ["guard: maximum overlap", "exceeds max_overlap=0.002 d", "packing, step"]),
])
def test_guard_trips(tmp_path, extra, fault, words):
    env = {"GRANSHEAR_RESULTS": str(tmp_path)}
    if fault:
        env["GRANSHEAR_FAULT"] = fault
    p = run_yade(SCENE, ARGS + extra, env=env, check=False)
    assert p.returncode == 3, p.stdout[-2000:]
    (f,) = [x for x in os.listdir(tmp_path) if x.endswith(".json")]
    r = json.loads((tmp_path / f).read_text())
    assert r["status"] == "incomplete"
    for w in words:
        assert w in r["reason"], r["reason"]
        assert w in p.stdout
    assert "(step " in r["reason"]
    assert r["series"] is not None                 # the partial time series is kept
