"""The accuracy-cost frontier: what a cheaper setting costs in accuracy, measured.

    /usr/bin/python3 studies/frontier.py table results/frontier/study.table [--remeasure [c1_fin,...]]
    /usr/bin/python3 studies/frontier.py analyse results/frontier [--out results/frontier/report]
                                                [--reference-out studies/reference]
                                                [--committed studies/reference]

Reference cases (issue 7): mu_s = 0.5, mu_r = 0.1 at phi = 0.58 and 0.60, gamma = 100 1/s;
the phi = 0.60 case at gamma = 10 1/s; the phi = 0.60 case without rolling friction.
For each case the finest setting is the paper's (N = 2000, dt = tc/50, window 6..12, a
sample every 0.01), and one setting at a time is varied from it:
* the time step: tc/25, tc/15, tc/10 (new runs);
* N: 1000, 500, 250 (new runs);
* the averaging window: 3..6, 4..8, 6..9, 9..12 (recomputed from the finest run's series:
  sampling never changes the trajectory; a window ending at W costs W/12 of the run);
* the sampling interval: every 0.02, 0.05, 0.1 (subsampled from the same series);
* the quick profile's candidates (QUICK_CANDIDATES: at most the first quick profile's work per
  run), each whole and with four seeds; the quick profile is the one whose single run is
  nearest the reference (least worst-case rms error), and tests/test_frontier.py holds it to it;
* the reference itself again with other seeds (REFERENCE_SEEDS: fin_seed2, ...), measured last:
  realizations of the paper's setting, whose scatter is the uncertainty of one run of it
  (granshear_analysis.frontier.reference_value) where a block SE alone can understate it.
Where both phi = 0.58 and 0.60 have a setting, the internal friction mu_i of the two-point
yield locus is compared too (MU_I_PAIR); where both 10 and 100 1/s have one, the shear rate's
effect on tau/sigma and tau d/kn (RATE_PAIR, rate_table).
Per case the table lists the reference first and then the variants from the cheapest up;
the analysis uses, per case, the finest setting that exists and says which.  Runs checkpoint, so
`make error-vs-runtime` resumes a cut-off study where it stopped; a run the committed tables
(COMMITTED) hold is not run again, and its row comes from them (committed()) unless results/
has it too.  A case's complete runs are kept there before its reference is (uncompared rows).
"""
import argparse
import dataclasses
import datetime
import functools
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import numpy as np  # noqa: E402

import parameters as P  # noqa: E402
import profiles  # noqa: E402
import run_batch  # noqa: E402
from granshear_analysis import cli, frontier as fr  # noqa: E402
from granshear_analysis import results  # noqa: E402
from granshear_analysis.files import save_figure, write_atomic, write_csv  # noqa: E402
from granshear_analysis.stats import mean_se, ratio_se  # noqa: E402

# the design (cases, the finest setting, the quick candidates, the run variants): studies/settings.py
from settings import (CASES, FINEST, MU_I_PAIR, QUICK_CANDIDATES, QUICK_FIRST, QUICK_SEEDS, RATE_PAIR,  # noqa: E402,F401
                      REFERENCE_ORDER, REFERENCE_SEEDS, RUN_VARIANTS, SAMPLINGS, WINDOWS, fixed_setting,
                      setting_overrides)

# The committed summary tables (make error-vs-runtime writes them; README there).  A run whose
# row they hold is not run again (table --remeasure does), and the analysis takes its row from
# them when results/ lacks it, so a new machine neither repeats nor loses the hours measured.
COMMITTED = os.path.join(HERE, "reference")
# the columns of frontier.csv, in order: those of the Markdown table, then what the analysis
# needs to take a committed row back (recommend, quick_table, plot), then its provenance
TABLE_COLS = ["case", "setting", "kind", "reference", "N", "dt_frac", "mu_app", "mu_app_se", "diff_mu_app",
              "diff_mu_app_in_se", "rms_error_mu_app", "rel_diff_tau_dkn", "diff_tau_dkn_in_se", "wall_s",
              "estimated_wall_s", "particle_steps", "pareto"]
