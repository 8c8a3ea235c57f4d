"""The committed run table (granshear_analysis.runtable) and the campaign's design and
plan (studies/campaign.py), on synthetic result files and tables."""
import json
import math
import os

import numpy as np
import pandas as pd
import pytest

import campaign
import parameters as P
from granshear_analysis import paper as paper_tables, runtable as rt


def fake_result(p, tau=400.0, sigma=1000.0, seed=0, rev="abc", n=1201):
    """A complete result file of parameters p, with noisy stress series over gamma*t 0..12."""
    rng = np.random.default_rng(seed)
    strain = np.linspace(0.0, 12.0, n)
    cols = {c: list(rng.normal(0, 1, n)) for c in rt.TENSOR + rt.KINETIC}
    cols["s_yz"] = list(-tau + 10 * rng.normal(size=n))
    cols["s_zz"] = list(sigma + 20 * rng.normal(size=n))
    cols.update(strain=list(strain), Z=list(4 + 0.01 * rng.normal(size=n)),
                overlap_mean_d=list(0.001 + 0 * strain))
    return {"format": "granshear-result/1", "scene": "lebc_shear", "status": "complete", "params": p,
            "derived": {"d_m": P.DIAMETER_M, "kn_target_N_m": P.KN_N_PER_M, "density_kg_m3": P.DENSITY_KG_M3,
                        "phi_end": p["phi"]},
            "contact": {"law": p["contact_law"], "rolling_law": p["rolling_law"], "deviation_from_paper": "x"},
            "structure": {"end": 0.8},
            "cost": {"wall_s": 100.0, "particle_steps": 1e9, "shear_particle_steps_per_s": 1e6},
            "provenance": {"yade_version": "2023.02a", "git_revision": rev, "host": "h", "cpu_model": "EPYC",
                           "written_utc": "2026-12-17T00:00:00Z", "description": P.run_name(p)},
            "series": cols}


def write_results(folder, ps, **kw):
    os.makedirs(folder, exist_ok=True)
    for i, p in enumerate(ps):
        with open(os.path.join(folder, P.run_name(p) + ".json"), "w") as f:
            json.dump(fake_result(p, seed=i, **kw), f)


def test_row_windows_and_blocks():
    p = campaign.line(0.5, 0.0, "frictvisco", 0.60, 1)
    row = rt.run_row(fake_result(p), P.run_name(p))
    w = row["windows"]
    assert set(w) == {"3-12", "3-6", "6-12"}
    assert w["3-12"]["n_samples"] == 901 and w["3-6"]["n_samples"] == 301
    assert w["3-12"]["tau_Pa"]["mean"] == pytest.approx(400.0, abs=2.0)
    assert w["3-12"]["mu_app"]["mean"] == pytest.approx(0.4, abs=0.003)
    # white noise: the SEs are the naive ones, and tau and sigma are independent
    assert w["3-12"]["tau_Pa"]["se_iat"] == pytest.approx(10 / math.sqrt(901), rel=0.2)
    assert abs(w["3-12"]["cov_tau_sigma_Pa2"]) < 3 * 10 * 20 / 901
    b = row["blocks"]
    assert len(b["strain_from"]) == 49 and b["strain_from"][12] == 3.0 and b["n"][12] == 25
    assert rt.WINDOWS == ((3.0, 12.0), (3.0, 6.0), (6.0, 12.0))
    assert rt.windows_for(6.0, 12.0) == ((6.0, 12.0), (6.0, 9.0), (9.0, 12.0))   # 6 not inside: the middle
    # a rolling line runs to 8: its own windows, 3-8 the main, 3-6 and 6-8 the two that do not overlap
    q = campaign.line(0.5, 0.1, "cohfrict", 0.60, 1)
    assert (q["strain_end"], q["window_end"]) == (8.0, 8.0)
    short = rt.run_row(fake_result(q), P.run_name(q))
    assert set(short["windows"]) == {"3-8", "3-6", "6-8"} and short["main_window"] == "3-8"
    assert short["windows"]["3-8"]["n_samples"] == 501
    flat, long_flat = rt.flatten(short), rt.flatten(row)
    assert flat["tau_Pa"] == short["windows"]["3-8"]["tau_Pa"]["mean"]
    assert flat["tau_Pa_early"] == short["windows"]["3-6"]["tau_Pa"]["mean"]
    assert flat["tau_Pa_late"] == short["windows"]["6-8"]["tau_Pa"]["mean"]
    assert long_flat["tau_Pa_late"] == w["6-12"]["tau_Pa"]["mean"] and not any(c.startswith("tau_Pa_w") for c in long_flat)
    assert set(rt.BLOCK_COLUMNS) <= set(b)
    assert len(json.dumps(row)) < 30000                       # a few kB a run
    assert row["cost"]["cpu_model"] == "EPYC" and row["provenance"]["dirty"] is False


def test_append_is_atomic_deduplicated_and_refuses_mismatch(tmp_path):
    path = str(tmp_path / "runs.jsonl")
    ps = [campaign.line(0.5, 0.0, "frictvisco", phi, 1) for phi in (0.56, 0.57)]
    design = {P.run_name(p): p for p in ps}
    rows = [rt.run_row(fake_result(p), P.run_name(p)) for p in ps]
    assert rt.append(path, rows[:1], design) == [rows[0]["key"]]
    assert rt.append(path, rows, design) == [rows[1]["key"]]      # the first is held: not replaced
    assert rt.append(path, rows, design) == []
    assert len(rt.read(path)) == 2 and not [f for f in os.listdir(tmp_path) if f.startswith(".tmp")]
    # a run sheared further than its line holds it (the rolling lines were shortened to 8); a shorter one does not
    q = campaign.line(0.5, 0.1, "cohfrict", 0.60, 1)
    rt.check_row(rt.run_row(fake_result(dict(q, strain_end=12.0, window_end=12.0)), P.run_name(q)), {P.run_name(q): q})
    with pytest.raises(rt.RunTableError, match="strain_end 8.0, the design 12.0"):
        rt.check_row(rt.run_row(fake_result(dict(ps[0], strain_end=8.0)), P.run_name(ps[0])), design)
    assert rt.held_keys(rt.read(path)) == set(design) and rt.held_keys(rt.read(path + ".none")) == set()
    before = open(path).read()
    bad = rt.run_row(fake_result(dict(ps[0], seed=1, dt_frac=0.02)), P.run_name(ps[0]))
    bad["key"] = "mus0.5_mur0_phi0.58_g100_N2000_frictvisco_s1"
    with pytest.raises(rt.RunTableError, match="not a line"):
        rt.append(path, [bad], design)
    bad["key"] = rows[0]["key"]
    with pytest.raises(rt.RunTableError, match="dt_frac"):
        rt.append(path, [bad], design)
    assert open(path).read() == before


def test_dirty_tree_is_marked():
    p = campaign.line(0.5, 0.0, "frictvisco", 0.60, 1)
    row = rt.run_row(fake_result(p, rev="abc+dirty"), P.run_name(p))
    assert row["provenance"] == dict(row["provenance"], git_revision="abc", dirty=True)


def test_collect_takes_complete_design_runs_only(tmp_path):
    folder, path = str(tmp_path / "res"), str(tmp_path / "runs.jsonl")
    ps = [campaign.line(0.5, 0.0, "frictvisco", phi, 1) for phi in (0.56, 0.57, 0.58)]
    write_results(folder, ps)
    r = json.load(open(os.path.join(folder, P.run_name(ps[2]) + ".json")))
    r["status"] = "interrupted"
    json.dump(r, open(os.path.join(folder, P.run_name(ps[2]) + ".json"), "w"))
    design = {P.run_name(p): p for p in ps[:2]}
    assert sorted(rt.collect(folder, path, design)) == sorted(design)
    assert rt.local_throughput(folder) == {"frictvisco": 1e6}


def test_design_order_and_skipping():
    lines = campaign.design([1])
    names = [P.run_name(p) for p in lines]
    assert len(lines) == 5 * 2 * 9 and len(set(names)) == len(names)
    # whole series first: mu_s 0.5 frictvisco's seven phi, then its two replicates
    assert [p["phi"] for p in lines[:9]] == list(campaign.PHI) + [0.61, 0.62]
    assert [p["seed"] for p in lines[:9]] == [1] * 7 + [2, 2]
    assert {p["contact_law"] for p in lines[9:18]} == {"cohfrict"} and lines[9]["mu_s"] == 0.5
    assert all(p["N"] == 2000 and p["dt_frac"] == 1 / 15 and p["window_start"] == 3.0 for p in lines)
    held = set(names[:4])
    assert campaign.missing(lines, held) == lines[4:]


def test_fit_sizes_to_the_time_left():
    lines = list(range(10))
    secs = [1000.0] * 10
    # two slots, 3000 s: each slot starts a run only with 1.3 x 1000 s left -> 2 per slot,
    # then one more each that runs to the limit and checkpoints (1000 s left >= 900)
    assert campaign.fit(lines, secs, 2, 3000.0) == [0, 1, 2, 3, 4, 5]
    # a line longer than the time left starts on an idle slot too (the next session resumes
    # it), and a slot whose line ends early takes one more rather than idle ...
    assert campaign.fit(lines, secs, 2, 1200.0) == [0, 1]
    assert campaign.fit(lines, [500.0, 5000.0, 100.0], 1, 3000.0) == [0, 1]
    assert campaign.fit(lines, [5000.0, 100.0], 1, 3000.0) == [0]
    # ... but not with less than PARTIAL_MIN_S left on it
    assert campaign.fit(lines, [1000.0, 1000.0], 1, 1500.0) == [0]
    assert campaign.fit(lines, [1000.0], 1, 600.0) == []
    # an engine without checkpoints (LAMMPS) starts only what fits, passing over a line that
    # would be cut at the limit for later ones that end in time
    assert campaign.fit(lines, secs, 2, 3000.0, partial=False) == [0, 1, 2, 3]
    assert campaign.fit(lines, secs, 2, 1200.0, partial=False) == []
    assert campaign.fit(lines, [500.0, 5000.0, 100.0, 2000.0], 1, 3000.0, partial=False) == [0, 2]
    assert campaign.fit(lines, [1000.0, 3000.0, 1000.0, 1000.0], 2, 3000.0, partial=False) == [0, 2, 3]
    assert campaign.fit(lines, secs, 2, None) == lines


def test_slot_order_starts_the_longest_first_where_that_ends_no_later():
    """A batch whose short lines come first leaves one slot idle beside the other's long last
    line: longest first ends sooner; where it would end later the planned order stays."""
    assert campaign.makespan([300.0, 300.0, 1200.0], 2) == 1500.0
    assert campaign.slot_order([300.0, 300.0, 1200.0], 2) == [2, 0, 1]          # ends at 1200
    assert campaign.slot_order([300.0, 300.0, 1200.0], 1) == [2, 0, 1]          # ties: longest first
    rng = np.random.default_rng(3)
    for _ in range(300):
        secs = list(rng.choice([300.0, 600.0, 1300.0, 1400.0, 1500.0], size=rng.integers(1, 9)))
        jobs = int(rng.integers(1, 4))
        order = campaign.slot_order(secs, jobs)
        assert sorted(order) == list(range(len(secs)))
        assert campaign.makespan([secs[i] for i in order], jobs) <= campaign.makespan(secs, jobs)
    # longest first is not always best: 3, 3, 2, 2, 2 ends at 7; this order puts 3 + 3 on one
    # slot and 2 + 2 + 2 on the other, ending at 6, and is kept
    assert campaign.makespan([3.0, 3.0, 2.0, 2.0, 2.0], 2) == 7.0
    assert campaign.makespan([2.0, 3.0, 2.0, 3.0, 2.0], 2) == 6.0
    assert campaign.slot_order([2.0, 3.0, 2.0, 3.0, 2.0], 2) == [0, 1, 2, 3, 4]
    # longest first within each group, the groups in their planned order: a lower priority's
    # long lines do not start before a higher one's short ones (the pace guard drops the last)
    assert campaign.slot_order([300.0, 1200.0, 2400.0, 2000.0], 2, ["a", "a", "b", "b"]) == [1, 0, 2, 3]
    assert campaign.slot_order([300.0, 1200.0, 2400.0, 2000.0], 2) == [2, 3, 1, 0]


