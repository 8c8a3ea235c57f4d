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
import datetime
import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path[:0] = [ROOT, HERE, os.path.join(ROOT, "yade_scripts")]

import numpy as np  # noqa: E402

import parameters as P  # noqa: E402
import profiles  # noqa: E402
import run_batch  # noqa: E402
from granshear_analysis import frontier as fr  # noqa: E402
from granshear_analysis.stats import mean_se, ratio_se, slope_two_series  # noqa: E402

CASES = {
    "c1": dict(mu_s=0.5, mu_r=0.1, phi=0.60, gamma=100.0),
    "c2": dict(mu_s=0.5, mu_r=0.1, phi=0.58, gamma=100.0),
    "c3": dict(mu_s=0.5, mu_r=0.0, phi=0.60, gamma=100.0),
    "c4": dict(mu_s=0.5, mu_r=0.1, phi=0.60, gamma=10.0),
}
FINEST = dict(profiles.PAPER_SETTING)      # the paper's setting: the reference of every case
# Quick-profile candidates: settings whose work per run (N x strain / dt_frac) is at most the
# first quick profile's (q-t3: 250 x 3 x 25), so that `make study` still takes minutes.  Each
# is run as a whole with QUICK_SEEDS seeds and compared with the finest reference only: a
# 250-particle run over a short window scatters from seed to seed more than its own block SE
# says, and the quick profile is the candidate whose single run is nearest the paper's setting.
QUICK_CANDIDATES = {
    "q-t3": dict(N=250, dt_frac=1.0 / 25.0, strain_end=3.0, window_start=1.5, window_end=3.0, sample_strain=0.01),
    "q-t6": dict(N=250, dt_frac=0.1, strain_end=6.0, window_start=3.0, window_end=6.0, sample_strain=0.01),
    "q-t7.5": dict(N=250, dt_frac=0.1, strain_end=7.5, window_start=3.0, window_end=7.5, sample_strain=0.01),
    "q-n500": dict(N=500, dt_frac=0.1, strain_end=3.0, window_start=1.5, window_end=3.0, sample_strain=0.01),
}
QUICK_SEEDS = (1, 2, 3, 4)
QUICK_FIRST = "q-t3"         # the quick profile until the candidates are measured
# More realizations of the reference (fin_seed2, ...): two c1_fin runs differing only at
# round-off (one resumed off its regular checkpoints) gave tau/sigma 0.429 and 0.453, 2.6
# combined block SEs apart, so the paper setting's uncertainty is measured from realizations
REFERENCE_SEEDS = (2, 3)
# per case: the reference first (the longest run, in one job slot), then (run_order) the
# settings of the profiles in use, then the quick candidates and the variants from the
# cheapest up (in the other slot), so a study cut short has a reference and the errors users
# meet rather than many variants and nothing to compare them with
RUN_VARIANTS = ([("fin", {})] +
                [(name if seed == 1 else "%s_seed%d" % (name, seed), dict(q) if seed == 1 else dict(q, seed=seed))
                 for name, q in QUICK_CANDIDATES.items() for seed in QUICK_SEEDS] +
                [("N250", dict(N=250)), ("N500", dict(N=500)), ("dt10", dict(dt_frac=0.1)),
                 ("dt15", dict(dt_frac=1.0 / 15.0)), ("N1000", dict(N=1000)), ("dt25", dict(dt_frac=0.04))] +
                [("fin_seed%d" % seed, dict(seed=seed)) for seed in REFERENCE_SEEDS])
WINDOWS = [(3.0, 6.0), (4.0, 8.0), (6.0, 9.0), (9.0, 12.0)]
SAMPLINGS = [2, 5, 10]
REFERENCE_ORDER = ["fin", "N1000", "dt25", "N500"]     # the finest first
MU_I_PAIR = ("c2", "c1")     # phi 0.58 and 0.60, same mu_s, mu_r, gamma: a two-point yield locus
RATE_PAIR = ("c4", "c1")     # gamma 10 and 100 1/s, same mu_s, mu_r, phi: the shear rate's effect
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


def candidate(setting):
    """The quick candidate a setting is a seed of ('q-t6_seed3' -> 'q-t6'), or None."""
    base = setting.split("_seed")[0]
    return base if base in QUICK_CANDIDATES else None


def is_realization(setting, ref_name):
    """True for the reference run itself and its other seeds ('fin', 'fin_seed2' of 'fin')."""
    return setting == ref_name or (isinstance(ref_name, str) and setting.startswith(ref_name + "_seed"))


def setting_group(setting):
    """The setting a run is a realization of: a quick candidate of its seeds, 'fin' of the
    reference's seeds, else the setting itself."""
    return candidate(setting) or ("fin" if is_realization(setting, "fin") else setting)


