"""The frontier and profile-selection code, on synthetic numbers with a known answer."""
import math
import os
import sys

import numpy as np
import pandas as pd
import pytest

import parameters as P
from granshear_analysis import frontier as fr

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_pareto_known_front():
    cost = [1, 2, 3, 4, 5, 2.5, 1.5]
    err = [10, 5, 2, 1, 0.5, 6, 12]
    on = fr.pareto_front(cost, err)
    assert list(on) == [True, True, True, True, True, False, False]
    # ties: an equal point does not dominate; a point equal in cost but worse in error is off
    assert list(fr.pareto_front([1, 1, 2], [3, 3, 1])) == [True, True, True]
    assert list(fr.pareto_front([1, 1], [3, 4])) == [True, False]
    assert list(fr.pareto_front([1, float("nan")], [1, 0])) == [True, False]


def test_select_cheapest_inside_bound():
    t = pd.DataFrame({"setting": ["a", "b", "c", "d"], "wall_s": [10, 20, 5, 40],
                      "abs_diff": [0.03, 0.01, 0.2, 0.0]})
    assert fr.select_cheapest(t, 0.02)["setting"] == "b"      # a and c are outside
    assert fr.select_cheapest(t, 0.05)["setting"] == "a"
    assert fr.select_cheapest(t, 1e-9)["setting"] == "d"
    assert fr.select_cheapest(t, -1) is None
    assert fr.select_cheapest(t.assign(err=[0.0, 1, 1, 1]), 0.5, error_col="err")["setting"] == "a"


def test_errors_and_variants():
    d, rel, nse = fr.errors(0.33, 0.003, 0.30, 0.004)
    assert d == 0.33 - 0.30 and math.isclose(rel, 0.1) and math.isclose(nse, 0.03 / 0.005)
    series = {"strain": list(np.arange(0, 1.01, 0.1)), "x": list(range(11))}
    m = fr.window_variant(series, 0.5, 1.0, lambda s: s["x"].mean())
    assert m == np.mean([5, 6, 7, 8, 9, 10])
    assert fr.subsample(series, 5)["x"] == [0, 5, 10]


def test_reference_value_of_realizations():
    """One run: its value and block SE.  Several: the mean; one run's uncertainty is the
    realizations' sd, or their mean block SE where that is larger; the mean's, that / sqrt(n)."""
    assert fr.reference_value([0.43], [0.008]) == (0.43, 0.008, 0.008)
    m, se_mean, se_run = fr.reference_value([0.40, 0.44, 0.42], [0.005, 0.005, 0.008])
    assert m == pytest.approx(0.42) and se_run == pytest.approx(0.02) and se_mean == pytest.approx(0.02 / math.sqrt(3))
    m, se_mean, se_run = fr.reference_value([0.420, 0.421], [0.01, 0.02])        # sd 7e-4 < block SEs
    assert se_run == pytest.approx(0.015) and se_mean == pytest.approx(0.015 / math.sqrt(2))
    with pytest.raises(ValueError, match="no realization"):
        fr.reference_value([], [])


def test_reference_realizations_set_the_bound():
    """fin and its other seeds are the reference: their mean is what the settings are compared
    with, their scatter the bound's unit; they are not candidates themselves.  dt10 is 0.01
    from the mean with SE 0.005: within 2 x 0.02 (the realizations' sd), though outside twice
    the block SE (0.005) that a single reference run would give."""
    import frontier
    base = dict(case="c1", kind="run", N=2000, tau_dkn=math.nan, tau_dkn_se=math.nan, particle_steps=1e9)
    rows = [dict(base, setting=st, dt_frac=0.02, mu_app=v, mu_app_se=0.005, wall_s=w)
            for st, v, w in (("fin", 0.40, 100.0), ("fin_seed2", 0.44, 90.0), ("fin_seed3", 0.42, 80.0))]
    rows.append(dict(base, setting="dt10", dt_frac=0.1, mu_app=0.43, mu_app_se=0.005, wall_s=20.0))
    df = frontier.compare(pd.DataFrame(rows)).set_index("setting")
    assert (df.reference == "fin").all() and (df.ref_runs == 3).all()
    assert df.at["dt10", "diff_mu_app"] == pytest.approx(0.01)
    assert df.at["dt10", "ref_se_mu_app"] == pytest.approx(0.02)
    assert df.at["dt10", "combined_se_mu_app"] == pytest.approx(math.hypot(0.005, 0.02 / math.sqrt(3)))
    # a realization against the mean of the others (0.40, 0.42), not a mean holding itself (0.42)
    assert df.at["fin_seed2", "diff_mu_app"] == pytest.approx(0.03)
    # the others' scatter: sd(0.40, 0.42) = 0.0141 over sqrt(2) runs
    assert df.at["fin_seed2", "combined_se_mu_app"] == pytest.approx(math.hypot(0.005, 0.02 / math.sqrt(2) / math.sqrt(2)))
    assert df.ref_mu_app.tolist() == pytest.approx([0.42] * 4)
    assert list(frontier.equivalence_candidates(df.reset_index()).setting) == ["dt10"]
    rec = frontier.recommend(df.reset_index()).iloc[0]
    assert rec.paper_equivalent == "dt10" and rec.reference_runs == 3 and rec.reference_mu_app == pytest.approx(0.42)
    one = frontier.compare(pd.DataFrame(rows[:1] + rows[3:])).set_index("setting")      # fin alone
    assert one.at["dt10", "ref_se_mu_app"] == 0.005 and one.at["dt10", "diff_mu_app"] == pytest.approx(0.03)
    assert frontier.recommend(one.reset_index()).iloc[0].paper_equivalent == "none measured"
    assert frontier.setting_group("fin_seed3") == "fin" and frontier.setting_group("q-t6_seed2") == "q-t6"
    assert frontier.setting_group("dt10") == "dt10" and not frontier.is_realization("fin_win6-9", "fin")