def test_a_campaign_run_plans_again_when_its_batch_runs_out_of_lines(tmp_path, monkeypatch):
    """campaign run: a batch whose every line completed early is followed by another, planned for
    the time left, until nothing fits; no further batch after a drain, a stop signal, a line not
    complete or a batch that added no row; a time_limit file's deadline holds for the next."""
    import time
    import run_batch
    lines = [campaign.line(0.5, 0.1, "cohfrict", phi, 1) for phi in (0.62, 0.61, 0.60)]
    res = str(tmp_path / "res")
    os.makedirs(res)

    def drive(ends, limit_s=3600.0):
        """campaign.run with batch k ending as ends[k] = (rc, batch_end fields, rows added)."""
        calls, batches, pending = [], list(ends), [0]

        def plan(stages, results, jobs, left_s, engine):
            calls.append(left_s)
            n = len(batches)
            return lines[:1] if n else [], [100.0] if n else [], lines[:n], [100.0] * n, "test"

        def batch(cmd):
            assert not os.path.exists(os.path.join(res, run_batch.END_FILE))     # the earlier one's removed
            rc, end, pending[0] = batches.pop(0)
            run_batch.write_batch_end(res, end.get("drained"), end.get("stopped"), end.get("limit_reset"),
                                      end.get("deadline_s"))
            return rc

        def collect(results, engine="yade"):
            added, pending[0] = ["row"] * pending[0], 0
            return added

        monkeypatch.setattr(campaign, "plan", plan)
        monkeypatch.setattr(campaign.run_batch, "call_forwarding", batch)
        monkeypatch.setattr(campaign, "collect", collect)
        return campaign.run(res, [2], 2, limit_s, "lammps"), calls

    rc, calls = drive([(0, {}, 1), (0, {}, 1)])
    assert rc == 0 and len(calls) == 3 and calls[2] is not None and calls[0] >= calls[1] >= calls[2]
    for end, rc_batch in (({"drained": True}, 0), ({"stopped": "SIGTERM"}, 0), ({}, 1)):
        rc, calls = drive([(rc_batch, end, 1), (0, {}, 1)])
        assert rc == rc_batch and len(calls) == 1, end
    rc, calls = drive([(0, {}, 0), (0, {}, 1)])
    assert len(calls) == 1                                     # added no row: it would run again
    soon = time.time() + 60.0
    rc, calls = drive([(0, {"limit_reset": True, "deadline_s": soon}, 1), (0, {}, 1)])
    assert len(calls) == 3 and 0 < calls[1] <= 60.0
    rc, calls = drive([(0, {}, 1), (0, {}, 1)], limit_s=None)
    assert len(calls) == 1                                     # no limit: the one batch held every line


def test_the_plans_estimates_are_the_lines_it_starts(tmp_path, monkeypatch):
    """The study table's estimates (run_batch --estimates) are each started line's own, also
    when the plan passed over a line that would be cut at the limit (LAMMPS)."""
    lines = [campaign.line(0.5, 0.1, "cohfrict", phi, 1) for phi in (0.62, 0.61, 0.60)]
    secs = [5000.0, 900.0, 800.0]
    now = campaign.fit(lines, secs, 1, 3000.0, partial=False)
    assert now == lines[1:]
    monkeypatch.setattr(campaign, "plan", lambda *a: (now, secs[1:], lines, secs, "test rates"))
    path = tmp_path / "study.table"
    assert campaign.main(["table", str(path), "--stages", "2", "--engine", "lammps", "--time-left", "50m"]) == 0
    est = json.loads((tmp_path / "study.estimates.json").read_text())
    assert est["seconds"] == {P.run_name(lines[1]): 900.0, P.run_name(lines[2]): 800.0}
    assert [d for _, d, _ in P.check_table(str(path))] == [P.run_name(p) for p in now]


def test_cost_lines_name_each_stages_longest_line(tmp_path):
    """`make cost`: per stage the lines to run and their core-hours; where lines are left, the
    longest, and for LAMMPS (no checkpoint) the stretch that starts it, START_FACTOR x it."""
    import re
    out = campaign.cost_lines([1, 5], str(tmp_path), 2)
    stages = [t for t in out if t.startswith("stage ")]
    assert len(stages) == 3 and any("LAMMPS" in t for t in stages)
    for t in stages:
        n_left, hours = int(re.search(r"(\d+) to run", t).group(1)), float(re.search(r"([0-9.]+) core-hours", t).group(1))
        longest = re.search(r"longest line ([0-9.]+) h here", t)
        assert (longest is not None) == (n_left > 0), t
        if longest:
            assert 0 < float(longest.group(1)) <= hours + 0.05
            stretch = re.search(r"a stretch of ([0-9.]+) h", t)
            assert (stretch is not None) == ("LAMMPS" in t), t
            if stretch:
                assert float(stretch.group(1)) == pytest.approx(campaign.START_FACTOR * float(longest.group(1)),
                                                                abs=0.1)


def synthetic_rows(mu_i, tau0=50.0, k=1.0, seeds_at=(0.61, 0.62), rng=None, mu_r=0.0, law="frictvisco"):
    """Run-table rows of one series on a known locus tau = tau0 + mu_i sigma, each run's
    points drawn with SE-scale noise times k (k > 1: the seed scatter exceeds the SEs)."""
    rng = rng or np.random.default_rng(0)
    out = []
    for phi in campaign.PHI:
        for seed in (1, 2) if phi in seeds_at else (1,):
            sigma = 1000.0 * math.exp(30 * (phi - 0.56))
            se_s, se_t = 0.01 * sigma, 0.01 * sigma * mu_i
            s = sigma + k * se_s * rng.normal()
            t = tau0 + mu_i * sigma + k * se_t * rng.normal()
            r = {"mu_s": 0.5, "mu_r": mu_r, "gamma": 100.0, "contact_law": law, "phi": phi, "seed": seed,
                 "mu_app": t / s, "mu_app_se": t / s * math.hypot(se_t / t, se_s / s)}
            r["mu_app_se_iat"] = r["mu_app_se"]
            for suf in ("",) + rt.SUB_WINDOWS:
                r.update({"tau_Pa" + suf: t, "sigma_Pa" + suf: s, "tau_se_Pa" + suf: se_t,
                          "tau_se_iat_Pa" + suf: se_t, "sigma_se_Pa" + suf: se_s, "sigma_se_iat_Pa" + suf: se_s,
                          "cov_tau_sigma_Pa2" + suf: 0.0})
            out.append(r)
    return pd.DataFrame(out)


def test_locus_gradient_against_finite_differences():
    rng = np.random.default_rng(3)
    x, y = rng.uniform(1, 5, 7), rng.uniform(1, 3, 7)
    b, a, gx, gy = rt.locus_gradient(x, y)
    assert b == pytest.approx(np.polyfit(x, y, 1)[0])
    h = 1e-6
    for i in range(7):
        xp, yp = x.copy(), y.copy()
        xp[i] += h
        yp[i] += h
        assert gx[i] == pytest.approx((np.polyfit(xp, y, 1)[0] - b) / h, rel=1e-4)
        assert gy[i] == pytest.approx((np.polyfit(x, yp, 1)[0] - b) / h, rel=1e-4)


def test_column_se_is_calibrated_on_synthetic_series():
    """Over 400 synthetic series with noise 2x the runs' SEs: the propagated SE(mu_i)
    (scatter factor from the replicates) covers the true mu_i at about the nominal rate,
    and is not the residual SE; with k = 1 the factor stays near 1."""
    rng = np.random.default_rng(5)
    z, k2 = [], []
    for _ in range(400):
        c = rt.column(synthetic_rows(0.37, k=2.0, rng=rng)).iloc[0]
        z.append((c.mu_i - 0.37) / c.mu_i_se)
        k2.append(c.k2_tau)
        assert c.scatter_from == "series" and c.n_phi == 7 and c.n_runs == 9
    z = np.array(z)
    assert np.mean(np.abs(z) < 1.96) > 0.85
    assert np.median(k2) == pytest.approx(4.0, rel=0.5)
    c1 = rt.column(synthetic_rows(0.37, k=1.0, rng=rng)).iloc[0]
    assert c1.mu_i_se != c1.mu_i_se_resid


def test_scatter_factor_of_the_ratio_is_a_floor_under_both():
    """Seeds whose tau and sigma move apart (tau up, sigma down, each by 2 of its SEs) while
    their within-run SEs are small: tau's and sigma's own factors are 8 (a difference of 4 SEs
    between the seeds) but the ratio's is 16 (its relative shift of 4 % a seed is 2.8 of its
    own SEs, sqrt(2) %): both factors become the ratio's."""
    rows = synthetic_rows(0.37, k=0.0)
    for phi in (0.61, 0.62):
        i1, i2 = rows.index[(rows.phi == phi) & (rows.seed == 1)][0], rows.index[(rows.phi == phi) & (rows.seed == 2)][0]
        for i, sign in ((i1, 1.0), (i2, -1.0)):
            rows.loc[i, "tau_Pa"] += sign * 2 * rows.loc[i, "tau_se_Pa"]
            rows.loc[i, "sigma_Pa"] -= sign * 2 * rows.loc[i, "sigma_se_Pa"]
            rows.loc[i, "mu_app"] = rows.loc[i, "tau_Pa"] / rows.loc[i, "sigma_Pa"]
    kt, ks, dof = rt.scatter_factor(rows)
    assert dof == 2 and kt == ks
    assert kt == pytest.approx(float(np.mean([np.var(rows[rows.phi == p].mu_app, ddof=1) for p in (0.61, 0.62)]))
                               / float(np.mean(rows[rows.phi >= 0.61].mu_app_se ** 2)), rel=1e-9)
    assert kt == pytest.approx(16.0, rel=0.05)


def test_column_pools_like_series_without_replicates():
    rng = np.random.default_rng(6)
    a = synthetic_rows(0.37, k=3.0, rng=rng)
    b = synthetic_rows(0.30, k=3.0, rng=rng, seeds_at=())
    b["mu_s"] = 0.3
    col = rt.column(pd.concat([a, b]))
    got = col.set_index("mu_s")
    assert got.loc[0.3, "scatter_from"] == "pooled" and got.loc[0.3, "k2_tau"] == got.loc[0.5, "k2_tau"]


def table_of_series(tmp_path, spec):
    """A run table from fake result files: spec [(mu_s, mu_r, law, mu_i)] on the locus
    tau = 50 Pa + mu_i sigma, sigma = 1000 Pa exp(30 (phi - 0.56)), seven phi and the
    replicates of the design."""
    folder, path = str(tmp_path / "res"), str(tmp_path / "runs.jsonl")
    design = {}
    for mu_s, mu_r, law, mu_i in spec:
        for k, p in enumerate(campaign.series_lines(mu_s, mu_r, law, seeds=(1, 2))):
            sigma = 1000.0 * math.exp(30 * (p["phi"] - 0.56))
            os.makedirs(folder, exist_ok=True)
            with open(os.path.join(folder, P.run_name(p) + ".json"), "w") as f:
                json.dump(fake_result(p, tau=50 + mu_i * sigma, sigma=sigma, seed=hash((mu_s, mu_r, law, k)) % 1000), f)
            design[P.run_name(p)] = p
    rt.collect(folder, path, design)
    return rt.read(path)


