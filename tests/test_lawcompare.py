"""The contact-law comparison's code on synthetic inputs with known answers (issue 3)."""
import math

import numpy as np
import pandas as pd
import pytest

from granshear_analysis import lawcompare as lc


def synthetic(rng, shifts, se=0.01, cases=((0.3, 0.0, 0.6), (0.5, 0.0, 0.6), (0.9, 0.0, 0.6), (0.5, 0.1, 0.6))):
    """Runs whose true value is 1 + 0.1 k (case k) for the reference, times (1 + shift) for
    a law; each measured with noise of standard error se."""
    rows = []
    for k, (mu_s, mu_r, phi) in enumerate(cases):
        for law, shift in dict(shifts, ref=0.0).items():
            row = {"mu_s": mu_s, "mu_r": mu_r, "phi": phi, "law": law}
            for q in lc.QUANTITIES:
                true = (1.0 + 0.1 * k) * (1.0 + shift)
                row[q] = true + rng.normal(0.0, se)
                row[q + "_se"] = se
            rows.append(row)
    return pd.DataFrame(rows)


def test_deviation_is_difference_over_combined_se():
    runs = pd.DataFrame([
        {"mu_s": 0.5, "mu_r": 0.0, "phi": 0.6, "law": "ref", **{q: 2.0 for q in lc.QUANTITIES},
         **{q + "_se": 0.03 for q in lc.QUANTITIES}},
        {"mu_s": 0.5, "mu_r": 0.0, "phi": 0.6, "law": "a", **{q: 2.5 for q in lc.QUANTITIES},
         **{q + "_se": 0.04 for q in lc.QUANTITIES}},
        {"mu_s": 0.3, "mu_r": 0.0, "phi": 0.6, "law": "a", **{q: 9.0 for q in lc.QUANTITIES},   # no reference
         **{q + "_se": 0.04 for q in lc.QUANTITIES}}])
    dev = lc.deviations(runs, "ref")
    assert len(dev) == 1
    r = dev.iloc[0]
    assert r["mu_app_diff"] == pytest.approx(0.5)
    assert r["mu_app_rel"] == pytest.approx(0.25)
    assert r["mu_app_se_comb"] == pytest.approx(0.05)                 # 3-4-5
    assert r["mu_app_z"] == pytest.approx(10.0)


def test_summary_recovers_known_bias_and_noise():
    rng = np.random.default_rng(3)
    cases = tuple((mu_s, mu_r, phi) for mu_s in (0.3, 0.5, 0.9) for mu_r in (0.0, 0.1) for phi in (0.58, 0.6, 0.62))
    runs = synthetic(rng, {"same": 0.0, "biased": 0.2}, se=0.01, cases=cases)
    summ = lc.summary(lc.deviations(runs, "ref"))
    same = summ[summ.law == "same"].iloc[0]
    biased = summ[summ.law == "biased"].iloc[0]
    assert same["cases"] == 18
    assert abs(same["mu_app_mean_rel"]) < 0.01
    assert 0.3 < same["mu_app_chi2_per_case"] < 2.5                   # noise only: about 1
    assert biased["mu_app_mean_rel"] == pytest.approx(0.2, abs=0.01)
    assert biased["mu_app_chi2_per_case"] > 100
    assert lc.pick_default(summ, ("biased", "same")) == "same"
    assert lc.pick_default(summ, ("biased",)) == "biased"
    assert lc.pick_default(summ, ("missing",)) is None


def test_summary_by_rolling():
    rng = np.random.default_rng(4)
    runs = synthetic(rng, {"a": 0.0}, se=0.01)
    summ = lc.summary(lc.deviations(runs, "ref"), by=("law", "mu_r"))
    assert sorted(zip(summ.law, summ.mu_r, summ.cases)) == [("a", 0.0, 3), ("a", 0.1, 1)]
    assert math.isnan(summ[summ.mu_r == 0.1].iloc[0]["mu_app_rel_spread"])    # one case: no spread