def setting_overrides(name):
    """The parameters a setting of the table changes from FINEST: a run variant ('dt10',
    'N250', ...), a window of the reference ('fin_win6-9': a run to 9 averaged over 6..9) or
    a sampling ('fin_sample0.05')."""
    variants = dict(RUN_VARIANTS)
    if name in variants:
        return dict(variants[name])
    base, _, what = name.partition("_")
    over = dict(variants.get(base, {}))
    if what.startswith("win"):
        ws, we = (float(x) for x in what[3:].split("-"))
        over.update(window_start=ws, window_end=we, strain_end=we)
    elif what.startswith("sample"):
        over.update(sample_strain=float(what[6:]))
    else:
        raise ValueError("setting %r: not a frontier setting" % name)
    return over


def _fixed(name):
    """The settings a run variant fixes, its seed left out."""
    return {k: v for k, v in dict(FINEST, **setting_overrides(name)).items() if k != "seed"}


def in_use(name):
    """True for a run variant that the quick or the paper_equivalent profile runs (any seed)."""
    return any(_fixed(name) == profiles.PROFILES[prof]["fixed"] for prof in ("quick", "paper_equivalent"))


def profile_setting(profile):
    """The run variant (seed 1) whose settings are the profile's ('dt15' for paper_equivalent), or None."""
    return next((n for n, _ in RUN_VARIANTS if "_seed" not in n and _fixed(n) == profiles.PROFILES[profile]["fixed"]),
                None)


def run_order():
    """The run variants in the order a case runs them: the reference, then the settings of
    the profiles in use (the errors users meet first), then the rest as RUN_VARIANTS lists
    them.  A case as costly as the 10 1/s one (about 50 core-hours, several sessions) thus
    measures what matters first."""
    rest = RUN_VARIANTS[1:]
    return RUN_VARIANTS[:1] + [v for v in rest if in_use(v[0])] + [v for v in rest if not in_use(v[0])]


def table_lines():
    """(description, params) of every run, cheapest cases first, each case in run_order()."""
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
    those that name none)."""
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
    `remeasure` names (remeasured())."""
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
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path + ".tmp", "w") as f:
        f.write("# granshear error-against-run-time study (studies/frontier.py); one line per run\n")
        f.write(" ".join(["description"] + cols) + "\n")
        for desc, p in rows:
            f.write(" ".join([desc] + [repr(p[c]) for c in cols]) + "\n")
    os.replace(path + ".tmp", path)
    print("wrote %s (%d lines)" % (path, len(rows)))


def _result_files(folder):
    """(description, result dict) of every readable result file in `folder`, any status: not
    checkpoints, nor the temporary files a live run writes and renames over its result
    (harness.write_json_atomic), which may be half written or gone by the time they are read."""
    for f in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        if not f.endswith(".json") or ".ckpt" in f or f.startswith(".tmp-"):
            continue
        try:
            with open(os.path.join(folder, f)) as fh:
                yield f[:-5], json.load(fh)
        except (OSError, ValueError):
            continue


def _results(folder):
    """{description: result dict} of the complete runs."""
    return {d: r for d, r in _result_files(folder) if r.get("status") == "complete"}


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
    NaN.  Rows of a case whose reference run is not measured yet have no reference."""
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
    whose N or dt_frac is not its setting's any more (RUN_VARIANTS changed) holds nothing."""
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
    held_runs(ref_dir), if the caller has it)."""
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
    checkpoint leaves (run_batch.checkpoint_share); None when every run is complete."""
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
            try:
                with open(os.path.join(folder, d + ".json")) as f:
                    r = json.load(f)
            except (OSError, ValueError):
                r = {}                    # a live run that has written nothing yet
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
    time less the build and the packing; None when there is too little to tell (a minute)."""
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
    the estimate's assumption; None without a run to tell."""
    ratios = []
    for _, r in _result_files(folder):
        rate, law = shear_throughput(r), (r.get("params") or {}).get("contact_law")
        if rate and law in profiles.DEFAULT_THROUGHPUT:
            ratios.append(rate / profiles.DEFAULT_THROUGHPUT[law])
    return (float(np.median(ratios)), len(ratios)) if ratios else None


def progress_lines(folder, held=(), jobs=2):
    """The Markdown lines of progress(): one bullet per case, saying how many of its
    complete runs the committed tables hold (`held`) and what is left, by the estimate and,
    where runs in `folder` show this machine's speed (machine_speed), at that speed."""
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
    samplings."""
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
    core): the measured wall time over this is the estimate's error on this machine."""
    return profiles.cost([params], 1, bench_path=None)["core_hours"] * 3600.0


def finest(names):
    """The reference a case's runs allow: the first of REFERENCE_ORDER among `names`, or None."""
    return next((n for n in REFERENCE_ORDER if n in names), None)


