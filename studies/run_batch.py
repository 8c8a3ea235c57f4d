"""Run a study table through yade-batch, and say honestly what came of every line.

    /usr/bin/python3 studies/run_batch.py TABLE RESULTS_DIR [--jobs 2] [--scene SCRIPT]
                                          [--time-limit 2.5h] [--summary-only] [--dry-run]

1. Every line of TABLE is validated (yade_scripts/parameters.py); one bad line refuses the
   whole batch before the first job starts.
2. Each line's result file RESULTS_DIR/<description>.json is read: complete lines are
   skipped, so rerunning runs only what is missing, failed, incomplete, interrupted (it
   resumes from its checkpoint) or stale (made with
   other parameters than the line's, e.g. after a profile changed).
3. The estimated cost of what will run is printed (steps x N over the measured throughput).
4. yade-batch runs the remaining lines (--lines), one thread per job, logs in
   RESULTS_DIR/logs (created first: a missing log folder makes yade-batch hang).
5. With --time-limit, once that much wall time has passed: yade-batch is stopped (it starts
   nothing more) and every run it started gets SIGTERM, so it stops at its next sample
   after a checkpoint (status interrupted; the next batch resumes it there).  A run still
   going --grace seconds later gets a second SIGTERM (it stops at once; its last regular
   checkpoint resumes it).  The driver waits for them all before it reports.  SIGTERM,
   SIGINT or SIGHUP to the driver stops the batch the same way.
   A file RESULTS_DIR/drain (`touch` it) asks the batch to wind down instead: it starts no new
   line and lets the running ones finish (a LAMMPS run, which has no checkpoint, is not lost);
   the time limit still stops them.  The driver removes the file when it has read it, and
   removes a stale one at its start.
   A file RESULTS_DIR/time_limit holding a duration (`echo 3h > RESULTS_DIR/time_limit`) sets
   the time limit anew, counted from the batch's start: a longer one lets a line finish that
   the first limit would cut, a shorter one ends the stretch sooner.  It is read once and
   removed, like the drain file; a bad duration is named and the limit kept.
   With --pinned the driver runs itself again from a clean git worktree of HEAD (and passes
   its stop signals on to it).
6. yade-batch exits 0 even when jobs fail, so the outcome comes from the result files: a
   summary of done, failed (with the reason) and missing lines; the exit status is 1 if
   any line is not complete.
7. RESULTS_DIR/batch_end says how the batch ended (a drain asked, a stop signal, its
   deadline and whether a time_limit file set it): the campaign starts another batch only
   after one that ran out of lines.
"""
import argparse
import json
import math
import os
import re
import signal
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
from granshear_analysis import cli  # noqa: E402

import harness           # noqa: E402
import parameters as P   # noqa: E402
import profiles          # noqa: E402
from granshear_analysis import results   # noqa: E402


def line_status(results_dir, desc, params=None):
    """('complete'|'stale'|'incomplete'|'interrupted'|'failed'|'running'|'missing'|'unreadable',
    reason).
    'stale': complete, but made with other parameters than the line's `params` (the table
    changed since), so it is run again (yade_scripts/parameters.py param_diff).
    'running': a live process holds the run's lock (harness.run_is_live); a result file that
    says 'running' without one is a run that died: 'incomplete'.

    Returns
    -------
    (str, str)
        status and reason.
    """
    path = os.path.join(results_dir, desc + ".json")
    live = harness.run_is_live(path)
    status, r, reason = results.read(path)
    if status == "missing":
        return ("running", "live: no partial result written yet") if live else ("missing", reason)
    if r is None:
        return "unreadable", reason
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
    return status, reason


def duration_s(text):
    """Seconds of a duration: '5400', '90s', '90m', '2.5h'.  ValueError otherwise.

    Returns
    -------
    float
    """
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*([smh]?)\s*", str(text))
    if not m or float(m.group(1)) <= 0:
        raise ValueError("--time-limit %r: expected a positive duration such as 5400, 90m or 2.5h" % text)
    return float(m.group(1)) * {"": 1, "s": 1, "m": 60, "h": 3600}[m.group(2)]


def _each_process(name):
    """(pid, bytes) of /proc/<pid>/<name> for the processes now (Linux); one that ended
    meanwhile is left out."""
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open("/proc/%s/%s" % (d, name), "rb") as f:
                    yield int(d), f.read()
            except OSError:
                continue


