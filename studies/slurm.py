"""Run a study table on a SLURM cluster: one job array, one array task per table line.

    /usr/bin/python3 studies/slurm.py submit TABLE RESULTS_DIR [--scene-kind lebc|sbc] [--pinned]
        [--partition P] [--account A] [--sbatch-extra "--qos=x ..."] [--preamble "module load yade"]
        [--margin 1.5] [--max-parallel K] [--wait] [--timeout S] [--poll S] [--dry-run]
    /usr/bin/python3 studies/slurm.py wait JOBID TABLE RESULTS_DIR [--timeout S] [--poll S]
    /usr/bin/python3 studies/slurm.py status TABLE RESULTS_DIR

There is one code path for a run, whoever schedules it: each array task sets
YADE_BATCH=TABLE:<line> (its array index is the table's line number) and runs the scene
with `yade -n -j1 -x`, exactly as yade-batch does, writing its own result file.

* The table is validated first; only its lines without a complete result are submitted, so
  resubmitting submits only the missing and failed lines.
* Per task: one core, a memory request from N, and a time limit from the cost estimate
  (studies/profiles.py) times --margin (default 1.5) plus 10 minutes.
* A task that nears its time limit gets SIGUSR1 two minutes before, stops its run and
  requeues itself; preempted or node-failed tasks requeue (--requeue).  The requeued task
  resumes from the run's checkpoint.  A cancelled task (scancel: SIGTERM to every process)
  stays in the queue until its run has stopped at a sample and let go of its lock (or
  SLURM's KillWait SIGKILL ended it: its last regular checkpoint resumes it), so a
  resubmission once it has left finds the line stopped, not running.
* Collecting uses the same batch summary as yade-batch (run_batch.summary): done, failed
  with reasons, missing; `wait` (or `submit --wait`) polls until the array has left the
  queue, prints it, and exits 1 if a line is not complete.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
from granshear_analysis import cli  # noqa: E402

import parameters as P   # noqa: E402
import profiles          # noqa: E402
import run_batch         # noqa: E402

SCENES = {"lebc": os.path.join(ROOT, "yade_scripts", "lebc_shear.py"),
          "sbc": os.path.join(ROOT, "yade_scripts", "sbc_shear.py")}
SCENE_KINDS_BY_ENGINE = {"yade": "lebc"}       # the campaign's engines a task can run (campaign.run_slurm)
MEMORY_BASE_MB, MEMORY_PER_PARTICLE_MB = 400, 0.1
TIME_PAD_S = 600


def memory_mb(rows):
    """The memory an array task asks for: a base plus a per-particle share for the largest N of the table.

    Returns
    -------
    int
        MB.
    """
    return int(MEMORY_BASE_MB + MEMORY_PER_PARTICLE_MB * max(p["N"] for _, _, p in rows))


def time_limit_s(rows, kind, margin, bench):
    """The time limit an array task asks for: the longest line's estimated cost x margin, plus a pad.

    Returns
    -------
    int
        s.
    """
    c = max(profiles.cost([p], 1, bench, kind)["longest_run_hours"] for _, _, p in rows)
    return int(math.ceil(c * 3600 * margin + TIME_PAD_S))


def hms(s):
    """Seconds as SLURM's D-HH:MM:SS.

    Returns
    -------
    str
    """
    return "%d-%02d:%02d:%02d" % (s // 86400, (s % 86400) // 3600, (s % 3600) // 60, s % 60)


def array_script(table, results, lines, kind, mem, limit, a, scene=None):
    """The sbatch script of the array (written next to the results, for the record); `scene`
    the scene each task runs (default SCENES[kind]; a pinned tree's with --pinned).

    Returns
    -------
    str
    """
    logs = os.path.join(results, "logs")
    head = ["#!/bin/bash",
            "#SBATCH --job-name=granshear-%s" % os.path.basename(os.path.normpath(results)),
            "#SBATCH --array=%s%s" % (",".join(str(n) for n in lines), ("%%%d" % a.max_parallel) if a.max_parallel else ""),
            "#SBATCH --ntasks=1", "#SBATCH --cpus-per-task=1",
            "#SBATCH --mem=%dM" % mem, "#SBATCH --time=%s" % hms(limit),
            "#SBATCH --output=%s/slurm-%%A_%%a.log" % logs, "#SBATCH --open-mode=append",
            "#SBATCH --requeue", "#SBATCH --signal=B:USR1@120"]
    if a.partition:
        head.append("#SBATCH --partition=%s" % a.partition)
    if a.account:
        head.append("#SBATCH --account=%s" % a.account)
    for opt in (a.sbatch_extra or "").split():
        head.append("#SBATCH %s" % opt)
    body = ["set -u", a.preamble or "",
            "export OMP_NUM_THREADS=1",
            "export GRANSHEAR_RESULTS=%s" % os.path.abspath(results),
            "export YADE_BATCH=%s:${SLURM_ARRAY_TASK_ID}" % os.path.abspath(table),
            "unset DISPLAY",
            "requeue() {",
            "  echo \"granshear: time limit near: stopping the run and requeueing ${SLURM_JOB_ID}\"",
            "  kill -TERM \"$child\" 2>/dev/null; wait \"$child\"",
            "  scontrol requeue \"${SLURM_JOB_ID}\"; exit 0",
            "}",
            "trap requeue USR1",
            "yade -n -j1 -x %s < /dev/null &" % (scene or SCENES[kind]),
            "child=$!",
            "# scancel signals every process of the task, yade too; the shell stays until yade has",
            "# written its checkpoint and let go of the run's lock, so the task leaves the queue after it",
            "trap 'wait \"$child\"; exit 143' TERM",
            "wait \"$child\"",
            "exit $?"]
    return "\n".join(head + [""] + body) + "\n"


def submit(a):
    """Submit the lines of a table that are not complete as one sbatch array.

    Returns
    -------
    (int, str or None)
        The exit code (1: sbatch failed, 2: a bad table) and the job id (None when nothing
        was submitted).
    """
    try:
        rows = P.check_table(a.table, a.scene_kind)
    except P.ParameterError as exc:
        print("granshear: the table is refused, nothing was submitted:\n%s" % exc)
        return 2, None
    todo = run_batch.plan(rows, a.results, a.table, "to submit")
    if not todo:
        return 0, None
    estimates = run_batch.line_estimates(todo, a.results, a.bench, a.scene_kind)
    print("granshear: estimated cost: " + run_batch.estimate(todo, a.cores or len(todo), estimates))
    mem, limit = memory_mb(todo), time_limit_s(todo, a.scene_kind, a.margin, a.bench)
    os.makedirs(os.path.join(a.results, "logs"), exist_ok=True)
    scene, tree = SCENES[a.scene_kind], None
    if a.pinned and not a.dry_run:
        tree, rev = run_batch.pinned_tree(a.results)
        scene = os.path.join(tree, os.path.relpath(scene, ROOT))
        print("granshear: the tasks run the scene of the clean worktree %s (HEAD %s)" % (tree, rev[:10]))
    script = os.path.join(a.results, "slurm-array.sh")
    with open(script, "w") as f:
        f.write(array_script(a.table, a.results, [ln for ln, _, _ in todo], a.scene_kind, mem, limit, a, scene))
    print("granshear: per task 1 core, %d MB, time limit %s (estimate x %.2f + %d s)" % (mem, hms(limit), a.margin, TIME_PAD_S))
    if a.dry_run:
        print(open(script).read())
        return 0, None
    out = subprocess.run(["sbatch", "--parsable", script], capture_output=True, text=True)
    if out.returncode != 0:
        print("granshear: sbatch failed: %s" % out.stderr.strip())
        return 1, None
    job = out.stdout.strip().split(";")[0]
    if tree:       # the tree stays while the job is queued (run_batch.prune_pinned)
        with open(os.path.join(tree, run_batch.SLURM_JOBS_FILE), "a") as f:
            f.write(job + "\n")
    with open(os.path.join(a.results, "slurm-jobs.jsonl"), "a") as f:
        f.write(json.dumps({"job": job, "lines": [ln for ln, _, _ in todo], "utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}) + "\n")
    print("granshear: submitted array job %s" % job)
    return 0, job


def in_queue(job):
    """The squeue lines of a job (its array tasks still queued or running).

    Returns
    -------
    list of str
    """
    out = subprocess.run(["squeue", "-h", "-j", str(job), "-o", "%i %T"], capture_output=True, text=True)
    return [line for line in out.stdout.splitlines() if line.strip()]


def wait(job, table, results, kind, timeout, poll_s=2.0):
    """Poll squeue every poll_s until the array has left the queue, then summarise its lines.

    Returns
    -------
    int
        The exit code (1: lines not complete, or the wait timed out).
    """
    t0 = time.time()
    while in_queue(job):
        if time.time() - t0 > timeout:
            print("granshear: timed out after %d s waiting for job %s" % (timeout, job))
            return 1
        time.sleep(poll_s)
    rows = P.check_table(table, kind)
    return 1 if run_batch.summary(rows, results) else 0


def main(argv=None):
    """The SLURM driver's CLI: submit [--wait], wait, summary.

    Returns
    -------
    int
        The exit code.
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("submit")
    s.add_argument("table")
    s.add_argument("results")
    s.add_argument("--scene-kind", default="lebc", choices=sorted(SCENES))
    s.add_argument("--partition", default=os.environ.get("SLURM_PARTITION") or None)
    s.add_argument("--account", default=os.environ.get("SLURM_ACCOUNT") or None)
    s.add_argument("--sbatch-extra", default=os.environ.get("SLURM_EXTRA") or None)
    s.add_argument("--preamble", default=os.environ.get("SLURM_PREAMBLE") or None,
                   help="shell lines run before yade in every task, e.g. 'module load yade'")
    s.add_argument("--margin", type=float, default=1.5, help="time limit = estimate x margin + 10 min")
    s.add_argument("--max-parallel", type=int, default=0, help="at most this many tasks at once (0: no limit)")
    s.add_argument("--cores", type=int, default=0, help="cores available, for the wall-time estimate")
    s.add_argument("--bench", default=os.path.join(ROOT, "results", "bench.json"))
    s.add_argument("--wait", action="store_true")
    s.add_argument("--timeout", type=float, default=7 * 86400)
    s.add_argument("--poll", type=float, default=2.0, help="seconds between looks at the queue with --wait")
    s.add_argument("--dry-run", action="store_true")
    s.add_argument("--pinned", action="store_true", help="the tasks run the scene of a clean git worktree of HEAD"
                   " (RESULTS/pinned, kept while the job is queued): they never see later edits, and their"
                   " revision is the code that made them")
    w = sub.add_parser("wait")
    w.add_argument("job")
    w.add_argument("table")
    w.add_argument("results")
    w.add_argument("--scene-kind", default="lebc", choices=sorted(SCENES))
    w.add_argument("--timeout", type=float, default=7 * 86400)
    w.add_argument("--poll", type=float, default=2.0, help="seconds between looks at the queue")
    st = sub.add_parser("status")
    st.add_argument("table")
    st.add_argument("results")
    st.add_argument("--scene-kind", default="lebc", choices=sorted(SCENES))
    a = ap.parse_args(argv)
    if a.cmd == "submit" and not a.margin > 0:
        print("granshear: --margin %g: allowed > 0 (a task's time limit = estimate x margin + 10 min);"
              " nothing was submitted" % a.margin)
        return 2
    if a.cmd == "status":
        return 1 if run_batch.summary(P.check_table(a.table, a.scene_kind), a.results) else 0
    if a.cmd == "wait":
        return wait(a.job, a.table, a.results, a.scene_kind, a.timeout, a.poll)
    rc, job = submit(a)
    if rc or not a.wait:
        return rc
    if job is None:
        return 1 if run_batch.summary(P.check_table(a.table, a.scene_kind), a.results) else 0
    return wait(job, a.table, a.results, a.scene_kind, a.timeout, a.poll)


if __name__ == "__main__":
    cli.run(main)
