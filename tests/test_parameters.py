"""Parameter validation: each rule refuses a bad value with the name, value and range."""
import os

import pytest

import parameters as P
from conftest import SCRIPTS, run_yade


def test_defaults_valid_and_auto_resolved():
    p = P.validate({})
    assert p["contact_law"] == "cohfrict" and p["rolling_law"] == "elastic_plastic"
    p0 = P.validate({"mu_r": 0.0})
    assert p0["contact_law"] == "frictvisco" and p0["rolling_law"] == "none"


@pytest.mark.parametrize("given,words", [
    ({"phi": 0.74}, ["phi", "0.74", "(0.0, 0.74)"]),
    ({"phi": 0.0}, ["phi", "(0.0, 0.74)"]),
    ({"mu_s": -0.1}, ["mu_s", "-0.1", "[0.0"]),
    ({"mu_r": -1}, ["mu_r", "[0.0"]),
    ({"gamma": 0}, ["gamma", "(0.0"]),
    ({"dt_frac": 0.5}, ["dt_frac", "0.5", "0.2]"]),
    ({"dt_frac": 0}, ["dt_frac", "(0.0"]),
    ({"N": 20}, ["N=20", "N >= "]),
    ({"N": 250.5}, ["N", "integer"]),
    ({"window_start": 6, "window_end": 13}, ["window_end=13", "strain_end=12"]),
    ({"window_start": 8, "window_end": 7}, ["window_start=8"]),
    ({"sample_strain": 1.0}, ["sample_strain", "10 samples"]),
    ({"contact_law": "hertz"}, ["contact_law", "hertz", "frictvisco"]),
    ({"rolling_law": "viscous"}, ["rolling_law", "viscous", "elastic_plastic"]),
    ({"contact_law": "viscel"}, ["viscel", "boundary-pair"]),
    ({"mu_r": 0.1, "rolling_law": "none"}, ["mu_r=0.1", "rolling law", "cohfrict"]),
    ({"mu_r": 0.1, "contact_law": "cohfrict", "rolling_law": "none"}, ["mu_r=0.1"]),
    ({"mu_r": 0.0, "rolling_law": "elastic_plastic"}, ["mu_r=0"]),
    ({"mu_r": 0.1, "contact_law": "frictvisco"}, ["frictvisco"]),
    ({"phi_target": 0.6}, ["unknown parameter", "phi_target"]),
    ({"mu_s": "0.3"}, ["mu_s", "number"]),
    ({"gamma": float("nan")}, ["gamma", "finite"]),
    ({"tangential_spring": "reset"}, ["tangential_spring", "reset", "truncate, keep"]),
])
def test_refused(given, words):
    with pytest.raises(P.ParameterError) as exc:
        P.validate(given)
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_viscel_allowed_without_velocity_gradient():
    assert P.validate({"contact_law": "viscel", "mu_r": 0}, scene="sbc")["contact_law"] == "viscel"
    with pytest.raises(P.ParameterError, match="mu_r=0.1 with contact_law='viscel'"):
        P.validate({"contact_law": "viscel", "mu_r": 0.1}, scene="sbc")


def test_table_checked_as_a_whole(tmp_path):
    t = tmp_path / "t.table"
    t.write_text("description mu_s mu_r phi contact_law\n"
                 "ok1 0.3 0.1 0.6 'auto'\n"
                 "bad1 0.3 0.1 0.80 'auto'   # phi too high\n"
                 "ok2 * 0 0.58 'frictvisco'\n"
                 "bad2 0.3 0 0.6 'viscel'\n")
    with pytest.raises(P.ParameterError) as exc:
        P.check_table(str(t))
    msg = str(exc.value)
    assert "t.table:3 (bad1)" in msg and "t.table:5 (bad2)" in msg
    assert "ok1" not in msg and "ok2" not in msg
    t.write_text("description mu_s mu_r\nx 0.3 0\ny 0.5 0\n")
    rows = P.check_table(str(t))
    assert [r[0] for r in rows] == [2, 3] and rows[1][2]["mu_s"] == 0.5


def test_scene_refuses_before_building(tmp_path):
    """The scene exits 2 with the message, and writes no result file."""
    p = run_yade(os.path.join(SCRIPTS, "lebc_shear.py"), ["phi=0.8"],
                 env={"GRANSHEAR_RESULTS": str(tmp_path)}, check=False)
    assert p.returncode == 2
    assert "parameter error: phi=0.8: outside the allowed range (0.0, 0.74)" in p.stdout
    assert list(tmp_path.iterdir()) == []