CSV_COLS = TABLE_COLS + ["rel_diff_mu_app", "combined_se_mu_app", "ref_se_mu_app", "ref_mu_app",
                         "ref_mean_se_mu_app", "ref_runs", "tau_dkn", "tau_dkn_se",
                         "combined_rel_se_tau_dkn", "rms_rel_error_tau_dkn", "source", "measured_utc",
                         "yade_version", "git_revision"]


# the analysis (granshear_analysis.frontier) bound to this study's design
DESIGN = fr.Design(cases=CASES, quick_candidates=tuple(QUICK_CANDIDATES), quick_first=QUICK_FIRST,
                   reference_order=tuple(REFERENCE_ORDER), mu_i_pair=MU_I_PAIR, rate_pair=RATE_PAIR,
                   proxy=None, csv_cols=tuple(CSV_COLS), table_cols=tuple(TABLE_COLS),
                   quick_seeds=tuple(QUICK_SEEDS))


def in_use(name):
    """True for a run variant that the quick or the paper_equivalent profile runs (any seed).

    Returns
    -------
    bool
    """
    return any(fixed_setting(name) == profiles.PROFILES[prof]["fixed"] for prof in ("quick", "paper_equivalent"))


def profile_setting(profile):
    """The run variant (seed 1) whose settings are the profile's ('dt15' for paper_equivalent), or None.

    Returns
    -------
    str or None
    """
    return next((n for n, _ in RUN_VARIANTS if "_seed" not in n and fixed_setting(n) == profiles.PROFILES[profile]["fixed"]),
                None)


DESIGN = dataclasses.replace(DESIGN, proxy=profile_setting("paper_equivalent"))
# (the script's own use and its tests': the page is fr.page, in main)
(compare, pareto, mu_i_table, rate_table, rate_lines, provisional_table, quick_points, quick_table, recommend_quick,
 recommend) = (functools.partial(f, design=DESIGN) for f in (
    fr.compare, fr.pareto, fr.mu_i_table, fr.rate_table, fr.rate_lines, fr.provisional_table, fr.quick_points,
    fr.quick_table, fr.recommend_quick, fr.recommend))
finest, candidate, setting_group, is_realization = DESIGN.finest, DESIGN.candidate, DESIGN.setting_group, fr.is_realization
equivalence_candidates, paper_equivalent_all_cases = fr.equivalence_candidates, fr.paper_equivalent_all_cases


def run_order():
    """The run variants in the order a case runs them: the reference, then the settings of
    the profiles in use (the errors users meet first), then the rest as RUN_VARIANTS lists
    them.  A case as costly as the 10 1/s one (about 50 core-hours, several sessions) thus
    measures what matters first.

    Returns
    -------
    list of (str, dict)
    """
    rest = RUN_VARIANTS[1:]
    return RUN_VARIANTS[:1] + [v for v in rest if in_use(v[0])] + [v for v in rest if not in_use(v[0])]


def table_lines():
    """(description, params) of every run, cheapest cases first, each case in run_order().

    Returns
    -------
    list of (str, dict)
    """
    out = []
    for case in ("c1", "c2", "c3", "c4"):
        for name, over in run_order():
            p = {**FINEST, "seed": 1, **CASES[case], **over}
            P.validate(p)
            out.append(("%s_%s" % (case, name), p))
    return out


def remeasured(spec, known=None):
    """The runs that REMEASURE names to run again though the committed tables hold them:
    none for '' or None, every one for '1' or 'all', else the comma-separated descriptions
    ('c1_fin,c1_dt15') or shell patterns ('c1_q-*': every quick seed of c1), each naming a
    run of the study (`known`: their descriptions, by default table_lines()'s; ValueError naming
    those that name none).

    Returns
    -------
    set of str
    """
    import fnmatch
    known = known or [d for d, _ in table_lines()]
    if not spec:
        return set()
    if str(spec).strip().lower() in ("1", "all", "true"):
        return set(known)
    pats = [s.strip() for s in str(spec).split(",") if s.strip()]
    bad = [p for p in pats if not fnmatch.filter(known, p)]
    names = {d for p in pats for d in fnmatch.filter(known, p)}
    if bad:
        raise ValueError("REMEASURE=%s: %s not a run of the study; allowed: 1 (every run) or a comma-separated"
                         " list of runs or patterns, such as %s, %s or c1_q-* (the study lists %d: case_setting)"
                         % (spec, ", ".join(bad), known[0], known[1], len(known)))
    return names


