"""The batch driver: yade-batch exits 0 even when jobs fail, so the outcome is read from
the result files; a bad table is refused before any job; reruns run only what is missing."""
import os
import re
import subprocess

import pytest

from conftest import ROOT

DRIVER = os.path.join(ROOT, "studies", "run_batch.py")
COLS = "description N phi strain_end window_start window_end sample_strain checkpoint_strain max_overlap\n"


def drive(table, results, *extra):
    return subprocess.run(["/usr/bin/python3", DRIVER, str(table), str(results), "--jobs", "2"] + list(extra),
                          capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)


def test_one_failing_line(tmp_path):
    t = tmp_path / "t.table"
    t.write_text(COLS + "good 150 0.58 0.05 0 0.05 0.005 0 0.4\n"
                        "tripped 150 0.62 0.05 0 0.05 0.005 0 0.001\n")
    res = tmp_path / "res"
    p = drive(t, res)
    assert p.returncode == 1, p.stdout
    assert "estimated cost: 2 runs" in p.stdout
    assert "batch summary (%s): 1 complete, 1 incomplete" % res in p.stdout
    assert "line 3 tripped" in p.stdout and "exceeds max_overlap=0.001 d" in p.stdout
    assert (res / "logs" / "good.log").exists()
    # rerun: only the line that is not complete runs again
    p2 = drive(t, res)
    assert "2 lines, 1 complete, 1 to run" in p2.stdout and "--lines 3 " in p2.stdout
    s = drive(t, res, "--summary-only")
    assert s.returncode == 1 and "1 complete, 1 incomplete" in s.stdout


def test_bad_table_refused_before_any_job(tmp_path):
    t = tmp_path / "t.table"
    t.write_text(COLS + "ok 150 0.58 0.05 0 0.05 0.005 0 0.4\n"
                        "bad 150 0.80 0.05 0 0.05 0.005 0 0.4\n")
    p = drive(t, tmp_path / "res")
    assert p.returncode == 2
    assert "the table is refused, nothing was run" in p.stdout and "t.table:3 (bad): phi=0.8" in p.stdout
    assert not (tmp_path / "res").exists()


def test_changed_line_is_stale_and_runs_again(tmp_path):
    """A complete result made with other parameters than its line's (a profile changed) is
    not reused: it is reported stale, naming what differs, and runs again."""
    import json
    import parameters as P
    import run_batch
    res = tmp_path / "res"
    res.mkdir()
    line = "one 150 0.58 0.05 0 0.05 0.005 0 0.4\n"
    t = tmp_path / "t.table"
    t.write_text(COLS + line)
    params = P.check_table(str(t))[0][2]
    old = {k: v for k, v in params.items() if k != "aspect"}      # a parameter added since counts as its default
    (res / "one.json").write_text(json.dumps({"format": "granshear-result/1", "status": "complete", "params": old}))
    assert run_batch.line_status(str(res), "one", params) == ("complete", "")
    assert "1 lines, 1 complete, 0 to run" in drive(t, res, "--dry-run").stdout
    t.write_text(COLS + line.replace("one 150", "one 200"))
    st, why = run_batch.line_status(str(res), "one", P.check_table(str(t))[0][2])
    assert st == "stale" and "N 150, the table 200" in why
    assert "1 lines, 0 complete, 1 to run" in drive(t, res, "--dry-run").stdout
    s = drive(t, res, "--summary-only")
    assert s.returncode == 1 and "STALE" in s.stdout
    assert run_batch.line_status(str(res), "one")[0] == "complete"    # without the line's params: as before


