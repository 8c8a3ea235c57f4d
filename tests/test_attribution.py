"""The attribution screen's analysis and page (studies/attribution.py,
granshear_analysis/attribution_report.py) on synthetic rows with known answers."""
import json
import math
import os

import numpy as np
import pandas as pd
import pytest

import attribution
import parameters as P
from granshear_analysis import attribution_report, campaign_report, paper as paper_tables, plots, runtable as rt
from test_runtable import fake_result


def screen_rows(tmp_path, mu_i, seeds=(1, 2, 3)):
    """Rows of the screen: every variant of `mu_i` ({variant: slope}) on the locus
    tau = 30 Pa + mu_i sigma, sigma = 1000 Pa exp(30 (phi - 0.58))."""
    folder, path = str(tmp_path / "res"), str(tmp_path / "att.jsonl")
    os.makedirs(folder, exist_ok=True)
    design = {}
    for k, (v, p) in enumerate(attribution.design(seeds, tuple(mu_i))):
        sigma = 1000.0 * math.exp(30 * (p["phi"] - 0.58))
        r = fake_result(dict(p, strain_end=8.0), tau=30 + mu_i[v] * sigma, sigma=sigma, seed=k, n=801)
        r["series"]["strain"] = list(np.linspace(0, 8, 801))
        with open(os.path.join(folder, P.run_name(p) + ".json"), "w") as f:
            json.dump(r, f)
        design[P.run_name(p)] = p
    rt.collect(folder, path, design, attribution.WINDOWS)
    rows = rt.read(path)
    idx = attribution.design_index()
    rows["variant"] = [idx[k][0] for k in rows.key]
    return rows


def test_effects_and_the_rule_on_synthetic_rows(tmp_path):
    rows = screen_rows(tmp_path, {"base": 0.45, "own_spin": 0.55, "R/2": 0.45})
    t = attribution.analyse(rows).set_index("variant")
    assert t.loc["base", "mu_i"] == pytest.approx(0.45, abs=0.002)
    assert t.loc["own_spin", "d_mu_i"] == pytest.approx(0.10, abs=0.003)
    assert t.loc["own_spin", "counts"] and not t.loc["R/2", "counts"]          # the same locus: no effect
    assert (t.mu_i_se < attribution.SE_TARGET).all() and (t.seeds == 3).all()
    assert t.loc["own_spin", "d_mu_i_se"] == pytest.approx(math.hypot(t.loc["own_spin", "mu_i_se"],
                                                                     t.loc["base", "mu_i_se"]))
    page = tmp_path / "PAPER_COMPARISON.md"
    line = attribution_report.write(t.reset_index(), str(page), attribution.SETTING, attribution.PHI,
                                    attribution.SE_TARGET, attribution.Z_COUNTS, "att.jsonl",
                                    not_run=[("kr10", "3", "kr x 10")])
    text = page.read_text()
    assert "2 variants screened, 1 count" in line
    assert "2 variants against the base" in text and "not run yet (no row): `kr10` (cause 3, kr x 10)" in text
    assert "| cause | reading | setting | effect on tau/sigma (phi 0.60) | effect on mu_i | SE | z | counts | cost |" in text
    assert "own_spin (eq. 5 on the particle's own spin" in text          # named in what remains


def test_a_variant_is_compared_with_its_own_base_where_one_is_named(tmp_path):
    """kr0.1 changes the base's rolling spring, own_spin is compared with mu_r0 as the LAMMPS
    screen compares readings with its mu_r 0: each effect is against the variant named for it,
    and the table says which; a named base without rows falls back to the base."""
    rows = screen_rows(tmp_path, {"mu_r0": 0.36, "base": 0.43, "own_spin": 0.37, "kr0.1": 0.40})
    t = attribution.analyse(rows, base="mu_r0", compared_with={"kr0.1": "base", "R/2": "base"}).set_index("variant")
    assert t.loc["kr0.1", "compared_with"] == "base" and t.loc["own_spin", "compared_with"] == "mu_r0"
    assert t.loc["kr0.1", "d_mu_i"] == pytest.approx(-0.03, abs=0.003)         # against base, not mu_r0 (+0.04)
    assert t.loc["own_spin", "d_mu_i"] == pytest.approx(0.01, abs=0.003)
    assert t.loc["kr0.1", "paired_d_mu_i"] == pytest.approx(-0.03, abs=0.003)
    assert t.loc["kr0.1", "d_mu_i_se"] == pytest.approx(math.hypot(t.loc["kr0.1", "mu_i_se"], t.loc["base", "mu_i_se"]))
    tab = attribution_report.attribution_rows(t.reset_index(), "N 500", "mu_r0").set_index("reading")
    kr = tab.loc[attribution.VARIANTS["kr0.1"][1]]
    assert "against `base`" in kr.setting and "x `base` per run" in kr.cost
    assert "against" not in tab.loc[attribution.VARIANTS["own_spin"][1]].setting
    alone = attribution.analyse(rows[rows.variant != "base"], base="mu_r0", compared_with={"kr0.1": "base"})
    assert alone.set_index("variant").loc["kr0.1", "d_mu_i"] == pytest.approx(0.04, abs=0.003)


def test_stress_readings_against_hand_values():
    """A run whose tensor is known: s_zz 1000, s_xx = s_yy 800 (p = 866.67), s_yz = -400,
    s_zy = -390, kinetic k_yz 10, k_zz 20: every reading by hand."""
    base = {"s_xx_Pa": 800.0, "s_yy_Pa": 800.0, "s_zz_Pa": 1000.0, "s_yz_Pa": -400.0, "s_zy_Pa": -390.0,
            "k_xx_Pa": 20.0, "k_yy_Pa": 20.0, "k_zz_Pa": 20.0, "k_yz_Pa": 10.0, "mu_s": 0.5, "mu_r": 0.0,
            "contact_law": "frictvisco"}
    rows = pd.DataFrame([dict(base, phi=phi) for phi in (0.58, 0.60)])
    r = attribution.stress_readings(rows).set_index("reading").mean_over_runs
    p = 2600.0 / 3
    assert r["tau/s_zz (contact)"] == pytest.approx(0.4)
    assert r["tau/p (contact)"] == pytest.approx(400 / p)
    assert r["tau/s_zz (contact + kinetic)"] == pytest.approx(410 / 1020)
    assert r["tau/p (contact + kinetic)"] == pytest.approx(410 / (p + 20))
    assert r["tau_zy/s_zz (the other shear component)"] == pytest.approx(0.39)


def test_paired_effect_seed_by_seed(tmp_path):
    """Seeds whose variant and base share a seed-dependent offset of the slope: the paired
    difference has (nearly) no scatter, the unpaired one does; with one seed no SE."""
    rows = screen_rows(tmp_path, {"base": 0.45, "own_spin": 0.40})
    bump = {1: 0.0, 2: 0.03, 3: -0.03}                 # a shared, seed-dependent shift of tau
    rows["tau_Pa"] = rows.tau_Pa + [bump[s] * sg for s, sg in zip(rows.seed, rows.sigma_Pa)]
    e = attribution.paired_effect(rows, "own_spin")
    assert e["paired_seeds"] == 3 and e["paired_d_mu_i"] == pytest.approx(-0.05, abs=0.003)
    assert e["paired_d_mu_i_se"] < 0.003 and abs(e["paired_z"]) > 10
    one = attribution.paired_effect(rows[rows.seed == 1], "own_spin")
    assert one["paired_seeds"] == 1 and math.isnan(one["paired_d_mu_i_se"])
    assert attribution.paired_effect(rows, "base")["paired_seeds"] == 0
    # the shift puts both variants' SE above the target: the seeds their scatter asks for, and the cost
    t = attribution.analyse(rows).set_index("variant")
    for v in ("base", "own_spin"):
        r = t.loc[v]
        assert r.mu_i_se > attribution.SE_TARGET and not r.meets_se_target
        assert r.seeds_to_target == math.ceil(3 * (r.mu_i_se / attribution.SE_TARGET) ** 2) > 3
        assert r.core_h_to_target == pytest.approx((r.seeds_to_target - 3) * 3 * r.wall_s_per_run / 3600.0)
    text = attribution_report._to_target_text(t.reset_index())
    assert text.startswith("Short of the SE target") and "own_spin 3 -> %d seeds" % t.loc["own_spin", "seeds_to_target"] in text
    assert attribution_report._to_target_text(t.reset_index().assign(seeds_to_target=3)) == ""