def measured_row(case, setting, kind, run, series, wall, psteps, folder):
    """A setting's measurement, before any comparison: tau/sigma and tau d/kn with their
    block SEs over the selected series, its cost (wall time, particle-steps, and the
    estimate scaled to the same fraction of the run) and where and when it was measured."""
    (mu, mu_se), (t, t_se) = _values(series, run["derived"]["d_m"], run["derived"]["kn_target_N_m"])
    return {"case": case, "setting": setting, "kind": kind, "N": run["params"]["N"],
            "dt_frac": run["params"]["dt_frac"], "mu_app": mu, "mu_app_se": mu_se, "tau_dkn": t, "tau_dkn_se": t_se,
            "wall_s": wall, "particle_steps": psteps,
            "estimated_wall_s": estimated_wall_s(run["params"]) * (wall / run["cost"]["wall_s"]),
            "source": _shown(folder),
            **{col: run.get("provenance", {}).get(key, "unknown") for col, key in
               (("measured_utc", "written_utc"), ("yade_version", "yade_version"), ("git_revision", "git_revision"))}}


def compare(df):
    """Every row against its case's reference, the finest setting of REFERENCE_ORDER among
    the case's runs: diff = x - x_ref, rel = diff / x_ref and |diff| / sqrt(se^2 + se_ref^2)
    (granshear_analysis.frontier.errors) for tau/sigma and tau d/kn, the combined SEs, and the
    error a user of the setting makes in one run, its bias and its noise: sqrt(diff^2 + se^2).
    The reference's value is the mean of its realizations (the run and its REFERENCE_SEEDS
    measured, fin_seed2, ...; ref_runs of them) with the SE of that mean (ref_mean_se_*); a
    realization itself is compared with the mean of the others (its diff_mu_app; ref_mu_app is
    the mean of all), and
    ref_se_mu_app, the bound's unit, is the uncertainty of one run of it
    (granshear_analysis.frontier.reference_value: its block SE while it has one realization).
    One setting at a time: a run is compared only if it differs from the reference in at most
    one of N and dt (a cut-short study may lack 'fin'), a quick candidate (compared as a
    whole) only with 'fin'.  Rows without tau_dkn (committed before 2026-12-15) keep their
    tau d/kn differences.  A case without a reference run keeps its rows, uncompared
    (reference NaN), until one is measured.  Pareto front per compared case."""
    out = df.copy()
    for c in CSV_COLS:
        if c not in out.columns:
            out[c] = math.nan
    out["reference"], out["pareto"] = out["reference"].astype(object), False
    for case, g in out.groupby("case"):
        ref_name = finest(set(g.setting[g.kind == "run"]))
        if ref_name is None:
            out.loc[g.index, "reference"] = math.nan
            continue
        ref = g[g.setting == ref_name].iloc[0]
        reals = g[(g.kind == "run") & [is_realization(st, ref_name) for st in g.setting]]
        mu_all, mu_all_se, mu_run_se = fr.reference_value(reals.mu_app, reals.mu_app_se)
        t_reals = reals[np.isfinite(reals.tau_dkn.astype(float))]
        t_all, t_all_se, _ = fr.reference_value(t_reals.tau_dkn, t_reals.tau_dkn_se) if len(t_reals) else \
            (math.nan,) * 3
        for i, r in g.iterrows():
            if r.kind == "quick":
                ok = ref_name == "fin"
            else:
                ok = (r.N != ref.N) + (r.dt_frac != ref.dt_frac) <= 1
            mu_ref, mu_ref_se = mu_all, mu_all_se
            others = reals[reals.setting != r.setting]
            if r.setting in set(reals.setting) and len(others):
                # a realization against the mean of the others, never against a mean holding itself
                mu_ref, mu_ref_se, _ = fr.reference_value(others.mu_app, others.mu_app_se)
            dm, rel, nse = fr.errors(r.mu_app, r.mu_app_se, mu_ref, mu_ref_se) if ok else (math.nan,) * 3
            new = {"reference": ref_name, "diff_mu_app": dm, "rel_diff_mu_app": rel, "diff_mu_app_in_se": nse,
                   "combined_se_mu_app": math.hypot(r.mu_app_se, mu_ref_se), "ref_se_mu_app": mu_run_se,
                   "ref_mu_app": mu_all, "ref_mean_se_mu_app": mu_all_se, "ref_runs": len(reals),
                   "rms_error_mu_app": math.hypot(dm, r.mu_app_se)}
            t_ref, t_ref_se = t_all, t_all_se
            t_others = t_reals[t_reals.setting != r.setting]
            if r.setting in set(t_reals.setting) and len(t_others):
                t_ref, t_ref_se, _ = fr.reference_value(t_others.tau_dkn, t_others.tau_dkn_se)
            if math.isfinite(r.tau_dkn) and math.isfinite(t_ref):
                _, relt, nset = fr.errors(r.tau_dkn, r.tau_dkn_se, t_ref, t_ref_se) if ok else (math.nan,) * 3
                new.update(rel_diff_tau_dkn=relt, diff_tau_dkn_in_se=nset,
                           combined_rel_se_tau_dkn=math.hypot(r.tau_dkn_se, t_ref_se) / t_ref,
                           rms_rel_error_tau_dkn=math.hypot(relt, r.tau_dkn_se / t_ref))
            for c, v in new.items():
                out.at[i, c] = v
        out.loc[g.index, "pareto"] = pareto(out.loc[g.index])
    return out