def _processes():
    """{pid: (parent pid, state)} of the processes now (Linux /proc)."""
    out = {}
    for pid, stat in _each_process("stat"):
        try:
            fields = stat.decode(errors="replace").rsplit(")", 1)[1].split()       # after '(comm)'
            out[pid] = (int(fields[1]), fields[0])
        except (IndexError, ValueError):
            continue          # it ended meanwhile
    return out


def descendants(pid):
    """The processes below pid (its children, theirs, ...).

    Returns
    -------
    list of int
    """
    procs, found, todo = _processes(), [], [pid]
    while todo:
        parent = todo.pop()
        kids = [c for c, (pp, _) in procs.items() if pp == parent]
        found += kids
        todo += kids
    return found


def living(pids):
    """Those of pids that still run (a zombie has ended).

    Returns
    -------
    list of int
    """
    procs = _processes()
    return [p for p in pids if p in procs and procs[p][1] != "Z"]


def _signal(pids, sig):
    for pid in pids:
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass


STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
POLL_S = 2.0              # how often the driver looks for a drain or time-limit request (and a draining batch's runs)
START_FACTOR = 1.3        # a line that keeps no checkpoint starts only if the time left is 1.3 x its estimate
KEEPS_CHECKPOINTS = {"lebc": True, "sbc": True, "lammps": False}   # by scene kind: a LAMMPS line cut is lost


class Stopped(BaseException):
    """The driver got a stop signal (its name the message): the batch stops as at a time limit.
    A BaseException, as harness.Interrupted, so that no `except Exception` on the way swallows it."""


def _stopped(signum, frame):
    raise Stopped(signal.Signals(signum).name)


def call_forwarding(cmd):
    """subprocess.call of `cmd`, with this process's stop signals passed on to it (a driver
    that runs another, so that `kill` of the outer one stops the batch too).

    Returns
    -------
    int
        The child's exit code.
    """
    child = subprocess.Popen(cmd)
    old = {s: signal.signal(s, lambda signum, frame: child.send_signal(signum)) for s in STOP_SIGNALS}
    try:
        return child.wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def stop_batch(proc, grace_s, poll_s=0.5):
    """Stop a yade-batch process and the runs it started, each at its next sample after a
    checkpoint: freeze yade-batch (so it starts no new job), SIGTERM every process below it,
    end it; a run still going after grace_s gets a second SIGTERM (it stops at once).  Returns
    when they have all ended (or, if some never do, after a second grace_s, naming them)."""
    runs = freeze_batch(proc)
    _signal(runs, signal.SIGTERM)
    proc.kill()
    proc.wait()
    print("granshear: SIGTERM to the %d processes of the batch; each run stops at its next sample,"
          " after a checkpoint" % len(runs), flush=True)
    t0, second = time.time(), False
    while True:
        alive = living(runs)
        if not alive:
            break
        if not second and time.time() - t0 > grace_s:
            print("granshear: %d still going after %.0f s: second SIGTERM (they stop at once)" % (
                len(alive), grace_s), flush=True)
            _signal(alive, signal.SIGTERM)
            second = True
        if time.time() - t0 > 2 * grace_s:
            print("granshear: processes %s did not end" % alive, flush=True)
            return
        time.sleep(poll_s)
    print("granshear: every run of the batch stopped, %.0f s after the signal" % (time.time() - t0), flush=True)


DRAIN_FILE = "drain"      # RESULTS_DIR/drain: start no new line, let the running ones finish


def take_drain(results_dir):
    """Whether RESULTS_DIR/drain is there (then removed: a request is read once).

    Returns
    -------
    bool
    """
    try:
        os.remove(os.path.join(results_dir, DRAIN_FILE))
        return True
    except FileNotFoundError:
        return False


LIMIT_FILE = "time_limit"  # RESULTS_DIR/time_limit: a new time limit, counted from the batch's start


def take_time_limit(results_dir):
    """The text of RESULTS_DIR/time_limit, if the file is there (then removed, as the drain file).

    Returns
    -------
    str or None
    """
    path = os.path.join(results_dir, LIMIT_FILE)
    try:
        with open(path) as f:
            text = f.read().strip()
        os.remove(path)
        return text
    except FileNotFoundError:
        return None


