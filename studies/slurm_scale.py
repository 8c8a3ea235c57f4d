"""Scale check of the SLURM path: the same tiny study (4 equal lines) on a local
single-node cluster offering 1 core, then 2 cores.  Prints the wall times and their ratio
(close to 2 on an idle 2-core machine).  A figure, not an assertion: machines here are
shared and noisy.  Run by `make test-slurm`."""
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
from granshear_analysis import cli  # noqa: E402

import slurm                            # noqa: E402
from slurm_local import LocalCluster    # noqa: E402

TABLE = ("description N phi strain_end window_start window_end sample_strain checkpoint_strain seed\n" +
         "".join("s%d 150 0.6 0.2 0.1 0.2 0.01 0 %d\n" % (k, k) for k in range(4)))


def timed(cpus, folder):
    """The wall time of the scale table on a local cluster of `cpus` CPUs.

    Returns
    -------
    (float, int)
        s, and the driver's exit code.
    """
    with LocalCluster(cpus=cpus) as cl:
        os.environ["SLURM_CONF"] = cl.env["SLURM_CONF"]
        t = os.path.join(folder, "t.table")
        with open(t, "w") as f:
            f.write(TABLE)
        t0 = time.time()
        rc = slurm.main(["submit", t, os.path.join(folder, "res%d" % cpus), "--wait", "--timeout", "900",
                         "--poll", "0.2"])       # the wall time to 0.2 s, not to the default 2 s
        return time.time() - t0, rc


def main():
    """The same table on 1 and on 2 CPUs: the wall times and their ratio.

    Returns
    -------
    int
        The exit code.
    """
    with tempfile.TemporaryDirectory() as d:
        w1, rc1 = timed(1, d)
        w2, rc2 = timed(2, d)
    print("SCALE tiny study (4 lines, N=150, gamma*t 0.2): 1 core %.1f s, 2 cores %.1f s, speed-up %.2f"
          % (w1, w2, w1 / w2))
    return rc1 or rc2


if __name__ == "__main__":
    cli.run(main)