def pareto(rows):
    """Per row of one case: on the Pareto front of error against wall time?  A run, window
    or sampling is a point of its own (rms_error_mu_app); a quick candidate is one point, its
    seeds' rms difference at their mean wall time (quick_table), and all its seeds share
    its answer."""
    plain, qt = rows[rows.kind != "quick"], quick_points(rows)
    on = fr.pareto_front(np.r_[plain.wall_s, qt.wall_s], np.r_[plain.rms_error_mu_app, qt.rms_error])
    flag, by_candidate = dict(zip(plain.index, on[:len(plain)])), dict(zip(qt.candidate, on[len(plain):]))
    return [bool(flag[i] if k != "quick" else by_candidate.get(candidate(st), False))
            for i, k, st in zip(rows.index, rows.kind, rows.setting)]


def analyse(folder, ref_dir=COMMITTED):
    """(frontier table, selected series, committed cases): one row per (case, setting) measured
    in `folder` (measured_row) or, failing that, held by the committed tables in ref_dir
    (committed(); ref_dir None: none; column committed_row says which), each compared with its
    case's reference (compare(); a case without a reference run comes uncompared); {case:
    (reference name, {setting: selected series})} of the cases whose reference run is in
    `folder`, for the internal-friction table; and the cases some of whose rows come from the
    committed tables."""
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


def mu_i_table(df, selected):
    """The internal friction coefficient mu_i of each setting that both cases of MU_I_PAIR
    have (the slope of the two-point yield locus tau against sigma, phi 0.58 and 0.60 at
    the same mu_s, mu_r and gamma), against the reference's: a setting compared in both
    cases (finite diff_mu_app) with the same reference.  Cost: both runs."""
    a, b = MU_I_PAIR
    if a not in selected or b not in selected or selected[a][0] != selected[b][0]:
        return fr.as_frame([])
    ref_name = selected[a][0]

    def mu_i(setting):
        sa, sb = selected[a][1][setting], selected[b][1][setting]
        return slope_two_series(-np.asarray(sa["s_yz"]), sa["s_zz"], -np.asarray(sb["s_yz"]), sb["s_zz"])

    ref = mu_i(ref_name)
    ga, gb = (df[df.case == c].set_index("setting") for c in (a, b))
    rows = []
    for setting in ga.index.intersection(gb.index):
        if setting != ref_name and not (math.isfinite(ga.at[setting, "diff_mu_app"]) and
                                        math.isfinite(gb.at[setting, "diff_mu_app"])):
            continue
        m = mu_i(setting)
        diff, rel, nse = fr.errors(m["mean"], m["se"], ref["mean"], ref["se"])
        rows.append({"cases": "%s+%s" % (a, b), "setting": setting, "kind": ga.at[setting, "kind"],
                     "reference": ref_name, "mu_i": m["mean"], "mu_i_se": m["se"], "diff_mu_i": diff,
                     "rel_diff_mu_i": rel, "diff_mu_i_in_se": nse,
                     "wall_s": ga.at[setting, "wall_s"] + gb.at[setting, "wall_s"]})
    return fr.as_frame(rows).sort_values("wall_s").reset_index(drop=True) if rows else fr.as_frame([])


def mu_i_or_committed(df, selected, taken, ref_dir=COMMITTED):
    """mu_i_table(df, selected) when both cases of MU_I_PAIR have their reference run in
    results/ (`selected`); otherwise, when the committed tables hold rows of both (`taken`),
    their committed mu_i table, which a fresh reference of one case alone (a REMEASURE)
    does not replace; else an empty table."""
    mu_i = mu_i_table(df, selected)
    if mu_i.empty and set(MU_I_PAIR) <= set(taken) and not set(MU_I_PAIR) <= set(selected):
        mu_i = committed(ref_dir)[1]
    return mu_i


def _mean_se_over_runs(values, ses):
    """(mean, SE) of one setting's runs: a single run's own block SE; over seeds, their
    standard deviation / sqrt(n), since a run's block SE understates the scatter from seed
    to seed (quick_table, seed_sd_over_se)."""
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return float(v[0]), float(np.asarray(ses, dtype=float)[0])
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size))


