"""Run a study table through yade-batch, and say honestly what came of every line.

    /usr/bin/python3 studies/run_batch.py TABLE RESULTS_DIR [--jobs 2] [--scene SCRIPT]
                                          [--summary-only] [--dry-run]

1. Every line of TABLE is validated (yade_scripts/parameters.py); one bad line refuses the
   whole batch before the first job starts.
2. Each line's result file RESULTS_DIR/<description>.json is read: complete lines are
   skipped, so rerunning runs only what is missing, failed, incomplete, interrupted (it
   resumes from its checkpoint) or stale (made with
   other parameters than the line's, e.g. after a profile changed).
3. The estimated cost of what will run is printed (steps x N over the measured throughput).
4. yade-batch runs the remaining lines (--lines), one thread per job, logs in
   RESULTS_DIR/logs (created first: a missing log folder makes yade-batch hang).
5. yade-batch exits 0 even when jobs fail, so the outcome comes from the result files: a
   summary of done, failed (with the reason) and missing lines; the exit status is 1 if
   any line is not complete.
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path[:0] = [HERE, os.path.join(ROOT, "yade_scripts")]

import harness           # noqa: E402
import parameters as P   # noqa: E402
import profiles          # noqa: E402


def line_status(results_dir, desc, params=None):
    """('complete'|'stale'|'incomplete'|'interrupted'|'failed'|'running'|'missing'|'unreadable',
    reason).
    'stale': complete, but made with other parameters than the line's `params` (the table
    changed since), so it is run again (yade_scripts/parameters.py param_diff).
    'running': a live process holds the run's lock (harness.run_is_live); a result file that
    says 'running' without one is a run that died: 'incomplete'."""
    path = os.path.join(results_dir, desc + ".json")
    live = harness.run_is_live(path)
    if not os.path.exists(path):
        return ("running", "live: no partial result written yet") if live else ("missing", "no result file")
    try:
        with open(path) as f:
            r = json.load(f)
    except (OSError, ValueError) as exc:
        return "unreadable", str(exc)
    status = r.get("status", "unreadable")
    if status != "complete" and live:
        strain = ((r.get("series") or {}).get("strain") or [0.0])[-1]
        return "running", "live: gamma*t %.2f of %g at its last partial write (%s)" % (
            strain, r.get("params", {}).get("strain_end", math.nan), r.get("provenance", {}).get("written_utc", "?"))
    if status == "complete" and params is not None:
        diff = P.param_diff(r.get("params", {}), params)
        if diff:
            return "stale", "made with other parameters (%s); runs again" % ", ".join(
                "%s %r, the table %r" % d for d in diff)
    if status == "running":
        return "incomplete", "the run stopped without finishing (last partial write %s)" % \
            r.get("provenance", {}).get("written_utc", "?")
    return status, r.get("reason") or ""


def plan(rows, results_dir, table, verb):
    """The lines (lineno, description, params) still to run: neither complete nor running
    in another process (those are named, not started again).  Prints the count."""
    status = {ln: line_status(results_dir, d, p)[0] for ln, d, p in rows}
    todo = [r for r in rows if status[r[0]] not in ("complete", "running")]
    live = [(ln, d) for ln, d, _ in rows if status[ln] == "running"]
    print("granshear: %s: %d lines, %d complete, %s%d %s" % (
        table, len(rows), sum(st == "complete" for st in status.values()),
        "%d running in another process, " % len(live) if live else "", len(todo), verb))
    for ln, d in live:
        print("granshear: line %d %s is running in another process: not started again" % (ln, d))
    return todo


def summary(rows, results_dir):
    """Print done / not done per line; return the list of lines not complete."""
    counts, bad = {}, []
    for lineno, desc, params in rows:
        st, reason = line_status(results_dir, desc, params)
        counts[st] = counts.get(st, 0) + 1
        if st != "complete":
            bad.append((lineno, desc, st, reason))
    print("batch summary (%s): %s" % (results_dir, ", ".join("%d %s" % (n, s) for s, n in sorted(counts.items()))))
    for lineno, desc, st, reason in bad:
        print("  line %d %-40s %-10s %s" % (lineno, desc, st.upper(), reason))
    return bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table")
    ap.add_argument("results")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scene", default=os.path.join(ROOT, "yade_scripts", "lebc_shear.py"))
    ap.add_argument("--scene-kind", default="lebc", choices=("lebc", "sbc", "lammps"),
                    help="lammps: the Lees-Edwards parameters, sheared in LAMMPS (lammps_shear.py)")
    ap.add_argument("--bench", default=os.path.join(ROOT, "results", "bench.json"),
                    help="benchmark file with this machine's throughput (make bench)")
    ap.add_argument("--summary-only", action="store_true", help="only report the outcome of each line")
    ap.add_argument("--dry-run", action="store_true", help="validate and estimate, run nothing")
    a = ap.parse_args(argv)

    try:
        rows = P.check_table(a.table, "lebc" if a.scene_kind == "lammps" else a.scene_kind)
    except P.ParameterError as exc:
        print("granshear: the table is refused, nothing was run:\n%s" % exc)
        return 2
    if a.summary_only:
        return 1 if summary(rows, a.results) else 0

    todo = plan(rows, a.results, a.table, "to run")
    if todo:
        c = profiles.cost([p for _, _, p in todo], a.jobs, a.bench, a.scene_kind)
        print("granshear: estimated cost: " + profiles.format_cost(c))
    if todo and not a.dry_run:
        logs = os.path.join(a.results, "logs")
        os.makedirs(logs, exist_ok=True)
        cmd = ["yade-batch", "-j", str(a.jobs), "--job-threads", "1",
               "--lines", ",".join(str(ln) for ln, _, _ in todo),
               "--log", os.path.join(logs, "@.log"), a.table, a.scene]
        env = dict(os.environ, GRANSHEAR_RESULTS=os.path.abspath(a.results), OMP_NUM_THREADS="1")
        env.pop("DISPLAY", None)
        print("granshear: " + " ".join(cmd), flush=True)
        subprocess.run(cmd, env=env, stdin=subprocess.DEVNULL)
    if a.dry_run:
        return 0
    return 1 if summary(rows, a.results) else 0


if __name__ == "__main__":
    sys.exit(main())