def test_one_seed_never_meets_the_target(tmp_path):
    """With one seed a variant's SE is its runs' own (a floor), however small: no effect counts
    on it, and the page says why."""
    rows = screen_rows(tmp_path, {"base": 0.45, "own_spin": 0.55}, seeds=(1,))
    t = attribution.analyse(rows).set_index("variant")
    assert (t.mu_i_se < attribution.SE_TARGET).all() and not t.meets_se_target.any() and not t.counts.any()
    assert "not yet: one seed" in attribution_report.attribution_rows(t.reset_index(), "N 500").counts.iloc[0]


def test_order_rows_against_hand_values():
    """Two runs at N 500, Z 4 (N_b = 1000 bonds, Q6_rand = 1/sqrt(1000)) with Q6 0.05 and
    0.03, drifts 0.01 and -0.01; a run without Q6 (made before it was sampled) is left out."""
    rows = pd.DataFrame({"label": ["base"] * 3, "N": [500] * 3, "phi": [0.62] * 3, "Z": [4.0, 4.0, 4.0],
                         "q6": [0.05, 0.03, np.nan], "q6_drift": [0.01, -0.01, np.nan]})
    o = attribution_report.order_rows(rows).iloc[0]
    assert o.runs == 2 and o.q6 == pytest.approx(0.04) and o.q6_sd == pytest.approx(0.02 / math.sqrt(2))
    assert o.q6_rand == pytest.approx(1 / math.sqrt(1000))
    assert o.q6_over_rand == pytest.approx(0.04 * math.sqrt(1000))
    assert o.q6_over_fcc == pytest.approx(0.04 / 0.575)
    assert o.q6_drift == pytest.approx(0.0) and o.q6_drift_sd == pytest.approx(0.02 / math.sqrt(2))
    assert attribution_report.order_rows(rows.iloc[2:]).empty


def test_rate_unit_reading_against_hand_values():
    """0.1 m/s over cells of 5 and 4 mm is 20-25 1/s; the jammed mu_r-0 runs' I range; the
    paper's largest change of mu_i at mu_r 0 between its rates (|0.30 - 0.32| = 0.02 here;
    mu_r 0.1's larger change is not counted)."""
    rows = pd.DataFrame({"phi": [0.58, 0.60, 0.62, 0.62], "mu_r": [0.0, 0.0, 0.0, 0.1],
                         "inertial_number": [0.05, 0.002, 0.001, 0.5]})
    paper = pd.DataFrame({"mu_s": [0.1, 0.1, 0.5, 0.5, 0.5, 0.5], "mu_r": [0.0, 0.0, 0.0, 0.0, 0.1, 0.1],
                          "gamma_1_s": [10, 100, 10, 100, 10, 100], "mu_i": [0.25, 0.26, 0.30, 0.32, 0.30, 0.40]})
    r = attribution_report.rate_unit_reading(rows, paper, {0.56: 5e-3, 0.62: 4e-3})
    assert r["gamma_alt_1_s"] == pytest.approx((20.0, 25.0))
    assert r["runs_jammed"] == 2 and r["I_jammed"] == pytest.approx((0.001, 0.002))
    assert r["paper_d_mu_i_max"] == pytest.approx(0.02)


def test_readings_side_by_side_against_hand_values():
    """Table 5 0.36 at mu_r 0.1 and 0.34 at mu_r 0 (noise 0.01 and 0.002): a reading at
    0.44 +- 0.008 differs in value (z 0.08/hypot(0.008, 0.01) = 6.2) and in effect
    ((0.44-0.37) - 0.02 = 0.05 over hypot(0.008, 0.001, 0.01, 0.002) = 3.8); one at
    0.365 +- 0.009 agrees in both; one whose SE misses the target is 'not yet' unless it
    differs anyway."""
    an = pd.DataFrame({"variant": ["base", "own_spin", "R/2", "mu_r0"], "reading": ["d", "o", "r", "z"],
                       "seeds": [4, 3, 2, 2], "mu_i": [0.44, 0.365, 0.41, 0.37], "mu_i_se": [0.008, 0.009, 0.02, 0.001],
                       "meets_se_target": [True, True, False, True]})
    r = attribution_report.readings_rows(an, (0.36, 0.34), (0.01, 0.002), 3.0).set_index("variant")
    assert list(r.index) == ["base", "own_spin", "R/2"]
    assert r.z_value["base"] == pytest.approx(0.08 / math.hypot(0.008, 0.01))
    assert r.rolling_effect["base"] == pytest.approx(0.07) and r.table5_effect["base"] == pytest.approx(0.02)
    assert r.z_effect["base"] == pytest.approx(0.05 / math.sqrt(0.008 ** 2 + 0.001 ** 2 + 0.01 ** 2 + 0.002 ** 2))
    assert (r.value["base"], r.effect["base"]) == ("differs", "differs")
    assert (r.value["own_spin"], r.effect["own_spin"]) == ("agrees", "agrees")
    assert r.value["R/2"].startswith("not yet") and r.effect["R/2"].startswith("not yet")
    assert attribution_report.readings_rows(an[an.variant != "mu_r0"], (0.36, 0.34), (0.01, 0.002), 3.0).empty
    # a reading whose own mu_r 0 is not measured yet falls back to "mu_r0", and says so
    b = attribution_report.readings_rows(an, (0.36, 0.34), (0.01, 0.002), 3.0, baselines={"own_spin": "x0"})
    assert b.set_index("variant").effect_from["own_spin"] == "mu_r0"


def test_the_readings_figure_rows_take_each_readings_own_mu_r_0(tmp_path):
    """A screened reading's mu_r 0 is the screen's mu_r 0 variant (0.37 +- 0.001), its paper
    noise the readings table's (0.01); a whole mu_r 0.1 series' mu_r 0 is its law's mu_r 0
    series at the same mu_s with the reading of eq. 5 taken off (lammps_paper+own_spin ->
    lammps_paper), NaN where none, its paper noise the series' own; only the screen's mu_s; the
    figure is drawn, and nothing is drawn from no rows."""
    an = pd.DataFrame({"variant": ["base", "own_spin_lammps", "mu_r0"], "reading": ["d", "o", "z"],
                       "seeds": [4, 1, 2], "mu_i": [0.44, 0.365, 0.37], "mu_i_se": [0.008, 0.009, 0.001],
                       "meets_se_target": [True, False, True]})
    readings = attribution_report.readings_rows(an, (0.36, 0.34), (0.01, 0.002), 3.0, ("base", "own_spin_lammps"))
    rolling = pd.DataFrame({"contact_law": ["lammps_paper", "lammps_paper+own_spin", "lammps_paper+keep", "lammps_paper"],
                            "mu_s": [0.5, 0.5, 0.5, 0.3], "n_phi": 7, "mu_i": [0.41, 0.38, 0.39, 0.4],
                            "mu_i_se": [0.004, 0.003, 0.005, 0.004], "mu_i_se_paper": [0.015, 0.016, 0.017, 0.014],
                            "scatter_from": ["series", "none", "series", "series"]})
    column = pd.DataFrame({"contact_law": ["lammps_paper", "lammps_paper", "lammps_paper"], "mu_s": [0.5, 0.5, 0.3],
                           "mu_r": [0.0, 0.1, 0.0], "n_phi": 7, "mu_i": [0.366, 0.41, 0.34], "mu_i_se": [0.001, 0.004, 0.001]})
    f = attribution_report.readings_figure_rows(readings, rolling, column, 0.5).set_index("label")
    assert list(f.index) == ["base (4 seeds)", "own_spin_lammps (1 seed)", "lammps_paper (rolling spring)",
                             "lammps_paper+own_spin, SE a floor", "lammps_paper+keep (rolling spring)"]
    assert f.group["base (4 seeds)"] == "N 500 screen, YADE" and f.group["own_spin_lammps (1 seed)"] == "N 500 screen, LAMMPS"
    assert f.mu_i_r0["base (4 seeds)"] == pytest.approx(0.37) and f.mu_i_r0_se["base (4 seeds)"] == pytest.approx(0.001)
    assert f.mu_i_r0["lammps_paper (rolling spring)"] == 0.366 and f.mu_i_r0["lammps_paper+own_spin, SE a floor"] == 0.366
    assert math.isnan(f.mu_i_r0["lammps_paper+keep (rolling spring)"])
    assert f.paper_se["base (4 seeds)"] == 0.01 and f.paper_se["lammps_paper+own_spin, SE a floor"] == 0.016
    figure = plots.readings_side_by_side(f.reset_index(), (0.36, 0.34), str(tmp_path / "r.png"), "c")
    assert figure and os.path.getsize(figure) > 10000
    assert plots.readings_side_by_side(f.iloc[:0], (0.36, 0.34), str(tmp_path / "s.png"), "c") is None
    assert attribution_report.readings_figure_rows(None, None, None, 0.5).empty
    assert "![The readings of eq. 5" in "\n".join(attribution_report._readings_section(readings, 3.0, "", None, "r.png"))