def test_time_limit_stops_every_run_at_a_sample_with_a_checkpoint(tmp_path):
    """--time-limit: when it is reached, both runs (each far from its end) stop at their next
    sample after a checkpoint (status interrupted), yade-batch starts no third, and the
    driver reports only once they have all ended."""
    import json
    import time
    t = tmp_path / "t.table"
    t.write_text(COLS + "".join("long%d 150 0.58 200 100 200 0.01 0.5 0.4\n" % k for k in range(3)))
    res = tmp_path / "res"
    t0 = time.time()
    p = drive(t, res, "--time-limit", "20s", "--grace", "60")
    took = time.time() - t0
    assert p.returncode == 1, p.stdout
    assert "time limit 20s reached" in p.stdout and "every run of the batch stopped" in p.stdout
    assert 20 <= took < 20 + 60, took
    assert "batch summary (%s): 2 interrupted, 1 missing" % res in p.stdout
    for k in range(2):
        r = json.loads((res / ("long%d.json" % k)).read_text())
        assert r["status"] == "interrupted" and "SIGTERM; checkpoint at shear step" in r["reason"]
        assert (res / ("long%d.ckpt.json" % k)).exists() and not (res / ("long%d.lock" % k)).exists()
    assert not (res / "long2.json").exists()
    again = drive(t, res, "--dry-run").stdout              # the estimate counts what is left of them
    assert "3 to run" in again and "what is left of 2 resumed from their checkpoints (long0 0 %, long1 0 %)" in again
    assert "--time-limit '0': expected a positive duration" in drive(t, res, "--time-limit", "0").stdout
    assert "--grace -1.0: expected a positive number" in drive(t, res, "--grace", "-1").stdout