def test_quantities_from_a_result():
    r = {"steady": {"mu_app": {"mean": 0.4, "se": 0.01}, "sigma_Pa": {"mean": 2e6, "se": 1e5},
                    "overlap_mean_d": {"mean": 0.02, "se": 0.001}, "Z": {"mean": 5.0, "se": 0.1}},
         "derived": {"d_m": 0.425e-3, "kn_target_N_m": 5e4}}
    q = lc.quantities(r)
    assert q["sigma_dkn"] == pytest.approx(2e6 * 0.425e-3 / 5e4)
    assert q["sigma_dkn_se"] == pytest.approx(1e5 * 0.425e-3 / 5e4)
    assert (q["mu_app"], q["Z_se"]) == (0.4, 0.1)


def test_study_lines_are_valid_and_complete():
    import lawcompare
    rows = lawcompare.lines()
    descs = [d for _, d, _ in rows]
    assert len(descs) == len(set(descs))
    lam = [p for t, _, p in rows if t == "lammps"]
    assert len(lam) == 18                                             # every case has its reference
    assert sum(1 for _, d, _ in rows if d.startswith("cohfrict_")) == 18
    assert sum(1 for _, d, _ in rows if d.startswith("frictvisco_")) == 9
    stock = [p for _, d, p in rows if d.startswith("viscel_mus")]
    assert stock and all(p["accept_lebc_defect"] == 1 and p["mu_r"] == 0 for p in stock)


def test_results_carry_the_measured_deviation_of_their_law(tmp_path):
    """species.measured_deviation reads the committed summary: the row of the law at the
    measured mu_r nearest to the run's; None for a law that was not measured."""
    import species
    path = tmp_path / "summary.csv"
    path.write_text("law,mu_r,cases,mu_app_mean_rel,sigma_dkn_mean_rel,overlap_mean_d_mean_rel,Z_mean_rel,"
                    "mu_app_chi2_per_case\ncohfrict,0.0,9,0.01,0.02,0.03,0.04,1.5\n"
                    "cohfrict,0.1,9,0.05,0.06,0.07,0.08,3.5\n")
    d = species.measured_deviation("cohfrict", 0.2, str(path))
    assert d["measured_at_mu_r"] == 0.1 and d["mu_app_mean_rel"] == 0.05 and d["cases"] == 9
    assert species.measured_deviation("cohfrict", 0.0, str(path))["Z_mean_rel"] == 0.04
    assert species.measured_deviation("frictvisco", 0.0, str(path)) is None
    assert species.measured_deviation("cohfrict", 0.0, str(tmp_path / "missing.csv")) is None


def test_report_states_each_laws_measured_deviation():
    """The report quotes the deviation each run recorded (contact.measured_deviation, flattened
    by simulation.run_row), one line per law and mu_r."""
    from granshear_analysis import report
    from granshear_analysis.simulation import LAW_DEVIATION_COLUMNS
    dev = {"cases": 9, "measured_at_mu_r": 0.1, "mu_app_median_rel": 0.027, "mu_app_chi2_per_case": 1.59,
           "sigma_dkn_median_rel": -0.004, "Z_median_rel": 0.001}
    row = {col: dev[key] for col, key in LAW_DEVIATION_COLUMNS.items()}
    runs = pd.DataFrame([dict(row, contact_law="cohfrict", mu_r=0.1), dict(row, contact_law="cohfrict", mu_r=0.2),
                         dict({c: math.nan for c in row}, contact_law="frictvisco", mu_r=0.0)])
    lines = report.law_deviation_lines(runs)
    assert len(lines) == 3
    assert "+2.7 %" in lines[0] and "chi2/case 1.59" in lines[0]
    assert "at mu_r = 0.2" in lines[1] and "cases at mu_r = 0.1" in lines[1]
    assert "no measured deviation" in lines[2]