def test_report_column_and_effects_on_synthetic_rows(tmp_path):
    from granshear_analysis import campaign_report as cr
    rows = table_of_series(tmp_path, [(0.5, 0.0, "frictvisco", 0.37), (0.5, 0.0, "cohfrict", 0.35),
                                      (0.5, 0.1, "cohfrict", 0.45)])
    assert len(rows) == 27
    lmp = table_of_series(tmp_path / "lmp", [(0.5, 0.0, "frictvisco", 0.38)]).assign(contact_law="lammps_paper")
    paper = paper_tables.table5()
    col = rt.column(rows, paper_rel_sd=0.04)
    got = col.set_index(["mu_r", "contact_law"]).mu_i
    assert got[(0.0, "frictvisco")] == pytest.approx(0.37, abs=0.003)
    assert got[(0.1, "cohfrict")] == pytest.approx(0.45, abs=0.003)
    assert (col.mu_i_se < 0.004).all() and (col.mu_i_se_paper > col.mu_i_se).all()
    pc = cr.paper_column(col, paper)
    fv = pc[(pc.contact_law == "frictvisco")].iloc[0]
    assert fv.mu_i_paper == 0.340 and fv["diff"] == pytest.approx(0.03, abs=0.003)
    assert fv.z == pytest.approx(fv["diff"] / math.hypot(fv.mu_i_se, fv.mu_i_se_paper))
    eff = cr.effects(col, paper).set_index("effect")
    roll = eff.loc["mu_r 0 -> 0.1 (cohfrict)"]
    assert roll.ours == pytest.approx(0.10, abs=0.005) and roll.z > 3
    assert roll.paper == pytest.approx(0.362 - 0.340)
    assert eff.loc["law at mu_r 0: cohfrict - frictvisco"].ours == pytest.approx(-0.02, abs=0.005)
    assert not eff.index.str.startswith("paper's model").any()               # no LAMMPS series: no row
    dash = cr.effects(rt.column(pd.concat([rows, lmp], ignore_index=True), paper_rel_sd=0.04), paper).set_index("effect")
    d = dash.loc["paper's model at mu_r 0: lammps_paper - frictvisco (tangential dashpot, engine)"]
    assert d.ours == pytest.approx(0.01, abs=0.005) and math.isnan(d.get("paper", math.nan))
    summary, per = cr.window_check(rows, col)
    assert summary["runs"] == 27 and 0.3 < summary["rms_z"] < 2.5
    out = str(tmp_path / "report")
    table4 = paper_tables.table4()
    line = cr.write(rows, out, paper, 0.04, "synthetic", [], "runs.jsonl", campaign.SE_TARGET, table4=table4)
    text = open(os.path.join(out, "index.md")).read()
    assert "3 series fitted" in line and "## The column" in text and "fig7_mu_i_column.png" in text
    crit = pd.read_csv(os.path.join(out, "critical_phi.csv"))          # Table 4 beside ours, at its own rate
    assert set(crit.loc[crit.mu_r == 0, "phi_c_table4"]) == {0.589} and set(crit.table4_gamma_1_s) == {10}
    assert "the paper's Table 4, at 10 1/s" in text
    for name in ("fig7_mu_i_column.png", "fig4_tau_vs_phi_cohfrict.png", "fig10_loci_frictvisco_mus0.5.png"):
        assert os.path.getsize(os.path.join(out, name)) > 10000
    # a series short of its seven phi (cohfrict mu_r 0 cut to the three lowest) is shown, but
    # not set against the paper, and it makes no effect
    cut = rows[~((rows.contact_law == "cohfrict") & (rows.mu_r == 0.0) & (rows.phi > 0.585))]
    col = rt.column(cut, paper_rel_sd=0.04)
    pc = cr.paper_column(col, paper).set_index(["mu_r", "contact_law"])
    assert not pc.loc[(0.0, "cohfrict"), "complete"] and math.isnan(pc.loc[(0.0, "cohfrict"), "z"])
    assert pc.loc[(0.0, "frictvisco"), "complete"] and math.isfinite(pc.loc[(0.0, "frictvisco"), "z"])
    cr.write(cut, out, paper, 0.04, "synthetic", [], "runs.jsonl", campaign.SE_TARGET)
    eff = pd.read_csv(os.path.join(out, "effects.csv"))
    assert not eff.effect.str.contains(r"0 -> 0.1 \(cohfrict\)|cohfrict - frictvisco").any()


def test_lammps_column_design_and_rows():
    """The LAMMPS engine runs stage 1's lines packed with frictvisco, the rolling stages'
    packed with cohfrict: the default reading's series at every mu_s, then the own-spin
    reading's at the paper's dt (stage 3, more seeds, lists nothing without rows); its rows are the series of the engine's model,
    lammps_paper, not of the packing law."""
    lines = campaign.design([1], engine="lammps")
    assert len(lines) == 45 and {p["contact_law"] for p in lines} == {"frictvisco"}
    rolling = campaign.design([2], engine="lammps")
    assert len(rolling) == 90
    default, own = (1 / 15, "elastic_plastic"), (0.02, "own_spin")
    assert [(p["mu_s"], p["dt_frac"], p["rolling_law"]) for p in rolling[::9]] == [
        (m, *r) for r in (default, own) for m in campaign.MU_S]
    assert {(p["mu_r"], p["contact_law"]) for p in rolling} == {(0.1, "cohfrict")}
    assert [(p["mu_s"], p["phi"], p["seed"], p["rolling_law"]) for p in rolling[45:54]] == [
        (0.5, phi, 1, "own_spin") for phi in (0.62, 0.61, 0.60, 0.59, 0.58, 0.57, 0.56)] + [
        (0.5, 0.62, 2, "own_spin"), (0.5, 0.61, 2, "own_spin")]
    assert len({P.run_name(p) for p in rolling}) == 90
    # stage 6: stage 1's lines with the tangential spring kept, a series of its own model
    keep = campaign.design([6], engine="lammps")
    assert sorted(P.run_name(dict(p, tangential_spring="truncate")) for p in keep) == sorted(P.run_name(p) for p in lines)
    assert [p["mu_s"] for p in keep[::9]] == list(campaign.KEEP_MU_S) == [0.5, 0.9, 0.1, 0.3, 0.7]
    assert {rt.series_law(p, "lammps_paper") for p in keep} == {"lammps_paper+keep"}
    # stage 7: stage 2's own-spin lines with the spring kept, mu_s 0.5 then 0.3 first
    keep_own = campaign.design([7], engine="lammps")
    assert sorted(P.run_name(dict(p, tangential_spring="truncate")) for p in keep_own) == sorted(
        P.run_name(p) for p in rolling if p["rolling_law"] == "own_spin")
    assert [p["mu_s"] for p in keep_own[::9]] == [0.5, 0.3, 0.1, 0.7, 0.9]
    assert {rt.series_law(p, "lammps_paper") for p in keep_own} == {"lammps_paper+own_spin+keep"}
    # stage 8: stage 7's at mu_r 0.2, its own lines
    keep_own2 = campaign.design([8], engine="lammps")
    assert [P.run_name(dict(p, mu_r=0.1)) for p in keep_own2] == [P.run_name(p) for p in keep_own]
    assert {(p["mu_r"], p["strain_end"], rt.series_law(p, "lammps_paper")) for p in keep_own2} == {
        (0.2, 8.0, "lammps_paper+own_spin+keep")}
    assert campaign.design([3], engine="lammps") == []
    both = campaign.design([2, 1], engine="lammps")
    assert both == lines + rolling                       # mu_r 0 first, whatever the order asked
    # stage 5: mu_r 0 at 0.6 x Table 5's mu_s, Table 5's order, 0.3 (stage 1's own) left out
    wall = campaign.design([5], engine="lammps")
    assert [p["mu_s"] for p in wall[::9]] == [0.18, 0.42, 0.06, 0.54] and len(wall) == 36
    assert {(p["mu_r"], p["contact_law"]) for p in wall} == {(0.0, "frictvisco")}
    assert campaign.main(["table", "/nonexistent/t.table", "--stages", "5"]) == 2          # YADE has no stage 5
    assert campaign.main(["table", "/nonexistent/t.table", "--engine", "lammps", "--stages", "9"]) == 2
    # mu_s 0.5 first, seed 1 from the jammed end down, then its replicates
    assert [(p["mu_s"], p["phi"], p["seed"]) for p in lines[:9]] == [(0.5, phi, 1) for phi in (
        0.62, 0.61, 0.60, 0.59, 0.58, 0.57, 0.56)] + [(0.5, 0.62, 2), (0.5, 0.61, 2)]
    p = lines[0]
    r = fake_result(p)
    r["scene"] = "lammps_shear"
    r["contact"] = {"engine": "lammps", "law": "lammps_paper", "packing_law": "frictvisco",   # as lammps_shear's
                    "deviation_from_paper": "x", "dashpots": "normal+tangential"}
    assert rt.run_row(r, P.run_name(p))["contact"]["rolling_law"] == "none"
    assert rt.flatten(rt.run_row(r, P.run_name(p)))["contact_law"] == "lammps_paper"
    # a row keeps the tangential spring's reading, and makes a series of its own; a row from before
    # the parameter is checked as the default it was
    k = keep[0]
    rk = fake_result(k)
    rk["scene"], rk["contact"] = "lammps_shear", dict(r["contact"], tangential_spring="keep")
    row = rt.run_row(rk, P.run_name(k))
    assert row["params"]["tangential_spring"] == "keep" and rt.flatten(row)["contact_law"] == "lammps_paper+keep"
    old = rt.run_row(r, P.run_name(p))
    del old["params"]["tangential_spring"]
    rt.check_row(old, {old["key"]: p})
    with pytest.raises(rt.RunTableError, match="tangential_spring 'truncate', the design 'keep'"):
        rt.check_row(dict(old, key=P.run_name(k)), {P.run_name(k): k})


def test_collect_leaves_out_the_reversed_rolling_spring(tmp_path):
    """A LAMMPS run at mu_r 0.1 sheared by pair granular's rolling sds (its displacement reversed
    on re-sorting, lammps_export.result_defect) makes no row; the same line by granshear/lsd's
    rolling spring does; mu_r 0 by pair granular is not touched."""
    import lammps_export as lx
    folder = tmp_path / "res"
    folder.mkdir()
    roll, plain = (campaign.design([2], engine="lammps")[0], campaign.design([1], engine="lammps")[0])
    contact = {"engine": "lammps", "law": "lammps_paper", "packing_law": "cohfrict", "deviation_from_paper": "x",
               "dashpots": "normal+tangential", "rolling_law": "rolling_sds", "pair_style": "granular"}
    for p, c in ((roll, contact), (plain, dict(contact, rolling_law="none", packing_law="frictvisco"))):
        r = fake_result(p)
        r["scene"], r["contact"] = "lammps_shear", c
        (folder / (P.run_name(p) + ".json")).write_text(json.dumps(r))
    table = str(tmp_path / "t.jsonl")
    design = {P.run_name(p): p for p in (roll, plain)}
    assert "reversed" in lx.result_defect(dict(fake_result(roll), scene="lammps_shear", contact=contact))
    assert rt.collect(str(folder), table, design, defect=lx.result_defect) == [P.run_name(plain)]
    fixed = json.loads((folder / (P.run_name(roll) + ".json")).read_text())
    fixed["contact"]["pair_style"] = "granshear/lsd truncate"
    (folder / (P.run_name(roll) + ".json")).write_text(json.dumps(fixed))
    assert rt.collect(str(folder), table, design, defect=lx.result_defect) == [P.run_name(roll)]