def test_dashpot_rows_against_hand_values():
    """LAMMPS one run at phi 0.62 (0.366 +- 0.002), frictvisco two seeds there (0.364 and
    0.366: mean 0.365, SE 0.001) and a cohfrict run that is not counted: diff +0.001,
    z 0.001 / hypot(0.002, 0.001); a phi only one side has is left out, and so is the run of
    another reading of the paper's model (the spring kept on sliding: before, it was pooled)."""
    lammps = pd.DataFrame({"mu_s": [0.5, 0.5, 0.5], "mu_r": [0.0, 0.0, 0.0], "phi": [0.62, 0.61, 0.62],
                           "contact_law": ["lammps_paper"] * 2 + ["lammps_paper+keep"],
                           "mu_app": [0.366, 0.37, 0.32], "mu_app_se": [0.002, 0.002, 0.002]})
    yade = pd.DataFrame({"mu_s": [0.5] * 3, "mu_r": [0.0] * 3, "phi": [0.62] * 3,
                         "contact_law": ["frictvisco", "frictvisco", "cohfrict"], "mu_app": [0.364, 0.366, 0.30],
                         "mu_app_se": [0.002, 0.002, 0.002]})
    d = attribution_report.dashpot_rows(lammps, yade)
    assert len(d) == 1
    r = d.iloc[0]
    assert (r.lammps_runs, r.frictvisco_runs) == (1, 2)
    assert r.frictvisco == pytest.approx(0.365) and r.frictvisco_se == pytest.approx(0.001)
    assert r["diff"] == pytest.approx(0.001) and r.diff_se == pytest.approx(math.hypot(0.002, 0.001))
    assert r.z == pytest.approx(0.001 / math.hypot(0.002, 0.001))
    assert attribution_report.dashpot_rows(lammps.iloc[:0], yade).empty


def test_dashpot_loci_against_hand_values():
    """Whole mu_r 0 series only: LAMMPS 0.366 +- 0.002 against frictvisco 0.363 +- 0.0015 at
    mu_s 0.5 gives +0.003 +- 0.0025 (z 1.2); a LAMMPS series short of seven phi, a mu_r 0.1
    one and a mu_s without frictvisco are left out."""
    col = pd.DataFrame({"mu_s": [0.5, 0.5, 0.3, 0.3, 0.5, 0.7], "mu_r": [0.0, 0.0, 0.0, 0.0, 0.1, 0.0],
                        "contact_law": ["lammps_paper", "frictvisco", "lammps_paper", "frictvisco", "lammps_paper",
                                        "lammps_paper"],
                        "n_phi": [7, 7, 5, 7, 7, 7], "mu_i": [0.366, 0.363, 0.30, 0.31, 0.40, 0.38],
                        "mu_i_se": [0.002, 0.0015, 0.002, 0.002, 0.002, 0.002],
                        "scatter_from": ["none", "series", "none", "none", "none", "none"]})
    d = attribution_report.dashpot_loci(col)
    assert list(d.mu_s) == [0.5]
    r = d.iloc[0]
    assert r["diff"] == pytest.approx(0.003) and r.diff_se == pytest.approx(0.0025) and r.z == pytest.approx(1.2)
    assert (r.lammps_scatter_from, r.frictvisco_scatter_from) == ("none", "series")
    assert attribution_report.dashpot_loci(col.iloc[:0]).empty


def test_gap_over_mu_s_against_hand_values():
    """Table 5 at 100 1/s, mu_r 0 (0.260, 0.307, 0.340, 0.359, 0.373 at mu_s 0.1-0.9): ours 0.366
    at mu_s 0.5 sits on the paper's curve at mu_s 0.7 + 0.2 * 7/14 = 0.8 (ratio 1.6), 0.333 at
    mu_s 0.3 at 0.5 - 0.2 * 7/33 (ratio 1.525); gaps +0.026 and +0.026 with equal weights give
    +0.026, chi2 0; 0.40, above the curve's top, has no equivalent; a series short of seven phi
    and a mu_r 0.1 series are left out."""
    paper = paper_tables.table5()
    col = pd.DataFrame({"mu_s": [0.5, 0.3, 0.9, 0.7, 0.5], "mu_r": [0.0, 0.0, 0.0, 0.0, 0.1],
                        "contact_law": ["frictvisco"] * 3 + ["lammps_paper", "frictvisco"],
                        "n_phi": [7, 7, 7, 5, 7], "mu_i": [0.366, 0.333, 0.40, 0.37, 0.45],
                        "mu_i_se": [0.003, 0.003, 0.004, 0.003, 0.003], "mu_i_se_paper": [0.0, 0.0, 0.003, 0.0, 0.0]})
    rows, summary = attribution_report.gap_over_mu_s(col, paper)
    assert list(zip(rows.contact_law, rows.mu_s)) == [("frictvisco", 0.3), ("frictvisco", 0.5), ("frictvisco", 0.9)]
    r = rows.set_index("mu_s")
    assert r.loc[0.5, "mu_s_paper_equiv"] == pytest.approx(0.8) and r.loc[0.5, "mu_s_ratio"] == pytest.approx(1.6)
    assert r.loc[0.3, "mu_s_paper_equiv"] == pytest.approx(0.5 - 0.2 * 7 / 33)
    assert math.isnan(r.loc[0.9, "mu_s_paper_equiv"])
    assert r.loc[0.5, "diff"] == pytest.approx(0.026) and r.loc[0.5, "z"] == pytest.approx(0.026 / 0.003)
    s = summary.set_index("contact_law").loc["frictvisco"]
    w = np.array([1 / 0.003 ** 2, 1 / 0.003 ** 2, 1 / 0.005 ** 2])
    d = np.array([0.026, 0.026, 0.027])
    gap = (w * d).sum() / w.sum()
    assert s.n_series == 3 and s.dof == 2 and s.gap == pytest.approx(gap) and s.gap_se == pytest.approx(w.sum() ** -0.5)
    assert s.chi2 == pytest.approx((w * (d - gap) ** 2).sum())
    # the ratio's SE through the curve's local slope: 0.07 per mu_s at 0.366, 0.165 at 0.333
    assert r.loc[0.5, "mu_s_ratio_se"] == pytest.approx(0.003 / 0.07 / 0.5)
    assert r.loc[0.3, "mu_s_ratio_se"] == pytest.approx(0.003 / 0.165 / 0.3) and math.isnan(r.loc[0.9, "mu_s_ratio_se"])
    wr = np.array([(0.003 / 0.165 / 0.3) ** -2, (0.003 / 0.07 / 0.5) ** -2])
    q = np.array([(0.5 - 0.2 * 7 / 33) / 0.3, 1.6])
    ratio = (wr * q).sum() / wr.sum()
    assert s.ratio == pytest.approx(ratio) and s.ratio_se == pytest.approx(wr.sum() ** -0.5) and s.ratio_dof == 1
    assert s.ratio_chi2 == pytest.approx((wr * (q - ratio) ** 2).sum())
    assert "one ratio fits" in "\n".join(attribution_report._gap_shape_section((rows, summary)))
    assert "one offset fits every mu_s" in "\n".join(attribution_report._gap_shape_section((rows, summary)))
    steep = col.assign(mu_i=[0.366, 0.307, 0.40, 0.37, 0.45])          # no gap at mu_s 0.3: not one offset
    text = "\n".join(attribution_report._gap_shape_section(attribution_report.gap_over_mu_s(steep, paper)))
    assert "not one offset" in text
    empty_rows, empty_summary = attribution_report.gap_over_mu_s(col.iloc[:0], paper)
    assert empty_rows.empty and empty_summary.empty