def write_table(path, remeasure=None, ref_dir=COMMITTED):
    """The study table: every run the committed tables do not hold, and those of them that
    `remeasure` names (remeasured()).

    Returns
    -------
    None
        Prints what it wrote, and what the committed tables hold and are not run again.
    """
    lines = table_lines()
    again = remeasured(remeasure, [d for d, _ in lines])
    held = held_runs(ref_dir)
    skip = held - again
    if skip:
        whole = [c for c in measured_cases(ref_dir, held) if not any(d.startswith(c + "_") for d in again)]
        part = {c: n for c in CASES if c not in whole and (n := sum(d.startswith(c + "_") for d in skip))}
        said = ["cases %s whole" % ", ".join(whole)] * bool(whole) + [
            "%s: %d of %d runs" % (c, n, len(RUN_VARIANTS)) for c, n in part.items()]
        print("granshear: measured in %s, not run again (REMEASURE=1 runs them, REMEASURE=c1_fin,... the runs"
              " named): %s" % (_shown(ref_dir), "; ".join(said)))
    if again & held:
        print("granshear: run again though measured (REMEASURE): %s" % ", ".join(sorted(again & held)))
    rows = [(d, p) for d, p in lines if d not in skip]
    if not rows:
        print("granshear: every case is measured; %s lists no run" % path)
    cols = list(lines[0][1])          # the header even when no case is left to run
    profiles.write_lines(path, [p for _, p in rows], cols,
                         "granshear error-against-run-time study (studies/frontier.py); one line per run",
                         names=[d for d, _ in rows])
    print("wrote %s (%d lines)" % (path, len(rows)))


def _result_files(folder):
    """(description, result dict) of every readable result file in `folder`, any status
    (granshear_analysis.results)."""
    return ((d, r) for d, _, r, _ in results.scan(folder) if r is not None)


def _results(folder):
    """{description: result dict} of the complete runs."""
    return dict(results.complete(folder))


def _shown(path):
    """A folder as the tables name it: relative to the repository if inside it."""
    full = os.path.abspath(path)
    return os.path.relpath(full, ROOT) if full.startswith(ROOT + os.sep) else path


def _committed_stamp(ref_dir):
    """When the committed tables were written (the provenance line of frontier.md), or None."""
    try:
        with open(os.path.join(ref_dir, "frontier.md")) as f:
            m = re.search(r", (\d{4}-\d\d-\d\d \d\d:\d\d UTC),", f.read())
    except OSError:
        return None
    return m.group(1) if m else None


def _when(measured_utc):
    """When rows were measured, in a few words: the range of their times ('2026-12-15T10:05:01Z
    to ...'), and the 'by <time>' of rows from tables that kept no time per row."""
    vals = {str(v) for v in measured_utc if str(v) not in ("", "nan", "unknown")}
    times = sorted(v for v in vals if not v.startswith("by "))
    span = [] if not times else [times[0] if len(times) == 1 else "%s to %s" % (times[0], times[-1])]
    return ", ".join(span + sorted(v for v in vals if v.startswith("by "))) or "at unknown times"


def committed(ref_dir=COMMITTED):
    """(frontier rows, mu_i rows) of the committed tables in ref_dir (empty frames if none).
    Tables written before every CSV_COLS column was kept lack some: compare() recomputes those
    of tau/sigma from the rows; of tau d/kn, rows without tau_dkn keep their differences, and
    combined_rel_se_tau_dkn = |rel_diff_tau_dkn| / diff_tau_dkn_in_se is recomputed (errors():
    the difference over sqrt(se^2 + se_ref^2)/tau_ref, so the ratio; NaN where the difference
    is 0).  tau_dkn, its SE and rms_rel_error_tau_dkn of such rows cannot be recomputed and stay
    NaN.  Rows of a case whose reference run is not measured yet have no reference.

    Returns
    -------
    (DataFrame, DataFrame)
    """
    import pandas as pd
    path = os.path.join(ref_dir, "frontier.csv")
    if not os.path.exists(path):
        return fr.as_frame([]), fr.as_frame([])
    df = pd.read_csv(path, float_precision="round_trip")
    for c in CSV_COLS:
        if c not in df.columns:
            df[c] = math.nan
    ratio = (df.rel_diff_tau_dkn.abs() / df.diff_tau_dkn_in_se).where(df.diff_tau_dkn_in_se > 0)
    df["combined_rel_se_tau_dkn"] = df["combined_rel_se_tau_dkn"].fillna(ratio)
    stamp = _committed_stamp(ref_dir)
    df["source"] = df["source"].astype(object).fillna(_shown(ref_dir))
    df["measured_utc"] = df["measured_utc"].astype(object).fillna("by " + stamp if stamp else "unknown")
    df["reference"] = df["reference"].astype(object)
    for c in ("yade_version", "git_revision"):
        df[c] = df[c].astype(object).fillna("unknown")
    mu_path = os.path.join(ref_dir, "frontier_mu_i.csv")
    has_mu_i = os.path.exists(mu_path) and os.path.getsize(mu_path) > 1        # an empty table is a bare newline
    mu_i = pd.read_csv(mu_path, float_precision="round_trip") if has_mu_i else fr.as_frame([])
    return df, mu_i