def test_the_one_result_reader_on_complete_incomplete_and_half_written_files(tmp_path):
    """granshear_analysis.results: a complete, an interrupted, a half-written (cut short,
    not JSON) and a foreign file, a checkpoint and a live run's temporary file beside them."""
    from granshear_analysis import results
    good = {"format": "granshear-result/1", "status": "complete", "reason": None, "params": {}}
    (tmp_path / "a.json").write_text(json.dumps(good))
    (tmp_path / "b.json").write_text(json.dumps(dict(good, status="interrupted", reason="SIGTERM")))
    (tmp_path / "c.json").write_text(json.dumps(good)[:25])
    (tmp_path / "d.json").write_text(json.dumps({"status": "complete"}))
    (tmp_path / "a.ckpt.json").write_text(json.dumps({"done": 3}))
    (tmp_path / ".tmp-a.json").write_text(json.dumps(good)[:10])
    (tmp_path / "bench.json").write_text("{}")
    seen = {d: (s, why) for d, s, _, why in results.scan(str(tmp_path))}
    assert set(seen) == {"a", "b", "c", "d"}
    assert seen["a"] == ("complete", "") and seen["b"] == ("interrupted", "SIGTERM")
    assert seen["c"][0] == "unreadable" and seen["d"][0] == "not a result"
    assert [d for d, _ in results.complete(str(tmp_path))] == ["a"]
    assert results.read(str(tmp_path / "none.json"))[0] == "missing"
    assert list(results.scan(str(tmp_path / "nowhere"))) == []


def test_the_mu_s_trend_is_the_ols_slope_as_the_papers():
    """mu_i bending over mu_s, best measured at low mu_s: the trend is the OLS slope over the
    series' mu_s (as the paper's beside it), SE sqrt(sum g_i^2 SE_i^2) with g_i = (x_i - xbar)
    / Sxx, not a weighted slope that follows the best-measured end."""
    from granshear_analysis import campaign_report as cr
    paper = paper_tables.table5()
    mus = [0.1, 0.3, 0.5, 0.7, 0.9]
    mu_i = [0.33, 0.43, 0.41, 0.40, 0.41]
    se = [0.0015, 0.0046, 0.0044, 0.017, 0.036]
    col = pd.DataFrame(dict(mu_s=mus, mu_r=0.1, contact_law="lammps_paper", mu_i=mu_i, mu_i_se=se,
                            mu_i_se_paper=0.012))
    t = cr.effects(col, paper).set_index("effect").loc["mu_s trend d mu_i/d mu_s (lammps_paper)"]
    x = np.array(mus)
    g = (x - x.mean()) / np.sum((x - x.mean()) ** 2)
    assert t.ours == pytest.approx(np.polyfit(x, mu_i, 1)[0]) == pytest.approx(0.026 / 0.4)   # sum (x - xbar) y / Sxx
    assert t.se == pytest.approx(math.sqrt(np.sum(g ** 2 * np.array(se) ** 2)))
    pp = [float(paper[(paper.mu_s == m) & (paper.mu_r == 0.1) & (paper.gamma_1_s == 100)].mu_i.iloc[0]) for m in mus]
    assert t.paper == pytest.approx(np.polyfit(x, pp, 1)[0])
    assert t.paper_se == pytest.approx(0.012 * math.sqrt(np.sum(g ** 2)))
    assert t.z_vs_paper == pytest.approx((t.ours - t.paper) / math.hypot(t.se, t.paper_se))


def test_runs_to_target_against_the_closed_form():
    """Three points at sigma 1, 2, 3, one seed each, var_tau v: the OLS slope's variance is
    (v/n_1 + v/n_3) / 4 (the middle point's gradient is 0).  For SE <= sqrt(v/8): 1/n_1 + 1/n_3
    <= 1/2, three more runs at each end and none in the middle."""
    v = 4.0e-4
    pts = pd.DataFrame(dict(phi=[0.58, 0.60, 0.62], n_seeds=[1, 1, 1], sigma_Pa=[1.0, 2.0, 3.0],
                            tau_Pa=[0.4, 0.8, 1.2], var_sigma=0.0, var_tau=v, cov_Pa2=0.0))
    assert rt.locus_fit(pts.sigma_Pa, pts.tau_Pa, pts.var_sigma, pts.var_tau, pts.cov_Pa2)["mu_i_se"] == \
        pytest.approx(math.sqrt(v / 2))
    added, se = rt.runs_to_target(pts, math.sqrt(v / 8) * (1 + 1e-9))
    assert added == {0.58: 3, 0.62: 3} and se == pytest.approx(math.sqrt(v / 8))
    assert rt.runs_to_target(pts, 1.0) == ({}, pytest.approx(math.sqrt(v / 2)))        # met already
    assert sum(rt.runs_to_target(pts, 1e-6, max_new=5)[0].values()) == 5              # capped


def test_phi_slowdown_from_rows_of_two_machines():
    """A machine twice as fast runs every phi twice as fast: the slowdown by phi is the same
    from either machine's rows; a phi without rows takes the nearest phi's factor within
    reach, else 1."""
    import pandas as pd
    base = {0.56: 4.0, 0.58: 2.0, 0.60: 1.0}
    rows = pd.DataFrame([dict(contact_law="frictvisco", phi=phi, cpu_model=cpu, particle_steps_per_s=rate * speed)
                         for cpu, speed in (("slow", 1.0), ("fast", 2.0)) for phi, rate in base.items()])
    slow = rt.phi_slowdown(rows)
    assert rt.slowdown_at(slow, 0.58) == pytest.approx(1.0)
    assert rt.slowdown_at(slow, 0.60) == pytest.approx(2.0)
    assert rt.slowdown_at(slow, 0.56) == pytest.approx(0.5)
    assert set(slow) == {"mu_r 0"} and set(slow["mu_r 0"]) == set(base)   # one shape, every law's
    assert rt.slowdown_at(slow, 0.61) == pytest.approx(2.0)                # the nearest phi, 0.60
    assert rt.slowdown_at(slow, 0.64) == 1.0 and rt.phi_slowdown(rows.iloc[0:0]) == {}
    assert rt.slowdown_at(slow, 0.56, mu_r=0.1) == 1.0                     # no row of that class


def test_phi_slowdown_has_a_shape_of_its_own_with_rolling_resistance():
    """mu_r > 0 jams the cell at a lower phi: its runs cost about the same at every phi, and
    a mu_r 0 law's steep shape is not theirs (nor do they flatten it)."""
    import pandas as pd
    steep = {0.56: 4.0, 0.58: 2.0, 0.60: 1.0}
    flat = {0.56: 1.2, 0.58: 1.1, 0.60: 1.0}
    rows = pd.DataFrame([dict(contact_law="lammps_paper", mu_r=0.0, phi=phi, cpu_model="c", particle_steps_per_s=v)
                         for phi, v in steep.items()] +
                        [dict(contact_law="lammps_paper", mu_r=0.1, rolling_law="elastic_plastic", phi=phi,
                              cpu_model="c", particle_steps_per_s=v / 2) for phi, v in flat.items()] +
                        [dict(contact_law="lammps_paper+own_spin", mu_r=0.1, rolling_law="own_spin", phi=0.58,
                              cpu_model="c", particle_steps_per_s=0.3)])
    slow = rt.phi_slowdown(rows)
    assert set(slow) == set(rt.SLOWDOWN_CLASSES)
    assert [rt.slowdown_at(slow, phi) for phi in steep] == pytest.approx([0.5, 1.0, 2.0])
    assert [rt.slowdown_at(slow, phi, 0.1) for phi in flat] == pytest.approx([1.1 / 1.2, 1.0, 1.1])
    # a typical run of each law, its own class's shape applied: the own-spin law, measured at
    # phi 0.58 only, takes the rolling class's factor there (1), not mu_r 0's
    got = rt.committed_throughput(rows, "c", slow)
    assert got == pytest.approx({"lammps_paper": 2.0, "lammps_paper+rolling": 0.55, "lammps_paper+own_spin": 0.3})
    # a law with rows in both classes (here the rolling rows read as a reference rolling law,
    # so that their cost_law is lammps_paper too) has a base rate in each
    both = rows.iloc[:6].assign(rolling_law="own_spin")
    assert set(rt._cost_laws(both)) == {"lammps_paper"}
    assert rt.phi_slowdown(both)["mu_r > 0"] == pytest.approx(slow["mu_r > 0"])
    p = campaign.line(0.5, 0.1, "cohfrict", 0.56, 1)
    assert campaign.estimate_s(p, got, 0.0, "lammps", slow) == pytest.approx(
        campaign.profiles.steps(p) * p["N"] / 0.55 * 1.1 / 1.2)


def test_phi_slowdown_gives_a_mu_s_its_own_factors_where_its_rows_flow():
    """At mu_s 0.1 the cell still flows at phi 0.56 where mu_s 0.5 has jammed: its runs there
    take a third of the class's time.  That mu_s gets its own factor at the phi it was run at;
    another phi, or a mu_s without rows, takes the class's shape; a class run at one mu_s only
    has no factors of its own mu_s."""
    import pandas as pd
    shape = {0.56: 1.0, 0.58: 1.0, 0.60: 1.0}
    rows = pd.DataFrame([dict(contact_law=law, mu_r=0.1, rolling_law="elastic_plastic", mu_s=mu_s, phi=phi,
                              cpu_model="c", particle_steps_per_s=rate * (3.0 if (mu_s, phi) == (0.1, 0.56) else 1.0))
                         for law, rate in (("cohfrict", 2.0), ("lammps_paper", 4.0))
                         for mu_s in (0.5, 0.3, 0.1) for phi in shape])
    slow = rt.phi_slowdown(rows)
    assert set(slow) == {"mu_r > 0"} | {rt.mu_s_shape_key("mu_r > 0", m) for m in (0.5, 0.3, 0.1)}
    assert [rt.slowdown_at(slow, phi, 0.1) for phi in shape] == pytest.approx([1.0, 1.0, 1.0])
    assert rt.slowdown_at(slow, 0.56, 0.1, 0.1) == pytest.approx(1 / 3)
    assert rt.slowdown_at(slow, 0.58, 0.1, 0.1) == pytest.approx(1.0)
    assert rt.slowdown_at(slow, 0.57, 0.1, 0.1) == pytest.approx(1.0)        # not run there: the class's
    assert rt.slowdown_at(slow, 0.56, 0.1, 0.7) == pytest.approx(1.0)        # a mu_s without rows
    assert rt.slowdown_at(slow, 0.56, 0.0, 0.1) == 1.0                       # another class
    assert set(rt.phi_slowdown(rows[rows.mu_s == 0.5])) == {"mu_r > 0"}
    # a typical run of each law is the same with the mu_s factors as without the flowing runs
    assert rt.committed_throughput(rows, "c", slow) == pytest.approx(
        rt.committed_throughput(rows[(rows.mu_s != 0.1) | (rows.phi != 0.56)], "c", slow))
    p = campaign.line(0.1, 0.1, "cohfrict", 0.56, 1)
    assert campaign.estimate_s(p, {"cohfrict": 2.0}, 0.0, "yade", slow) == pytest.approx(
        campaign.profiles.steps(p) * p["N"] / 2.0 / 3)