def test_expected_error_text():
    rec = pd.DataFrame({"case": ["c1"], "reference": ["fin"], "reference_se": [0.008], "quick_setting": ["q-t6"],
                        "quick_seeds": [4], "quick_error": [-0.03], "quick_error_se": [0.012],
                        "quick_rel_error": [-0.066], "quick_rms_error": [0.041], "paper_equivalent": ["N500"],
                        "paper_equivalent_error": [0.004], "profile_paper_equivalent": ["N1000"],
                        "profile_paper_equivalent_error": [0.002]})
    text = fr.expected_error_text("quick", rec)
    assert "-0.030 +- 0.012" in text and "-7 %" in text and "q-t6" in text and "4 seeds" in text and "0.041 rms" in text
    assert "0.008" in fr.expected_error_text("paper", rec)
    assert "N1000" in fr.expected_error_text("paper_equivalent", rec) and "+0.002" in \
        fr.expected_error_text("paper_equivalent", rec)
    assert "no setting" in fr.expected_error_text("paper_equivalent", rec.assign(profile_paper_equivalent="none measured"))
    assert "not measured yet" in fr.expected_error_text("quick", rec.iloc[0:0])
    assert "not measured yet" in fr.expected_error_text("quick", rec.assign(quick_error=math.nan))
    assert "not measured yet" in fr.expected_error_text("quick", rec.drop(columns="quick_rms_error"))


def _quick_rows(case, cand, values, ref=0.40, ref_se=0.01):
    names = [cand if k == 0 else "%s_seed%d" % (cand, k + 1) for k in range(len(values))]
    return [{"case": case, "setting": n, "kind": "quick", "mu_app": v, "diff_mu_app": v - ref, "ref_se_mu_app": ref_se,
             "ref_mean_se_mu_app": ref_se,
             "mu_app_se": 0.01, "tau_dkn": 1e-3 * (1 + v), "tau_dkn_se": 1e-5,
             "combined_se_mu_app": 0.02, "wall_s": 60.0, "particle_steps": 1e7} for n, v in zip(names, values)]


def test_quick_table_and_recommendation():
    """rms error of a single run = sqrt(mean (x_i - ref)^2); the recommendation is the least
    worst-case rms error over the cases where every candidate has 2 seeds or more."""
    import frontier
    cands = list(frontier.QUICK_CANDIDATES)
    good, biased, noisy = cands[1], cands[0], cands[2]
    rows = (_quick_rows("c1", good, [0.41, 0.39, 0.42, 0.38]) + _quick_rows("c1", biased, [0.46, 0.46, 0.47, 0.45]) +
            _quick_rows("c1", noisy, [0.30, 0.50, 0.35, 0.45]))
    rows += [r for c in cands[3:] for r in _quick_rows("c1", c, [0.50, 0.30])]
    qt = frontier.quick_table(pd.DataFrame(rows)).set_index("candidate")
    assert qt.at[good, "rms_error"] == pytest.approx(math.sqrt((0.01 ** 2 * 2 + 0.02 ** 2 * 2) / 4))
    assert qt.at[biased, "bias"] == pytest.approx(0.06) and qt.at[biased, "seeds"] == 4
    assert qt.at[noisy, "seed_sd"] == pytest.approx(np.std([0.30, 0.50, 0.35, 0.45], ddof=1))
    assert qt.at[noisy, "seed_sd_over_se"] == pytest.approx(qt.at[noisy, "seed_sd"] / 0.01)
    assert qt.at[noisy, "tau_dkn_sd_over_se"] == pytest.approx(1e-3 * qt.at[noisy, "seed_sd"] / 1e-5)
    assert qt.at[good, "bias_se"] == pytest.approx(math.hypot(np.std([0.41, 0.39, 0.42, 0.38], ddof=1) / 2, 0.01))
    assert frontier.recommend_quick(qt.reset_index()) == good
    # a case where one candidate lacks seeds does not count; none complete -> None
    one = pd.DataFrame(_quick_rows("c2", good, [0.41]))
    assert frontier.recommend_quick(frontier.quick_table(one)) is None
    assert frontier.recommend_quick(frontier.quick_table(pd.DataFrame(rows + _quick_rows("c2", biased, [0.9])))) == good


def test_a_quick_candidate_is_one_point_of_the_front():
    """The Pareto front weighs a quick candidate by its seeds' rms difference at their mean
    wall time: a lucky seed does not put it on the front, and all its seeds share its flag."""
    import frontier
    cands = list(frontier.QUICK_CANDIDATES)
    lucky, steady = (pd.DataFrame(_quick_rows("c1", c, v)) for c, v in ((cands[0], [0.401, 0.45]), (cands[1], [0.402, 0.403])))
    lucky["wall_s"], steady["wall_s"] = [5.0, 13.0], [8.0, 8.0]          # (9 s, rms 0.035) and (8 s, rms 0.0025)
    rows = pd.concat([pd.DataFrame([{"case": "c1", "setting": "fin", "kind": "run", "wall_s": 100.0, "rms_error_mu_app": 0.001},
                                    {"case": "c1", "setting": "N250", "kind": "run", "wall_s": 50.0, "rms_error_mu_app": 0.02}]),
                      lucky.assign(rms_error_mu_app=[0.0014, 0.05]), steady.assign(rms_error_mu_app=0.01)],
                     ignore_index=True)
    assert frontier.pareto(rows) == [True, False, False, False, True, True]
    # each seed on its own, the lucky one (5 s, 0.0014) would have dominated all but fin
    assert list(fr.pareto_front(rows.wall_s, rows.rms_error_mu_app)) == [True, False, True, False, False, False]