def held_runs(ref_dir=COMMITTED):
    """The descriptions ('c4_q-n500_seed2') of the runs whose rows the committed tables hold:
    they are not run again, so that a new machine repeats none of the hours measured.  A row
    whose N or dt_frac is not its setting's any more (RUN_VARIANTS changed) holds nothing.

    Returns
    -------
    set of str
    """
    df, _ = committed(ref_dir)
    if df.empty:
        return set()
    runs = df[df.kind.isin(["run", "quick"])]

    def current(setting, n, dt_frac):
        try:
            now = dict(FINEST, **setting_overrides(setting))
        except ValueError:                 # a setting no longer defined
            return False
        return now["N"] == n and now["dt_frac"] == dt_frac
    return {"%s_%s" % (c, st) for c, st, n, dt in zip(runs.case, runs.setting, runs.N, runs.dt_frac)
            if current(st, n, dt)}


def measured_cases(ref_dir=COMMITTED, held=None):
    """The cases whose every run (RUN_VARIANTS, each seed) the committed tables hold (`held`:
    held_runs(ref_dir), if the caller has it).

    Returns
    -------
    list of str
    """
    held = held_runs(ref_dir) if held is None else held
    return [c for c in CASES if all("%s_%s" % (c, name) in held for name, _ in RUN_VARIANTS)]


def progress(folder, held=(), jobs=2):
    """Per case of the table: (case, complete, total, [(run, status, gamma*t reached,
    strain_end)] of the runs begun and not complete, the estimate of what is left), from
    the result files (partial ones are rewritten every minute, interrupted ones at the stop;
    'running' if its process lives, 'stopped' if it died without a word); a run in `held`
    (held_runs: the committed tables hold it) counts as complete.  What is left is
    profiles.cost's default-throughput estimate of the runs not complete on `jobs` parallel
    jobs (core_hours, wall_hours, longest_run_hours), each resumed run counting what its
    checkpoint leaves (run_batch.checkpoint_share); None when every run is complete.

    Returns
    -------
    list of tuple
    """
    out = []
    for case in CASES:
        descs = [(d, P.validate(p)) for d, p in table_lines() if d.startswith(case + "_")]
        done, begun, left = 0, [], []
        for d, p in descs:
            status = "complete" if d in held else run_batch.line_status(folder, d, p)[0]
            if status == "complete":
                done += 1
                continue
            left.append((d, p))
            if status in ("missing", "unreadable"):
                continue
            r = results.read(os.path.join(folder, d + ".json"))[1] or {}    # {}: a live run that has written nothing yet
            if status == "incomplete" and r.get("status") == "running":
                status = "stopped"        # its process died without a word (a kill -9, a lost machine)
            strain = ((r.get("series") or {}).get("strain") or [0.0])[-1]
            begun.append((d, status, strain, p["strain_end"]))
        shares = [run_batch.checkpoint_share(folder, d, p) for d, p in left]
        cost = profiles.cost([p for _, p in left], jobs, None, "lebc", shares) if left else None
        out.append((case, done, len(descs), begun, cost))
    return out


