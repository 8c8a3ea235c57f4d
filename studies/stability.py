"""Stiff and extreme cases: each must run stably with sensible numbers, or be refused, or be
stopped by a guard with a clear message; none may abort YADE or hang.

    /usr/bin/python3 studies/stability.py [RESULTS_DIR] [--jobs 2]      # make stability

Small cells (N = 200) and short strains keep the table to minutes.  Writes
RESULTS_DIR/stability.md and .csv: case, outcome, exit status, max overlap/d, the kinetic
energy at the end over its guard reference, tau/sigma (with its SE), and wall time.  The
dt = tc/5 case is compared with the baseline at tc/50 in units of the combined SE.
"""
import argparse
import concurrent.futures as cf
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENE = os.path.join(ROOT, "yade_scripts", "lebc_shear.py")
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
from granshear_analysis import cli  # noqa: E402
import profiles  # noqa: E402
import pandas as pd  # noqa: E402
from granshear_analysis import results  # noqa: E402
from granshear_analysis.files import write_atomic, write_csv  # noqa: E402
BASE = dict(N=200, phi=0.60, mu_s=0.5, mu_r=0.1, gamma=100.0, strain_end=0.6, window_start=0.3,
            window_end=0.6, sample_strain=0.01, checkpoint_strain=0.0)
CASES = [
    ("baseline (mu_s 0.5, mu_r 0.1, phi 0.60, dt tc/50)", {}),
    ("kn x 100, dt from its tc", dict(stiffness_scale=100.0, strain_end=0.2, window_start=0.1, window_end=0.2)),
    ("mu_s = 0", dict(mu_s=0.0)),
    ("mu_s = 2", dict(mu_s=2.0)),
    ("mu_r = 1", dict(mu_r=1.0)),
    ("phi = 0.66 (above jamming)", dict(phi=0.66)),
    ("gamma = 1000 1/s", dict(gamma=1000.0)),
    ("dt = tc/2 (refused)", dict(dt_frac=0.5)),
    ("dt = tc/5 (largest allowed)", dict(dt_frac=0.2)),
    ("smallest allowed N at phi 0.60", dict(N=144)),
]
TIMEOUT_S = 900


def run_case(name, over, out):
    """One stiff case: its table, a run of the scene under a timeout, its outcome (complete, refused, guarded, hung) and values.

    Returns
    -------
    dict
        The case's row.
    """
    p = dict(BASE, **over)
    desc = "case%02d" % [c[0] for c in CASES].index(name)
    folder = os.path.join(out, desc)
    table = os.path.join(folder, "case.table")
    os.makedirs(folder, exist_ok=True)
    profiles.write_lines(table, [p], list(p), "granshear stability case %s (studies/stability.py)" % name,
                         names=[desc])
    env = dict(os.environ, GRANSHEAR_RESULTS=folder, YADE_BATCH=table + ":3", OMP_NUM_THREADS="1")
    env.pop("DISPLAY", None)
    t0 = time.time()
    try:
        proc = subprocess.run(["yade", "-n", "-j1", "-x", SCENE], env=env, capture_output=True, text=True,
                              timeout=TIMEOUT_S, stdin=subprocess.DEVNULL)
        rc, text = proc.returncode, proc.stdout + proc.stderr
    except subprocess.TimeoutExpired:
        rc, text = None, "hung: killed after %d s" % TIMEOUT_S
    wall = time.time() - t0
    res = results.read(os.path.join(folder, desc + ".json"))[1]     # None: no (readable) result file
    msg = [line for line in text.splitlines() if "granshear:" in line and ("error" in line or "STOPPED" in line
                                                                         or "FAILED" in line)]
    outcome = {0: "stable", 2: "refused", 3: "stopped by a guard"}.get(rc, "CRASHED (exit %s)" % rc if rc is not None else "HUNG")
    row = {"case": name, "outcome": outcome, "exit": rc, "wall_s": wall,
           "message": (msg[-1].split("granshear: ", 1)[1] if msg else "")}
    if res and res.get("series"):
        s = res["series"]
        row["max_overlap_d"] = max(s["overlap_max_d"]) if s["overlap_max_d"] else math.nan
        ke_ref = 0.5 * p["N"] * res["derived"]["mass_kg"] * ((p["gamma"] * res["derived"]["L_m"]) ** 2 + res["params"]["pack_v_rms"] ** 2)
        row["ke_end_over_ref"] = s["ke_fluct_J"][-1] / ke_ref if s["ke_fluct_J"] else math.nan
        row["steps"] = res["cost"].get("steps")
    if res and res.get("steady"):
        row["tau_sigma"] = res["steady"]["mu_app"]["mean"]
        row["tau_sigma_se"] = res["steady"]["mu_app"]["se"]
        row["overlap_mean_d"] = res["steady"]["overlap_mean_d"]["mean"]
    return row


def markdown(rows, note):
    """The cases as a Markdown table, with the note below.

    Returns
    -------
    str
    """
    cols = ["case", "outcome", "max_overlap_d", "ke_end_over_ref", "tau_sigma", "tau_sigma_se", "wall_s", "message"]
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        out.append("| " + " | ".join(("%.4g" % r[c]) if isinstance(r.get(c), float) else str(r.get(c, ""))
                                     for c in cols) + " |")
    return "\n".join(out) + "\n\n" + note + "\n"


def main(argv=None):
    """Run every case (two at a time) and write stability.md.

    Returns
    -------
    int
        The exit code (1: a case ended otherwise than expected).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="?", default=os.path.join("results", "stability"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    os.makedirs(a.results, exist_ok=True)
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(run_case, name, over, a.results) for name, over in CASES]
        rows = [f.result() for f in futs]
    for r in rows:
        print("%-50s %-20s %s" % (r["case"], r["outcome"], r["message"]), flush=True)
    base = rows[0]
    big = [r for r in rows if r["case"].startswith("dt = tc/5")][0]
    note = "Base case: %s. KE reference: 1/2 N m ((gamma L)^2 + v_rms^2)." % \
        ", ".join("%s=%g" % kv for kv in BASE.items())
    if "tau_sigma" in big and "tau_sigma" in base:
        d = big["tau_sigma"] - base["tau_sigma"]
        se = math.hypot(big["tau_sigma_se"], base["tau_sigma_se"])
        note += ("  dt = tc/5 against tc/50: tau/sigma differs by %.4f, %.1f combined SE (one short run each;"
                 " the error-against-run-time study, issue 7, measures it properly)." % (d, abs(d) / se))
    write_csv(pd.DataFrame(rows, columns=sorted({k for r in rows for k in r})), os.path.join(a.results, "stability.csv"))
    write_atomic(os.path.join(a.results, "stability.md"), "# Stiff and extreme cases\n\n" + markdown(rows, note))
    print("wrote %s" % os.path.join(a.results, "stability.md"))
    bad = [r for r in rows if r["outcome"].startswith(("CRASHED", "HUNG"))]
    return 1 if bad else 0


if __name__ == "__main__":
    cli.run(main)