END_FILE = "batch_end"  # RESULTS_DIR/batch_end: how the last batch ended, for an outer driver


def write_batch_end(results_dir, drained, stopped, limit_reset, deadline_s):
    """RESULTS_DIR/batch_end, written atomically at the batch's end: whether a drain file
    wound it down (`drained`), the stop signal that ended it (`stopped`, or None), and its
    deadline in epoch seconds (`deadline_s`, None without a time limit) with whether a
    time_limit file set it (`limit_reset`).  The campaign reads it (read_batch_end) to start
    another batch only where this one ran out of lines, not of time or of the user's patience.

    Returns
    -------
    None
    """
    from granshear_analysis.files import write_atomic
    write_atomic(os.path.join(results_dir, END_FILE), json.dumps(dict(
        drained=bool(drained), stopped=stopped, limit_reset=bool(limit_reset), deadline_s=deadline_s,
        ended_utc=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))))


def read_batch_end(results_dir):
    """RESULTS_DIR/batch_end as a dict ({} where it is missing or unreadable).

    Returns
    -------
    dict
    """
    try:
        with open(os.path.join(results_dir, END_FILE)) as f:
            out = json.load(f)
        return out if isinstance(out, dict) else {}
    except (OSError, ValueError):
        return {}


def freeze_batch(proc):
    """Freeze a yade-batch process (so that it starts no new job) and return the processes
    below it, its running jobs, which go on.

    Returns
    -------
    list of int
    """
    try:
        os.kill(proc.pid, signal.SIGSTOP)
    except ProcessLookupError:
        pass
    return descendants(proc.pid)


def checkpoint_share(results_dir, desc, params):
    """The share of a line's shear phase that its checkpoint holds (shear steps done over
    the run's shear steps), 0 without a checkpoint made with the line's parameters.

    Returns
    -------
    float
        In [0, 1].
    """
    try:
        with open(os.path.join(results_dir, desc + ".ckpt.json")) as f:
            state = json.load(f)
        if P.param_diff(state["params"], params):
            return 0.0
        return min(1.0, state["done"] / P.shear_schedule(params, P.contact_values(params)["dt_s"])[0])
    except (OSError, ValueError, KeyError, TypeError):
        return 0.0


def partial_share(results_dir, desc):
    """The share of a line's shear its result file has reached: the last sampled gamma*t
    over strain_end (1 when complete, 0 without a result file or samples).

    Returns
    -------
    float
        In [0, 1].
    """
    status, r, _ = results.read(os.path.join(results_dir, desc + ".json"))
    if status == "complete":
        return 1.0
    try:
        return min(1.0, max(0.0, float(r["series"]["strain"][-1]) / float(r["params"]["strain_end"])))
    except (TypeError, KeyError, IndexError, ValueError, ZeroDivisionError):
        return 0.0


def read_estimates(path):
    """(source, {description: seconds}): the estimates file of whoever planned the table
    (studies/campaign.py writes one from this machine's committed runs), JSON
    {"source": str, "seconds": {description: estimated wall seconds left}}.

    Returns
    -------
    (str, dict)

    Raises
    ------
    ValueError
        Naming the file and what is wrong with it.
    """
    try:
        with open(path) as f:
            e = json.load(f)
        secs = {str(d): float(s) for d, s in e["seconds"].items()}
        source = str(e["source"])
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ValueError("--estimates %s: not an estimates file (%s: %s); expected JSON {\"source\": ..., "
                         "\"seconds\": {description: seconds}}" % (path, type(exc).__name__, exc))
    bad = [d for d, s in secs.items() if not (s >= 0 and math.isfinite(s))]
    if bad:
        raise ValueError("--estimates %s: seconds of %s: expected a finite number >= 0" % (path, ", ".join(bad)))
    return source, secs


def line_estimates(todo, results_dir, bench, kind, given=None):
    """What each line to run has done and has left, computed once for the cost line and the
    progress line: the share of its shear its checkpoint holds (checkpoint_share), and its
    estimated wall seconds left, from `given` (read_estimates) where that names every line,
    else profiles.line_seconds at the benchmark's throughput.

    Returns
    -------
    (dict, dict, str)
        {description: share done}, {description: seconds left}, the estimates' source.
    """
    start = {d: checkpoint_share(results_dir, d, p) for _, d, p in todo}
    if given and all(d in given[1] for _, d, _ in todo):
        return start, {d: given[1][d] for _, d, _ in todo}, given[0]
    tp, source = profiles.throughput(bench)
    return start, {d: profiles.line_seconds(p, tp, kind, start[d]) for _, d, p in todo}, source