def rate_table(every):
    """The shear rate's effect, setting by setting, whether compared with a reference or not:
    for each setting that both cases of RATE_PAIR (the slow case first) have, a quick
    candidate taken over its seeds, tau/sigma of the slow case minus the fast one's,
    diff = x_slow - x_fast with SE sqrt(se_slow^2 + se_fast^2) (each from
    _mean_se_over_runs), and tau d/kn's ratio r - 1 = t_slow/t_fast - 1 with SE
    r sqrt((se_slow/t_slow)^2 + (se_fast/t_fast)^2) (NaN where a case's rows lack tau d/kn)."""
    slow, fast = RATE_PAIR
    if every.empty:
        return fr.as_frame([])
    pair = every[every.case.isin(RATE_PAIR)]
    rows = []
    for setting, g in pair.groupby(pair.setting.map(setting_group), sort=False):
        gs, gf = g[g.case == slow], g[g.case == fast]
        if gs.empty or gf.empty:
            continue
        (ms, ss), (mf, sf) = (_mean_se_over_runs(x["mu_app"], x["mu_app_se"]) for x in (gs, gf))
        (ts, tss), (tf, tsf) = (_mean_se_over_runs(x["tau_dkn"], x["tau_dkn_se"]) if "tau_dkn" in x else
                                (math.nan, math.nan) for x in (gs, gf))
        diff, _, nse = fr.errors(ms, ss, mf, sf)
        r = ts / tf if tf else math.nan
        rows.append({"setting": setting, "kind": gs.kind.iloc[0], "runs_slow": len(gs), "runs_fast": len(gf),
                     "mu_app_slow": ms, "mu_app_fast": mf, "diff_mu_app": diff, "diff_mu_app_se": math.hypot(ss, sf),
                     "diff_mu_app_in_se": nse, "tau_dkn_slow": ts, "tau_dkn_fast": tf, "rel_diff_tau_dkn": r - 1,
                     "rel_diff_tau_dkn_se": r * math.hypot(tss / ts, tsf / tf) if ts else math.nan})
    return fr.as_frame(rows)


def rate_lines(rt):
    """The Markdown section of rate_table(rt)."""
    slow, fast = (CASES[c] for c in RATE_PAIR)
    head = ["## The shear rate (%s against %s)" % RATE_PAIR, "",
            "%s (gamma %g 1/s) minus %s (gamma %g 1/s), both mu_s %g, mu_r %g, phi %.2f, per setting both have"
            " (rate_table: over the seeds of a quick candidate, their SE from the seed scatter)."
            % (RATE_PAIR[0], slow["gamma"], RATE_PAIR[1], fast["gamma"], slow["mu_s"], slow["mu_r"], slow["phi"]), ""]
    if rt.empty:
        return head + ["No setting measured in both yet."]
    out = int((rt.diff_mu_app_in_se > 2).sum())
    shown = [c for c in rt.columns if rt[c].notna().any()]
    return head + ["tau/sigma: %d of %d settings differ by more than 2 SE (settings share runs: the window and"
                   " sampling variants are the reference run's).%s" % (out, len(rt), "" if "rel_diff_tau_dkn" in shown else
                   "  tau d/kn: not comparable yet, the rows of one case lack it (committed 2026-12-13 and before).")
                   , "", fr.table_markdown(rt, shown)]


def provisional_table(every):
    """The cases without a reference run (every row uncompared), against their run of the
    paper_equivalent profile's setting instead (the proxy, profile_setting): per setting
    (a quick candidate over its seeds, _mean_se_over_runs), tau/sigma minus the proxy's with
    the combined SE, a single run's rms difference sqrt(mean (x_i - x_proxy)^2) and tau d/kn's
    ratio - 1.  Provisional: the proxy carries its own error from the reference (measured
    in the other cases: proxy_check) and one realization's noise."""
    proxy = profile_setting("paper_equivalent")
    rows = []
    for case, g in (every.groupby("case") if proxy and not every.empty else ()):
        if g.reference.notna().any() or not (g.setting == proxy).any():
            continue
        p = g[g.setting == proxy].iloc[0]
        rest = g[g.setting != proxy]
        for setting, x in rest.groupby(rest.setting.map(setting_group), sort=False):
            m, se = _mean_se_over_runs(x.mu_app, x.mu_app_se)
            diff, _, nse = fr.errors(m, se, p.mu_app, p.mu_app_se)
            t = _mean_se_over_runs(x.tau_dkn, x.tau_dkn_se)[0]
            rows.append({"case": case, "setting": setting, "kind": x.kind.iloc[0], "runs": len(x), "proxy": proxy,
                         "mu_app": m, "mu_app_proxy": p.mu_app, "diff_mu_app": diff,
                         "diff_mu_app_se": math.hypot(se, p.mu_app_se), "diff_mu_app_in_se": nse,
                         "rms_error_mu_app": math.sqrt(float(((x.mu_app - p.mu_app) ** 2).mean())),
                         "rel_diff_tau_dkn": t / p.tau_dkn - 1.0, "wall_s": float(x.wall_s.mean())})
    return fr.as_frame(rows)


