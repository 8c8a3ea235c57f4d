"""A tiny sheared Lees-Edwards cell, run end to end through the scene itself."""
import json
import math
import os

import pytest

from conftest import SCRIPTS, run_yade

SCENE = os.path.join(SCRIPTS, "lebc_shear.py")
ARGS = ["N=200", "phi=0.6", "mu_s=0.5", "mu_r=0.1", "strain_end=1.0", "window_start=0.5",
        "window_end=1.0", "seed=7"]
DOCUMENTED = {"format", "scene", "status", "reason", "params", "params_explicit", "derived",
              "contact", "structure", "provenance", "cost", "series", "steady"}


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("lebc")
    p = run_yade(SCENE, ARGS, env={"GRANSHEAR_RESULTS": str(out)}, timeout=600)   # a hang guard: 181 s on a slow machine beside two runs
    files = [f for f in os.listdir(out) if f.endswith(".json")]
    assert len(files) == 1, files
    with open(out / files[0]) as f:
        return json.load(f), p.stdout


def test_complete_with_documented_fields(result):
    r, _ = result
    assert r["status"] == "complete" and r["reason"] is None
    assert DOCUMENTED <= set(r)
    assert r["format"] == "granshear-result/1"
    for key in ("yade_version", "git_revision", "description", "started_utc"):
        assert r["provenance"][key]
    assert r["provenance"]["yade_version"].startswith("2023")
    for key in ("tc_s", "dt_s", "mass_kg", "shear_steps", "pack_steps", "L_m"):
        assert r["derived"][key] > 0
    assert r["params"]["seed"] == 7 and "seed" in r["params_explicit"]
    assert r["cost"]["wall_s"] > 0 and r["cost"]["shear_particle_steps_per_s"] > 0


def test_phi_held_and_strain_equals_gamma_t(result):
    r, _ = result
    d = r["derived"]
    assert d["phi_after_pack"] == pytest.approx(0.6, abs=1e-9)
    assert d["phi_end"] == pytest.approx(0.6, abs=1e-9)
    assert d["cell_strain"] == pytest.approx(d["strain_from_steps"], rel=1e-9)
    assert d["strain_from_steps"] == pytest.approx(1.0, abs=r["params"]["gamma"] * d["dt_s"])
    series = r["series"]
    assert series["strain"][-1] == pytest.approx(d["strain_from_steps"], rel=1e-12)


def test_stresses_finite_compressive_and_friction_between_0_and_1(result):
    r, _ = result
    st = r["steady"]
    for q in ("tau_Pa", "sigma_Pa", "p_Pa", "mu_app", "Z"):
        assert math.isfinite(st[q]["mean"]) and math.isfinite(st[q]["se"]) and st[q]["se"] > 0
    assert st["sigma_Pa"]["mean"] > 0 and st["p_Pa"]["mean"] > 0
    assert 0 < st["mu_app"]["mean"] < 1
    assert st["n_samples"] >= 10
    # the kinetic (streaming) stress is reported separately and is negligible here
    assert abs(st["kinetic_zz_Pa"]["mean"]) < 1e-3 * st["sigma_Pa"]["mean"]


def test_law_recorded_and_read_back(result):
    r, _ = result
    c = r["contact"]
    assert c["law"] == "cohfrict" and c["rolling_law"] == "elastic_plastic"
    assert "no normal or tangential dashpot" in c["deviation_from_paper"]
    assert c["yade_values"]["kn"] == pytest.approx(5e4) and c["yade_values"]["ks"] == pytest.approx(5e4)
    assert c["yade_values"]["maxRollPl"] == pytest.approx(0.1 * r["derived"]["R_m"])


def test_not_a_crystal_and_progress_printed(result):
    r, out = result
    assert r["structure"]["after_pack"] < 0.95 and r["structure"]["end"] < 0.95
    assert "gamma*t =" in out and "ETA" in out


def test_seeded_packing_reproducible(tmp_path):
    """Same seed, same packing: two short runs give bit-identical series (one thread)."""
    args = ["N=150", "phi=0.58", "strain_end=0.05", "window_start=0", "window_end=0.05",
            "sample_strain=0.005", "seed=3"]
    rs = []
    for k in range(2):
        out = tmp_path / str(k)
        run_yade(SCENE, args, env={"GRANSHEAR_RESULTS": str(out)})
        (f,) = out.iterdir()
        rs.append(json.loads(f.read_text()))
    assert rs[0]["series"]["s_yz"] == rs[1]["series"]["s_yz"]
    assert rs[0]["series"]["s_zz"] == rs[1]["series"]["s_zz"]