def estimate(todo, jobs, estimates):
    """The estimated cost of the lines to run (line_estimates), a resumed one's what is left of
    it, in one line that names those.

    Returns
    -------
    str
    """
    start, secs, source = estimates
    c = profiles.cost_of([secs[d] for _, d, _ in todo], jobs, source)
    resumed = ["%s %.0f %%" % (d, 100 * start[d]) for _, d, _ in todo if start[d] > 0]
    return profiles.format_cost(c) + ("; what is left of %d resumed from their checkpoints (%s)" % (
        len(resumed), ", ".join(resumed)) if resumed else "")


class BatchProgress:
    """The batch's own progress line beside yade-batch's per-job lines: k of n lines done,
    the elapsed time, and an ETA from the work done so far, printed every EVERY_S seconds.
    Each line weighs its estimated seconds left at the start (line_estimates); a running line
    counts for the share of that its result file has reached (partial_share), so a batch of
    one long line has an ETA before it ends.  Until a line is done or MEASURED_SHARE of the
    work is, the ETA is the plan's (the estimates over the job slots): a run's first minutes
    are its packing, which its shear share does not count, and the measured ETA then reads
    many times too long (19 h for a 3 h batch at 5 min).  Once a drain is asked for (drain),
    only the lines started by then count."""
    EVERY_S = 300.0
    MEASURED_SHARE = 0.1

    def __init__(self, todo, results, estimates, jobs=1):
        self.todo, self.results, self.t0, self.jobs = todo, results, time.time(), max(int(jobs), 1)
        self.start, self.work, _ = estimates
        self._paces, self._seen = {}, {}       # pace(): the completed lines' (time, wall / estimate); the files read

    def line(self):
        done = [d for _, d, p in self.todo if line_status(self.results, d, p)[0] == "complete"]
        el = time.time() - self.t0

        def share(d):                # of what was left of line d at the start
            f0 = self.start[d]
            if d in done or f0 >= 1:
                return 1.0
            return max(0.0, partial_share(self.results, d) - f0) / (1 - f0)
        w_done = sum(self.work[d] * share(d) for _, d, _ in self.todo)
        w_all = sum(self.work[d] for _, d, _ in self.todo)
        if not self.todo:
            return "batch: no line to run, %s elapsed" % harness._hms(el)
        if w_done > 0 and (done or w_done >= self.MEASURED_SHARE * w_all):
            return "batch: %d of %d lines done, %s elapsed, ETA %s" % (
                len(done), len(self.todo), harness._hms(el), harness._hms(el * (w_all - w_done) / w_done))
        return "batch: %d of %d lines done, %s elapsed, ETA %s (planned: the estimates over %d job slots, until %d %%" \
            " of the work or a line is done)" % (len(done), len(self.todo), harness._hms(el),
                                                  harness._hms((w_all - w_done) / self.jobs), self.jobs,
                                                  round(100 * self.MEASURED_SHARE))

    def _log_opened(self, desc):
        """Whether yade-batch opened the line's log since the batch began (it started the line)."""
        try:
            return os.path.getmtime(os.path.join(self.results, "logs", desc + ".log")) >= self.t0 - 1
        except OSError:
            return False

    def drain(self):
        """From a drain on, the batch is the lines complete or started now (none starts after):
        running (a live lock) or with a log yade-batch opened since the batch began (a line in
        its first second has not taken its lock yet)."""
        self.todo = [t for t in self.todo if self._log_opened(t[1])
                     or line_status(self.results, t[1], t[2])[0] in ("complete", "running")]

    def next_line(self):
        """The line yade-batch starts next (the first whose log it has not opened; it starts
        them in order), or None."""
        return next((d for _, d, _ in self.todo if not self._log_opened(d)), None)

    def pace(self):
        """Wall seconds over the estimate of the lines this batch completed last, the median of
        one per job slot (the machine's load now: lines run beside a test suite took 1.58 x
        their estimate and about 1.0 once it ended); 1 before any (a machine busier or slower
        than its rows said runs above 1).

        Returns
        -------
        float
        """
        for _, d, p in self.todo:
            if d not in self._paces and self._log_opened(d):
                path = os.path.join(self.results, d + ".json")
                try:
                    stamp = os.path.getmtime(path)
                except OSError:
                    continue
                if self._seen.get(d) == stamp:
                    continue
                self._seen[d] = stamp
                status, r, _ = results.read(path)
                wall = (r or {}).get("cost", {}).get("wall_s")
                if status == "complete" and wall and self.work.get(d):
                    self._paces[d] = (stamp, wall / self.work[d])
        last = sorted(self._paces.values())[-self.jobs:]
        return float(statistics.median(r for _, r in last)) if last else 1.0

    def late_start(self, left_s):
        """The next line and its expected seconds (its estimate x pace) where START_FACTOR x
        that exceeds the time left, else None: a line that keeps no checkpoint and would be cut
        at the time limit is lost, so it should not start.

        Returns
        -------
        (str, float, float) or None
            The line, its expected seconds and the pace they were reckoned at.
        """
        d = self.next_line()
        if d is None:
            return None
        pace = self.pace()
        expect = self.work.get(d, 0.0) * pace
        return (d, expect, pace) if START_FACTOR * expect > left_s else None