def test_a_time_limit_file_sets_the_limit_anew_from_the_batch_start(tmp_path):
    """RESULTS/time_limit while two long lines run under --time-limit 10m: a bad duration is
    named and ignored, then '25s' takes over (counted from the batch's start, not from the
    file): both runs stop as at a time limit; each file is read once; a stale one is removed."""
    import json
    import time
    t = tmp_path / "t.table"
    t.write_text(COLS + "".join("long%d 150 0.58 200 100 200 0.01 0.5 0.4\n" % k for k in range(3)))
    res = tmp_path / "res"
    res.mkdir()
    (res / "time_limit").write_text("1s\n")                   # stale: obeyed, it would stop at once
    p = subprocess.Popen(["/usr/bin/python3", DRIVER, str(t), str(res), "--jobs", "2", "--time-limit", "10m",
                          "--grace", "60"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
    t0 = time.time()
    while time.time() - t0 < 120 and not all((res / ("long%d.json" % k)).exists() for k in range(2)):
        time.sleep(0.5)                      # both runs have begun their shear (a partial result file)
    assert not (res / "time_limit").exists()
    for text in ("soon", "25s"):
        (res / "time_limit").write_text(text + "\n")
        while time.time() - t0 < 120 and (res / "time_limit").exists():
            time.sleep(0.5)
    out = p.communicate(timeout=300)[0]
    took = time.time() - t0
    assert p.returncode == 1, out
    assert "a stale %s was removed" % (res / "time_limit") in out
    assert "%s: 'soon' is not a positive duration" % (res / "time_limit") in out and "unchanged" in out
    assert "time limit set to 25s by %s, counted from the batch's start" % (res / "time_limit") in out, out
    assert "time limit 25s reached" in out and "every run of the batch stopped" in out
    assert 25 <= took < 25 + 60, took
    assert "batch summary (%s): 2 interrupted, 1 missing" % res in out
    for k in range(2):
        assert json.loads((res / ("long%d.json" % k)).read_text())["status"] == "interrupted"
    assert not (res / "long2.json").exists() and not (res / "time_limit").exists()
    end = json.loads((res / "batch_end").read_text())         # for the campaign's next batch
    assert end["limit_reset"] and end["deadline_s"] == pytest.approx(t0 + 25, abs=10) and not end["drained"]


def test_a_signal_to_the_driver_stops_the_batch_as_a_time_limit(tmp_path):
    """SIGTERM to the driver alone (kill PID, not the process group): yade-batch starts no
    third run and both runs stop at their next sample after a checkpoint, as at a time limit
    (it left them running, and yade-batch starting more, before)."""
    import json
    import signal
    import time
    t = tmp_path / "t.table"
    t.write_text(COLS + "".join("long%d 150 0.58 200 100 200 0.01 0.5 0.4\n" % k for k in range(3)))
    res = tmp_path / "res"
    p = subprocess.Popen(["/usr/bin/python3", DRIVER, str(t), str(res), "--jobs", "2", "--grace", "60"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
    t0 = time.time()
    while time.time() - t0 < 120 and not all((res / ("long%d.json" % k)).exists() for k in range(2)):
        time.sleep(0.5)                      # both runs have begun their shear (a partial result file)
    p.send_signal(signal.SIGTERM)
    out = p.communicate(timeout=240)[0]
    assert p.returncode == 1, out
    assert "SIGTERM: the batch stops as at a time limit" in out and "every run of the batch stopped" in out
    assert json.loads((res / "batch_end").read_text())["stopped"] == "SIGTERM"
    assert "batch summary (%s): 2 interrupted, 1 missing" % res in out
    for k in range(2):
        assert json.loads((res / ("long%d.json" % k)).read_text())["status"] == "interrupted"
    assert not (res / "long2.json").exists()


def test_a_drain_file_lets_the_running_lines_finish_and_starts_no_new_one(tmp_path):
    """RESULTS/drain while two lines run: both finish (complete, not interrupted), yade-batch
    starts no third, the request is consumed; a stale request at the start is removed, not
    obeyed."""
    import json
    import time
    t = tmp_path / "t.table"
    t.write_text(COLS + "".join("short%d 150 0.58 0.2 0 0.2 0.01 0 0.4\n" % k for k in range(3)))
    res = tmp_path / "res"
    res.mkdir()
    (res / "drain").touch()                                    # stale: from an earlier batch
    p = subprocess.Popen(["/usr/bin/python3", DRIVER, str(t), str(res), "--jobs", "2"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
    t0 = time.time()
    logs = [res / "logs" / ("short%d.log" % k) for k in range(2)]
    while time.time() - t0 < 120 and not all(log.exists() for log in logs):
        time.sleep(0.1)                      # yade-batch has started both lines (their logs are open)
    assert not (res / "drain").exists() and not any((res / ("short%d.json" % k)).exists() for k in range(2))
    (res / "drain").touch()
    out = p.communicate(timeout=400)[0]
    assert p.returncode == 1, out
    assert "a stale %s was removed" % (res / "drain") in out
    assert "drain asked" in out and "drained: every running line finished" in out, out
    assert "batch: 0 of 2 lines done" in out, out            # both started lines count, before their locks
    assert "batch summary (%s): 2 complete, 1 missing" % res in out
    for k in range(2):
        assert json.loads((res / ("short%d.json" % k)).read_text())["status"] == "complete"
    assert not (res / "short2.json").exists() and not (res / "drain").exists()
    end = json.loads((res / "batch_end").read_text())
    assert end["drained"] and end["stopped"] is None and end["deadline_s"] is None


def test_an_outer_driver_passes_its_stop_signal_on(tmp_path):
    """call_forwarding (the pinned driver, the campaign): a SIGTERM to the caller reaches the
    child, whose handler runs; the caller returns the child's exit code."""
    import signal
    import threading
    import time
    import run_batch
    mark = tmp_path / "got"
    child = ("import signal, sys, time\n"
             "signal.signal(signal.SIGTERM, lambda *a: (open(%r, 'w').write('TERM'), sys.exit(7)))\n"
             "open(%r + '.up', 'w').close()\n"
             "time.sleep(60)\n" % (str(mark), str(mark)))

    def kill_me_when_up():
        t0 = time.time()
        while not os.path.exists(str(mark) + ".up") and time.time() - t0 < 30:
            time.sleep(0.05)
        os.kill(os.getpid(), signal.SIGTERM)
    before = signal.getsignal(signal.SIGTERM)
    threading.Thread(target=kill_me_when_up, daemon=True).start()
    assert run_batch.call_forwarding(["/usr/bin/python3", "-c", child]) == 7
    assert mark.read_text() == "TERM"
    assert signal.getsignal(signal.SIGTERM) is before          # the caller's own handler back


def test_a_resumed_run_costs_what_is_left_of_its_shear():
    import pytest
    import parameters as P
    import profiles
    p = P.validate({"N": 500, "strain_end": 4.0, "window_start": 2.0, "window_end": 4.0})
    shear = P.shear_schedule(p, P.contact_values(p)["dt_s"])[0]
    full, part = (profiles.cost([p], 1, done=d)["core_hours"] for d in (None, [0.75]))
    assert profiles.cost([p], 1, done=[0.0])["core_hours"] == full
    assert part == pytest.approx(full * 0.25 * shear / profiles.steps(p))


def test_the_phi_c_rate_profile_is_a_lammps_study_at_both_rates():
    """phic_rate: mu_s 0.5, mu_r 0, the seven phi at 10 and 100 1/s, N 500, costed at LAMMPS's
    throughput (its runs are LAMMPS's), a tenth of the time at 100 1/s of that at 10."""
    import pytest
    import parameters as P
    import profiles
    rows = [P.validate(r) for r in profiles.lines("phic_rate")]
    assert len(rows) == 14 and {(r["gamma"], r["N"]) for r in rows} == {(10.0, 500), (100.0, 500)}
    assert profiles.cost_scene("phic_rate") == "lammps" and profiles.cost_scene("paper") == "lebc"
    tp = {"lammps": 3.0e6, "frictvisco": 3.0e5}
    slow, fast = (profiles.line_seconds(r, tp, "lammps") for r in rows[:2])       # phi 0.56 at 10, then 100 1/s
    assert slow / fast == pytest.approx(10.0, rel=0.05)
    assert profiles.line_seconds(rows[0], tp, "lebc") == pytest.approx(10 * slow)


def test_the_cost_line_and_the_progress_line_share_one_estimate(tmp_path):
    """line_estimates reads a line's checkpoint once: its share done, and seconds left equal
    to profiles.cost's for the resumed run; an estimates file naming every line replaces
    them, one naming only some does not."""
    import json
    import pytest
    import parameters as P
    import profiles
    import run_batch
    ps = [P.validate({"N": 500, "strain_end": 4.0, "window_start": 2.0, "window_end": 4.0, "phi": phi})
          for phi in (0.58, 0.60)]
    todo = [(k + 2, P.run_name(p), p) for k, p in enumerate(ps)]
    shear = P.shear_schedule(ps[1], P.contact_values(ps[1])["dt_s"])[0]
    (tmp_path / (todo[1][1] + ".ckpt.json")).write_text(json.dumps({"params": ps[1], "done": 0.75 * shear}))
    start, secs, source = run_batch.line_estimates(todo, str(tmp_path), None, "lebc")
    assert start == {todo[0][1]: 0.0, todo[1][1]: pytest.approx(0.75)}
    assert secs[todo[1][1]] == pytest.approx(profiles.cost([ps[1]], 1, done=[0.75])["core_hours"] * 3600)
    assert secs[todo[0][1]] == pytest.approx(profiles.cost([ps[0]], 1)["core_hours"] * 3600)
    given = ("the planner's", {todo[0][1]: 10.0, todo[1][1]: 20.0})
    assert run_batch.line_estimates(todo, str(tmp_path), None, "lebc", given)[1:] == (
        {todo[0][1]: 10.0, todo[1][1]: 20.0}, "the planner's")
    assert run_batch.line_estimates(todo, str(tmp_path), None, "lebc", ("x", {todo[0][1]: 10.0}))[1] == secs
    assert "what is left of 1 resumed" in run_batch.estimate(todo, 1, (start, secs, source))


def test_make_study_cut_by_its_time_limit_still_writes_the_report(tmp_path):
    """`make study TIME_LIMIT=...`: the runs stop at the limit (interrupted, not complete),
    the report is written from what is complete all the same, and make exits non-zero
    naming what is left; before, the failed `runs` prerequisite skipped the report."""
    res, rep = tmp_path / "res", tmp_path / "rep"
    p = subprocess.run(["make", "--no-print-directory", "-C", ROOT, "study", "RESULTS=%s" % res,
                        "REPORT=%s" % rep, "TIME_LIMIT=3s", "JOBS=2"],
                       capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode != 0, p.stdout
    # a run still starting YADE when the signal comes dies with nothing written (missing)
    assert "time limit 3s reached" in p.stdout, p.stdout
    m = re.search(r"batch summary \(%s/quick\): (\d interrupted, )?1\d missing\n" % re.escape(str(res)), p.stdout)
    assert m, p.stdout
    assert "not every run is complete" in p.stdout and "make study again runs the rest" in p.stdout
    index = (rep / "index.md").read_text()
    assert "No complete runs yet" in index
    assert ("Skipped (not complete" in index) == bool(m.group(1))     # the interrupted runs are named


def test_batch_progress_line(tmp_path):
    """k of n lines done, and an ETA from the estimated work of the lines done; before a tenth
    of it is done, the plan's (400 s of estimates on 1 slot, 0 s elapsed: 6m40s)."""
    import json
    import run_batch
    import parameters as P
    ps = [P.validate(dict(N=250, phi=phi, mu_r=0.0, strain_end=1.0, window_start=0.5, window_end=1.0))
          for phi in (0.56, 0.60)]
    todo = [(k + 2, P.run_name(p), p) for k, p in enumerate(ps)]
    given = ("test", {P.run_name(ps[0]): 100.0, P.run_name(ps[1]): 300.0})
    prog = run_batch.BatchProgress(todo, str(tmp_path), run_batch.line_estimates(todo, str(tmp_path), None, "lebc", given))
    assert "0 of 2 lines done" in prog.line() and "ETA 6m40s (planned" in prog.line()
    # the long line half way through its shear (a partial result file): 150 of 400 s done
    (tmp_path / (P.run_name(ps[1]) + ".json")).write_text(json.dumps({
        "format": "granshear-result/1", "status": "running", "params": ps[1], "series": {"strain": [0.25, 0.5]}}))
    prog.t0 -= 150.0
    line = prog.line()
    assert "0 of 2 lines done" in line and "ETA ?" not in line
    assert re.search(r"ETA (\S+)", line).group(1) in ("4m10s", "4m11s")     # 150 s x 250 / 150
    (tmp_path / (P.run_name(ps[0]) + ".json")).write_text(json.dumps({"format": "granshear-result/1", "status": "complete", "params": ps[0]}))
    line = prog.line()
    assert "1 of 2 lines done" in line and "ETA ?" not in line
    # a drain with no line running: the batch is the line done, nothing is left
    prog.drain()
    line = prog.line()
    assert "1 of 1 lines done" in line and "ETA 0m00s" in line, line


def two_line_progress(tmp_path):
    """Two lines (phi 0.56 and 0.60, estimated 100 and 300 s) and a BatchProgress over them in
    tmp_path, with its logs folder."""
    import run_batch
    import parameters as P
    ps = [P.validate(dict(N=250, phi=phi, strain_end=1.0, window_start=0.5, window_end=1.0)) for phi in (0.56, 0.60)]
    todo = [(k + 2, P.run_name(p), p) for k, p in enumerate(ps)]
    given = ("test", {P.run_name(ps[0]): 100.0, P.run_name(ps[1]): 300.0})
    (tmp_path / "logs").mkdir(exist_ok=True)
    return ps, run_batch.BatchProgress(todo, str(tmp_path), run_batch.line_estimates(todo, str(tmp_path), None, "lebc",
                                                                                   given))


def test_a_drain_counts_the_lines_yade_batch_started_before_their_lock(tmp_path):
    """A drain in a line's first second (its log opened, no lock or result yet) keeps it in
    the batch; a log left by an earlier batch does not; a drain before any line started
    leaves no line, and the progress line says so (it divided by zero)."""
    import os
    import parameters as P
    ps, prog = two_line_progress(tmp_path)
    _, empty = two_line_progress(tmp_path)
    empty.drain()
    assert empty.todo == [] and "no line to run" in empty.line()
    old, new = (tmp_path / "logs" / (P.run_name(p) + ".log") for p in ps)
    old.write_text("an earlier batch\n")
    os.utime(old, (prog.t0 - 600, prog.t0 - 600))
    new.write_text("")
    prog.drain()
    assert [d for _, d, _ in prog.todo] == [P.run_name(ps[1])]
    assert "0 of 1 lines done" in prog.line() and "ETA 5m00s (planned" in prog.line()


def test_planner_estimates_drive_the_cost_line_and_bad_ones_are_refused(tmp_path):
    """--estimates (what studies/campaign.py writes from this machine's runs) replaces the
    benchmark's estimate when it names every line; a file that is not one exits 2, naming it."""
    import json
    t = tmp_path / "t.table"
    t.write_text(COLS + "a 150 0.58 0.05 0 0.05 0.005 0 0.4\nb 150 0.60 0.05 0 0.05 0.005 0 0.4\n")
    est = tmp_path / "e.json"
    est.write_text(json.dumps({"source": "the planner's test figures", "seconds": {"a": 5400.0, "b": 1800.0}}))
    p = drive(t, tmp_path / "res", "--dry-run", "--estimates", str(est))
    assert p.returncode == 0, p.stdout
    # 2 h on one core, 1.5 h of wall time on 2 jobs (the longest run), from the planner
    assert "2 runs, 2.00 core-hours; about 1.5 h wall time on 2 parallel jobs" in p.stdout
    assert "throughput from the planner's test figures" in p.stdout
    est.write_text(json.dumps({"source": "partial", "seconds": {"a": 5400.0}}))
    p = drive(t, tmp_path / "res", "--dry-run", "--estimates", str(est))
    assert "throughput from partial" not in p.stdout and "estimated cost: 2 runs" in p.stdout
    est.write_text(json.dumps({"source": "x", "seconds": {"a": -1}}))
    p = drive(t, tmp_path / "res", "--dry-run", "--estimates", str(est))
    assert p.returncode == 2 and "--estimates %s: seconds of a" % est in p.stdout and "Traceback" not in p.stderr
    est.write_text("not json")
    p = drive(t, tmp_path / "res", "--dry-run", "--estimates", str(est))
    assert p.returncode == 2 and "not an estimates file" in p.stdout


def test_slurm_dry_run_plans_like_yade_batch(tmp_path):
    """studies/slurm.py submit --dry-run needs no cluster: it refuses nothing valid, prints the
    same cost line as run_batch and an array script over the lines without a result (the
    SLURM path's planning, run here so `make test` sees it, not only `make test-slurm`)."""
    t = tmp_path / "t.table"
    t.write_text(COLS + "a 150 0.58 0.05 0 0.05 0.005 0 0.4\n"
                        "b 150 0.60 0.05 0 0.05 0.005 0 0.4\n")
    p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "studies", "slurm.py"), "submit", str(t),
                        str(tmp_path / "res"), "--dry-run", "--cores", "2"],
                       capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "estimated cost: 2 runs" in p.stdout
    assert "#SBATCH --array=2,3\n" in p.stdout, p.stdout
    assert "YADE_BATCH=" in p.stdout


def test_pinned_worktrees_no_process_uses_are_pruned(tmp_path):
    """A new revision's pinned tree removes the older ones, but not one a running batch names
    (its scene, its driver) on its command line."""
    import sys
    import time
    import run_batch
    folder = tmp_path / "pinned"
    trees = [folder / name for name in ("old", "busy")]
    for tree in trees:
        subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", str(tree), "HEAD"], check=True,
                       capture_output=True)
    user = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)",
                             str(trees[1] / "yade_scripts" / "lammps_shear.py")])
    t0 = time.time()              # Popen can return before /proc shows the new command line
    while "busy" not in open("/proc/%d/cmdline" % user.pid).read() and time.time() - t0 < 10:
        time.sleep(0.05)
    try:
        assert run_batch.prune_pinned(str(folder)) == [str(trees[0])]
        assert not trees[0].exists() and (trees[1] / "Makefile").exists()
    finally:
        user.kill()
        user.wait()
    assert run_batch.prune_pinned(str(folder)) == [str(trees[1])]
    listed = subprocess.run(["git", "-C", ROOT, "worktree", "list"], capture_output=True, text=True).stdout
    assert str(folder) not in listed


def test_a_line_that_keeps_no_checkpoint_starts_only_if_it_ends_in_time(tmp_path):
    """late_start: the next line is the first whose log yade-batch has not opened; it is late
    where 1.3 x its estimate x the batch's pace (the wall over estimate of the lines completed
    last, one per job slot; 1 before any) exceeds the time left; the guard is the LAMMPS
    scene's only."""
    import json
    import os
    import run_batch
    import parameters as P
    ps, prog = two_line_progress(tmp_path)
    assert prog.next_line() == P.run_name(ps[0]) and prog.pace() == 1.0
    (tmp_path / "logs" / (P.run_name(ps[0]) + ".log")).write_text("")
    assert prog.next_line() == P.run_name(ps[1])
    assert prog.late_start(400.0) is None                                  # 1.3 x 300 = 390 s fit in 400
    assert prog.late_start(350.0) == (P.run_name(ps[1]), pytest.approx(300.0), 1.0)
    (tmp_path / (P.run_name(ps[0]) + ".json")).write_text(json.dumps({
        "format": "granshear-result/1", "status": "complete", "params": ps[0], "cost": {"wall_s": 150.0}}))
    assert prog.pace() == pytest.approx(1.5)                               # 150 s for an estimate of 100
    assert prog.late_start(500.0) == (P.run_name(ps[1]), pytest.approx(450.0), pytest.approx(1.5))   # 1.3 x 450 > 500
    assert prog.late_start(600.0) is None
    (tmp_path / "logs" / (P.run_name(ps[1]) + ".log")).write_text("")
    assert prog.next_line() is None and prog.late_start(1.0) is None
    # the pace is the last completed line's on one slot (the load now), not every line's median
    done = tmp_path / (P.run_name(ps[1]) + ".json")
    done.write_text(json.dumps({"format": "granshear-result/1", "status": "complete", "params": ps[1],
                                "cost": {"wall_s": 300.0}}))
    t = os.path.getmtime(tmp_path / (P.run_name(ps[0]) + ".json")) + 60
    os.utime(done, (t, t))
    assert prog.pace() == pytest.approx(1.0)
    prog.jobs = 2                                                          # one per slot: both lines
    assert prog.pace() == pytest.approx(1.25)
    assert run_batch.KEEPS_CHECKPOINTS == {"lebc": True, "sbc": True, "lammps": False}


def test_a_pinned_tree_with_a_queued_slurm_job_is_kept(tmp_path, monkeypatch):
    """run_batch.slurm_jobs_queued: a tree without a jobs file is free; with one, it is kept
    while squeue lists one of its jobs (an array task as JOB_TASK), or when squeue cannot be
    run (its tasks run on other nodes, which no local process list shows)."""
    import run_batch
    tree = tmp_path / "tree"
    tree.mkdir()
    assert not run_batch.slurm_jobs_queued(str(tree))
    (tree / run_batch.SLURM_JOBS_FILE).write_text("123\n")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    squeue = bin_dir / "squeue"
    monkeypatch.setenv("PATH", str(bin_dir))
    assert run_batch.slurm_jobs_queued(str(tree))                       # no squeue: kept
    for listed, queued in (("123_4\n77\n", True), ("77\n1234_1\n", False), ("", False)):
        squeue.write_text("#!/bin/sh\nprintf '%s'\n" % listed.replace("\n", "\\n"))
        squeue.chmod(0o755)
        assert run_batch.slurm_jobs_queued(str(tree)) == queued, listed
    squeue.write_text("#!/bin/sh\nexit 1\n")                           # no controller: kept
    assert run_batch.slurm_jobs_queued(str(tree))