def test_stress_reading_gap_finds_the_reading_that_closes_the_column(tmp_path):
    """Two readings of sigma over one law's whole series at mu_s 0.1, 0.5, 0.9: "s_zz" sits
    0.02 below Table 5 (0.260, 0.340, 0.373) at each (one offset, chi2 0, but not zero), "p"
    on it; the section names p with that law as the reading that closes the column, and only
    that one; a law with one series has no chi2; no series: empty tables."""
    paper = paper_tables.table5()
    base = pd.DataFrame({"mu_s": [0.1, 0.5, 0.9], "mu_r": [0.0] * 3, "contact_law": ["lammps_paper+keep"] * 3,
                         "n_phi": [7] * 3, "mu_i_se": [0.002] * 3, "mu_i_se_paper": [0.0] * 3})
    one = pd.DataFrame({"mu_s": [0.5], "mu_r": [0.0], "contact_law": ["frictvisco"], "n_phi": [7],
                        "mu_i": [0.366], "mu_i_se": [0.003], "mu_i_se_paper": [0.0]})
    columns = {"tau/s_zz": pd.concat([base.assign(mu_i=[0.24, 0.32, 0.353]), one]),
               "tau/p": pd.concat([base.assign(mu_i=[0.26, 0.341, 0.372]), one.assign(mu_i=0.39)])}
    series, summary = attribution_report.stress_reading_gap(columns, paper)
    assert list(series.columns[:3]) == ["reading", "contact_law", "mu_s"] and len(series) == 8
    s = summary.set_index(["reading", "contact_law"])
    assert s.loc[("tau/s_zz", "lammps_paper+keep"), "gap"] == pytest.approx(-0.02)
    assert s.loc[("tau/s_zz", "lammps_paper+keep"), "chi2"] == pytest.approx(0.0, abs=1e-9)
    assert s.loc[("tau/p", "lammps_paper+keep"), "gap"] == pytest.approx(0.0, abs=1e-9)
    assert math.isnan(s.loc[("tau/p", "frictvisco"), "chi2"]) and s.loc[("tau/p", "frictvisco"), "dof"] == 0
    z = series.set_index(["reading", "contact_law", "mu_s"]).z
    assert z[("tau/s_zz", "lammps_paper+keep", 0.5)] == pytest.approx(-0.02 / 0.002)
    text = "\n".join(attribution_report._stress_section(None, "", (series, summary), "rows"))
    assert "Within 3 SE of zero with chi2 p > 0.01: tau/p with lammps_paper+keep" in text
    closing = [ln for ln in text.splitlines() if ln.startswith("Within 3 SE")][0]
    assert closing.count(" with lammps_paper") == 1 and text.index("mu_i (tau/s_zz)") < text.index("mu_i (tau/p)")
    # series by series: p with the law within the noise at all three mu_s, s_zz at none (z -10)
    agree = attribution_report.reading_agreement(series).set_index(["reading", "contact_law"])
    assert agree.loc[("tau/p", "lammps_paper+keep"), "within"] == "0.1, 0.5, 0.9"
    assert agree.loc[("tau/s_zz", "lammps_paper+keep"), "n_within"] == 0
    assert "0.5 (-0.020, z -10.0)" in agree.loc[("tau/s_zz", "lammps_paper+keep"), "off"]
    assert agree.index[0] == ("tau/p", "lammps_paper+keep")
    assert "Closest series by series: tau/p with lammps_paper+keep, within the paper's noise at mu_s 0.1, 0.5, 0.9 of its 3 series." in text
    assert "No reading of sigma" in "\n".join(attribution_report._stress_section(
        None, "", attribution_report.stress_reading_gap({"tau/s_zz": columns["tau/s_zz"]}, paper), "rows"))
    empty_series, empty_summary = attribution_report.stress_reading_gap({}, paper)
    assert empty_series.empty and empty_summary.empty
    figure = plots.stress_readings_column(series, paper, str(tmp_path / "f.png"), "caption")
    assert figure and os.path.getsize(figure) > 10000
    assert plots.stress_readings_column(empty_series, paper, str(tmp_path / "g.png"), "caption") is None
    assert "![" in "\n".join(attribution_report._stress_section(None, "", (series, summary), "rows", "f.png"))
    clause = attribution_report._stress_reading_text((series, summary))
    assert clause.startswith("only tau/p with lammps_paper+keep closes it")
    assert "lammps_paper+keep tau/s_zz -0.020 +- 0.001 (chi2 0.0 on 2), tau/p +0.000 +- 0.001 (chi2 0.5 on 2)" in clause
    assert "frictvisco tau/s_zz +0.026 +- 0.003, tau/p" in clause         # one series: no chi2
    assert "cause 5" in attribution_report._stress_reading_text(None)
    assert attribution_report._stress_reading_text(attribution_report.stress_reading_gap(
        {"tau/s_zz": columns["tau/s_zz"]}, paper)).startswith("no reading of sigma closes it")


def test_the_wall_share_reading_of_table5s_mu_s_against_hand_values():
    """Table 5's mu_s read as ours / 0.6: ours at 0.3 (0.3395) against Table 5 at 0.5 (0.340),
    at 0.5 (0.366) against Table 5 at 0.8333 (0.359 + 0.014 * 0.1333 / 0.2), at 0.06 (off
    Table 5's grid: only this reading) against 0.260; at 0.9 (Table 5 at 1.5) none; the chi2
    sums z^2 with nothing fitted."""
    paper = paper_tables.table5()
    col = pd.DataFrame({"mu_s": [0.3, 0.5, 0.06, 0.9], "mu_r": [0.0] * 4, "contact_law": ["lammps_paper"] * 4,
                        "n_phi": [7] * 4, "mu_i": [0.3395, 0.366, 0.262, 0.40], "mu_i_se": [0.002, 0.003, 0.002, 0.003],
                        "mu_i_se_paper": [0.0015, 0.0, 0.0015, 0.0]})
    rows, summary = attribution_report.gap_over_mu_s(col, paper, wall_share=0.6)
    r = rows.set_index("mu_s")
    assert r.loc[0.3, "mu_i_paper_wall"] == pytest.approx(0.340)
    assert r.loc[0.5, "mu_i_paper_wall"] == pytest.approx(0.359 + 0.014 * (0.5 / 0.6 - 0.7) / 0.2)
    assert r.loc[0.06, "mu_i_paper_wall"] == pytest.approx(0.260) and math.isnan(r.loc[0.06, "diff"])
    assert math.isnan(r.loc[0.06, "mu_s_ratio"]) and math.isnan(r.loc[0.9, "mu_i_paper_wall"])
    z = np.array([(0.3395 - 0.340) / 0.0025, (0.366 - r.loc[0.5, "mu_i_paper_wall"]) / 0.003, 0.002 / 0.0025])
    assert [r.loc[m, "z_wall"] for m in (0.3, 0.5, 0.06)] == pytest.approx(list(z))
    s = summary.iloc[0]
    assert s.n_series == 3 and s.n_wall == 3 and s.chi2_wall == pytest.approx((z ** 2).sum())
    text = "\n".join(attribution_report._gap_shape_section((rows, summary)))
    assert "chi2 %.1f on 3 series" % (z ** 2).sum() in text and "consistent with the column" in text
    assert "mu_i_paper_wall" not in attribution_report.gap_over_mu_s(col, paper)[0]     # no share: no reading