def shear_throughput(r):
    """Particle-steps/s of a run's shear phase, from its result file: a complete run's own
    figure; a begun one's, its shear steps so far (gamma*t reached / (gamma dt)) over its wall
    time less the build and the packing; None when there is too little to tell (a minute).

    Returns
    -------
    float or None
    """
    cost = r.get("cost") or {}
    if r.get("status") == "complete":
        return cost.get("shear_particle_steps_per_s")
    try:
        steps = r["series"]["strain"][-1] / (r["params"]["gamma"] * r["derived"]["dt_s"])
        t = cost["wall_s"] - sum(cost.get("phases_s", {}).get(k, 0.0) for k in ("build", "pack"))
    except (KeyError, IndexError, TypeError):
        return None
    return r["params"]["N"] * steps / t if t > 60.0 and steps > 0 else None


def machine_speed(folder):
    """(median, n) over the runs in `folder` of shear_throughput / the default throughput of
    their contact law (profiles.DEFAULT_THROUGHPUT): how fast this machine runs them against
    the estimate's assumption; None without a run to tell.

    Returns
    -------
    (float, int) or None
    """
    ratios = []
    for _, r in _result_files(folder):
        rate, law = shear_throughput(r), (r.get("params") or {}).get("contact_law")
        if rate and law in profiles.DEFAULT_THROUGHPUT:
            ratios.append(rate / profiles.DEFAULT_THROUGHPUT[law])
    return (float(np.median(ratios)), len(ratios)) if ratios else None


def progress_lines(folder, held=(), jobs=2):
    """The Markdown lines of progress(): one bullet per case, saying how many of its
    complete runs the committed tables hold (`held`) and what is left, by the estimate and,
    where runs in `folder` show this machine's speed (machine_speed), at that speed.

    Returns
    -------
    list of str
    """
    lines = []
    speed = machine_speed(folder)
    for case, done, total, begun, cost in progress(folder, held, jobs):
        n_held = sum(d.startswith(case + "_") for d in held)
        what = ", ".join("%s %s at gamma*t %.2f of %g" % b for b in begun)
        state = "%d of %d runs complete" % (done, total) + (
            " (%s in the committed tables, not run again)" % ("all" if n_held == total else n_held) if n_held else "")
        lines.append("- %s (%s): %s%s%s" % (
            case, ", ".join("%s %g" % kv for kv in CASES[case].items()), state,
            "; begun: " + what if what else "",
            "; about %.3g core-hours left by the estimate, %s of wall time on %d parallel jobs"
            " (its longest run %s)%s" % (
                cost["core_hours"], profiles.duration(cost["wall_hours"]), jobs,
                profiles.duration(cost["longest_run_hours"]),
                "" if not speed else "; at the speed runs show on this machine (%.2f x the estimate's, median of"
                " %d), %.3g core-hours, %s (longest run %s)" % (
                    speed[0], speed[1], cost["core_hours"] / speed[0],
                    profiles.duration(cost["wall_hours"] / speed[0]),
                    profiles.duration(cost["longest_run_hours"] / speed[0]))) if cost else ""))
    return lines


def _values(series, d_m, kn):
    """(tau/sigma mean, se), (tau d/kn mean, se) of a (selected) series."""
    tau = -np.asarray(series["s_yz"], dtype=float)
    sig = np.asarray(series["s_zz"], dtype=float)
    mu = ratio_se(tau, sig)
    t = mean_se(tau * d_m / kn)
    return (mu["mean"], mu["se"]), (t["mean"], t["se"])


def variants(have, ref_name):
    """Every setting the runs of one case allow, as (setting, kind, run, selected series,
    wall_s, particle_steps): each run over its own window, and (ref_name not None) the
    reference's shorter windows (costing the fraction of the run they need) and sparser
    samplings.

    Returns
    -------
    iterator of tuple
    """
    def sel(series, ws, we):
        return fr.window_variant(series, ws, we, lambda s: s)

    for name, r in have.items():
        p = r["params"]
        yield (name, "quick" if candidate(name) else "run", r,
               sel(r["series"], p["window_start"], p["window_end"]), r["cost"]["wall_s"], r["cost"]["particle_steps"])
    if ref_name is None:
        return
    ref = have[ref_name]
    wall, ps = ref["cost"]["wall_s"], ref["cost"]["particle_steps"]
    for ws, we in WINDOWS:
        frac = we / ref["params"]["strain_end"]
        yield "%s_win%g-%g" % (ref_name, ws, we), "window", ref, sel(ref["series"], ws, we), wall * frac, ps * frac
    for k in SAMPLINGS:
        yield ("%s_sample%g" % (ref_name, k * ref["params"]["sample_strain"]), "sampling", ref,
               sel(fr.subsample(ref["series"], k), FINEST["window_start"], FINEST["window_end"]), wall, ps)