def test_tangential_spring_kept_only_where_an_engine_has_it(tmp_path):
    """keep names the run and is refused by YADE's scenes (exit 2, no result file): the baffled
    box at validation, the Lees-Edwards scene when it starts (only LAMMPS's scene has it)."""
    p = P.validate(dict(mu_r=0.0, tangential_spring="keep"))
    assert P.run_name(p).endswith("_frictvisco_keep_s1")
    assert P.run_name(P.validate(dict(mu_r=0.0))).endswith("_frictvisco_s1")
    with pytest.raises(P.ParameterError, match="LAMMPS scene"):
        P.validate(dict(mu_r=0.0, tangential_spring="keep", N=250), "sbc")
    r = run_yade(os.path.join(SCRIPTS, "lebc_shear.py"), ["mu_r=0", "tangential_spring=keep"],
                 env={"GRANSHEAR_RESULTS": str(tmp_path)}, check=False)
    assert r.returncode == 2 and "tangential_spring='keep': lebc_shear has truncate only" in r.stdout
    assert list(tmp_path.iterdir()) == []


def test_scene_refuses_unknown_table_column(tmp_path):
    t = tmp_path / "t.table"
    t.write_text("description mu_s colour\nx 0.3 1\n")
    p = run_yade(os.path.join(SCRIPTS, "lebc_shear.py"), env={"YADE_BATCH": "%s:2" % t,
                 "GRANSHEAR_RESULTS": str(tmp_path)}, check=False)
    assert p.returncode == 2 and "unknown parameter(s) colour" in p.stdout


def test_accept_lebc_defect_is_explicit_and_narrow():
    """Stock viscel runs under Lees-Edwards only when asked, to measure the defect; the flag is
    refused where it would change nothing."""
    p = P.validate({"contact_law": "viscel", "mu_r": 0, "accept_lebc_defect": 1})
    assert p["contact_law"] == "viscel"
    with pytest.raises(P.ParameterError, match="accept_lebc_defect=1: only for a law that fails"):
        P.validate({"contact_law": "frictvisco", "mu_r": 0, "accept_lebc_defect": 1})
    with pytest.raises(P.ParameterError, match="accept_lebc_defect=1: only for"):
        P.validate({"contact_law": "viscel", "mu_r": 0, "accept_lebc_defect": 1}, scene="sbc")


def test_derived_against_hand_values():
    """parameters.derived: dt = tc/50 = 5.03e-8 s (SPEC), L of 2000 spheres of 0.425 mm at
    phi 0.6, the schedule, the guard's reference and the stress scale, by hand."""
    import math
    p = P.validate({"N": 2000, "phi": 0.6, "mu_r": 0.0})
    d = P.derived(p)
    m = 1450.0 * math.pi * 0.425e-3 ** 3 / 6
    tc = math.pi / (math.sqrt(5e4 / (m / 2)) * math.sqrt(1 - 0.09))
    L = (2000 * math.pi * 0.425e-3 ** 3 / 6 / 0.6) ** (1 / 3)
    assert d["dt_s"] == pytest.approx(tc / 50, rel=1e-12) and d["dt_s"] == pytest.approx(5.03e-8, rel=1e-3)
    assert d["L_m"] == pytest.approx(L, rel=1e-12) and d["H_m"] == d["L_m"]
    assert d["shear_steps"] == round(12.0 / (100 * tc / 50)) and d["sample_every_steps"] == round(0.01 / (100 * tc / 50))
    assert d["ke_ref_J"] == pytest.approx(0.5 * 2000 * m * ((100 * L) ** 2 + 0.5 ** 2), rel=1e-12)
    assert d["stress_scale_Pa"] == pytest.approx(5e4 / 0.425e-3) and d["strain_per_step"] == pytest.approx(100 * tc / 50)
    s = P.derived(P.validate({"N": 2000, "phi": 0.6, "mu_r": 0.1, "aspect": 2.0}, "sbc"), "sbc")
    assert s["H_m"] == pytest.approx(2 * s["L_m"]) and s["v_shear_m_s"] == pytest.approx(100 * s["H_m"])


def test_run_name_of_a_baffled_box_with_a_law_refused_under_lees_edwards():
    """viscel fails the boundary-pair test, so only the Lees-Edwards cell refuses it; naming an
    sbc run with it must not (it ended the sbc scene with a traceback before its first step)."""
    p = P.validate(dict(contact_law="viscel", mu_r=0.0, aspect=2.0), "sbc")
    assert P.run_name(p) == "A2_mus0.5_mur0_phi0.60_g100_N2000_viscel_s1"