def test_a_law_measured_only_where_the_cell_flows_is_not_taken_for_fast_everywhere(tmp_path):
    """cohfrict measured only at phi 0.56, twice as fast as frictvisco there: its estimate at
    the jammed phi 0.60 is half frictvisco's measured time there, not a quarter (the rate
    of a run at a flowing phi is scaled to a typical run's before it stands for the law)."""
    import pandas as pd
    fv = {0.56: 4.0e5, 0.58: 2.0e5, 0.60: 1.0e5}
    rows = pd.DataFrame([dict(contact_law="frictvisco", phi=phi, cpu_model="c", particle_steps_per_s=r)
                         for phi, r in fv.items()] +
                        [dict(contact_law="cohfrict", phi=0.56, cpu_model="c", particle_steps_per_s=8.0e5)])
    slow = rt.phi_slowdown(rows)
    folder = str(tmp_path / "res")
    ps = [campaign.line(0.5, 0.0, "frictvisco", phi, 1) for phi in fv] + [campaign.line(0.5, 0.0, "cohfrict", 0.56, 1)]
    os.makedirs(folder)
    for p, rate in zip(ps, list(fv.values()) + [8.0e5]):
        r = fake_result(p)
        r["cost"]["shear_particle_steps_per_s"] = rate
        with open(os.path.join(folder, P.run_name(p) + ".json"), "w") as f:
            json.dump(r, f)
    tp = rt.local_throughput(folder, slow)
    p_fv, p_cf = campaign.line(0.5, 0.0, "frictvisco", 0.60, 1), campaign.line(0.5, 0.0, "cohfrict", 0.60, 1)
    t_fv, t_cf = (campaign.estimate_s(p, tp, 0.0, "yade", slow) for p in (p_fv, p_cf))
    assert t_cf / t_fv == pytest.approx(0.5)
    assert t_fv == pytest.approx(campaign.profiles.steps(p_fv) * p_fv["N"] / fv[0.60])   # its measured rate


def test_a_new_machine_takes_its_cpu_models_committed_rows_for_its_speed(tmp_path, monkeypatch):
    """With an empty results/ the estimate is the committed rows' of this CPU model, each
    scaled to a typical run (a row at a jammed phi is not taken for the law's rate
    everywhere); rows of another CPU model are left out; the machine's own runs win."""
    import pandas as pd
    fv = {0.56: 4.0e5, 0.58: 2.0e5, 0.60: 1.0e5}
    rows = pd.DataFrame([dict(contact_law=law, phi=phi, cpu_model=cpu, particle_steps_per_s=r * x)
                         for law, cpu, x in (("frictvisco", "here", 1.0), ("cohfrict", "here", 0.5),
                                             ("cohfrict", "elsewhere", 1e3)) for phi, r in fv.items()])
    slow = rt.phi_slowdown(rows)                                # f: 0.56 x0.5, 0.58 x1, 0.60 x2
    got = rt.committed_throughput(rows, "here", slow)
    assert got == pytest.approx({"frictvisco": 2.0e5, "cohfrict": 1.0e5})   # a typical run: x f(phi)
    assert rt.committed_throughput(rows, "nowhere", slow) == {} and rt.committed_throughput(rows.iloc[0:0], "here") == {}
    # rows that name the model only stand in for a machine named in full, until it has rows of its own
    assert rt.committed_throughput(rows, "here (family 25, model 17)", slow) == pytest.approx(got)
    full = pd.concat([rows, rows.assign(cpu_model="here (family 25, model 17)",
                                        particle_steps_per_s=rows.particle_steps_per_s * 3)])
    assert rt.committed_throughput(full, "here (family 25, model 17)", slow)["frictvisco"] == pytest.approx(6.0e5)
    jammed = rows[rows.phi == 0.60]                             # measured at phi 0.60 only
    assert rt.committed_throughput(jammed, "here", slow) == pytest.approx({"frictvisco": 2.0e5, "cohfrict": 1.0e5})
    assert rt.committed_throughput(jammed, "here") == pytest.approx({"frictvisco": 1.0e5, "cohfrict": 0.5e5})
    # a law's code made 3x faster (its rows name the new pair_version): the older rows no longer
    # count; a law whose rows name no version keeps them all
    fv_rows = rows[rows.contact_law == "frictvisco"]
    faster = pd.concat([fv_rows.assign(pair_version=None), fv_rows.assign(pair_version=2.0, particle_steps_per_s=3 *
                                                                         fv_rows.particle_steps_per_s), rows])
    got = rt.committed_throughput(faster, "here", slow)
    assert got["frictvisco"] == pytest.approx(6.0e5) and got["cohfrict"] == pytest.approx(1.0e5)
    # a machine whose only rows are of frictvisco: cohfrict at its rate on the other models,
    # scaled by this model's speed against each (frictvisco's ratio): 0.5 x elsewhere's here
    new = pd.concat([rows[rows.cpu_model == "here"].assign(cpu_model="other"),
                     rows[(rows.cpu_model == "here") & (rows.contact_law == "frictvisco")].assign(
                         cpu_model="new", particle_steps_per_s=lambda r: r.particle_steps_per_s / 4)])
    got = rt.committed_throughput(new, "new", slow)
    assert got == pytest.approx({"frictvisco": 0.5e5, "cohfrict": 0.25e5})
    # the speed from the rates at the phi both models ran, not through f, which need not fit a
    # few rows (a slowdown that puts phi 0.60 at x10): 0.25 at phi 0.60, so cohfrict 0.25 x 2e5
    odd = {"mu_r 0": {0.56: 1.0, 0.58: 1.0, 0.60: 10.0}}
    at_060 = new[(new.cpu_model == "other") | (new.phi == 0.60)]
    assert rt.committed_throughput(at_060, "new", odd) == pytest.approx({"frictvisco": 2.5e5, "cohfrict": 5.0e4})
    # a model that shares no law with this one does not scale it ("elsewhere": cohfrict only)
    assert rt.committed_throughput(pd.concat([new, rows[rows.cpu_model == "elsewhere"]]), "new", slow) == pytest.approx(got)
    tables, read = {e["table"] for e in campaign.ENGINES.values()}, rt.read
    monkeypatch.setattr(campaign.runtable, "read", lambda path: rows if path in tables else read(path))
    monkeypatch.setattr(campaign.harness, "cpu_model", lambda: "here")
    tp, source = campaign.throughput_here(str(tmp_path / "empty"), slow)
    assert tp["cohfrict"] == pytest.approx(1.0e5) and "committed rows made on this CPU model" in source
    folder = str(tmp_path / "res")
    os.makedirs(folder)
    p = campaign.line(0.5, 0.0, "cohfrict", 0.58, 1)
    r = fake_result(p)
    r["cost"]["shear_particle_steps_per_s"] = 3.0e5
    with open(os.path.join(folder, P.run_name(p) + ".json"), "w") as f:
        json.dump(r, f)
    tp, source = campaign.throughput_here(folder, slow)
    assert tp["cohfrict"] == pytest.approx(3.0e5 * rt.slowdown_at(slow, 0.58)) and "this machine's runs" in source


def test_block_window_and_the_shorter_run_trade():
    """A window recomputed from the committed block means has the series' mean over it (white
    noise: the naive SE); the shorter-run table finds the locus slope over 3-8 and 8-12 of
    rows on a known straight locus (no drift: z small) and costs nothing new."""
    from granshear_analysis import campaign_report as cr
    p = campaign.line(0.5, 0.0, "frictvisco", 0.60, 1)
    res = fake_result(p)
    row = rt.run_row(res, P.run_name(p))
    bw = rt.block_window(row, 3.0, 8.0)
    s = np.asarray(res["series"]["strain"])
    inside = (s >= 3.0) & (s < 8.0 - 1e-9)
    assert bw["n_blocks"] == 20
    assert bw["tau_Pa"] == pytest.approx(-np.mean(np.asarray(res["series"]["s_yz"])[inside]), rel=1e-5)
    assert bw["tau_se_Pa"] == pytest.approx(10 / math.sqrt(inside.sum()), rel=0.4)
    assert math.isnan(rt.block_window(row, 11.9, 12.0)["tau_Pa"])
    rows = []
    for k, phi in enumerate((0.58, 0.60, 0.62)):
        q = campaign.line(0.5, 0.0, "frictvisco", phi, 1)
        sigma = 1000.0 * (1 + k)
        rows.append(rt.flatten(rt.run_row(fake_result(q, tau=50.0 + 0.4 * sigma, sigma=sigma, seed=k), P.run_name(q))))
    trade = cr.shorter_run(pd.DataFrame(rows)).iloc[0]
    assert trade.mu_i_3_8 == pytest.approx(0.4, abs=0.01) and trade.mu_i_8_12 == pytest.approx(0.4, abs=0.01)
    assert abs(trade.z_3_8_vs_8_12) < 4 and 1.0 < trade.se_ratio < 2.0
    # a run to 8 has no 8-12: it is left out of the trade, which the runs to 12 make alone
    q = dict(campaign.line(0.5, 0.0, "frictvisco", 0.61, 1), strain_end=8.0, window_end=8.0)
    short = rt.flatten(rt.run_row(fake_result(q, tau=50.0 + 0.5 * 2500.0, sigma=2500.0, seed=9), P.run_name(q)))
    mixed = cr.shorter_run(pd.DataFrame(rows + [short])).iloc[0]
    assert mixed.n_phi == 3 and mixed.mu_i_3_8 == trade.mu_i_3_8


def test_block_drift_is_the_second_half_minus_the_first():
    """q6 rising linearly by b per unit strain over blocks of 0.25 from gamma*t 3 to 12: the
    second half's mean minus the first's is b x 4.5; a column the row lacks, or a window with
    fewer than two blocks a half, gives NaN."""
    s = np.arange(3.0, 12.0, 0.25)
    b = 0.002
    row = {"blocks": {"strain_from": list(s), "n": [25] * len(s), "q6": list(0.03 + b * s)}}
    assert rt.block_drift(row, "q6", 3.0, 12.0) == pytest.approx(b * 4.5)
    assert np.isnan(rt.block_drift(row, "q6", 3.0, 3.75))        # one block a half
    assert np.isnan(rt.block_drift(row, "Z", 3.0, 12.0))
    row["blocks"]["q6"][-1] = float("nan")                       # a sample without contacts
    assert rt.block_drift(row, "q6", 3.0, 12.0) == pytest.approx(
        np.mean(0.03 + b * s[18:-1]) - np.mean(0.03 + b * s[:18]))


def test_reading_cost_ratio_is_the_median_over_phi_of_the_rate_ratios():
    """The base runs at 6e5 particle-steps/s at every phi, own_spin at 2e5, 3e5 and 1.5e5:
    ratios 3, 2 and 4, median 3 over 3 phi; a phi the base lacks is not counted."""
    screen = pd.DataFrame({"variant": ["base"] * 3 + ["own_spin"] * 4, "phi": [0.58, 0.60, 0.62, 0.58, 0.60, 0.62, 0.61],
                           "particle_steps_per_s": [6e5, 6e5, 6e5, 2e5, 3e5, 1.5e5, 1e4]})
    assert campaign.reading_cost_ratio(screen) == (pytest.approx(3.0), 3)
    assert campaign.reading_cost_ratio(screen, "R/2") is None
    assert campaign.reading_cost_ratio(pd.DataFrame()) is None


def test_progress_sorts_table5s_mu_s_by_how_far_each_series_is():
    """Per (law, mu_r): a whole series at its target, a whole one short of it, one fitted on
    3 phi, one with runs at 2 phi (not fitted: only in `begun`), and the rest of Table 5's
    five mu_s not begun; a law with runs but no fitted series is listed too."""
    from granshear_analysis import campaign_report as cr
    paper = paper_tables.table5()
    pc = pd.DataFrame({"contact_law": ["L"] * 3, "mu_r": [0.1] * 3, "mu_s": [0.1, 0.3, 0.5],
                       "complete": [True, True, False], "meets_target": [True, False, False]})
    begun = [("L", 0.1, 0.1), ("L", 0.1, 0.3), ("L", 0.1, 0.5), ("L", 0.1, 0.7), ("M", 0.0, 0.9)]
    t = cr.progress(pc, paper, begun=begun).set_index(["contact_law", "mu_r"])
    assert t.loc[("L", 0.1)].to_dict() == {"of": 5, "at_target": "0.1", "whole_short": "0.3", "begun": "0.5/0.7",
                                           "not_begun": "0.9"}
    assert t.loc[("M", 0.0)].to_dict() == {"of": 5, "at_target": "", "whole_short": "", "begun": "0.9",
                                           "not_begun": "0.1/0.3/0.5/0.7"}
    assert cr.progress(None, paper).empty