def proxy_check(df):
    """How far the proxy of provisional_table is from the reference where both are measured:
    (case, diff_mu_app, diff_mu_app_in_se) of its compared rows."""
    proxy = profile_setting("paper_equivalent")
    r = df[(df.setting == proxy) & df.diff_mu_app.notna()] if not df.empty else df
    return list(zip(r.case, r.diff_mu_app, r.diff_mu_app_in_se)) if len(r) else []


def provisional_lines(pt, df):
    """The Markdown section of provisional_table(pt), with proxy_check(df)."""
    if pt.empty:
        return []
    check = ", ".join("%s %+.4f (%.1f SE)" % c for c in proxy_check(df))
    return ["## Cases without their reference run: against the paper-equivalent run (provisional)", "",
            "Case %s has no reference run yet; its settings are set here against its run of the paper_equivalent"
            " profile's setting (%s), which differs from the reference by %s where both are measured.  A quick"
            " candidate is taken over its seeds (SE from their scatter); rms_error_mu_app: a single run's rms"
            " difference from the proxy." % (", ".join(sorted(set(pt.case))), pt.proxy.iloc[0],
                                             check or "(not measured)"),
            "", fr.table_markdown(pt, [c for c in pt.columns if c != "proxy"])]


def quick_points(rows):
    """quick_table(rows), with its candidate, wall_s, rms_error and rms_rel_diff_tau_dkn
    columns also when no candidate is compared: one point per candidate."""
    qt = quick_table(rows)
    return qt if not qt.empty else fr.as_frame(
        {"candidate": [], "wall_s": [], "rms_error": [], "rms_rel_diff_tau_dkn": []})


def quick_table(df):
    """Per (case, quick candidate): its seeds' tau/sigma against the finest reference: the
    mean difference (bias) with its SE (seed scatter / sqrt(n) and the reference's SE; with one
    seed, the run's own block SE and the reference's, which understate the scatter), the
    seed-to-seed standard deviation, and the rms error of a single run, sqrt(mean (x_i - ref)^2),
    which holds the bias, the scatter and the reference's own noise (rms_rel_diff_tau_dkn: the
    same of tau d/kn, relative); cost per run.  Whether a
    run's block SE tells its scatter: seed_sd_over_se (tau/sigma) and tau_dkn_sd_over_se
    (tau d/kn), the seeds' standard deviation over their mean block SE (NaN where the rows
    lack tau_dkn: committed before 2026-12-15)."""
    q = df[(df.kind == "quick") & df["diff_mu_app"].notna()]
    rows = []
    for (case, cand), g in q.groupby([q.case, q.setting.map(candidate)]):
        n = len(g)
        sd = float(g["mu_app"].std(ddof=1)) if n > 1 else math.nan
        ref_se, ref = g["ref_mean_se_mu_app"].iloc[0], (g["mu_app"] - g["diff_mu_app"]).iloc[0]
        bias = float(g["diff_mu_app"].mean())
        bias_se = math.hypot(_mean_se_over_runs(g["mu_app"], g["mu_app_se"])[1], ref_se)
        rows.append({"case": case, "candidate": cand, "seeds": n, "mu_app_mean": float(g["mu_app"].mean()),
                     "bias": bias, "bias_se": bias_se,
                     "rel_bias": bias / ref, "seed_sd": sd,
                     "seed_sd_over_se": sd / float(g["mu_app_se"].mean()) if n > 1 else math.nan,
                     "tau_dkn_sd_over_se": (float(g["tau_dkn"].std(ddof=1)) / float(g["tau_dkn_se"].mean())
                                            if n > 1 and "tau_dkn" in g else math.nan),
                     "rms_error": math.sqrt(float((g["diff_mu_app"] ** 2).mean())),
                     "rms_rel_diff_tau_dkn": (math.sqrt(float((g["rel_diff_tau_dkn"] ** 2).mean()))
                                              if "rel_diff_tau_dkn" in g else math.nan),
                     "wall_s": float(g["wall_s"].mean()), "particle_steps": float(g["particle_steps"].mean())})
    return fr.as_frame(rows)


def profile_candidate():
    """The quick candidate that the quick profile (studies/profiles.py) runs, or None."""
    return next((c for c, q in QUICK_CANDIDATES.items() if q == profiles.PROFILES["quick"]["fixed"]), None)


def recommend_quick(qt, min_seeds=2):
    """The quick profile's candidate: over the cases in which every candidate has at least
    `min_seeds` seeds, the one whose worst rms error of a single run is least.  None while no
    case has them all."""
    if qt.empty:
        return None
    ok = qt[qt.seeds >= min_seeds]
    full = [c for c, g in ok.groupby("case") if set(g.candidate) == set(QUICK_CANDIDATES)]
    if not full:
        return None
    worst = ok[ok.case.isin(full)].groupby("candidate")["rms_error"].max()
    return worst.idxmin()


def equivalence_candidates(df):
    """The rows that may be a paper-equivalent setting: runs, windows and samplings compared
    with their case's reference, the reference's realizations and the quick candidates left out."""
    other = [not is_realization(st, ref) for st, ref in zip(df.setting, df.reference)]
    return df[df.kind.isin(["run", "window", "sampling"]) & df["diff_mu_app"].notna() & other]