def test_the_page_tells_order_from_correlation_by_the_polydisperse_control(tmp_path):
    """Q6 of poly5 within twice the base's seed SD of the base's: the page says the excess
    over Q6_rand is not order; far above it, it says it is not within."""
    rows = screen_rows(tmp_path, {"base": 0.45, "own_spin": 0.55})
    t = attribution.analyse(rows).reset_index(drop=True)

    def page_with(q6_poly):
        order = pd.DataFrame({"label": ["base"] * 3 + ["poly5"], "N": [500] * 4, "phi": [0.62] * 4,
                              "Z": [5.0] * 4, "q6": [0.040, 0.044, 0.042, q6_poly], "q6_drift": [0.0] * 4})
        page = tmp_path / "p.md"
        attribution_report.write(t, str(page), attribution.SETTING, attribution.PHI, attribution.SE_TARGET,
                                 attribution.Z_COUNTS, "att.jsonl", order=attribution_report.order_rows(order))
        return page.read_text()
    assert "0.0430 against 0.0420 (0.0020) at phi 0.62: within twice that SD everywhere" in page_with(0.043)
    assert "not within twice that SD everywhere" in page_with(0.060)


def test_the_mu_r_0p1_gap_at_full_size_is_quoted_from_whole_series_only():
    """No whole mu_r 0.1 series: the page says so; one: its mu_i, SE, Table 5's value, the
    difference and z, as the series' row gives them."""
    assert "no whole mu_r 0.1 series has run yet" in attribution_report._rolling_gap_text(None)
    rolling = pd.DataFrame({"contact_law": ["lammps_paper"], "mu_s": [0.5], "mu_i": [0.43], "mu_i_se": [0.004],
                            "mu_i_paper": [0.362], "diff": [0.068], "z": [5.9]})
    text = attribution_report._rolling_gap_text(rolling)
    assert "lammps_paper at mu_s 0.5: 0.430 +- 0.004 against Table 5's 0.362 (+0.068, z +5.9)" in text
    floor = attribution_report._rolling_gap_text(rolling.assign(scatter_from="none"))     # no replicate yet
    assert "0.430 +- 0.004 (one seed a phi: its SE a floor) against Table 5's 0.362" in floor


def test_phi_c_beside_table4_at_our_mu_s_and_under_the_wall_share_reading():
    """Ours 0.596 at mu_s 0.3 is Table 4's own (z 0); under the wall-share reading Table 4 at
    0.5 (0.589) is 0.007 off, z 0.007 / sqrt(0.001^2 + 0.0005^2 / 3); at mu_s 0.5 the reading
    interpolates Table 4 at 0.8333; a series without phi_c or at mu_r 0.1 is left out; the
    page says which reading phi_c agrees with."""
    table4 = paper_tables.table4()
    crit = pd.DataFrame({"scene": ["lebc:lammps_paper"] * 4, "mu_s": [0.3, 0.5, 0.7, 0.5], "mu_r": [0.0, 0.0, 0.0, 0.1],
                         "phi_c": [0.596, 0.589, math.nan, 0.585], "phi_c_boot_sd": [0.001, 0.001, math.nan, 0.001]})
    got = attribution_report.phi_c_readings(crit, table4, 0.6).set_index("mu_s")
    se = math.hypot(0.001, 0.0005 / math.sqrt(3))
    assert list(got.index) == [0.3, 0.5] and got.loc[0.3, "z_table4"] == pytest.approx(0.0)
    assert got.loc[0.3, "phi_c_table4_wall"] == pytest.approx(0.589)
    assert got.loc[0.3, "z_table4_wall"] == pytest.approx(0.007 / se)
    assert got.loc[0.5, "phi_c_table4_wall"] == pytest.approx(0.585 + (0.583 - 0.585) * (0.5 / 0.6 - 0.7) / 0.2)
    text = "\n".join(attribution_report._phi_c_text(got.reset_index()))
    assert "lebc:lammps_paper: at our own mu_s, |z| 0.0-0.0 over 2 series" in text
    assert "agrees with Table 4 at the nominal mu_s and not under the wall-share reading" in text
    assert attribution_report.phi_c_readings(crit.iloc[:0], table4, 0.6).empty
    # another reading's series gets its own verdict, and leaves the model's alone (before, one pooled line)
    keep = pd.DataFrame({"scene": ["lebc:lammps_paper+keep"], "mu_s": [0.5], "mu_r": [0.0], "phi_c": [0.600],
                         "phi_c_boot_sd": [0.001]})
    both = attribution_report.phi_c_readings(pd.concat([crit, keep]), table4, 0.6)
    text = "\n".join(attribution_report._phi_c_text(both))
    assert "- lebc:lammps_paper: at our own mu_s, |z| 0.0-0.0 over 2 series" in text
    assert "- lebc:lammps_paper+keep: at our own mu_s, |z| 10.6-10.6 over 1 series" in text
    assert "phi_c differs from Table 4 at the nominal mu_s and under the wall-share reading." in text


def test_the_wall_reading_verdict_takes_each_laws_own_phi_c():
    """mu_i consistent (chi2 1 on 3) with phi_c off by z 5 for one law and 1 for the other:
    a candidate for the first, followed at this precision for the second; chi2 30 on 3:
    ruled out by mu_i."""
    summary = pd.DataFrame({"contact_law": ["lammps_paper", "frictvisco"], "wall_share": [0.6, 0.6], "n_wall": [3, 1],
                            "chi2_wall": [1.0, 0.5]})
    phi_c = pd.DataFrame({"scene": ["lebc:lammps_paper", "lebc:frictvisco"], "z_table4_wall": [5.0, 1.0]})
    a, b = attribution_report._wall_reading_text(summary, phi_c)
    assert "(lammps_paper)" in a and "does not follow it (|z| up to 5.0" in a and "a candidate" in a
    assert "(frictvisco)" in b and "follows it (|z| up to 1.0" in b
    (c,) = attribution_report._wall_reading_text(summary.iloc[:1].assign(chi2_wall=30.0), phi_c)
    assert "ruled out by mu_i" in c and "filling fraction" not in c
    assert attribution_report._wall_reading_text(pd.DataFrame(), phi_c) == []