def test_fig7_draws_a_series_short_of_its_phi_apart(tmp_path, monkeypatch):
    """A whole series (7 phi) is 'this study'; one with 3 phi is grey, hollow and labelled
    as not the estimand; the paper's point is drawn beside both."""
    from granshear_analysis import plots
    col = pd.DataFrame({"mu_s": [0.5, 0.3], "mu_r": [0.0, 0.0], "contact_law": ["cohfrict"] * 2, "n_phi": [7, 3],
                        "mu_i": [0.37, 0.40], "mu_i_se": [0.002, 0.003], "mu_i_se_paper": [0.002, 0.004]})
    paper = pd.DataFrame({"mu_s": [0.3, 0.5], "mu_r": [0.0, 0.0], "gamma_1_s": [100.0, 100.0], "mu_i": [0.307, 0.340]})
    seen = {}
    monkeypatch.setattr(plots, "_save", lambda fig, path, label: seen.setdefault(
        "labels", fig.axes[0].get_legend_handles_labels()[1]) and path)
    assert plots.fig7_column(col, paper, str(tmp_path / "f.png"), "t", n_phi_full=7)
    labels = seen["labels"]
    assert r"this study, $\mu_r$ = 0" in labels
    assert any("series so far (3 of 7 phi): not the estimand" in s for s in labels)
    assert not any("wall share" in s for s in labels)
    # the wall-share reading: Table 5's mu_r 0 curve again at 0.6 x its mu_s
    monkeypatch.setattr(plots, "_save", lambda fig, path, label: seen.update(
        line=[(tuple(l.get_xdata()), tuple(l.get_ydata())) for l in fig.axes[0].get_lines()
              if "wall share" in l.get_label()]) or path)
    assert plots.fig7_column(col, paper, str(tmp_path / "f.png"), "t", n_phi_full=7, wall_share=0.6)
    assert seen["line"] == [(pytest.approx((0.18, 0.3)), (0.307, 0.340))]


def test_fig7_shows_a_reference_reading_beside_its_models_mu_r0(tmp_path, monkeypatch):
    """A panel of eq. 5 on the own spin (no mu_r 0 series of its own) has its model's whole
    mu_r 0 series in grey (L+keep's, not L's, and not L+keep's short one); a law with its own
    mu_r 0 gets none."""
    from granshear_analysis import plots
    col = pd.DataFrame({"mu_s": [0.5, 0.3, 0.5, 0.5], "mu_r": [0.0, 0.0, 0.0, 0.1],
                        "contact_law": ["L+keep", "L+keep", "L", "L+own_spin+keep"], "n_phi": [7, 3, 7, 7],
                        "mu_i": [0.32, 0.29, 0.37, 0.34], "mu_i_se": [0.002] * 4, "mu_i_se_paper": [0.004] * 4})
    paper = pd.DataFrame({"mu_s": [0.5, 0.5], "mu_r": [0.0, 0.1], "gamma_1_s": [100.0] * 2, "mu_i": [0.340, 0.362]})
    seen = {}
    def drawn(ax):                 # each legend entry's label and its points' y
        return [(name, tuple(getattr(h, "lines", [h])[0].get_ydata())) for h, name in zip(
            *ax.get_legend_handles_labels())]
    monkeypatch.setattr(plots, "_save", lambda fig, path, label: seen.update(
        {ax.get_title(): drawn(ax) for ax in fig.axes if ax.get_visible()}) or path)
    assert plots.fig7_column(col, paper, str(tmp_path / "f.png"), "t", n_phi_full=7)
    grey = [y for name, y in seen["L+own_spin+keep, 100 1/s"] if "its model's" in name]
    assert grey == [(0.32,)]
    assert not any("its model's" in name for name, _ in seen["L+keep, 100 1/s"] + seen["L, 100 1/s"])


def test_rolling_stages_run_the_own_spin_reading_as_a_series_of_its_own(tmp_path, monkeypatch):
    """Stage 2 is the default law and the own-spin reading, per mu_s one after the other; an
    own-spin run's row is the series cohfrict+own_spin, apart from cohfrict's in the column;
    its cost, with no own-spin run here, is cohfrict's rate over the screen's ratio."""
    lines = campaign.design([2])
    assert len(lines) == 90
    first = lines[:18]
    assert [p["rolling_law"] for p in first] == ["elastic_plastic"] * 9 + ["own_spin"] * 9
    assert {p["mu_s"] for p in first} == {0.5} and len({P.run_name(p) for p in lines}) == 90
    p_os, p_ep = campaign.line(0.5, 0.1, "cohfrict+own_spin", 0.60, 1), campaign.line(0.5, 0.1, "cohfrict", 0.60, 1)
    assert (p_os["contact_law"], p_os["rolling_law"]) == ("cohfrict", "own_spin")
    assert rt.series_law(p_os) == "cohfrict+own_spin" and rt.series_law(p_ep) == "cohfrict"
    assert rt.series_law(p_ep, "lammps_paper") == "lammps_paper"
    assert rt.series_law(p_os, "lammps_paper") == "lammps_paper+own_spin"
    assert rt.mu_r0_law(rt.series_law(p_os, "lammps_paper")) == "lammps_paper" == rt.mu_r0_law("lammps_paper")
    assert rt.mu_r0_law("lammps_paper+own_spin+keep") == "lammps_paper+keep"
    assert rt.mu_r0_law("cohfrict+own_spin_literal") == "cohfrict"
    ps = [campaign.line(0.5, 0.1, law, phi, 1) for law in ("cohfrict", "cohfrict+own_spin") for phi in (0.58, 0.60, 0.62)]
    rows = pd.DataFrame([rt.flatten(rt.run_row(fake_result(p, tau=400.0 + 300 * (p["phi"] - 0.58) / 0.04 * (
        1.0 if p["rolling_law"] == "own_spin" else 1.2), sigma=1000.0 + 750 * (p["phi"] - 0.58) / 0.04, seed=k),
        P.run_name(p))) for k, p in enumerate(ps)])
    col = rt.column(rows).set_index("contact_law")
    assert set(col.index) == {"cohfrict", "cohfrict+own_spin"}
    assert col.mu_i["cohfrict+own_spin"] == pytest.approx(0.4, abs=0.02) and col.mu_i["cohfrict"] == pytest.approx(0.48, abs=0.02)
    monkeypatch.setattr(campaign, "screen_cost_ratio", lambda reading: 2.5)
    assert campaign.model_rate({"cohfrict": 5e5}, "cohfrict+own_spin") == pytest.approx(2e5)
    assert campaign.model_rate({"cohfrict": 5e5, "cohfrict+own_spin": 3e5}, "cohfrict+own_spin") == 3e5
    assert campaign.model_rate({"lammps": 3e6}, "lammps_paper") == 3e6
    # the rolling spring's speed is its own (LAMMPS's rolling sds costs 3-6 x a mu_r 0 step):
    # its rows give "+rolling", the own-spin reading and mu_r 0 not; until one is measured the
    # law's own rate (over ROLLING_SPRING_COST in LAMMPS) stands in
    assert rt.cost_law(p_ep) == "cohfrict+rolling" and rt.cost_law(p_ep, "lammps_paper") == "lammps_paper+rolling"
    assert rt.cost_law(p_os) == "cohfrict+own_spin" and rt.cost_law(campaign.line(0.5, 0.0, "cohfrict", 0.6, 1)) == "cohfrict"
    mixed = rows.assign(cpu_model="here", particle_steps_per_s=np.where(rows.rolling_law == "own_spin", 3e5, 1e5))
    assert rt.committed_throughput(mixed, "here") == pytest.approx({"cohfrict+rolling": 1e5, "cohfrict+own_spin": 3e5})
    assert campaign.model_rate({"cohfrict": 5e5}, "cohfrict+rolling") == 5e5       # YADE: the moment law runs anyway
    assert campaign.model_rate({"lammps": 3e6}, "lammps_paper+rolling") == pytest.approx(
        3e6 / campaign.ROLLING_SPRING_COST["lammps_paper"])
    assert campaign.model_rate({"cohfrict": 5e5, "cohfrict+rolling": 1e5}, "cohfrict+rolling") == 1e5
    assert campaign.estimate_s(p_ep, {"cohfrict": 5e5, "cohfrict+rolling": 1e5}) == pytest.approx(
        5 * campaign.estimate_s(p_ep, {"cohfrict": 5e5}))


def test_the_campaigns_table_runs_each_line_as_named(tmp_path):
    """A stage-2 table read back as yade-batch reads it gives every line its own parameters:
    the own-spin line keeps its rolling_law (before, the table had no such column and the line
    would have run as the default law under the own-spin name, its row then refused)."""
    lines = [campaign.line(0.5, 0.1, law, 0.60, 1) for law in ("cohfrict", "cohfrict+own_spin")] + \
        [campaign.line(0.5, 0.0, "frictvisco", 0.62, 2)]
    path = tmp_path / "study.table"
    campaign.write_table(str(path), lines, engine="lammps")
    assert "table5_lammps_runs.jsonl lacks" in path.read_text().splitlines()[0]    # the engine's own table
    back = P.check_table(str(path))
    assert [d for _, d, _ in back] == [P.run_name(p) for p in lines]
    for (_, d, q), p in zip(back, lines):
        assert P.param_diff(q, p) == [] and P.run_name(q) == d, d


def test_effects_of_the_own_spin_reading_on_synthetic_series(tmp_path):
    """cohfrict mu_r 0 at 0.35, the default law at mu_r 0.1 at 0.45, the own-spin reading at
    0.36: the reading's rolling effect is +0.01 against cohfrict's mu_r 0, and the reading
    against the default at mu_r 0.1 is -0.09."""
    from granshear_analysis import campaign_report as cr
    rows = table_of_series(tmp_path, [(0.5, 0.0, "cohfrict", 0.35), (0.5, 0.1, "cohfrict", 0.45),
                                      (0.5, 0.1, "cohfrict+own_spin", 0.36)])
    assert set(rows.contact_law) == {"cohfrict", "cohfrict+own_spin"} and len(rows) == 27
    paper = paper_tables.table5()
    eff = cr.effects(rt.column(rows), paper).set_index("effect")
    assert eff.loc["mu_r 0 -> 0.1 (cohfrict+own_spin, from cohfrict)"].ours == pytest.approx(0.01, abs=0.004)
    assert eff.loc["mu_r 0 -> 0.1 (cohfrict+own_spin, from cohfrict)"].paper == pytest.approx(0.362 - 0.340)
    assert eff.loc["reading at mu_r 0.1: cohfrict+own_spin - cohfrict"].ours == pytest.approx(-0.09, abs=0.004)
    # a reading with the kept spring takes its rolling effect from the kept spring's mu_r 0
    pairs = {name: (a, b) for a, b, name in cr.effect_pairs(["lammps_paper+own_spin+keep", "lammps_paper"])}
    assert pairs["mu_r 0 -> 0.1 (lammps_paper+own_spin+keep, from lammps_paper+keep)"] == (
        (0.0, "lammps_paper+keep"), (0.1, "lammps_paper+own_spin+keep"))
    assert pairs["mu_r 0 -> 0.1 (lammps_paper)"] == ((0.0, "lammps_paper"), (0.1, "lammps_paper"))
    assert "reading at mu_r 0.1: lammps_paper - lammps_paper" not in pairs


