"""A small baffled box, run end to end through the standard-boundary scene."""
import json
import math
import os

import pytest

from conftest import SCRIPTS, run_yade

SCENE = os.path.join(SCRIPTS, "sbc_shear.py")
ARGS = ["N=200", "phi=0.6", "mu_s=0.5", "mu_r=0.1", "strain_end=0.4", "window_start=0.2",
        "window_end=0.4", "pack_rate=1000", "checkpoint_strain=0", "seed=2"]


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("sbc")
    run_yade(SCENE, ARGS, env={"GRANSHEAR_RESULTS": str(out)}, timeout=300)
    (f,) = [x for x in os.listdir(out) if x.endswith(".json")]
    with open(out / f) as fh:
        return json.load(fh)


def test_no_escapes_and_lid_moved_v_t(result):
    r = result
    assert r["status"] == "complete" and r["scene"] == "sbc_shear"
    assert max(r["series"]["escapes"]) == 0
    d = r["derived"]
    assert d["lid_travel_m"] == pytest.approx(d["lid_speed_m_s"] * d["dt_s"] * d["shear_steps"], rel=1e-9)
    assert d["lid_speed_m_s"] == pytest.approx(r["params"]["gamma"] * d["H_m"], rel=1e-12)
    assert d["phi_after_pack"] == pytest.approx(0.6, abs=1e-9) and abs(d["lid_height_error_m"]) < 1e-12
    g = r["geometry"]
    assert g["baffle_height_m"] == pytest.approx(2 * d["d_m"]) and g["tile_side_m"] < g["L_m"] / 2
    assert g["aspect_H_L"] == pytest.approx(1.0, rel=1e-9) and g["Lz_cell_m"] > 2 * g["H_m"]


def test_base_balances_lid_in_steady_state(result):
    st = result["steady"]
    for a, b in (("tau_lid_Pa", "tau_base_Pa"), ("sigma_lid_Pa", "sigma_base_Pa")):
        se = math.hypot(st[a]["se"], st[b]["se"])
        assert abs(st[a]["mean"] - st[b]["mean"]) <= 2 * se, (a, st[a], st[b])
    assert st["sigma_lid_Pa"]["mean"] > 0 and 0 < st["mu_lid"]["mean"] < 1
    # the central-region contact stress tells the same story as the lid, within a few SE
    assert abs(st["tau_Pa"]["mean"] - st["tau_lid_Pa"]["mean"]) < 5 * math.hypot(st["tau_Pa"]["se"], st["tau_lid_Pa"]["se"])


def test_wall_contacts_have_the_intended_friction(result):
    c = result["contact"]
    assert c["yade_values"]["tangensOfFrictionAngle"] == pytest.approx(0.5)
    assert c["yade_values_wall"]["tangensOfFrictionAngle"] == pytest.approx(0.3)
    assert c["yade_values_wall"]["maxRollPl"] == pytest.approx(0.6 * c["yade_values"]["maxRollPl"])


def test_escape_guard_trips(tmp_path):
    """A particle put outside the gap (test fault hook) stops the run with the reason."""
    p = run_yade(SCENE, ARGS + ["strain_end=0.05", "window_start=0", "window_end=0.05", "sample_strain=0.005"],
                 env={"GRANSHEAR_RESULTS": str(tmp_path), "GRANSHEAR_FAULT": "escape@0.02"}, check=False)
    assert p.returncode == 3
    (f,) = [x for x in os.listdir(tmp_path) if x.endswith(".json")]
    r = json.loads((tmp_path / f).read_text())
    assert r["status"] == "incomplete" and "escaped the gap between base and lid" in r["reason"]


def test_viscel_allowed_here_refused_under_lees_edwards(tmp_path):
    p = run_yade(os.path.join(SCRIPTS, "lebc_shear.py"), ["contact_law=viscel", "mu_r=0"],
                 env={"GRANSHEAR_RESULTS": str(tmp_path)}, check=False)
    assert p.returncode == 2 and "boundary-pair" in p.stdout