def estimated_wall_s(params):
    """The run's cost as studies/profiles.py estimates it from the default throughput (one
    core): the measured wall time over this is the estimate's error on this machine.

    Returns
    -------
    float
        s.
    """
    return profiles.cost([params], 1, bench_path=None)["core_hours"] * 3600.0


def measured_row(case, setting, kind, run, series, wall, psteps, folder):
    """A setting's measurement, before any comparison: tau/sigma and tau d/kn with their
    block SEs over the selected series, its cost (wall time, particle-steps, and the
    estimate scaled to the same fraction of the run) and where and when it was measured.

    Returns
    -------
    dict
    """
    (mu, mu_se), (t, t_se) = _values(series, run["derived"]["d_m"], run["derived"]["kn_target_N_m"])
    return {"case": case, "setting": setting, "kind": kind, "N": run["params"]["N"],
            "dt_frac": run["params"]["dt_frac"], "mu_app": mu, "mu_app_se": mu_se, "tau_dkn": t, "tau_dkn_se": t_se,
            "wall_s": wall, "particle_steps": psteps,
            "estimated_wall_s": estimated_wall_s(run["params"]) * (wall / run["cost"]["wall_s"]),
            "source": _shown(folder),
            **{col: run.get("provenance", {}).get(key, "unknown") for col, key in
               (("measured_utc", "written_utc"), ("yade_version", "yade_version"), ("git_revision", "git_revision"))}}


def analyse(folder, ref_dir=COMMITTED):
    """(frontier table, selected series, committed cases): one row per (case, setting) measured
    in `folder` (measured_row) or, failing that, held by the committed tables in ref_dir
    (committed(); ref_dir None: none; column committed_row says which), each compared with its
    case's reference (compare(); a case without a reference run comes uncompared); {case:
    (reference name, {setting: selected series})} of the cases whose reference run is in
    `folder`, for the internal-friction table; and the cases some of whose rows come from the
    committed tables.

    Returns
    -------
    (DataFrame, dict, list of str)
    """
    import pandas as pd
    res = _results(folder)
    old = committed(ref_dir)[0] if ref_dir else fr.as_frame([])
    rows, selected = [], {}
    for case in CASES:
        have = {k.split("_", 1)[1]: r for k, r in res.items() if k.startswith(case + "_")}
        held = set() if old.empty else set(old[(old.case == case) & (old.kind == "run")].setting)
        ref_name = finest(set(have) | held)
        var = list(variants(have, ref_name if ref_name in have else None))
        if ref_name in have:
            selected[case] = (ref_name, {v[0]: v[3] for v in var})
        rows += [measured_row(case, *v, folder) for v in var]
    df = fr.as_frame(rows).assign(committed_row=False)
    if not old.empty:
        fresh = set(zip(df.case, df.setting)) if not df.empty else set()
        old = old[[cs not in fresh for cs in zip(old.case, old.setting)]].assign(committed_row=True)
        df = pd.concat([d for d in (df, old) if not d.empty], ignore_index=True)
    if df.empty:
        return df, selected, []
    taken = [c for c in CASES if c in set(old.case)] if not old.empty else []
    return compare(df).sort_values("case", kind="stable").reset_index(drop=True), selected, taken


def mu_i_or_committed(df, selected, taken, ref_dir=COMMITTED):
    """mu_i_table(df, selected) when both cases of MU_I_PAIR have their reference run in
    results/ (`selected`); otherwise, when the committed tables hold rows of both (`taken`),
    their committed mu_i table, which a fresh reference of one case alone (a REMEASURE)
    does not replace; else an empty table.

    Returns
    -------
    DataFrame
    """
    mu_i = mu_i_table(df, selected)
    if mu_i.empty and set(MU_I_PAIR) <= set(taken) and not set(MU_I_PAIR) <= set(selected):
        mu_i = committed(ref_dir)[1]
    return mu_i