def test_quick_profile_is_the_recommended_candidate():
    """The quick profile runs the candidate the committed measurement recommends (the first
    quick profile's until one is recommended)."""
    import frontier
    import profiles
    path = os.path.join(ROOT, "studies", "reference", "frontier_quick.csv")
    t = pd.read_csv(path) if os.path.exists(path) else pd.DataFrame()
    best = t[t.recommended].candidate.iloc[0] if not t.empty and t.recommended.any() else frontier.QUICK_FIRST
    assert profiles.PROFILES["quick"]["fixed"] == frontier.QUICK_CANDIDATES[best]
    assert frontier.profile_candidate() == best
    work = {c: q["N"] * q["strain_end"] / q["dt_frac"] for c, q in frontier.QUICK_CANDIDATES.items()}
    assert max(work.values()) <= work[frontier.QUICK_FIRST] * (1 + 1e-9)


def test_setting_overrides():
    import frontier
    assert frontier.setting_overrides("dt10") == {"dt_frac": 0.1}
    assert frontier.setting_overrides("fin_win6-9") == {"window_start": 6.0, "window_end": 9.0, "strain_end": 9.0}
    assert frontier.setting_overrides("N500_sample0.05") == {"N": 500, "sample_strain": 0.05}
    with pytest.raises(ValueError, match="not a frontier setting"):
        frontier.setting_overrides("fin_bogus")


def test_table_runs_the_reference_then_the_profiles_in_use():
    """Each case: fin first, then every setting a profile in use runs (all its seeds), then
    the rest; every run variant exactly once per case, cases in order."""
    import frontier
    import profiles
    lines = frontier.table_lines()
    names = [n for n, _ in frontier.RUN_VARIANTS]
    assert len(lines) == len(frontier.CASES) * len(names)
    for i, case in enumerate(frontier.CASES):
        got = [d.split("_", 1)[1] for d, _ in lines[i * len(names):(i + 1) * len(names)]]
        assert sorted(got) == sorted(names) and got[0] == "fin"
        used = [frontier.in_use(n) for n in got[1:]]
        k = sum(used)
        assert k >= 5 and used == [True] * k + [False] * (len(used) - k)   # 4 quick seeds + dt10
        for n in got[1:k + 1]:
            s = {kk: v for kk, v in dict(frontier.FINEST, **frontier.setting_overrides(n)).items() if kk != "seed"}
            assert s in (profiles.PROFILES["quick"]["fixed"], profiles.PROFILES["paper_equivalent"]["fixed"])
    assert not frontier.in_use("N1000") and not frontier.in_use("fin")


