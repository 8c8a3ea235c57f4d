"""The calibration of (mu_s, mu_r) against a measured mu_i (granshear_analysis.calibrate)
on synthetic simulation tables made from a known surface plus noise."""
import numpy as np
import pandas as pd
import pytest

from granshear_analysis import calibrate as cal


def surface(mu_s, mu_r):
    """A mu_i(mu_s, mu_r) shaped like Table 5's: rising, saturating in mu_s, up with mu_r."""
    return 0.24 + 0.2 * mu_s - 0.1 * mu_s ** 2 + 0.4 * mu_r - 0.8 * mu_r ** 2


GRID_S, GRID_R = (0.1, 0.3, 0.5, 0.7, 0.9), (0.0, 0.1, 0.2)


def table(rng, se=0.004, skip=()):
    rows = [(s, r) for s in GRID_S for r in GRID_R if (s, r) not in skip]
    mu = np.array([surface(s, r) for s, r in rows]) + se * rng.standard_normal(len(rows))
    return pd.DataFrame({"mu_s": [s for s, _ in rows], "mu_r": [r for _, r in rows], "mu_i": mu,
                         "mu_i_se": se, "phi_c": [0.60 - 0.02 * s + 0.05 * r for s, r in rows], "phi_c_se": 0.002})


def test_recovers_a_known_point_in_its_95_region_and_reports_a_curve():
    """100 noise draws of table and target: the true (0.5, 0.1) inside the 95 % region in at
    least 90; with one target the region is a curve across mu_s, not a point."""
    rng = np.random.default_rng(23)
    truth = (0.5, 0.1)
    inside, widths = 0, []
    for _ in range(100):
        col = table(rng)
        t = (surface(*truth) + 0.01 * rng.standard_normal(), 0.01)
        r = cal.calibrate(col, t, k=0, n_grid=(41, 21))
        pts, reg = r["points"], r["region"]
        d = np.hypot((pts[:, 0] - truth[0]) / 0.8, (pts[:, 1] - truth[1]) / 0.2)
        inside += bool(reg[int(np.argmin(d))])
        widths.append(r["extent_mu_i"]["mu_s"][1] - r["extent_mu_i"]["mu_s"][0])
    assert inside >= 90
    assert np.median(widths) > 0.3                  # one target: a curve of solutions


def test_the_second_target_narrows_the_region():
    """phi_c's contours cross mu_i's (it falls with mu_s and rises with mu_r here): the two
    targets together pin a much smaller region than mu_i alone."""
    rng = np.random.default_rng(5)
    col = table(rng)
    r = cal.calibrate(col, (surface(0.5, 0.1), 0.01), target_phi=(0.60 - 0.01 + 0.005, 0.002), k=0, n_grid=(41, 21))
    assert 0 < r["narrowing"] < 0.7
    assert r["loo_mu_i"][0] < 0.01 and 0.3 < r["loo_mu_i"][1] < 3


def test_out_of_reach_is_measured():
    col = table(np.random.default_rng(7))
    r = cal.calibrate(col, (0.50, 0.01), k=0, n_grid=(41, 21))    # FT4 C200's steady mu_i
    z, point, m = r["reach_mu_i"]
    assert z > 5 and m == pytest.approx(max(surface(s, rr) for s in GRID_S for rr in GRID_R), abs=0.01)


def test_next_runs_go_to_the_unexplored_corner():
    """No series near (0.9, 0.2) and a target whose contour runs through that corner: the
    first proposal lands there."""
    skip = {(0.9, 0.2), (0.7, 0.2), (0.9, 0.1)}
    col = table(np.random.default_rng(9), skip=skip)
    r = cal.calibrate(col, (surface(0.9, 0.2), 0.01), k=2, n_grid=(41, 21))
    s, rr = r["next"][0]
    assert s >= 0.7 and rr >= 0.12, r["next"]


def test_mixed_settings_are_refused():
    rows = pd.DataFrame({"N": [2000, 500], "dt_frac": [1 / 15] * 2})
    with pytest.raises(cal.CalibrationError, match="mix settings: N"):
        cal.series_table(table(np.random.default_rng(1)), rows)
    with pytest.raises(cal.CalibrationError, match="at least 3"):
        cal.series_table(table(np.random.default_rng(1)).iloc[:2], pd.DataFrame({"N": [2000]}))


def test_the_command_end_to_end_on_a_synthetic_run_table(tmp_path, capsys):
    """A run table of six cohfrict series (fake result files on known loci) and the shipped
    FT4 data: exit 0, the answer under both densities, the out-of-reach case (C200's steady
    mu_i 0.50 against at most 0.42 here), the outputs with their inputs' hashes."""
    import json
    import os
    from test_runtable import table_of_series
    from granshear_analysis import __main__ as cli
    spec = [(s, r, "cohfrict", surface(s, r)) for s in (0.3, 0.5, 0.7) for r in (0.0, 0.1)]
    table_of_series(tmp_path, spec)
    out = tmp_path / "cal"
    rc = cli.main(["calibrate", "data/ft4", "--material", "C200", "--runs", str(tmp_path / "runs.jsonl"),
                   "--out", str(out), "--k", "2"])
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "OUT OF REACH" in text and "DERIVED" in text and "bulk solid fraction" in text and "tap solid" in text
    assert "one target: a curve of solutions" in text and "next runs" in text
    rec = json.load(open(out / "calibration.json"))
    assert rec["derived_data"] and len(rec["inputs"]["runs"]["sha256_16"]) == 16 and len(rec["next_runs"]) == 2
    assert os.path.getsize(out / "calibration_map.png") > 10000 and (out / "next_runs.csv").exists()
    # this machine's own result files, not in any committed table, are read too (--local)
    rc = cli.main(["calibrate", "data/ft4", "--material", "C200", "--runs", str(tmp_path / "none.jsonl"),
                   "--local", str(tmp_path / "res"), "--out", str(tmp_path / "cal2"), "--k", "1"])
    assert rc == 0 and "simulated series: 6" in capsys.readouterr().out