def test_a_reading_in_lammps_beside_its_yade_counterpart(tmp_path):
    """The LAMMPS readings' rows (their own table: the YADE variants' run names at tc/50) are
    analysed like variants; against Table 5 with the others, and against the YADE counterpart:
    slopes 0.40 and 0.36 give +0.04 with the two SEs in quadrature, on the page; the own-spin
    reading's rolling effect is taken from the LAMMPS mu_r 0 (slope 0.33: +0.07), not YADE's."""
    yade = screen_rows(tmp_path / "y", {"base": 0.45, "own_spin": 0.36, "mu_r0": 0.37})
    folder, path = str(tmp_path / "lmp"), str(tmp_path / "lmp.jsonl")
    os.makedirs(folder)
    design, slope = {}, {"own_spin_lammps": 0.40, "mu_r0_lammps": 0.33, "keep_lammps": 0.30, "keep_own_spin_lammps": 0.32,
                         "rolling_lammps": 0.43, "keep_rolling_lammps": 0.39, "own_spin_literal_lammps": 0.35,
                         "kr0.1_lammps": 0.41, "kr10_lammps": 0.44, "R/2_lammps": 0.40}
    for k, (v, p) in enumerate(attribution.design((1, 2, 3), tuple(attribution.LAMMPS_VARIANTS))):
        assert p["dt_frac"] == pytest.approx(0.02)
        assert (p["rolling_law"], p["mu_r"]) == (("own_spin_literal", 0.1) if "literal" in v else ("own_spin", 0.1)
                                                 if "own_spin" in v else ("elastic_plastic", 0.1)
                                                 if "rolling" in v or v.startswith("kr") else ("elastic_plastic", 0.05)
                                                 if v.startswith("R/2") else ("none", 0.0))
        assert p["kr_scale"] == {"kr0.1_lammps": 0.1, "kr10_lammps": 10.0}.get(v, 1.0)
        assert p["tangential_spring"] == ("keep" if v.startswith("keep") else "truncate")
        sigma = 1000.0 * math.exp(30 * (p["phi"] - 0.58))
        r = fake_result(dict(p, strain_end=8.0), tau=30 + slope[v] * sigma, sigma=sigma, seed=100 + k, n=801)
        r["series"]["strain"] = list(np.linspace(0, 8, 801))
        with open(os.path.join(folder, P.run_name(p) + ".json"), "w") as f:
            json.dump(r, f)
        design[P.run_name(p)] = p
    assert set(design) <= set(attribution.lammps_design_index())
    assert set(design) & set(attribution.design_index())                  # the same names: a table of its own
    rt.collect(folder, path, design, attribution.WINDOWS)
    lmp = attribution.analyse(attribution.rows_with_variant(path, attribution.lammps_design_index()),
                              attribution.LAMMPS_VARIANTS, attribution.LAMMPS_BASE)
    assert list(lmp.variant) == ["own_spin_lammps", "mu_r0_lammps", "own_spin_literal_lammps", "keep_lammps",
                                 "keep_own_spin_lammps", "rolling_lammps", "keep_rolling_lammps", "kr0.1_lammps",
                                 "kr10_lammps", "R/2_lammps"]
    k = lmp.set_index("variant")                 # against the paper's model at mu_r 0: 0.30 - 0.33
    assert k.d_mu_i["keep_lammps"] == pytest.approx(-0.03, abs=0.004)
    assert k.d_mu_i["own_spin_lammps"] == pytest.approx(k.mu_i["own_spin_lammps"] - k.mu_i["mu_r0_lammps"])
    page = "\n".join(attribution_report._lammps_screen_section(lmp, attribution.LAMMPS_BASE, "x"))
    assert "against `mu_r0_lammps`" in page and "kept on sliding" in page and "| 8 |" in page
    assert "but at N 500, tc/50, in LAMMPS" in page and "| N 500, tc/50 (LAMMPS), 3 seeds |" in page
    (text,) = attribution_report._lammps_mu_r0_text(lmp, attribution.LAMMPS_MU_R0_READINGS, attribution.LAMMPS_BASE,
                                                    (0.340, 0.0022), 3.0)
    kz = (k.mu_i["keep_lammps"] - 0.340) / math.hypot(k.mu_i_se["keep_lammps"], 0.0022)
    assert "%+.3f +- %.3f (z %+.1f)" % (k.d_mu_i["keep_lammps"], k.d_mu_i_se["keep_lammps"], k.z_mu_i["keep_lammps"]) in text
    assert "against Table 5's 0.340: %+.3f (z %+.1f" % (k.mu_i["keep_lammps"] - 0.340, kz) in text
    an = pd.concat([attribution.analyse(yade), lmp], ignore_index=True)
    readings = attribution_report.readings_rows(an, (0.362, 0.340), (0.0107, 0.0022), 3.0,
                                                attribution_report.READINGS + attribution.LAMMPS_READINGS,
                                                attribution.ROLLING_BASELINE)
    assert "own_spin_lammps" in set(readings.variant)
    m = an.set_index("variant")
    lr = readings.set_index("variant").loc["own_spin_lammps"]
    assert lr.effect_from == "mu_r0_lammps"
    assert lr.rolling_effect == pytest.approx(m.mu_i["own_spin_lammps"] - m.mu_i["mu_r0_lammps"])
    assert lr.rolling_effect == pytest.approx(0.07, abs=0.004)
    assert lr.rolling_effect_se == pytest.approx(math.hypot(m.mu_i_se["own_spin_lammps"], m.mu_i_se["mu_r0_lammps"]))
    assert readings.set_index("variant").effect_from["own_spin"] == "mu_r0"
    ko = readings.set_index("variant").loc["keep_own_spin_lammps"]     # its rolling effect within keep: 0.32 - 0.30
    assert ko.effect_from == "keep_lammps" and ko.rolling_effect == pytest.approx(0.02, abs=0.004)
    kl = readings.set_index("variant").loc["own_spin_literal_lammps"]  # cause 2 in LAMMPS: 0.35 - 0.33
    assert kl.effect_from == "mu_r0_lammps" and kl.rolling_effect == pytest.approx(0.02, abs=0.004)
    kr = readings.set_index("variant").loc["keep_rolling_lammps"]      # the rolling spring within keep: 0.39 - 0.30
    assert kr.effect_from == "keep_lammps" and kr.rolling_effect == pytest.approx(0.09, abs=0.004)
    k10 = readings.set_index("variant").loc["kr10_lammps"]             # cause 3 in LAMMPS: 0.44 - 0.33
    assert k10.effect_from == "mu_r0_lammps" and k10.rolling_effect == pytest.approx(0.11, abs=0.004)
    pairs = attribution_report.reading_pairs(readings, attribution.LAMMPS_PAIRS, 3.0)
    r = readings.set_index("variant")
    p, q = pairs.itertuples()
    assert q.diff == pytest.approx(0.43 - 0.45, abs=0.003)           # the default reading: LAMMPS against YADE's base
    assert p.diff == pytest.approx(0.04, abs=0.003)
    assert p.diff_se == pytest.approx(math.hypot(r.mu_i_se["own_spin_lammps"], r.mu_i_se["own_spin"]))
    assert p.verdict == ("differs" if abs(p.diff / p.diff_se) >= 3 else "agrees")
    text = "\n".join(attribution_report._readings_section(readings, 3.0, "", pairs))
    assert "- own_spin_lammps - own_spin: %+.4f +- %.4f in mu_i" % (p.diff, p.diff_se) in text
    assert attribution_report.reading_pairs(readings.iloc[:0], attribution.LAMMPS_PAIRS, 3.0).empty
    verdicts = attribution_report._readings_verdicts(readings)         # what remains unexplained, from the rows
    assert "own_spin_lammps is %s Table 5 (mu_i %.3f" % ("off" if r.value["own_spin_lammps"] == "differs" else "within",
                                                         r.mu_i["own_spin_lammps"]) in verdicts


def test_the_screens_table_comes_with_its_lines_estimates(tmp_path, capsys):
    """`attribution.py table`: a yade-batch table of what the run table lacks, and beside it
    each line's estimated seconds for run_batch --estimates (before, the batch costed every
    LAMMPS reading at the default YADE throughput); an unknown variant is refused (exit 2)."""
    import json
    path = tmp_path / "study.table"
    assert attribution.main(["table", str(path), "--seeds", "99", "--engine", "lammps"]) == 0
    lines = P.check_table(str(path))
    assert len(lines) == len(attribution.LAMMPS_VARIANTS) * len(attribution.PHI)
    est = json.loads((tmp_path / "study.estimates.json").read_text())
    assert set(est["seconds"]) == {d for _, d, _ in lines} and est["source"]
    for phi in attribution.PHI:              # each reading at its own law's throughput, not one for all
        at = [est["seconds"][d] for _, d, p in lines if p["phi"] == phi]
        assert min(at) > 0 and len(set(round(x, 6) for x in at)) > 1
    assert attribution.main(["table", str(path), "--variants", "nope", "--engine", "lammps"]) == 2
    assert "unknown nope" in capsys.readouterr().out


def test_a_screen_short_of_its_target_is_topped_up_to_the_seeds_its_scatter_needs(tmp_path, capsys, monkeypatch):
    """--to-target: a variant whose SE(mu_i) is above SE_TARGET gets seeds 1 to its
    seeds_to_target (n (SE / target)^2 rounded up, at least 2); one at its target none; one
    without rows the --seeds given; the table holds only the lines its run table lacks."""
    an = pd.DataFrame({"variant": ["base", "R/2", "poly5"], "meets_se_target": [True, False, False],
                       "seeds": [3, 3, 1], "seeds_to_target": [3, 7, 1]})
    got = attribution.seeds_to_target(an, ["base", "R/2", "poly5", "kr10"], [1, 2])
    assert got == {"R/2": list(range(1, 8)), "poly5": [1, 2], "kr10": [1, 2]}
    assert attribution.seeds_to_target(an.iloc[:0], ["base"], [4]) == {"base": [4]}
    import screen
    an = attribution.analyse(screen_rows(tmp_path, {"base": 0.45, "R/2": 0.45}))
    monkeypatch.setattr(attribution, "screen_analysis", lambda engine="yade": an.assign(
        meets_se_target=an.variant != "R/2", seeds_to_target=np.where(an.variant == "R/2", 5, an.seeds)))
    path = tmp_path / "study.table"
    assert attribution.main(["table", str(path), "--variants", "base,R/2", "--to-target"]) == 0
    assert "to the SE target (0.01 on mu_i): R/2 seeds 1-5" in capsys.readouterr().out
    held = rt.held_keys(rt.read(attribution.RUN_TABLE))
    assert {(p["seed"], p["phi"]) for _, _, p in P.check_table(str(path))} == {
        (s, phi) for s in range(1, 6) for phi in attribution.PHI
        if P.run_name(screen.line("R/2", phi, s)) not in held}