def test_progress_counts_complete_and_begun_runs(tmp_path):
    """Complete with the table's parameters counts; stale (other parameters), interrupted
    and stopped ones (the file says running, no process holds its lock) are listed as begun
    with the gamma*t their series reached."""
    import json
    import frontier
    lines = dict(frontier.table_lines())

    def put(desc, status, strains, **over):
        r = {"format": "granshear-result/1", "status": status, "params": P.validate(dict(lines[desc], **over)), "series": {"strain": strains}}
        (tmp_path / (desc + ".json")).write_text(json.dumps(r))
    put("c1_fin", "complete", [0.0, 12.0])
    put("c1_dt10", "complete", [0.0, 12.0], N=1000)              # stale
    put("c4_fin", "interrupted", [0.0, 0.25, 0.5])
    put("c4_q-n500", "running", [0.0, 1.0])
    (tmp_path / "c4_dt10.json").write_text("{not json")          # unreadable: not begun
    prog = {c: (done, total, begun) for c, done, total, begun, _ in frontier.progress(str(tmp_path))}
    left = {c: cost for c, *_, cost in frontier.progress(str(tmp_path), jobs=3)}
    import profiles
    runs = [(d, P.validate(p)) for d, p in frontier.table_lines()]
    assert left["c2"] == pytest.approx(profiles.cost([p for d, p in runs if d.startswith("c2_")], 3))
    assert left["c1"] == pytest.approx(profiles.cost([p for d, p in runs if d.startswith("c1_") and d != "c1_fin"],
                                                     3))       # c1_fin is complete
    # c4_fin's checkpoint holds half its shear: c4 has that much less left
    fin = dict(runs)["c4_fin"]
    shear = P.shear_schedule(fin, P.contact_values(fin)["dt_s"])[0]
    (tmp_path / "c4_fin.ckpt.json").write_text(json.dumps({"params": fin, "done": shear // 2}))
    after = {c: cost["core_hours"] for c, *_, cost in frontier.progress(str(tmp_path))}
    assert left["c4"]["core_hours"] - after["c4"] == pytest.approx(
        profiles.cost([fin], 1)["core_hours"] - profiles.cost([fin], 1, done=[(shear // 2) / shear])["core_hours"])
    n = len(frontier.RUN_VARIANTS)
    assert prog["c1"] == (1, n, [("c1_dt10", "stale", 12.0, 12.0)])
    assert prog["c2"] == (0, n, [])
    assert prog["c4"] == (0, n, [("c4_fin", "interrupted", 0.5, 12.0), ("c4_q-n500", "stopped", 1.0, 3.0)])
    text = "\n".join(frontier.progress_lines(str(tmp_path), jobs=3))
    assert "c4_fin interrupted at gamma*t 0.50 of 12" in text and "- c2 (" in text
    c2 = left["c2"]
    assert "about %.3g core-hours left by the estimate, %s of wall time on 3 parallel jobs (its longest run %s)" % (
        c2["core_hours"], profiles.duration(c2["wall_hours"]), profiles.duration(c2["longest_run_hours"])) in text


def test_progress_at_the_speed_runs_show_on_this_machine(tmp_path):
    """A complete run's shear throughput and a begun one's (shear steps so far over its wall
    time less build and packing), each over its law's default throughput: their median scales
    what is left.  Without a run to tell, the estimate alone."""
    import json
    import frontier
    import profiles
    assert frontier.machine_speed(str(tmp_path)) is None
    assert "at the speed" not in "\n".join(frontier.progress_lines(str(tmp_path)))
    lines = dict(frontier.table_lines())
    p = P.validate(lines["c1_fin"])
    default = profiles.DEFAULT_THROUGHPUT[p["contact_law"]]
    (tmp_path / "c1_fin.json").write_text(json.dumps({"format": "granshear-result/1", "status": "complete", "params": p, "series": {"strain": [12.0]},
                                                     "cost": {"shear_particle_steps_per_s": 0.5 * default}}))
    dt = P.contact_values(p)["dt_s"]
    steps = 1.0 / (p["gamma"] * dt)                          # gamma*t 1 reached
    wall = p["N"] * steps / (0.25 * default)                  # at a quarter of the default
    (tmp_path / "c1_dt10.json").write_text(json.dumps({
        "format": "granshear-result/1", "status": "interrupted", "params": P.validate(lines["c1_dt10"]), "series": {"strain": [0.0, 1.0]},
        "derived": {"dt_s": dt * 5}, "cost": {"wall_s": wall / 5 + 100.0, "phases_s": {"build": 40.0, "pack": 60.0}}}))
    r = json.loads((tmp_path / "c1_dt10.json").read_text())
    assert frontier.shear_throughput(r) == pytest.approx(0.25 * default)
    assert frontier.shear_throughput(dict(r, cost={"wall_s": 30.0})) is None          # under a minute: no figure
    # a live run's temporary file (harness.write_json_atomic), whole or half written, is no result
    (tmp_path / ".tmp-abc.json").write_text((tmp_path / "c1_fin.json").read_text())
    (tmp_path / ".tmp-def.json").write_text('{"status": "compl')
    speed, n = frontier.machine_speed(str(tmp_path))
    assert (speed, n) == (pytest.approx(0.375), 2)
    c2 = {c: cost for c, *_, cost in frontier.progress(str(tmp_path))}["c2"]
    text = "\n".join(frontier.progress_lines(str(tmp_path)))
    assert "at the speed runs show on this machine (0.38 x the estimate's, median of 2), %.3g core-hours" % (
        c2["core_hours"] / 0.375) in text


def test_paper_equivalent_profile_is_the_measured_one():
    """The paper_equivalent profile's settings are those of the committed measurement: the
    paper's setting with the overrides of the cheapest setting within the bound in every case."""
    import frontier
    import profiles
    rec = fr.load_recommended()
    assert rec is not None, "studies/reference/frontier_recommended.csv is missing"
    setting = rec["profile_paper_equivalent"].iloc[0]
    assert setting != "none measured", "no setting is within the bound in every case"
    assert profiles.PROFILES["paper_equivalent"]["fixed"] == dict(frontier.FINEST, **frontier.setting_overrides(setting))
    assert profiles.PROFILES["paper_equivalent"]["grid"] == profiles.PROFILES["paper"]["grid"]


def test_paper_equivalent_all_cases_known_answer():
    """Cheapest (summed wall time) among the settings inside 2 se_ref in every case; a setting
    missing from a case or outside the bound in one case does not qualify."""
    import frontier
    rows = []
    for case, se in (("c1", 0.01), ("c2", 0.02)):
        rows.append(dict(case=case, setting="fin", kind="run", reference="fin", diff_mu_app=0.0,
                         rms_error_mu_app=se, ref_se_mu_app=se, wall_s=100.0))
    def add(case, setting, rms, wall, kind="run"):
        rows.append(dict(case=case, setting=setting, kind=kind, reference="fin", diff_mu_app=rms,
                         rms_error_mu_app=rms, ref_se_mu_app=0.01 if case == "c1" else 0.02, wall_s=wall))
    add("c1", "cheap_bad", 0.05, 1.0); add("c2", "cheap_bad", 0.001, 1.0)      # outside in c1
    add("c1", "only_c1", 0.001, 2.0)                                           # not measured in c2
    add("c1", "dt10", 0.015, 10.0); add("c2", "dt10", 0.03, 10.0)             # inside in both
    add("c1", "N1000", 0.001, 30.0); add("c2", "N1000", 0.001, 30.0)
    add("c1", "q-t3", 0.0, 0.5, "quick"); add("c2", "q-t3", 0.0, 0.5, "quick")  # quick candidates do not count
    df = pd.DataFrame(rows)
    assert frontier.paper_equivalent_all_cases(df) == "dt10"
    assert frontier.paper_equivalent_all_cases(df[df.setting != "dt10"]) == "N1000"
    assert frontier.paper_equivalent_all_cases(df[~df.setting.isin(["dt10", "N1000"])]) is None


def _series(sigma, mu, n=512, seed=0):
    """A synthetic stored series with tau = mu sigma + noise (s_yz = -tau)."""
    rng = np.random.default_rng(seed)
    s = sigma * (1 + 0.01 * rng.normal(size=n))
    return {"s_zz": s, "s_yz": -(mu * s + 0.001 * sigma * rng.normal(size=n))}


def test_mu_i_table_two_point_slope():
    """mu_i of a setting is the slope through the two cases' means; only settings compared in
    both cases count; its difference from the reference's slope is reported."""
    import frontier
    a, b = frontier.MU_I_PAIR
    # tau = 1 + 0.4 sigma at the reference, 1 + 0.5 sigma for dt10: slopes 0.4 and 0.5
    sel = {a: ("fin", {"fin": _series(4.0, 0.4 + 1 / 4.0), "dt10": _series(4.0, 0.5 + 1 / 4.0, seed=1),
                       "N250": _series(4.0, 0.3)}),
           b: ("fin", {"fin": _series(10.0, 0.4 + 1 / 10.0, seed=2), "dt10": _series(10.0, 0.5 + 1 / 10.0, seed=3),
                       "N250": _series(10.0, 0.3)})}
    df = pd.DataFrame({"case": [a, a, a, b, b, b], "setting": ["fin", "dt10", "N250"] * 2,
                       "kind": ["run"] * 6, "diff_mu_app": [0.0, 0.1, math.nan, 0.0, 0.1, 0.2],
                       "wall_s": [10.0, 2.0, 1.0, 10.0, 2.0, 1.0]})
    t = frontier.mu_i_table(df, sel).set_index("setting")
    assert list(t.index) == ["dt10", "fin"]               # N250 is not comparable in case a
    assert t.at["fin", "mu_i"] == pytest.approx(0.4, abs=0.01)
    assert t.at["dt10", "diff_mu_i"] == pytest.approx(0.1, abs=0.01)
    assert t.at["dt10", "wall_s"] == 4.0
    # different references in the two cases: nothing to compare
    assert frontier.mu_i_table(df, dict(sel, **{b: ("N1000", sel[b][1])})).empty


def test_measured_cost_ratio():
    import profiles
    t = pd.DataFrame({"setting": ["fin", "fin", "dt15", "fin_win6-9"], "kind": ["run", "run", "run", "window"],
                      "wall_s": [14.0, 16.0, 30.0, 1.0], "estimated_wall_s": [10.0, 10.0, 10.0, 10.0]})
    assert profiles.measured_cost_ratio("paper", t) == (1.5, 2)
    assert profiles.measured_cost_ratio("paper_equivalent", t) == (3.0, 1)
    assert profiles.measured_cost_ratio("quick", t) is None
    assert profiles.measured_cost_ratio("sbc_quick", t) is None
    assert profiles.measured_cost_ratio("paper", t.drop(columns="estimated_wall_s")) is None
    c = profiles.cost([P.validate(r) for r in profiles.lines("quick")], 2)
    assert "1.50 x" in profiles.format_cost(c, (1.5, 2)) and "%.2g core-hours" % (1.5 * c["default_core_hours"]) \
        in profiles.format_cost(c, (1.5, 2))


def _committed_dir(tmp_path):
    """A committed frontier.csv in the format written before 2026-12-15 (TABLE_COLS only):
    case c1 with every run of the table (reference fin and its other seeds: 0.40 +- 0.01, the
    others 0.42 +- 0.02, tau d/kn 10 % off at 2 combined SEs), case c2 with its reference only."""
    import frontier
    rows = []
    for case, names in (("c1", [n for n, _ in frontier.RUN_VARIANTS]), ("c2", ["fin"])):
        for n in names:
            ref = frontier.is_realization(n, "fin")
            rows.append({"case": case, "setting": n, "kind": "quick" if frontier.candidate(n) else "run",
                         "reference": "fin", **{k: dict(frontier.FINEST, **frontier.setting_overrides(n))[k]
                                                for k in ("N", "dt_frac")}, "mu_app": 0.40 if ref else 0.42,
                         "mu_app_se": 0.01 if ref else 0.02, "diff_mu_app": 0.0 if ref else 0.02,
                         "diff_mu_app_in_se": 0.0 if ref else 0.02 / math.hypot(0.01, 0.02),
                         "rms_error_mu_app": 0.01 if ref else math.hypot(0.02, 0.02),
                         "rel_diff_tau_dkn": 0.0 if ref else -0.1, "diff_tau_dkn_in_se": 0.0 if ref else 2.0,
                         "wall_s": 100.0 if ref else 10.0, "estimated_wall_s": 90.0, "particle_steps": 1e9,
                         "pareto": False})
    d = tmp_path / "reference"
    d.mkdir()
    pd.DataFrame(rows)[frontier.TABLE_COLS].to_csv(d / "frontier.csv", index=False)
    (d / "frontier.md").write_text("# Error against run time\n\nMeasured by x (y), 2026-12-13 13:42 UTC, from 46\n")
    return str(d)


def test_committed_rows_recompute_what_old_tables_did_not_keep(tmp_path):
    import frontier
    ref = _committed_dir(tmp_path)
    df, mu_i = frontier.committed(ref)
    assert mu_i.empty and list(df.columns[:len(frontier.TABLE_COLS)]) == frontier.TABLE_COLS
    r = df[(df.case == "c1") & (df.setting == "dt10")].iloc[0]
    assert r.combined_rel_se_tau_dkn == pytest.approx(0.05)          # 0.1 off at 2 SEs
    assert math.isnan(df[(df.case == "c1") & (df.setting == "fin")].combined_rel_se_tau_dkn.iloc[0])
    assert r.source.endswith("reference") and r.measured_utc == "by 2026-12-13 13:42 UTC"
    # compare() recomputes the tau/sigma comparison from the rows; rows without tau_dkn keep theirs
    empty = tmp_path / "results"
    empty.mkdir()
    r = frontier.analyse(str(empty), ref)[0].set_index(["case", "setting"]).loc[("c1", "dt10")]
    assert r.ref_se_mu_app == pytest.approx(0.01) and r.diff_mu_app == pytest.approx(0.02)
    n_ref = 1 + len(frontier.REFERENCE_SEEDS)             # equal realizations: the mean's SE is se / sqrt(n)
    assert r.ref_runs == n_ref and r.ref_mean_se_mu_app == pytest.approx(0.01 / math.sqrt(n_ref))
    assert r.combined_se_mu_app == pytest.approx(math.hypot(0.02, 0.01 / math.sqrt(n_ref)))
    assert r.rel_diff_mu_app == pytest.approx(0.02 / 0.40)
    assert r.diff_mu_app_in_se == pytest.approx(0.02 / math.hypot(0.02, 0.01 / math.sqrt(n_ref)))
    assert r.rel_diff_tau_dkn == -0.1 and r.diff_tau_dkn_in_se == 2.0
    assert frontier.committed(str(tmp_path / "nowhere"))[0].empty
    assert frontier._when(["2026-12-15T10:00:00Z", "by X", "2026-12-14T09:00:00Z", "unknown"]) == \
        "2026-12-14T09:00:00Z to 2026-12-15T10:00:00Z, by X"


def test_a_run_the_committed_tables_hold_is_not_rerun(tmp_path):
    import frontier
    ref = _committed_dir(tmp_path)
    assert frontier.measured_cases(ref) == ["c1"]                 # c2 has only its reference
    assert "c2_fin" in frontier.held_runs(ref) and "c2_dt10" not in frontier.held_runs(ref)
    old = pd.read_csv(os.path.join(ref, "frontier.csv"), float_precision="round_trip")
    old.loc[old.setting == "dt10", "dt_frac"] = 0.02       # a row that is not its setting's any more
    old.to_csv(os.path.join(ref, "frontier.csv"), index=False)
    assert "c1_dt10" not in frontier.held_runs(ref) and "c1_dt15" in frontier.held_runs(ref)
    assert frontier.measured_cases(ref) == []
    old.loc[old.setting == "dt10", "dt_frac"] = 0.1
    old.to_csv(os.path.join(ref, "frontier.csv"), index=False)
    path = tmp_path / "study.table"
    frontier.write_table(str(path), ref_dir=ref)
    descs = [ln.split()[0] for ln in path.read_text().splitlines()[2:]]
    assert descs and not any(d.startswith("c1_") for d in descs) and "c2_fin" not in descs
    assert "c2_dt10" in descs and len(descs) == len(frontier.table_lines()) - len(frontier.RUN_VARIANTS) - 1
    frontier.write_table(str(path), remeasure="1", ref_dir=ref)
    assert len(path.read_text().splitlines()[2:]) == len(frontier.table_lines())
    # REMEASURE=c1_fin,c2_fin: those two again, besides what is not held; a run that is not one refused
    frontier.write_table(str(path), remeasure="c1_fin, c2_fin", ref_dir=ref)
    again = [ln.split()[0] for ln in path.read_text().splitlines()[2:]]
    assert sorted(set(again) - set(descs)) == ["c1_fin", "c2_fin"] and set(descs) <= set(again)
    with pytest.raises(ValueError, match=r"REMEASURE=c1_fin,c9_fin: c9_fin not a run of the study; allowed: 1"):
        frontier.write_table(str(path), remeasure="c1_fin,c9_fin", ref_dir=ref)
    assert frontier.remeasured("c1_q-t6*, c2_fin") == {"c2_fin"} | {
        "c1_q-t6" if k == 1 else "c1_q-t6_seed%d" % k for k in frontier.QUICK_SEEDS}
    with pytest.raises(ValueError, match=r"c9_\*"):
        frontier.remeasured("c1_fin,c9_*")
    assert frontier.main(["table", str(tmp_path / "other.table"), "--remeasure=c1_bogus"]) == 2
    assert not (tmp_path / "other.table").exists()
    text = "\n".join(frontier.progress_lines(str(tmp_path), frontier.held_runs(ref)))
    assert "- c2 (mu_s 0.5, mu_r 0.1, phi 0.58, gamma 100): 1 of %d runs complete (1 in the committed" % len(
        frontier.RUN_VARIANTS) in text and "(all in the committed tables" in text


def _fresh_run(res, desc, mu, wall_s=50.0):
    """A complete result file of table line `desc` whose tau/sigma is mu (to 1e-3)."""
    import json
    import frontier
    p = P.validate(dict(frontier.table_lines())[desc])
    n = int(round(p["strain_end"] / p["sample_strain"])) + 1
    series = {"strain": list(np.linspace(0.0, p["strain_end"], n)), "s_zz": [1000.0] * n,
              "s_yz": [-1000.0 * mu + (i % 2) for i in range(n)]}
    r = {"format": "granshear-result/1", "status": "complete", "params": p, "series": series, "cost": {"wall_s": wall_s, "particle_steps": 1e9},
         "derived": {"d_m": 1e-3, "kn_target_N_m": 1e3}, "provenance": {"written_utc": "2026-12-15T10:00:00"}}
    (res / (desc + ".json")).write_text(json.dumps(r))


def test_analyse_takes_committed_rows_and_prefers_fresh_runs(tmp_path):
    """Without results the committed rows come back as they were (Pareto recomputed); a
    fresh run replaces the committed row of its setting, and the case's other committed
    rows are compared with the fresh reference."""
    import frontier
    ref = _committed_dir(tmp_path)
    res = tmp_path / "results"
    res.mkdir()
    df, selected, taken = frontier.analyse(str(res), ref)
    assert taken == ["c1", "c2"] and selected == {}
    assert len(df[df.case == "c1"]) == len(frontier.RUN_VARIANTS) and df.pareto.any()
    assert frontier.analyse(str(res), None)[0].empty
    _fresh_run(res, "c1_fin", 0.5)
    df, selected, taken = frontier.analyse(str(res), ref)
    assert taken == ["c1", "c2"] and list(selected) == ["c1"]
    c1 = df[df.case == "c1"].set_index("setting")
    assert c1.at["fin", "source"] == str(res) and c1.at["fin", "measured_utc"] == "2026-12-15T10:00:00"
    assert c1.at["fin", "mu_app"] == pytest.approx(0.5, abs=1e-3)
    assert c1.at["dt10", "source"].endswith("reference")                         # committed, compared afresh
    reals = ["fin"] + ["fin_seed%d" % k for k in frontier.REFERENCE_SEEDS]     # the fresh fin and the committed seeds
    assert c1.at["dt10", "diff_mu_app"] == pytest.approx(0.42 - c1.loc[reals, "mu_app"].mean())
    assert c1.at["fin_win3-6", "kind"] == "window" and c1.at["fin_win3-6", "source"] == str(res)
    assert len(c1) == len(frontier.RUN_VARIANTS) + len(frontier.WINDOWS) + len(frontier.SAMPLINGS)


def test_runs_of_a_case_without_its_reference_are_kept_until_it_comes(tmp_path):
    """A case whose reference run is not complete: its complete runs are rows without a
    reference (kept in frontier.csv, so a new machine does not rerun them); once the
    reference is in, they are compared with it, also when they come from the committed
    tables."""
    import frontier
    res = tmp_path / "results"
    res.mkdir()
    for seed, desc in enumerate(["c4_q-n500", "c4_q-n500_seed2"]):
        _fresh_run(res, desc, 0.45 + 0.01 * seed)
    df, selected, taken = frontier.analyse(str(res), None)
    assert len(df) == 2 and df.reference.isna().all() and df.diff_mu_app.isna().all() and selected == {}
    assert df.mu_app.tolist() == pytest.approx([0.45, 0.46], abs=1e-3) and not df.pareto.any()
    ref = tmp_path / "reference"                      # commit them, as --reference-out does
    ref.mkdir()
    df[frontier.CSV_COLS].to_csv(ref / "frontier.csv", index=False)
    assert frontier.held_runs(str(ref)) == {"c4_q-n500", "c4_q-n500_seed2"}
    assert frontier.measured_cases(str(ref)) == []
    later = tmp_path / "later"                        # a new machine: only the reference run
    later.mkdir()
    _fresh_run(later, "c4_fin", 0.40)
    df, selected, taken = frontier.analyse(str(later), str(ref))
    assert taken == ["c4"] and list(selected) == ["c4"]
    q = df[df.kind == "quick"].set_index("setting")
    assert (q.reference == "fin").all()
    assert q.diff_mu_app.tolist() == pytest.approx([0.05, 0.06], abs=2e-3)
    qt = frontier.quick_table(df)
    assert qt.seeds.tolist() == [2] and qt.bias.iloc[0] == pytest.approx(0.055, abs=2e-3)


def test_rate_table_pairs_settings_across_the_rate():
    """The slow case minus the fast one per setting both have: a run's block SEs combined,
    a quick candidate's seed mean with the seed scatter / sqrt(n); tau d/kn as a ratio."""
    import frontier
    slow, fast = frontier.RATE_PAIR
    cand = next(iter(frontier.QUICK_CANDIDATES))

    def row(case, setting, kind, mu, se, t, tse):
        return {"case": case, "setting": setting, "kind": kind, "mu_app": mu, "mu_app_se": se, "tau_dkn": t, "tau_dkn_se": tse}
    every = pd.DataFrame([row(slow, "dt15", "run", 0.43, 0.01, 0.012, 0.0003), row(fast, "dt15", "run", 0.40, 0.02, 0.010, 0.0004),
                          row(slow, "N250", "run", 0.5, 0.01, 0.01, 0.001),                 # only in the slow case
                          row("c3", "dt15", "run", 0.3, 0.01, 0.01, 0.001)] +             # not of the pair
                         [row(slow, n, "quick", v, 0.001, 0.02, 0.001) for n, v in ((cand, 0.44), (cand + "_seed2", 0.46))] +
                         [row(fast, n, "quick", v, 0.001, 0.01, 0.001) for n, v in ((cand, 0.41), (cand + "_seed2", 0.45),
                                                                                   (cand + "_seed3", 0.43))])
    rt = frontier.rate_table(every).set_index("setting")
    assert sorted(rt.index) == sorted(["dt15", cand])
    assert rt.at["dt15", "diff_mu_app"] == pytest.approx(0.03)
    assert rt.at["dt15", "diff_mu_app_se"] == pytest.approx(math.hypot(0.01, 0.02))
    assert rt.at["dt15", "diff_mu_app_in_se"] == pytest.approx(0.03 / math.hypot(0.01, 0.02))
    assert rt.at["dt15", "rel_diff_tau_dkn"] == pytest.approx(0.2)
    assert rt.at["dt15", "rel_diff_tau_dkn_se"] == pytest.approx(1.2 * math.hypot(0.0003 / 0.012, 0.0004 / 0.010))
    se = math.hypot(np.std([0.44, 0.46], ddof=1) / math.sqrt(2), np.std([0.41, 0.45, 0.43], ddof=1) / math.sqrt(3))
    assert (rt.at[cand, "runs_slow"], rt.at[cand, "runs_fast"]) == (2, 3)
    assert rt.at[cand, "diff_mu_app"] == pytest.approx(0.45 - 0.43) and rt.at[cand, "diff_mu_app_se"] == pytest.approx(se)
    assert rt.at[cand, "rel_diff_tau_dkn"] == pytest.approx(1.0)
    # a case without tau d/kn: NaN there, and the Markdown leaves those columns out and says so
    rt = frontier.rate_table(every.assign(tau_dkn=np.where(every.case == fast, np.nan, every.tau_dkn)))
    assert rt.rel_diff_tau_dkn.isna().all() and rt.diff_mu_app.notna().all()
    text = "\n".join(frontier.rate_lines(rt))
    assert "rel_diff_tau_dkn" not in text and "not comparable yet" in text and "0 of 2 settings" in text
    assert "No setting measured in both" in "\n".join(frontier.rate_lines(frontier.rate_table(every[every.case != fast])))


def test_a_case_without_its_reference_is_set_against_the_paper_equivalent_run():
    """Only a case whose rows are all uncompared, and only if it has the paper_equivalent
    profile's run (the proxy): each setting (a quick candidate over its seeds) minus the proxy,
    the seed scatter / sqrt(n) and the proxy's SE combined, a single run's rms difference."""
    import frontier
    proxy = frontier.profile_setting("paper_equivalent")
    assert proxy and frontier.fixed_setting(proxy) == frontier.profiles.PROFILES["paper_equivalent"]["fixed"]
    cand = next(iter(frontier.QUICK_CANDIDATES))

    def row(case, setting, kind, mu, se, ref=math.nan, t=0.01):
        return {"case": case, "setting": setting, "kind": kind, "mu_app": mu, "mu_app_se": se, "tau_dkn": t,
                "tau_dkn_se": 1e-4, "reference": ref, "wall_s": 10.0}
    every = pd.DataFrame([row("c4", proxy, "run", 0.40, 0.01), row("c4", "N250", "run", 0.43, 0.02, t=0.011),
                          row("c4", cand, "quick", 0.44, 0.01), row("c4", cand + "_seed2", "quick", 0.42, 0.01),
                          row("c2", proxy, "run", 0.40, 0.01), row("c2", "N250", "run", 0.5, 0.01),
                          row("c1", proxy, "run", 0.40, 0.01, "fin"), row("c1", "N250", "run", 0.5, 0.01, "fin")])
    every = every[~((every.case == "c2") & (every.setting == proxy))]          # c2 lacks the proxy run
    pt = frontier.provisional_table(every).set_index("setting")
    assert set(pt.case) == {"c4"} and sorted(pt.index) == sorted(["N250", cand])
    assert pt.at["N250", "diff_mu_app"] == pytest.approx(0.03) and pt.at["N250", "diff_mu_app_se"] == pytest.approx(
        math.hypot(0.02, 0.01))
    assert pt.at["N250", "rel_diff_tau_dkn"] == pytest.approx(0.1)
    assert pt.at[cand, "runs"] == 2 and pt.at[cand, "diff_mu_app"] == pytest.approx(0.03)
    assert pt.at[cand, "diff_mu_app_se"] == pytest.approx(math.hypot(np.std([0.44, 0.42], ddof=1) / math.sqrt(2), 0.01))
    assert pt.at[cand, "rms_error_mu_app"] == pytest.approx(math.sqrt((0.04 ** 2 + 0.02 ** 2) / 2))
    assert frontier.provisional_table(every[every.case != "c4"]).empty


def test_a_fresh_reference_of_one_case_keeps_the_committed_mu_i(tmp_path):
    """mu_i needs both references' series: with only c1's fresh (REMEASURE=c1_fin), the
    committed mu_i table stands; with neither fresh too; with both fresh, it is recomputed."""
    import frontier
    ref = _committed_dir(tmp_path)
    a, b = frontier.MU_I_PAIR
    pd.DataFrame([{"cases": "%s+%s" % (a, b), "setting": "fin", "mu_i": 0.387}]).to_csv(
        os.path.join(ref, "frontier_mu_i.csv"), index=False)
    df = frontier.committed(ref)[0]
    fresh = {"fin": {"s_yz": [-400.0, -420.0, -410.0, -390.0] * 8, "s_zz": [1000.0] * 32}}
    for selected in ({}, {b: ("fin", fresh)}):
        assert list(frontier.mu_i_or_committed(df, selected, [a, b], ref).mu_i) == [0.387]
    assert frontier.mu_i_or_committed(df, {b: ("fin", fresh)}, [b], ref).empty       # a case not committed
    other = {"fin": {"s_yz": [-500.0, -520.0, -510.0, -490.0] * 8, "s_zz": [1200.0] * 32}}
    both = frontier.mu_i_or_committed(df, {a: ("fin", fresh), b: ("fin", other)}, [a, b], ref)
    assert both.mu_i.iloc[0] == pytest.approx((505.0 - 405.0) / (1200.0 - 1000.0))


def test_committed_tables_regenerate_byte_for_byte(tmp_path):
    """`frontier.py analyse` with no results of its own rebuilds studies/reference's frontier
    tables from their committed rows byte for byte (the Markdown's stamp line aside): the
    study's design and analysis can be refactored without moving a committed number."""
    import subprocess
    ref = os.path.join(ROOT, "studies", "reference")
    out = tmp_path / "ref"
    subprocess.run([sys.executable, os.path.join(ROOT, "studies", "frontier.py"), "analyse", str(tmp_path / "none"),
                    "--out", str(tmp_path / "report"), "--reference-out", str(out), "--committed", ref],
                   check=True, capture_output=True, text=True, cwd=ROOT)
    made = sorted(os.listdir(out))
    assert "frontier.csv" in made and "frontier_recommended.csv" in made
    for name in made:
        with open(out / name) as f, open(os.path.join(ref, name)) as g:
            new, old = f.read().splitlines(), g.read().splitlines()
        if name.endswith(".md"):
            new, old = ([ln for ln in t if not ln.startswith("Measured by studies/frontier.py")] for t in (new, old))
        assert new == old, name