def test_commit_rows_commits_only_the_table_that_gained_rows_naming_its_keys(tmp_path, monkeypatch):
    """A sweep in a scratch repository: each collect is a fresh process; the table it added to
    is committed alone (an edited file beside it stays uncommitted), its message names the
    rows HEAD lacks; a folder that is not there and a collect that adds nothing commit
    nothing; rows a failed commit left go in with the next sweep."""
    import subprocess
    import commit_rows
    repo = tmp_path / "repo"
    (repo / "t").mkdir(parents=True)
    (tmp_path / "results" / "reproduce").mkdir(parents=True)
    (tmp_path / "results" / "attribution").mkdir(parents=True)
    git = lambda *a: subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t"] + list(a), cwd=repo,
                                    check=True, capture_output=True, text=True).stdout
    table, other = repo / "t" / "runs.jsonl", repo / "t" / "code.py"
    table.write_text('{"key": "old_s1"}\n')
    other.write_text("x = 1\n")
    git("init", "-q")
    git("add", ".")
    git("commit", "-q", "-m", "start")
    for k, v in (("NAME", "t"), ("EMAIL", "t@t")):
        monkeypatch.setenv("GIT_AUTHOR_" + k, v), monkeypatch.setenv("GIT_COMMITTER_" + k, v)
    collector = tmp_path / "collect.py"          # a collect CLI: appends its rows, takes the folder last
    collector.write_text("import sys\nopen(sys.argv[1], 'a').write(''.join('{\"key\": \"%s\"}\\n' % k "
                         "for k in sys.argv[2:-1]))\n")
    add_two = [str(collector), str(table), "b_s2", "a_s1"]
    monkeypatch.setattr(commit_rows, "ROOT", str(repo))
    monkeypatch.setattr(commit_rows, "SOURCES", [("reproduce", add_two, str(table), "Campaign"),
                                                 ("attribution", [str(collector), str(table)], str(table), "Attribution"),
                                                 ("missing", add_two, str(table), "Nothing")])
    other.write_text("x = 2\n")                       # half-made edit: must stay out of the commit
    assert commit_rows.sweep(str(tmp_path / "results")) == 2
    log = git("log", "--format=%s")
    assert log.splitlines() == ["Campaign rows: a_s1, b_s2", "start"]
    assert git("status", "--short").split() == ["M", "t/code.py"]
    assert commit_rows.main(["--every", "5", "--results", str(tmp_path / "results")]) == 2
    # rows a failed commit left in the table go in with the next sweep, though it adds none
    table.write_text(table.read_text() + '{"key": "c_s1"}\n')
    monkeypatch.setattr(commit_rows, "SOURCES", [("attribution", [str(collector), str(table)], str(table),
                                                  "Attribution")])
    assert commit_rows.sweep(str(tmp_path / "results")) == 1
    assert git("log", "-1", "--format=%s") == "Attribution rows: c_s1\n"
    assert git("status", "--short").split() == ["M", "t/code.py"]
    assert commit_rows.sweep(str(tmp_path / "results")) == 0 and len(git("log", "--format=%s").splitlines()) == 3


def test_effects_within_the_lammps_column_on_synthetic_series(tmp_path):
    """LAMMPS's series at mu_r 0 (0.37) and 0.1 (0.40), cohfrict at 0.1 (0.45): the rolling
    effect within the paper's springs and dashpots is +0.03 beside Table 5's +0.022, and the
    dashpots at mu_r 0.1 take -0.05 off cohfrict."""
    from granshear_analysis import campaign_report as cr
    lmp = table_of_series(tmp_path / "lmp", [(0.5, 0.0, "frictvisco", 0.37), (0.5, 0.1, "cohfrict", 0.40)])
    yade = table_of_series(tmp_path / "yade", [(0.5, 0.1, "cohfrict", 0.45)])
    rows = pd.concat([lmp.assign(contact_law="lammps_paper"), yade], ignore_index=True)
    paper = paper_tables.table5()
    eff = cr.effects(rt.column(rows), paper).set_index("effect")
    assert eff.loc["mu_r 0 -> 0.1 (lammps_paper)"].ours == pytest.approx(0.03, abs=0.004)
    assert eff.loc["mu_r 0 -> 0.1 (lammps_paper)"].paper == pytest.approx(0.362 - 0.340)
    assert eff.loc["dashpots at mu_r 0.1: lammps_paper - cohfrict"].ours == pytest.approx(-0.05, abs=0.004)
    assert "mu_r 0.1 -> 0.2 (lammps_paper)" not in eff.index


def test_mean_corr_of_two_correlated_series():
    """y = x + w, x and w independent AR(1) of one coefficient: the correlation of the means is
    1/sqrt(2) (both have one spectrum); a series with itself gives 1, with its negative -1."""
    from granshear_analysis import stats
    rng = np.random.default_rng(3)

    def ar1(n, a=0.8):
        e, x = rng.normal(size=n), np.empty(n)
        x[0] = e[0]
        for t in range(1, n):
            x[t] = a * x[t - 1] + e[t]
        return x
    x, w = ar1(40000), ar1(40000)
    assert stats.mean_corr(x, x + w) == pytest.approx(1 / math.sqrt(2), abs=0.05)
    assert stats.mean_corr(x, x) == pytest.approx(1.0) and stats.mean_corr(x, -x) == pytest.approx(-1.0)
    assert math.isnan(stats.mean_corr([1.0], [2.0]))


def test_reading_rows_fit_the_locus_under_each_normal_stress():
    """Three phi on tau = 50 + 0.4 s_zz with s_xx = 0.8 s_zz and s_yy = 0.9 s_zz (p = 0.9 s_zz):
    over a row's own window, s_zz is the row's own statistics (the campaign's numbers exactly)
    and p its own mean and SEs of p, the covariance the blocks' correlation (near 1 here: tau
    nearly proportional to sigma) times those SEs; another window comes from the blocks; the
    locus over s_zz has slope 0.4 and over p 0.4/0.9; an unknown reading is refused."""
    rows = []
    for k, phi in enumerate((0.58, 0.60, 0.62)):
        q = campaign.line(0.5, 0.0, "frictvisco", phi, 1)
        sigma = 1000.0 * (1 + k)
        res = fake_result(q, tau=50.0 + 0.4 * sigma, sigma=sigma, seed=k)
        s = res["series"]
        s["s_yz"] = list(-50.0 - 0.4 * np.asarray(s["s_zz"]) + np.random.default_rng(k).normal(size=len(s["s_zz"])))
        s["s_xx"], s["s_yy"] = list(0.8 * np.asarray(s["s_zz"])), list(0.9 * np.asarray(s["s_zz"]))
        rows.append(rt.run_row(res, P.run_name(q)))
    flat = pd.DataFrame([rt.flatten(r) for r in rows])
    by = {n: rt.reading_rows(rows, n) for n in rt.NORMAL_STRESS}
    for c in ("tau_Pa", "sigma_Pa", "tau_se_Pa", "sigma_se_iat_Pa", "cov_tau_sigma_Pa2", "mu_app", "mu_app_se"):
        assert by["s_zz"][c].to_numpy() == pytest.approx(flat[c].to_numpy(), rel=1e-12), c
    p = by["p"]
    assert p.sigma_Pa.to_numpy() == pytest.approx(flat.p_Pa.to_numpy(), rel=1e-12)
    assert p.sigma_se_Pa.to_numpy() == pytest.approx(flat.p_se_Pa.to_numpy(), rel=1e-12)
    assert p.mu_app.to_numpy() == pytest.approx((flat.tau_Pa / flat.p_Pa).to_numpy(), rel=1e-12)
    assert (p.normal_stress == "p").all() and not any(c.startswith("tau_Pa_w") for c in p.columns)
    rho = p.cov_tau_sigma_Pa2 / (np.maximum(p.tau_se_Pa, p.tau_se_iat_Pa) * np.maximum(p.sigma_se_Pa, p.sigma_se_iat_Pa))
    assert (rho > 0.9).all() and (rho <= 1.0 + 1e-12).all()
    # tau/p's SE by the delta method from those
    t, sp, st = p.tau_Pa, np.maximum(p.sigma_se_Pa, p.sigma_se_iat_Pa), np.maximum(p.tau_se_Pa, p.tau_se_iat_Pa)
    want = (t / p.sigma_Pa) * np.sqrt(np.maximum((st / t) ** 2 + (sp / p.sigma_Pa) ** 2
                                                 - 2 * p.cov_tau_sigma_Pa2 / (t * p.sigma_Pa), 0))
    assert p.mu_app_se.to_numpy() == pytest.approx(want.to_numpy(), rel=1e-9)
    # another window: from the blocks, which end where the window's last sample begins
    early = rt.reading_rows(rows, "s_zz", (3.0, 6.0))
    assert early.sigma_Pa.to_numpy() == pytest.approx(flat["sigma_Pa_early"].to_numpy(), rel=1e-3)
    assert not np.allclose(early.tau_se_Pa.to_numpy(), flat["tau_se_Pa_early"].to_numpy(), rtol=1e-9)
    assert rt.column(by["s_zz"]).mu_i.iloc[0] == pytest.approx(0.4, abs=0.002)
    assert rt.column(by["p"]).mu_i.iloc[0] == pytest.approx(0.4 / 0.9, abs=0.002)
    with pytest.raises(ValueError, match="normal"):
        rt.reading_rows(rows, "s_xx")


def test_a_whole_run_costs_its_packing_beside_its_shear():
    """wall_overhead: wall_s x shear rate / particle_steps, the median by cost law (a law at
    mu_r > 0 on the rolling spring its own), one-segment rows only; never below 1.  The
    campaign's estimate of a whole run takes it, a resumed one (no packing) does not."""
    import pandas as pd
    rows = pd.DataFrame([
        dict(contact_law="lammps_paper", mu_r=0.0, rolling_law="none", wall_s=w, particle_steps=1e9,
             particle_steps_per_s=1e6, segments=1) for w in (1100.0, 1200.0, 1300.0)] + [
        dict(contact_law="lammps_paper", mu_r=0.0, rolling_law="none", wall_s=5000.0, particle_steps=1e9,
             particle_steps_per_s=1e6, segments=2),                        # resumed: not one run's wall
        dict(contact_law="lammps_paper", mu_r=0.1, rolling_law="elastic_plastic", wall_s=900.0, particle_steps=1e9,
             particle_steps_per_s=1e6, segments=1),                        # faster than its steps: 1
        dict(contact_law="lammps_paper+own_spin+keep", mu_r=0.1, rolling_law="own_spin", wall_s=1260.0,
             particle_steps=2e9, particle_steps_per_s=2e6, segments=1)])
    over = rt.wall_overhead(rows)
    assert over == pytest.approx({"lammps_paper": 1.2, "lammps_paper+rolling": 1.0, "lammps_paper+own_spin+keep": 1.26})
    assert rt.wall_overhead(rows.iloc[0:0]) == {} and rt.wall_overhead(None) == {}
    p = P.validate({"N": 500, "mu_r": 0.1, "rolling_law": "own_spin", "tangential_spring": "keep", "dt_frac": 0.02,
                    "strain_end": 4.0, "window_start": 2.0, "window_end": 4.0})
    tp = {"lammps_paper+own_spin+keep": 2e6}
    bare = campaign.estimate_s(p, tp, 0.0, "lammps")
    assert campaign.estimate_s(p, tp, 0.0, "lammps", None, over) == pytest.approx(1.26 * bare)
    assert campaign.estimate_s(p, tp, 0.5, "lammps", None, over) == pytest.approx(campaign.estimate_s(p, tp, 0.5, "lammps"))
    assert "lammps_paper 1.20" in campaign.overhead_text(over) and "rolling" not in campaign.overhead_text(over)