def test_the_column_beside_table5_against_hand_values():
    """The page's first table: per Table 5 mu_s the paper's value with its noise and each law's
    whole series with z = (ours - paper) / sqrt(SE^2 + SE_paper^2); a short series, or a mu_s
    Table 5 lacks, is left out."""
    paper = paper_tables.table5()
    series = pd.DataFrame([
        dict(mu_s=0.5, mu_r=0.0, contact_law="lammps_paper", n_phi=7, mu_i=0.366, mu_i_se=0.003, mu_i_se_paper=0.004),
        dict(mu_s=0.3, mu_r=0.0, contact_law="lammps_paper", n_phi=5, mu_i=0.300, mu_i_se=0.003, mu_i_se_paper=0.004),
        dict(mu_s=0.42, mu_r=0.0, contact_law="lammps_paper", n_phi=7, mu_i=0.35, mu_i_se=0.003, mu_i_se_paper=0.004),
        dict(mu_s=0.5, mu_r=0.1, contact_law="lammps_paper+own_spin", n_phi=7, mu_i=0.362 - 0.012, mu_i_se=0.009,
             mu_i_se_paper=0.012)])
    t = campaign_report.column_beside_table5(series, paper).set_index("mu_s")
    assert list(t.index) == [0.1, 0.3, 0.5, 0.7, 0.9]
    assert list(t.columns) == ["mu_r 0: Table 5", "mu_r 0: lammps_paper", "mu_r 0.1: Table 5",
                               "mu_r 0.1: lammps_paper+own_spin"]
    assert t.loc[0.5, "mu_r 0: Table 5"] == "0.340 +- 0.004" and t.loc[0.3, "mu_r 0: Table 5"] == "0.307"
    assert t.loc[0.5, "mu_r 0: lammps_paper"] == "0.3660 +- 0.0030 (z +%.1f)" % (0.026 / math.hypot(0.003, 0.004))
    assert t.loc[0.3, "mu_r 0: lammps_paper"] == ""                       # five phi: not the estimand
    assert t.loc[0.5, "mu_r 0.1: lammps_paper+own_spin"] == "0.3500 +- 0.0090 (z -0.8)"   # -0.012 / 0.015
    assert campaign_report.column_beside_table5(series.iloc[:0], paper).empty


def test_phi_c_rolling_against_hand_values():
    """A reading with a transition at 0.583 +- 0.002 (Table 4 0.585, its own mu_r 0 at 0.586
    +- 0.0015): z = -0.002 / hypot(0.002, 0.0005/sqrt(3)), d_phi_c -0.003 +- 0.0025; one whose
    lines meet outside the range in 80 % of the draws has no phi_c, and says why; its mu_r 0 is
    the law without the reading (lammps_paper+own_spin -> lammps_paper)."""
    crit = pd.DataFrame({"scene": ["lebc:lammps_paper", "lebc:lammps_paper", "lebc:lammps_paper+own_spin",
                                   "lebc:lammps_paper+keep"],
                         "mu_s": 0.5, "mu_r": [0.0, 0.1, 0.1, 0.1], "phi_c": [0.586, 0.648, 0.583, 0.584],
                         "phi_c_boot_sd": [0.0015, 0.035, 0.002, 0.011], "phi_c_boot_outside": [0.0, 0.8, 0.0, 0.1],
                         "note": ["", "the lines meet outside", "", ""]})
    table4 = pd.DataFrame({"mu_s": [0.5, 0.5], "mu_r": [0.0, 0.1], "gamma_1_s": 10.0, "phi_c": [0.589, 0.585]})
    r = attribution_report.phi_c_rolling(crit, table4).set_index("scene")
    own, rel = r.loc["lebc:lammps_paper+own_spin"], r.loc["lebc:lammps_paper"]
    assert own.transition and own.z_table4 == pytest.approx(-0.002 / math.hypot(0.002, 0.0005 / math.sqrt(3)))
    assert own.phi_c_mu_r0 == 0.586 and own.d_phi_c == pytest.approx(-0.003)
    assert own.d_phi_c_se == pytest.approx(0.0025) and own.table4_d_phi_c == pytest.approx(-0.004)
    assert not rel.transition and math.isnan(rel.phi_c) and math.isnan(rel.z_table4) and "80 %" in rel.note
    assert rel.note.startswith("the two lines are near parallel")
    broad = r.loc["lebc:lammps_paper+keep"]          # 10 % outside: an estimate, not resolved; no mu_r 0 of its own
    assert not broad.transition and broad.note.startswith("the lines meet outside") and "(phi_c 0.584 +- 0.011)" in broad.note
    assert math.isnan(broad.phi_c_mu_r0)
    text = "\n".join(attribution_report._readings_section(
        attribution_report.readings_rows(pd.DataFrame({"variant": ["base", "mu_r0"], "reading": ["d", "z"], "seeds": 2,
                                                       "mu_i": [0.44, 0.37], "mu_i_se": 0.005,
                                                       "meets_se_target": True}),
                                         (0.36, 0.34), (0.01, 0.002), 3.0), 3.0, "", phi_c=r.reset_index()))
    assert "lammps_paper+own_spin, mu_s 0.5: phi_c 0.5830 +- 0.0020 against Table 4's 0.585 (z -1.0)" in text
    assert "lammps_paper, mu_s 0.5: no phi_c resolved in the simulated phi (Table 4: 0.585); the two lines" in text
    assert attribution_report.phi_c_rolling(crit[crit.mu_r == 0], table4).empty


def test_readings_by_sigma_judges_each_combination_on_three_numbers():
    """Two readings of eq. 5 under two readings of sigma against Table 5 (0.340 +- 0.002 at
    mu_r 0): z_r0 by hand, n_agree counts mu_r 0, mu_r 0.1 and the effect, the combination
    agreeing on all three first, and the page names it; none: the page says so."""
    def rows(mu_r0, value, effect):
        return pd.DataFrame({"variant": ["a", "b"], "effect_from": ["a0", "b0"], "mu_i_r0": mu_r0,
                             "mu_i_r0_se": [0.0015, 0.0015], "mu_i": [0.36, 0.42], "mu_i_se": [0.004, 0.004],
                             "z_value": [0.1, 4.0], "value": value, "rolling_effect": [0.02, 0.08],
                             "rolling_effect_se": [0.005, 0.005], "z_effect": [0.0, 3.5], "effect": effect})
    t = attribution_report.readings_by_sigma({
        "tau/s_zz": rows([0.366, 0.366], ["agrees", "differs"], ["agrees", "differs"]),
        "tau/p": rows([0.341, 0.341], ["agrees", "differs"], ["agrees", "differs"])}, (0.340, 0.002), 3.0)
    assert (t.sigma.iloc[0], t.variant.iloc[0], t.n_agree.iloc[0]) == ("tau/p", "a", 3)
    z = t.set_index(["sigma", "variant"]).z_r0
    assert z[("tau/s_zz", "a")] == pytest.approx(0.026 / 0.0025) and z[("tau/p", "b")] == pytest.approx(0.4)
    assert t.set_index(["sigma", "variant"]).n_agree[("tau/s_zz", "a")] == 2
    text = "\n".join(attribution_report._readings_by_sigma_section(t, (0.340, 0.002), 0.5))
    assert "Within the paper's noise on all three: a under tau/p (mu_r 0 0.341, mu_r 0.1 0.360" in text
    assert "(1 of the 4 combinations tried;" in text
    text = "\n".join(attribution_report._readings_by_sigma_section(t[t.n_agree < 3], (0.340, 0.002), 0.5))
    assert "No reading is within the paper's noise on all three (3 combinations tried)." in text
    assert attribution_report.readings_by_sigma({}, (0.34, 0.002), 3.0).empty