def paper_equivalent_all_cases(df):
    """The setting for the paper_equivalent profile: of the settings measured (and compared)
    in every case, the cheapest (summed wall time) whose error sqrt(diff^2 + se^2) is within
    2 se_ref in each case; None if none is."""
    cand = equivalence_candidates(df)
    ok = cand.assign(inside=cand["rms_error_mu_app"] <= 2 * cand["ref_se_mu_app"])
    ncases = df.case.nunique()
    g = ok.groupby("setting").agg(cases=("case", "nunique"), inside=("inside", "all"), wall_s=("wall_s", "sum"))
    g = g[(g.cases == ncases) & g.inside]
    return g["wall_s"].idxmin() if len(g) else None


def recommend(df, quick=None):
    """Per case: the paper-equivalent setting of the case, the cheapest setting (a run, a shorter window
    of the reference or a sparser sampling) whose error in tau/sigma stays within the
    statistical uncertainty of the paper's setting at 95 %: its measured difference from the
    reference and its own standard error together, sqrt(diff^2 + se^2), at most twice the
    reference's standard error (so a noisy setting cannot pass by a lucky mean); the
    paper_equivalent profile's setting (within the bound in every case) and its error; and the
    measured error of the quick profile's candidate `quick` (default: the recommended one, else
    the first quick profile's), over its seeds."""
    qt = quick_table(df)
    quick = quick or recommend_quick(qt) or QUICK_FIRST
    pe_all = paper_equivalent_all_cases(df)
    out = []
    for case, g in df.groupby("case"):
        ref_se = g["ref_se_mu_app"].iloc[0]
        pe = fr.select_cheapest(equivalence_candidates(g), 2 * ref_se, error_col="rms_error_mu_app")
        q = qt[(qt.case == case) & (qt.candidate == quick)] if not qt.empty else qt
        q = q.iloc[0] if len(q) else None
        ref_row = g[g.setting == g["reference"].iloc[0]]
        out.append({"case": case, "reference": g["reference"].iloc[0], "reference_runs": int(g["ref_runs"].iloc[0]),
                    "reference_mu_app": g["ref_mu_app"].iloc[0], "reference_se": ref_se,
                    "reference_wall_s": ref_row["wall_s"].iloc[0] if len(ref_row) else math.nan,
                    "paper_equivalent": pe["setting"] if pe is not None else "none measured",
                    "paper_equivalent_error": pe["diff_mu_app"] if pe is not None else math.nan,
                    "paper_equivalent_wall_s": pe["wall_s"] if pe is not None else math.nan,
                    "profile_paper_equivalent": pe_all or "none measured",
                    "profile_paper_equivalent_error": (g[g.setting == pe_all]["diff_mu_app"].iloc[0]
                                                       if pe_all else math.nan),
                    "quick_setting": quick,
                    "quick_seeds": q["seeds"] if q is not None else 0,
                    "quick_error": q["bias"] if q is not None else math.nan,
                    "quick_error_se": q["bias_se"] if q is not None else math.nan,
                    "quick_rel_error": q["rel_bias"] if q is not None else math.nan,
                    "quick_rms_error": q["rms_error"] if q is not None else math.nan,
                    "quick_wall_s": q["wall_s"] if q is not None else math.nan})
    return fr.as_frame(out)