def plan(rows, results_dir, table, verb):
    """The lines (lineno, description, params) still to run: neither complete nor running
    in another process (those are named, not started again).  Prints the count.

    Returns
    -------
    list of (int, str, dict)
    """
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
    """Print done / not done per line; return the list of lines not complete.

    Returns
    -------
    list of (int, str, dict)
        The lines not complete.
    """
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


def pinned_tree(results):
    """A clean git worktree of HEAD under RESULTS/pinned/<revision> (made once per revision),
    for runs that must not pick up half-made edits and whose rows must name the code that made
    them.  Says so if the working tree has uncommitted changes (they are not in the runs).

    Returns
    -------
    (str, str)
        The worktree's path and the revision.
    """
    rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True,
                         check=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    if dirty:
        print("granshear: the working tree has uncommitted changes; the runs use HEAD %s without them" % rev[:10])
    path = os.path.join(os.path.abspath(results), "pinned", rev[:12])
    if not os.path.isdir(path):
        prune_pinned(os.path.dirname(path))
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", path, rev], check=True,
                       stdout=subprocess.DEVNULL)
    return path, rev


def _command_lines():
    """The command lines of the processes now (Linux /proc), each as one string."""
    return [cmd.replace(b"\0", b" ").decode(errors="replace") for _, cmd in _each_process("cmdline")]


SLURM_JOBS_FILE = ".granshear-slurm-jobs"     # in a pinned tree: the SLURM jobs that run its scene


def slurm_jobs_queued(tree):
    """Whether a SLURM job that runs the scene of a pinned `tree` (its SLURM_JOBS_FILE, written
    by slurm.py submit --pinned) is still queued or running: squeue knows it, or squeue cannot
    be asked (kept, to be safe: its tasks run on other nodes, which no local process list shows).

    Returns
    -------
    bool
    """
    path = os.path.join(tree, SLURM_JOBS_FILE)
    if not os.path.exists(path):
        return False
    jobs = {j.strip() for j in open(path) if j.strip()}
    try:                 # every queued job (asking for gone ids by -j is an error squeue shares with others)
        out = subprocess.run(["squeue", "-h", "-o", "%i"], capture_output=True, text=True)
    except OSError:
        return True
    return out.returncode != 0 or bool(jobs & {ln.split("_")[0].strip() for ln in out.stdout.splitlines()})


def prune_pinned(folder):
    """Remove the pinned worktrees in `folder` that no running process names on its command
    line (an older revision's batch may still run from its own) and no queued SLURM job runs
    (slurm_jobs_queued), and git's records of gone ones.

    Returns
    -------
    list of str
        The worktrees removed.
    """
    gone = []
    if os.path.isdir(folder):
        cmds = _command_lines()
        for name in sorted(os.listdir(folder)):
            tree = os.path.join(folder, name)
            if os.path.isdir(tree) and not any(tree + os.sep in c for c in cmds) and not slurm_jobs_queued(tree):
                if subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", tree],
                                  capture_output=True).returncode == 0:
                    gone.append(tree)
    subprocess.run(["git", "-C", ROOT, "worktree", "prune"], check=False)
    if gone:
        print("granshear: removed %d pinned worktree%s of earlier revisions, no longer in use (%s)" % (
            len(gone), "s" if len(gone) > 1 else "", ", ".join(os.path.basename(g) for g in gone)), flush=True)
    return gone