def test_rolling_by_sigma_tests_the_pointer_on_whole_series():
    """Whole series at mu_s 0.5 against Table 5 (0.340 at mu_r 0, 0.362 at mu_r 0.1): the kept
    spring's mu_r 0 0.343 and own-spin 0.366 under p (each SE 0.003, the paper's noise 0.004)
    give z 0.6, 0.8 and (0.023 - 0.022) / sqrt(2 x 0.003^2 + 2 x 0.004^2) in the effect: all
    three agree; under s_zz z -4 at mu_r 0; a series whose model has no mu_r 0 is judged on
    its value only; one short of seven phi is left out; the page names the combination."""
    paper = paper_tables.table5()

    def col(r0, r1):
        return pd.DataFrame({"mu_s": [0.5, 0.5, 0.5, 0.3], "mu_r": [0.0, 0.1, 0.1, 0.1],
                             "contact_law": ["L+keep", "L+own_spin+keep", "L+own_spin", "L+own_spin+keep"],
                             "n_phi": [7, 7, 7, 5], "mu_i": [r0, r1, 0.37, 0.35], "mu_i_se": [0.003] * 4,
                             "mu_i_se_paper": [0.004] * 4})
    t = attribution_report.rolling_by_sigma({"tau/s_zz": col(0.32, 0.33), "tau/p": col(0.343, 0.366)}, paper)
    assert len(t) == 4 and 0.3 not in set(t.mu_s)
    first = t.iloc[0]
    assert (first.sigma, first.contact_law, first.effect_from, first.n_judged, first.n_agree) == (
        "tau/p", "L+own_spin+keep", "L+keep", 3, 3)
    assert first.z_r0 == pytest.approx(0.6) and first.z_value == pytest.approx(0.8)
    assert first.rolling_effect == pytest.approx(0.023) and first.table5_effect == pytest.approx(0.022)
    assert first.z_effect == pytest.approx(0.001 / math.sqrt(2 * 0.003 ** 2 + 2 * 0.004 ** 2))
    t_i = t.set_index(["sigma", "contact_law"])
    assert t_i.loc[("tau/s_zz", "L+own_spin+keep"), "z_r0"] == pytest.approx(-4.0)
    assert t_i.loc[("tau/s_zz", "L+own_spin+keep"), "n_agree"] == 1
    assert t_i.loc[("tau/p", "L+own_spin"), "n_judged"] == 1 and math.isnan(t_i.loc[("tau/p", "L+own_spin"), "z_r0"])
    text = "\n".join(attribution_report._rolling_by_sigma_section(t))
    assert ("At full size, within the paper's noise on all three: L+own_spin+keep at mu_s 0.5 under tau/p (mu_r 0 "
            "0.343, mu_r 0.1 0.366, rolling effect +0.023) (1 of 2 combinations judged on all three).") in text
    assert "none within the paper's noise on all three (1 combination judged on all three); the closest, " \
           "L+own_spin+keep at mu_s 0.5 under tau/s_zz, 1 of 3 (z -4.0 at mu_r 0" in \
           attribution_report._full_size_verdict(t[t.sigma == "tau/s_zz"])
    assert attribution_report.rolling_by_sigma({}, paper).empty and attribution_report._rolling_by_sigma_section(None) == []
    # the screen's own picks (all three within the noise at N 500), each found by its series law
    screen = pd.DataFrame({"variant": ["k", "k", "o"], "sigma": ["tau/p", "tau/s_zz", "tau/p"], "n_agree": [3, 3, 2]})
    laws = {"k": "L+own_spin+keep", "o": "L+own_spin"}
    text = "\n".join(attribution_report._rolling_by_sigma_section(t, screen, laws))
    assert ("The screen's pointer: k under tau/p, which the N 500 screen named before the series ran, meets all three "
            "at mu_s 0.5; k under tau/s_zz, which the N 500 screen named before the series ran, meets 1 of 3 at mu_s "
            "0.5 (a prediction tested") in text
    # a second whole series of the same law: one clause, its mu_s grouped by how many numbers agree
    two = pd.concat([t, t[t.mu_s == 0.5].assign(mu_s=0.3), t[t.mu_s == 0.5].assign(mu_s=0.7, n_agree=2)],
                    ignore_index=True)
    assert ("k under tau/p, which the N 500 screen named before the series ran, meets all three at mu_s 0.3 and 0.5, "
            "2 of 3 at mu_s 0.7;") in attribution_report._prediction_text(two, screen, laws)
    assert "The screen's pointer" not in "\n".join(attribution_report._rolling_by_sigma_section(t, screen, {}))


def test_rolling_by_sigma_figure_draws_each_reading_of_sigma(tmp_path):
    """The whole series' figure: one panel a reading of sigma, the project's s_zz first, each
    series at mu_r 0.1 and its mu_r 0; nothing drawn without rows; the section links it."""
    import matplotlib.image as mpimg
    paper = paper_tables.table5()
    col = pd.DataFrame({"mu_s": [0.5, 0.5], "mu_r": [0.0, 0.1], "contact_law": ["L+keep", "L+own_spin+keep"],
                        "n_phi": [7, 7], "mu_i": [0.343, 0.366], "mu_i_se": [0.003] * 2, "mu_i_se_paper": [0.004] * 2})
    t = attribution_report.rolling_by_sigma({"tau/p": col, "tau/s_zz": col.assign(mu_i=[0.32, 0.33])}, paper)
    assert list(t.sigma) == ["tau/p", "tau/s_zz"]               # the most agreeing first in the table
    path = plots.rolling_by_sigma_column(t, paper, str(tmp_path / "r.png"), "caption")
    img = mpimg.imread(path)
    assert img.shape[1] > 1.8 * img.shape[0]                    # two panels side by side
    assert plots.rolling_by_sigma_column(t.iloc[:0], paper, str(tmp_path / "s.png"), "c") is None
    assert not (tmp_path / "s.png").exists()
    text = "\n".join(attribution_report._rolling_by_sigma_section(t, figure="figures/r.png"))
    assert "](figures/r.png)" in text


def test_the_fluctuation_text_counts_each_laws_slips_and_names_the_contrast():
    """fluctuation_text: per (law, mu_r) the block robust SD's range, the runs that slip out of
    all and where, the largest k2; the contrast is stated only where a rolling spring slips and
    an own-spin reading does not."""
    f = pd.DataFrame([
        dict(mu_s=0.5, mu_r=0.1, gamma=100.0, contact_law="lammps_paper", n_runs=5, block_rsd=0.030, slip_share=0.06,
             runs_slipping=1.0, k2_tau=1.0, k2_sigma=1.0),
        dict(mu_s=0.9, mu_r=0.1, gamma=100.0, contact_law="lammps_paper", n_runs=5, block_rsd=0.023, slip_share=0.06,
             runs_slipping=0.6, k2_tau=8.7, k2_sigma=11.6, slip_effect=-0.051, slip_effect_se=0.009, n_phi_both=2),
        dict(mu_s=0.3, mu_r=0.1, gamma=100.0, contact_law="lammps_paper", n_runs=5, block_rsd=0.022, slip_share=0.0,
             runs_slipping=0.0, k2_tau=2.7, k2_sigma=2.0),
        dict(mu_s=0.5, mu_r=0.1, gamma=100.0, contact_law="lammps_paper+own_spin+keep", n_runs=5, block_rsd=0.009,
             slip_share=0.0, runs_slipping=0.0, k2_tau=1.0, k2_sigma=1.3)])
    text = attribution_report.fluctuation_text(f)[0]
    assert "lammps_paper at mu_r 0.1: robust SD 0.022-0.030 over mu_s 0.3/0.5/0.9; slips in 8 of 15 runs (mu_s 0.5, 0.9);" in text
    assert "(2 phi); k2 up to 11.6" in text
    assert "lammps_paper+own_spin+keep at mu_r 0.1: robust SD 0.009 over mu_s 0.5; slips in 0 of 5 runs" in text
    assert "at mu_s 0.9, where a phi has runs of both kinds, the slipping runs' tau/sigma -0.051 +- 0.009 from the" \
        " steady ones' (2 phi)" in text and text.count("runs of both kinds") == 1
    assert "does not slip at any mu_s measured" in text
    calm = attribution_report.fluctuation_text(f.assign(runs_slipping=0.0, slip_share=0.0))[0]
    assert "slips in 0 of 15 runs" in calm and "intermittent" not in calm
    assert attribution_report.fluctuation_text(pd.DataFrame()) == []
    assert "k2" not in attribution_report.fluctuation_text(f.assign(k2_tau=math.nan, k2_sigma=math.nan))[0]