def plot(df, rec, path):
    """Two log-log panels, error against wall time per case: tau/sigma (the error of one run,
    sqrt(bias^2 + se^2), with the Pareto front and the paper-equivalent bound 2 se_ref) and
    tau d/kn (the relative difference from the reference with its combined SE as a bar: the
    columns a committed row keeps).  Ringed: the paper_equivalent profile's setting (solid),
    and the case's own cheapest setting within the bound where that is another (dashed).  A
    quick candidate is one star at its seeds' rms difference from the reference and mean wall
    time (the error of a single run, as the quick pick weighs it), its seeds faint beside it."""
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
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("table")
    t.add_argument("path")
    t.add_argument("--remeasure", nargs="?", const="1", default=None, metavar="RUNS",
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
    os.makedirs(out, exist_ok=True)
    every, selected, taken = analyse(a.results, a.committed)
    if every.empty:
        print("granshear: no complete frontier runs in %s yet" % a.results)
        return 1
    df, pending = every[every.reference.notna()], every[every.reference.isna()]
    qt = quick_table(df)
    best, current = recommend_quick(qt), profile_candidate()
    rec = recommend(df, quick=current)
    if not qt.empty:
        qt = qt.assign(recommended=qt.candidate == best, profile=qt.candidate == current)
    mu_i = mu_i_or_committed(df, selected, taken, a.committed)
    stamp = datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC")
    runs = every[every.kind.isin(["run", "quick"])]
    old = runs[runs.committed_row.astype(bool)]      # a committed row may name this very folder as its source
    prov = ("Measured by studies/frontier.py on this machine (2 vCPU, YADE 2023.02a, two runs at a time), %s,"
            " from %d complete runs in %s%s.  Reference per case: the finest setting that exists (column"
            " reference), the mean of its realizations (ref_runs: the run and its other seeds measured, %s);"
            " ref_se_mu_app, the bound's unit, is the uncertainty of one run of it, the larger of the"
            " realizations' sd and their mean block SE (the block SE while there is one).  estimated_wall_s:"
            " what studies/profiles.py estimates from its default throughput; frontier.csv also gives each"
            " row's source, measured_utc and git_revision." %
            (stamp, len(runs) - len(old), a.results,
             "" if old.empty else "; %d runs of cases %s from the committed tables (%s, measured %s), not rerun" % (
                 len(old), ", ".join(taken), _shown(a.committed), _when(old.measured_utc)),
             ", ".join("fin_seed%d" % k for k in REFERENCE_SEEDS)))
    held = held_runs(a.committed) if a.committed else set()
    md = ["# Error against run time", "", prov, "", "## Progress of the study", ""] + progress_lines(a.results, held, a.jobs)
    if not pending.empty:
        md += ["", "Measured, awaiting their case's reference run (not compared yet; frontier.csv keeps them):", "",
               fr.table_markdown(pending, ["case", "setting", "kind", "N", "dt_frac", "mu_app", "mu_app_se",
                                           "tau_dkn", "tau_dkn_se", "wall_s", "measured_utc"])]
    md += [
          "", "A case enters the tables below once one of its reference runs (%s, the finest first) is"
          " complete." % ", ".join(REFERENCE_ORDER), "",
          "## Measured settings", "", fr.table_markdown(df, TABLE_COLS), "", "## Recommended settings", "",
          fr.table_markdown(rec, list(rec.columns)), "",
          "Criterion: paper-equivalent = the cheapest setting with sqrt(diff^2 + se^2) <= 2 se_ref in tau/sigma;"
          " the profile's (profile_paper_equivalent) is the cheapest within that bound in every case."
          "  The quick_* columns are the quick profile's own setting (%s), run and compared as a whole." % current,
          "", "## Quick-profile candidates", "",
          "Settings of at most the first quick profile's work per run, %d seeds each, against the finest"
          " reference; rms_error = the rms difference of a single run from the reference.  Recommended (least"
          " worst-case rms_error over the cases where every candidate has 2 seeds or more): **%s**; the quick"
          " profile is %s." % (len(QUICK_SEEDS), best or "not yet (too few seeds measured)", current), "",
          fr.table_markdown(qt, list(qt.columns)) if not qt.empty else "No candidate measured yet.", "",
          "## Internal friction mu_i (%s)" % "+".join(MU_I_PAIR), ""]
    md += ([("Slope of the two-point yield locus tau against sigma through cases %s (phi %s), per setting both"
             " cases have; SE by the delta method within each run (granshear_analysis.stats.slope_two_series)."
             % (" and ".join(MU_I_PAIR), " and ".join("%.2f" % CASES[c]["phi"] for c in MU_I_PAIR))), "",
            fr.table_markdown(mu_i, list(mu_i.columns))] if not mu_i.empty else
           ["Not measured yet: needs the same reference setting in both cases %s." % " and ".join(MU_I_PAIR)])
    rate = rate_table(every)
    md += [""] + rate_lines(rate)
    provisional = provisional_table(every)
    md += ([""] + provisional_lines(provisional, df)) if not provisional.empty else []
    md += ["", "## What the profiles cost on this machine (make cost)", ""]
    md += ["- %s: %s; %s" % (prof, profiles.format_cost(
        profiles.cost([P.validate(r) for r in profiles.lines(prof)], 2), profiles.measured_cost_ratio(prof, every)),
        fr.expected_error_text(prof, rec)) for prof in ("paper", "paper_equivalent", "quick")] + [""]
    for folder in [out] + ([a.reference_out] if a.reference_out else []):
        os.makedirs(folder, exist_ok=True)
        every[CSV_COLS].to_csv(os.path.join(folder, "frontier.csv"), index=False)
        rec.to_csv(os.path.join(folder, "frontier_recommended.csv"), index=False)
        mu_i.to_csv(os.path.join(folder, "frontier_mu_i.csv"), index=False)
        qt.to_csv(os.path.join(folder, "frontier_quick.csv"), index=False)
        rate.to_csv(os.path.join(folder, "frontier_rate.csv"), index=False)
        provisional.to_csv(os.path.join(folder, "frontier_provisional.csv"), index=False)
        with open(os.path.join(folder, "frontier.md"), "w") as f:
            f.write("\n".join(md))
    if not df.empty:
        plot(df, rec, os.path.join(out, "frontier.png"))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