def run_pinned(argv, results, scene):
    """Run this driver again from the pinned tree of HEAD, its scene from there too.

    Returns
    -------
    int
        The pinned driver's exit code.
    """
    tree, rev = pinned_tree(results)
    print("granshear: running from the clean worktree %s (HEAD %s)" % (tree, rev[:10]), flush=True)
    rest = [a for a in argv if a != "--pinned"]
    if "--scene" in rest:
        k = rest.index("--scene")
        del rest[k:k + 2]
    scene = os.path.join(tree, os.path.relpath(os.path.abspath(scene), ROOT))
    return call_forwarding([sys.executable, os.path.join(tree, "studies", "run_batch.py")] + rest + ["--scene", scene])


def main(argv=None):
    """The batch driver: validate the table, plan, estimate, run through yade-batch with a batch progress line and the time limit, summarise.

    Returns
    -------
    int
        The exit code (1: lines not complete, 2: a bad table).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table")
    ap.add_argument("results")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scene", default=os.path.join(ROOT, "yade_scripts", "lebc_shear.py"))
    ap.add_argument("--scene-kind", default="lebc", choices=("lebc", "sbc", "lammps"),
                    help="lammps: the Lees-Edwards parameters, sheared in LAMMPS (lammps_shear.py)")
    ap.add_argument("--bench", default=os.path.join(ROOT, "results", "bench.json"),
                    help="benchmark file with this machine's throughput (make bench)")
    ap.add_argument("--estimates", default=None, help="JSON {\"source\": ..., \"seconds\": {description: s}}:"
                    " the planner's estimates of the lines (studies/campaign.py writes one), used for the cost and ETA")
    ap.add_argument("--time-limit", default=None, help="stop the runs (each at its next sample, after a checkpoint)"
                    " once this much wall time has passed: seconds, or 90m, 2.5h")
    ap.add_argument("--grace", type=float, default=300.0, help="seconds a run has, after the time limit, to reach"
                    " its next sample before a second SIGTERM stops it at once (default %(default)s)")
    ap.add_argument("--summary-only", action="store_true", help="only report the outcome of each line")
    ap.add_argument("--dry-run", action="store_true", help="validate and estimate, run nothing")
    ap.add_argument("--pinned", action="store_true", help="run from a clean git worktree of HEAD (RESULTS/pinned):"
                    " the runs never see uncommitted edits, and their revision is the code that made them")
    a = ap.parse_args(argv)
    if a.pinned:
        return run_pinned(sys.argv[1:] if argv is None else argv, a.results, a.scene)
    t_start = time.time()
    try:
        limit_s = None if a.time_limit is None else duration_s(a.time_limit)
        limit_text = a.time_limit
        given = read_estimates(a.estimates) if a.estimates else None
        if not a.grace > 0:
            raise ValueError("--grace %r: expected a positive number of seconds" % a.grace)
    except ValueError as exc:
        print("granshear: %s; nothing was run" % exc)
        return 2

    try:
        rows = P.check_table(a.table, "lebc" if a.scene_kind == "lammps" else a.scene_kind)
    except P.ParameterError as exc:
        print("granshear: the table is refused, nothing was run:\n%s" % exc)
        return 2
    if a.summary_only:
        return 1 if summary(rows, a.results) else 0

    todo = plan(rows, a.results, a.table, "to run")
    estimates = line_estimates(todo, a.results, a.bench, a.scene_kind, given)
    if todo:
        print("granshear: estimated cost: " + estimate(todo, a.jobs, estimates))
    if todo and not a.dry_run:
        logs = os.path.join(a.results, "logs")
        os.makedirs(logs, exist_ok=True)
        # --plot-update 0: no periodic plot thread (it printed a ConnectionRefusedError traceback
        # when a job's XMLRPC server had gone); the scenes make no yade plots
        cmd = ["yade-batch", "-j", str(a.jobs), "--job-threads", "1", "--plot-update", "0", "--disable-pynotify",
               "--lines", ",".join(str(ln) for ln, _, _ in todo),
               "--log", os.path.join(logs, "@.log"), a.table, a.scene]
        # yade-batch imports the 'pipes' module, which warns of its removal in Python 3.13
        env = dict(os.environ, GRANSHEAR_RESULTS=os.path.abspath(a.results), OMP_NUM_THREADS="1",
                   PYTHONWARNINGS="ignore::DeprecationWarning")
        env.pop("DISPLAY", None)
        print("granshear: " + " ".join(cmd), flush=True)
        old = {s: signal.signal(s, _stopped) for s in STOP_SIGNALS}       # a stop signal: as a time limit
        if take_drain(a.results):
            print("granshear: a stale %s was removed" % os.path.join(a.results, DRAIN_FILE), flush=True)
        if take_time_limit(a.results) is not None:
            print("granshear: a stale %s was removed" % os.path.join(a.results, LIMIT_FILE), flush=True)
        proc = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL)
        progress = BatchProgress(todo, a.results, estimates, a.jobs)
        draining, printed_s = None, time.time()   # the running jobs once a drain was asked for
        asked_drain, stopped, limit_reset = False, None, False
        try:
            while True:
                left = None if limit_s is None else limit_s - (time.time() - t_start)
                try:
                    proc.wait(timeout=POLL_S if left is None else max(0.0, min(left, POLL_S)))
                    break
                except subprocess.TimeoutExpired:
                    asked = take_time_limit(a.results)
                    if asked is not None:
                        limit_path = os.path.join(a.results, LIMIT_FILE)
                        try:
                            limit_s, limit_text, limit_reset = duration_s(asked), asked, True
                            left = limit_s - (time.time() - t_start)
                            print("granshear: time limit set to %s by %s, counted from the batch's start"
                                  " (%.0f s left)" % (asked, limit_path, max(0.0, left)), flush=True)
                        except ValueError:
                            print("granshear: %s: %r is not a positive duration such as 5400, 90m or 2.5h;"
                                  " the time limit is unchanged" % (limit_path, asked), flush=True)
                    if left is not None and left <= POLL_S:
                        print("granshear: time limit %s reached" % limit_text, flush=True)
                        stop_batch(proc, a.grace)
                        break
                    late = progress.late_start(left) if draining is None and left is not None and \
                        not KEEPS_CHECKPOINTS[a.scene_kind] else None
                    if draining is None and not late:
                        asked_drain = take_drain(a.results)
                    if draining is None and (late or asked_drain):
                        draining = freeze_batch(proc)
                        progress.drain()
                        print("granshear: " + (
                            "drain asked (%s): no new line; the running ones finish" % DRAIN_FILE if not late else
                            "the next line, %s, would not end inside the time limit (%s expected: its estimate x this"
                            " batch's pace %.2f; %s left, %.1f x it needed) and keeps no checkpoint: no new line;"
                            " the running ones finish" % (late[0], harness._hms(late[1]), late[2],
                                                          harness._hms(left), START_FACTOR)), flush=True)
                        print("granshear: " + progress.line(), flush=True)
                        printed_s = time.time()
                    if draining is not None and not living(draining):
                        proc.kill()
                        proc.wait()
                        print("granshear: drained: every running line finished", flush=True)
                        break
                    if time.time() - printed_s >= progress.EVERY_S - 1:
                        print("granshear: " + progress.line(), flush=True)
                        printed_s = time.time()
        except Stopped as exc:
            stopped = str(exc)
            for sig in STOP_SIGNALS:            # the runs get theirs from stop_batch (a second after grace)
                signal.signal(sig, signal.SIG_IGN)
            print("granshear: %s: the batch stops as at a time limit (no new run; each run at its next sample)"
                  % exc, flush=True)
            stop_batch(proc, a.grace)
        finally:
            for sig, h in old.items():
                signal.signal(sig, h)
            write_batch_end(a.results, asked_drain, stopped, limit_reset,
                            None if limit_s is None else t_start + limit_s)
    if a.dry_run:
        return 0
    return 1 if summary(rows, a.results) else 0


if __name__ == "__main__":
    cli.run(main)