def test_more_seeds_tops_up_a_whole_series_short_of_its_target_in_rounds(tmp_path, monkeypatch):
    """Stage 3: a whole series above its SE target gets the runs runtable.more_runs places, at
    most a round of them, each its design line at the seed after the highest its phi holds,
    the highest phi first; a series within its target, or not whole, gets none; such a run is
    collected into the run table, a run at a seed of no design line is not."""
    import lammps_export as lx
    rows = synthetic_rows(0.4, k=8.0, mu_r=0.1, law="lammps_paper", rng=np.random.default_rng(2))
    c = rt.column(rows).iloc[0]
    assert c.mu_i_se > campaign.SE_TARGET[0.1] and c.scatter_from == "series"
    want, _ = rt.more_runs(rows, c.k2_tau, c.k2_sigma, campaign.SE_TARGET[0.1], 2)
    lines = campaign.more_seeds(rows, "lammps", per_round=2)
    assert len(lines) == 2 == sum(want.values())
    assert [p["phi"] for p in lines] == sorted((p["phi"] for p in lines), reverse=True)
    assert {phi: sum(p["phi"] == phi for p in lines) for phi in want} == want
    stage2 = {P.run_name(p): p for p in campaign.design([2], engine="lammps")}
    for p in lines:
        first = 3 if p["phi"] in (0.61, 0.62) else 2
        assert p["seed"] >= first and stage2[P.run_name(dict(p, seed=1))] == dict(p, seed=1)
        assert rt.series_law(p, "lammps_paper") == "lammps_paper" and p["rolling_law"] == "elastic_plastic"
    # all of it when the round is large enough, and the seeds at one phi run on
    more = campaign.more_seeds(rows, "lammps", per_round=200)
    full, _ = rt.more_runs(rows, c.k2_tau, c.k2_sigma, campaign.SE_TARGET[0.1])
    assert len(more) == sum(full.values()) > 2
    top = max(full, key=full.get)
    assert sorted(p["seed"] for p in more if p["phi"] == top) == list(range(
        2 + (top in (0.61, 0.62)), 2 + (top in (0.61, 0.62)) + full[top]))
    # the stage is these lines, after the others', each once
    assert campaign.design([3], rows, "lammps") == campaign.more_seeds(rows, "lammps")
    both = campaign.design([2, 3], rows, "lammps")
    assert len({P.run_name(p) for p in both}) == len(both) == 90 + len(campaign.more_seeds(rows, "lammps"))
    # none within the target, none for a series not whole
    calm = synthetic_rows(0.4, k=1.0, mu_r=0.1, law="lammps_paper", rng=np.random.default_rng(3))
    assert rt.column(calm).iloc[0].mu_i_se <= campaign.SE_TARGET[0.1]
    assert campaign.more_seeds(calm, "lammps") == [] and campaign.more_seeds(rows[rows.phi != 0.56], "lammps") == []
    # the YADE engine's own series: cohfrict's
    assert campaign.more_seeds(rows.assign(contact_law="cohfrict"), "yade", 4)[0]["contact_law"] == "cohfrict"
    # collected: the run at seed 3 of a design line; not one at a seed of a line the design lacks
    folder = tmp_path / "res"
    folder.mkdir()
    contact = {"engine": "lammps", "law": "lammps_paper", "packing_law": "cohfrict", "deviation_from_paper": "x",
               "dashpots": "normal+tangential", "rolling_law": "rolling_sds", "pair_style": "granshear/lsd truncate"}
    stray = P.validate(dict(lines[0], N=500))
    for p in (lines[0], stray):
        r = fake_result(p)
        r["scene"], r["contact"] = "lammps_shear", contact
        (folder / (P.run_name(p) + ".json")).write_text(json.dumps(r))
    assert lx.result_defect(json.loads((folder / (P.run_name(p) + ".json")).read_text())) is None
    monkeypatch.setitem(campaign.ENGINES, "lammps", dict(campaign.ENGINES["lammps"], table=str(tmp_path / "t.jsonl")))
    assert campaign.collect(str(folder), "lammps") == [P.run_name(lines[0])]
    assert campaign.collect(str(folder), "lammps") == []


def test_block_fluctuation_against_a_hand_count_and_in_the_report(tmp_path):
    """block_fluctuation over the main window's blocks: the robust SD 1.4826 x the median
    absolute deviation of tau/sigma, and the share below the median by more than SLIP_DROP;
    blocks outside the window are not counted; the report's table per series."""
    from granshear_analysis import campaign_report as cr
    p = campaign.line(0.5, 0.1, "cohfrict", 0.61, 1)
    row = rt.run_row(fake_result(p), P.run_name(p))
    b = row["blocks"]
    sf = np.asarray(b["strain_from"])
    inside = (sf >= 3.0) & (sf + rt.BLOCK_STRAIN <= 8.0 + 1e-9)
    assert row["main_window"] == "3-8" and inside.sum() == 20
    q = 0.40 + 0.01 * np.where(np.arange(20) % 2, 1.0, -1.0) * (1 + np.arange(20) % 3)   # |dev| 0.01, 0.02, 0.03
    q[[4, 11]] = [0.40 - rt.SLIP_DROP - 0.03, 0.40 - rt.SLIP_DROP + 0.04]           # one slip, one short of it
    s_zz = np.full(len(sf), 1000.0)
    s_yz = np.full(len(sf), -900.0)                    # outside the window: tau/sigma 0.9, not counted
    s_yz[inside] = -q * 1000.0
    b["s_zz"], b["s_yz"] = list(s_zz), list(s_yz)
    rsd, slips = rt.block_fluctuation(row)
    med = np.median(q)
    assert q[4] < med - rt.SLIP_DROP < q[11]
    assert rsd == pytest.approx(1.4826 * np.median(np.abs(q - med)), rel=1e-9)
    assert slips == pytest.approx(1 / 20)
    flat = rt.flatten(row)
    assert (flat["block_rsd"], flat["slip_share"]) == (rsd, slips)
    calm = rt.run_row(fake_result(dict(p, seed=2)), P.run_name(dict(p, seed=2)))
    rows = pd.DataFrame([flat, rt.flatten(calm)])
    f = cr.fluctuations(rows, rt.column(rows)).iloc[0]
    assert (f.n_runs, f.runs_slipping, f.slip_share) == (2, 0.5, pytest.approx(1 / 40))
    from granshear_analysis import plots
    fig = plots.fluctuations(cr.fluctuations(rows, rt.column(rows)), str(tmp_path / "f.png"), "synthetic")
    assert fig and os.path.getsize(fig) > 10000
    assert plots.fluctuations(pd.DataFrame(), str(tmp_path / "g.png"), "none") is None and not (tmp_path / "g.png").exists()
    assert math.isnan(rt.block_fluctuation({"blocks": {}, "main_window": "3-8"})[0])


def test_cost_of_more_seeds_is_a_round_and_the_whole_beside_it(tmp_path, monkeypatch):
    """`make cost` for stage 3: the round's lines (at most MORE_SEEDS_ROUND per series) and,
    beside them, every run the targets need at the scatter measured so far."""
    import re
    rows = synthetic_rows(0.4, k=8.0, mu_r=0.1, law="lammps_paper", rng=np.random.default_rng(2)).assign(
        cpu_model="elsewhere", particle_steps_per_s=3e6, wall_s=1000.0, particle_steps=3e9, N=2000,
        dt_frac=1 / 15, strain_end=8.0, rolling_law="elastic_plastic", tangential_spring="truncate",
        key=lambda d: ["synthetic_%d" % i for i in range(len(d))])
    table, read = campaign.ENGINES["lammps"]["table"], rt.read
    monkeypatch.setattr(rt, "read", lambda path: rows if path == table else read(path))
    monkeypatch.setattr(campaign, "MORE_SEEDS_ROUND", 2)
    out = campaign.cost_lines([3], str(tmp_path), 2)
    rnd = [t for t in out if t.startswith("stage 3 (LAMMPS, --engine lammps)")][0]
    whole = [t for t in out if t.startswith("stage 3 (LAMMPS) to every target")][0]
    c = rt.column(rows).iloc[0]
    full, _ = rt.more_runs(rows, c.k2_tau, c.k2_sigma, campaign.SE_TARGET[0.1], campaign.MORE_SEEDS_ALL)
    assert int(re.search(r"(\d+) to run", rnd).group(1)) == 2
    assert int(re.search(r": (\d+) runs", whole).group(1)) == sum(full.values()) > 2
    assert "2 per series per round" in whole


def test_the_campaign_on_slurm_submits_every_missing_line_pinned_and_collects(tmp_path, monkeypatch):
    """campaign run --backend slurm: every line the run table lacks (no time limit) in the
    study table, submitted as one pinned array and waited for, then collected; the LAMMPS
    engine, which keeps no checkpoint to requeue from, is refused (exit 2) before anything."""
    import slurm
    results = tmp_path / "res"
    results.mkdir()
    monkeypatch.setitem(campaign.ENGINES, "yade", dict(campaign.ENGINES["yade"], table=str(tmp_path / "t.jsonl")))
    seen, collected, real_main = {}, [], slurm.main
    monkeypatch.setattr(slurm, "main", lambda argv: seen.setdefault("argv", argv) and 0)
    monkeypatch.setattr(campaign, "collect", lambda res, engine="yade": collected.append(res) or [])
    assert campaign.main(["run", str(results), "--stages", "1", "--backend", "slurm", "--margin", "2",
                          "--time-limit", "1h"]) == 0
    argv = seen["argv"]
    assert argv[:3] == ["submit", str(results / "study.table"), str(results)]
    assert "--pinned" in argv and "--wait" in argv and argv[argv.index("--margin") + 1] == "2"
    rows = P.check_table(str(results / "study.table"), "lebc")
    assert [P.run_name(p) for _, _, p in rows] == [P.run_name(p) for p in campaign.design([1])]   # all 90
    assert len(collected) == 2
    seen.clear()
    assert campaign.main(["run", str(results), "--engine", "lammps", "--stages", "1", "--backend", "slurm"]) == 2
    assert campaign.main(["run", str(results), "--stages", "1", "--backend", "slurm", "--margin", "0"]) == 2
    assert "argv" not in seen
    assert real_main(["submit", str(results / "study.table"), str(results), "--margin", "-1"]) == 2


def test_the_slip_effect_against_hand_values():
    """fluctuations' slip_effect: at each phi with slipping and steady runs, the mean tau/sigma
    of the one less the other's, averaged over those phi; its SE from each mean's <se^2>/n;
    a phi with one kind only, or a run below phi 0.60, is not counted."""
    from granshear_analysis import campaign_report as cr
    base = dict(mu_s=0.9, mu_r=0.1, gamma=100.0, contact_law="lammps_paper", block_rsd=0.03)
    runs = [(0.61, 0.00, 0.45, 0.004), (0.61, 0.10, 0.40, 0.016),
            (0.62, 0.00, 0.44, 0.004), (0.62, 0.00, 0.42, 0.006), (0.62, 0.15, 0.39, 0.012),
            (0.62, 0.05, 0.37, 0.016), (0.60, 0.10, 0.30, 0.010), (0.58, 0.00, 0.90, 0.010)]
    rows = pd.DataFrame([dict(base, phi=phi, slip_share=sl, mu_app=m, mu_app_se=se, mu_app_se_iat=se / 2)
                         for phi, sl, m, se in runs])
    f = cr.fluctuations(rows, pd.DataFrame()).iloc[0]
    d61, d62 = 0.40 - 0.45, (0.39 + 0.37) / 2 - (0.44 + 0.42) / 2
    assert f.n_phi_both == 2 and f.slip_effect == pytest.approx((d61 + d62) / 2)
    v61 = 0.016 ** 2 + 0.004 ** 2
    v62 = (0.012 ** 2 + 0.016 ** 2) / 2 / 2 + (0.004 ** 2 + 0.006 ** 2) / 2 / 2
    assert f.slip_effect_se == pytest.approx(math.sqrt(v61 + v62) / 2)
    assert f.n_runs == 7 and math.isnan(cr.fluctuations(rows[rows.phi == 0.60], pd.DataFrame()).iloc[0].slip_effect)
