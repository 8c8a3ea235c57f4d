"""The study tables on a real single-node SLURM cluster (munged, slurmctld, slurmd started
here as child processes): results complete and bitwise identical to yade-batch's, and a
cancelled array task reruns alone, from its checkpoint.  Run by `make test-slurm`."""
import json
import os
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (the repository's folders on sys.path)

import run_batch         # noqa: E402
import slurm             # noqa: E402
from slurm_local import LocalCluster  # noqa: E402

COLS = "description N phi strain_end window_start window_end sample_strain checkpoint_strain seed\n"


def results(folder):
    out = {}
    for f in os.listdir(folder):
        if f.endswith(".json") and ".ckpt" not in f and not f.startswith("slurm"):
            with open(os.path.join(folder, f)) as fh:
                out[f] = json.load(fh)
    return out


@pytest.fixture(scope="module")
def cluster():
    with LocalCluster(cpus=2) as cl:
        old = os.environ.get("SLURM_CONF")
        os.environ["SLURM_CONF"] = cl.env["SLURM_CONF"]
        yield cl
        if old is None:
            os.environ.pop("SLURM_CONF")
        else:
            os.environ["SLURM_CONF"] = old


def test_array_matches_yade_batch_bitwise(cluster, tmp_path):
    t = tmp_path / "t.table"
    t.write_text(COLS + "".join("p%d 150 %g 0.15 0.05 0.15 0.01 0.05 3\n" % (k, phi)
                                for k, phi in enumerate((0.58, 0.60, 0.62))))
    rs, rb = tmp_path / "slurm", tmp_path / "batch"
    assert slurm.main(["submit", str(t), str(rs), "--wait", "--timeout", "600"]) == 0
    assert run_batch.main([str(t), str(rb), "--jobs", "2"]) == 0
    a, b = results(rs), results(rb)
    assert sorted(a) == sorted(b) and len(a) == 3
    for name in a:
        assert a[name]["status"] == "complete"
        assert a[name]["provenance"]["batch_line"].endswith(":%d" % (int(name[1]) + 2))
        assert a[name]["steady"] == b[name]["steady"] and a[name]["series"] == b[name]["series"], name
    script = open(rs / "slurm-array.sh").read()
    assert "#SBATCH --array=2,3,4" in script and "--cpus-per-task=1" in script and "--requeue" in script
    # resubmitting a finished study submits nothing
    assert slurm.main(["submit", str(t), str(rs), "--wait"]) == 0


def test_cancelled_task_reruns_alone_from_its_checkpoint(cluster, tmp_path):
    t = tmp_path / "t.table"
    t.write_text(COLS + "short 150 0.6 0.1 0 0.1 0.01 0 4\n"
                        "long 150 0.6 1.2 0.6 1.2 0.01 0.1 4\n")
    rs = tmp_path / "slurm"
    rc, job = slurm.submit(slurm_args(t, rs))
    assert rc == 0 and job
    ck = rs / "long.ckpt.json"
    t0 = time.time()
    while not ck.exists() and time.time() - t0 < 300:
        time.sleep(0.2)
    assert ck.exists(), "no checkpoint of the long line"
    subprocess.run(["scancel", "%s_3" % job], check=True)
    while slurm.in_queue(job):
        time.sleep(0.5)
    short_mtime = os.path.getmtime(rs / "short.json")
    assert run_batch.line_status(str(rs), "short")[0] == "complete"
    # the task leaves the queue only after its run has stopped and let go of its lock
    long_status = run_batch.line_status(str(rs), "long")
    assert long_status[0] == "interrupted", long_status
    rc, job2 = slurm.submit(slurm_args(t, rs))
    assert rc == 0 and job2
    assert "#SBATCH --array=3\n" in open(rs / "slurm-array.sh").read()       # only that line
    assert slurm.wait(job2, str(t), str(rs), "lebc", 600) == 0
    r = json.loads((rs / "long.json").read_text())
    assert r["status"] == "complete" and r["provenance"]["resumed"][0]["at_shear_step"] > 0
    assert os.path.getmtime(rs / "short.json") == short_mtime


def slurm_args(table, results):
    ap = slurm.main.__globals__["argparse"]
    ns = ap.Namespace(table=str(table), results=str(results), scene_kind="lebc", partition=None, account=None,
                      sbatch_extra=None, preamble=None, margin=1.5, max_parallel=0, cores=2,
                      bench=os.path.join(ROOT, "results", "bench.json"), dry_run=False, pinned=False)
    return ns


def test_a_pinned_array_runs_heads_scene_and_keeps_its_tree_while_queued(cluster, tmp_path):
    """submit --pinned: the tasks run the scene of a clean worktree of HEAD under
    RESULTS/pinned, whose revision the results carry; the tree names its job, and
    run_batch.prune_pinned removes it only once the job has left the queue."""
    t = tmp_path / "t.table"
    t.write_text(COLS + "p0 150 0.60 0.15 0.05 0.15 0.01 0.05 3\n")
    rs = tmp_path / "slurm"
    assert slurm.main(["submit", str(t), str(rs), "--pinned", "--wait", "--timeout", "600"]) == 0
    rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    tree = rs / "pinned" / rev[:12]
    script = open(rs / "slurm-array.sh").read()
    assert "-x %s" % (tree / "yade_scripts" / "lebc_shear.py") in script
    r = results(rs)["p0.json"]
    assert r["status"] == "complete" and r["provenance"]["git_revision"].startswith(rev[:10])
    jobs = (tree / run_batch.SLURM_JOBS_FILE).read_text().split()
    assert len(jobs) == 1 and not run_batch.slurm_jobs_queued(str(tree))      # it has left the queue
    assert run_batch.prune_pinned(str(rs / "pinned")) == [str(tree)] and not tree.exists()