def profile_candidate():
    """The quick candidate that the quick profile (studies/profiles.py) runs, or None.

    Returns
    -------
    str or None
    """
    return next((c for c, q in QUICK_CANDIDATES.items() if q == profiles.PROFILES["quick"]["fixed"]), None)


def plot(df, rec, path):
    """Two log-log panels, error against wall time per case: tau/sigma (the error of one run,
    sqrt(bias^2 + se^2), with the Pareto front and the paper-equivalent bound 2 se_ref) and
    tau d/kn (the relative difference from the reference with its combined SE as a bar: the
    columns a committed row keeps).  Ringed: the paper_equivalent profile's setting (solid),
    and the case's own cheapest setting within the bound where that is another (dashed).  A
    quick candidate is one star at its seeds' rms difference from the reference and mean wall
    time (the error of a single run, as the quick pick weighs it), its seeds faint beside it.

    Returns
    -------
    None
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharex=True)
    marks = {"run": "o", "window": "s", "sampling": "^", "quick": "*"}
    own = dict(zip(rec["case"], rec["paper_equivalent"]))
    profile = dict(zip(rec["case"], rec["profile_paper_equivalent"]))
    rings = {"-": dict(s=160, lw=1.5, label="ringed: the paper_equivalent profile"),      # marker size, edge width
             "--": dict(s=260, lw=1.0, label="dashed ring: the case's own cheapest within the bound")}
    for k, (case, g) in enumerate(df.groupby("case")):
        color = "C%d" % k
        label = "%s: phi %.2f, mu_r %g, %g 1/s" % (case, CASES[case]["phi"], CASES[case]["mu_r"], CASES[case]["gamma"])
        g = g.assign(abs_rel_diff_tau_dkn=g.rel_diff_tau_dkn.abs())
        cands = quick_points(g).set_index("candidate").assign(pareto=lambda c: [
            bool(g[g.setting.map(candidate) == name].pareto.any()) for name in c.index])
        for ax, col, qcol in zip(axes, ("rms_error_mu_app", "abs_rel_diff_tau_dkn"), ("rms_error", "rms_rel_diff_tau_dkn")):
            for kind, sub in g.groupby("kind"):
                q = kind == "quick"
                ax.scatter(sub.wall_s, sub[col], marker=marks[kind], color=color, alpha=0.25 if q else 0.8,
                           s=14 if q else 22, label=label if kind == "run" and ax is axes[0] else None)
                if ax is axes[1] and not q:
                    ax.errorbar(sub.wall_s, sub[col], yerr=[np.minimum(sub.combined_rel_se_tau_dkn, 0.9 * sub[col]),
                                sub.combined_rel_se_tau_dkn], fmt="none", ecolor=color, alpha=0.35, lw=0.8)
            ax.scatter(cands.wall_s, cands[qcol], marker="*", s=90, color=color, edgecolors="k", lw=0.5)
            for cand, r in cands.iterrows():
                ax.annotate(cand, (r.wall_s, r[qcol]), fontsize=6, alpha=0.8, xytext=(-4, 4),
                            textcoords="offset points", ha="right")
            shown = [(profile.get(case), "-")] + ([(own.get(case), "--")] if own.get(case) != profile.get(case) else [])
            for setting, ls in shown:
                ring = g[g.setting == setting]
                ax.scatter(ring.wall_s, ring[col], s=rings[ls]["s"], lw=rings[ls]["lw"], facecolors="none",
                           edgecolors=color, linestyles=ls)
            for _, r in g[g.kind == "run"].iterrows():
                ax.annotate(r.setting, (r.wall_s, r[col]), fontsize=7, alpha=0.7, xytext=(3, 2),
                            textcoords="offset points")
        plain, qc = g[g.pareto & (g.kind != "quick")], cands[cands.pareto]
        front = sorted(zip(np.r_[plain.wall_s, qc.wall_s], np.r_[plain.rms_error_mu_app, qc.rms_error]))
        axes[0].plot([w for w, _ in front], [e for _, e in front], "-", color=color, lw=1,
                     marker=".", ms=5, mfc="k", mec="k")          # a front of one point shows too
        axes[0].axhline(2 * g["ref_se_mu_app"].iloc[0], color=color, ls=":", lw=0.9)
    for ax, lab in zip(axes, ("error of tau/sigma, sqrt(bias$^2$ + se$^2$)",
                              "|difference| of tau d/kn from the reference, relative")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the run (s, one core, two runs at a time)")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3, which="both")
    axes[0].set_title("tau/sigma: Pareto front (line, black dots), 2 se of the paper's setting (dotted)", fontsize=10)
    axes[1].set_title("tau d/kn, bars: combined SE", fontsize=10)
    handles = [plt.Line2D([], [], marker=m, ls="", color="0.4", label=k) for k, m in marks.items()]
    handles[-1].set_label("quick: a seed (faint), the rms of its seeds")
    handles += [axes[1].scatter([], [], facecolors="none", edgecolors="0.4", linestyles=ls, **style)
                for ls, style in rings.items()]
    leg = axes[0].legend(fontsize=7, loc="lower left")
    axes[0].add_artist(leg)
    axes[1].legend(handles=handles, fontsize=7, loc="lower left", title="setting kind", title_fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def main(argv=None):
    """The frontier's CLI: table, analyse.

    Returns
    -------
    int
        The exit code (1: no complete runs yet, 2: bad input).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    tp = sub.add_parser("table")
    tp.add_argument("path")
    tp.add_argument("--remeasure", nargs="?", const="1", default=None, metavar="RUNS",
                   help="list also runs the committed tables hold: all of them (no value, or 1), or those named"
                        " or matched (c1_fin,c1_q-*)")
    a_ = sub.add_parser("analyse")
    a_.add_argument("results")
    a_.add_argument("--out", default=None)
    a_.add_argument("--reference-out", default=None, help="also write the summary tables here (to commit)")
    a_.add_argument("--jobs", type=int, default=2, help="parallel jobs the progress's wall-time estimate assumes")
    a_.add_argument("--committed", default=COMMITTED,
                    help="take the cases without a reference run in RESULTS from the tables here (default %(default)s)")
    a = ap.parse_args(argv)
    if a.cmd == "table":
        try:
            write_table(a.path, a.remeasure)
        except ValueError as e:
            print("granshear: %s" % e, file=sys.stderr)
            return 2
        return 0
    out = a.out or os.path.join(a.results, "report")
    every, selected, taken = analyse(a.results, a.committed)
    if every.empty:
        print("granshear: no complete frontier runs in %s yet" % a.results)
        return 1
    t = fr.tables(every, profile_candidate(), DESIGN, mu_i=lambda df: mu_i_or_committed(df, selected, taken, a.committed))
    runs = every[every.kind.isin(["run", "quick"])]
    old = runs[runs.committed_row.astype(bool)]      # a committed row may name this very folder as its source
    prov = fr.provenance_text(
        datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"), a.results, len(runs) - len(old), REFERENCE_SEEDS,
        None if old.empty else dict(n=len(old), cases=taken, where=_shown(a.committed), when=_when(old.measured_utc)))
    held = held_runs(a.committed) if a.committed else set()
    costs = ["- %s: %s; %s" % (prof, profiles.format_cost(
        profiles.cost([P.validate(r) for r in profiles.lines(prof)], 2), profiles.measured_cost_ratio(prof, every)),
        fr.expected_error_text(prof, t.recommended)) for prof in ("paper", "paper_equivalent", "quick")]
    md = fr.page(t, DESIGN, prov, progress_lines(a.results, held, a.jobs), costs)
    for folder in [out] + ([a.reference_out] if a.reference_out else []):
        for name, table in (("frontier", every[CSV_COLS]), ("frontier_recommended", t.recommended),
                            ("frontier_mu_i", t.mu_i), ("frontier_quick", t.quick), ("frontier_rate", t.rate),
                            ("frontier_provisional", t.provisional)):
            write_csv(table, os.path.join(folder, name + ".csv"))
        write_atomic(os.path.join(folder, "frontier.md"), md)
    if not t.measured.empty:
        plot(t.measured, t.recommended, os.path.join(out, "frontier.png"))
    print(md)
    return 0


if __name__ == "__main__":
    cli.run(main)
