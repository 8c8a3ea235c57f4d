"""The cost of a step of each LAMMPS pair the reference scene runs, measured on one packed,
sheared state in one process, so that the ratios are of the same machine at the same moment.

    /usr/bin/python3 studies/bench_lammps.py [--state STATE_DATA] [--steps 2000] [--rounds 2]
                                             [--out results/bench_lammps/bench_lammps.json]

Without --state the reference scene packs and shears a cell for a moment first (N 2000,
phi 0.60, mu_s 0.5, mu_r 0.1, 100 1/s, tc/50: yade_scripts/lammps_shear.py into
results/bench_lammps) and its exported state is used.  Each pair runs STEPS steps of the
scene's shear from that state, in ROUNDS interleaved rounds (the median is reported):

* granular                 LAMMPS's pair granular, the paper's model at mu_r 0 (the base)
* granular + rolling sds   the same with its rolling spring at mu_r 0.1 (the default reading of eq. 5)
* granular + Python spin   the same with eq. 5 on the own spin in LAMMPS's Python (lammps_own_spin)
* lsd truncate             build/lmp_granshear's granshear/lsd, the spring reset (as granular)
* lsd truncate + rolling   the same with its rolling spring (the scene's mu_r > 0: pair granular's
                           rolling sds with the displacement kept the same from either atom)
* lsd truncate + own spin  the same with eq. 5 on the own spin in the pair's C++ (the scene's)
* lsd keep                 the spring kept on sliding; + rolling, + own spin as above

It prints ms a step, particle-steps/s and the ratio to the base, and writes them to --out.
A figure, not an assertion: machines here are shared and noisy.  Run by `make bench-lammps`.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import harness                    # noqa: E402
import lammps_export as lx        # noqa: E402
import parameters as P            # noqa: E402
from granshear_analysis import cli, files   # noqa: E402

SCENE_PARAMS = dict(N=2000, phi=0.60, mu_s=0.5, mu_r=0.1, gamma=100.0, dt_frac=0.02, strain_end=0.02,
                    window_start=0.01, window_end=0.02, sample_strain=0.001)
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms")


def pairs(mu_r=SCENE_PARAMS["mu_r"]):
    """[(label, executable, pair_style, own-spin input lines, the pair's rolling mu_r)] of the
    benchmark, the base first."""
    granular = lx.pair_style("truncate")
    out = [("granular", granular[0], granular[1], "", 0.0),
           ("granular + rolling sds", granular[0], granular[1], "", mu_r),
           ("granular + Python spin", granular[0], granular[1], None, 0.0)]      # None: the reference's lines
    for spring in ("truncate", "keep"):
        out.append(("lsd %s" % spring, lx.GRANSHEAR_LMP, "granshear/lsd " + spring, "", 0.0))
        out.append(("lsd %s + rolling" % spring, lx.GRANSHEAR_LMP, "granshear/lsd " + spring, "", mu_r))
        exe, style = lx.pair_style(spring, (mu_r, True))
        out.append(("lsd %s + own spin" % spring, exe, style, lx.OWN_SPIN_LINES, 0.0))
    return out


def scene_state(folder, p):
    """The exported state of a short reference-scene run of `p` (SCENE_PARAMS validated) in
    `folder` (made once).

    Returns
    -------
    (str, dict)
        The state.data path and the run's result (its contact's cn).
    """
    name = "lebc_" + P.run_name(p)       # the scene's result file's stem
    result = os.path.join(folder, name + ".json")
    state = os.path.join(folder, name + ".lammps", "state.data")
    if not (os.path.exists(result) and os.path.exists(state)):
        env = dict(os.environ, OMP_NUM_THREADS="1", GRANSHEAR_RESULTS=folder)
        env.pop("DISPLAY", None)
        args = ["yade", "-n", "-j1", "-x", os.path.join(ROOT, "yade_scripts", "lammps_shear.py")] + [
            "%s=%r" % kv if isinstance(kv[1], str) else "%s=%g" % kv for kv in SCENE_PARAMS.items()]
        print("granshear: packing the benchmark's cell (%s)" % " ".join(args[4:]), flush=True)
        try:
            r = subprocess.run(args, env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True)
        except OSError as exc:
            raise RuntimeError("yade could not be started: %s" % exc) from exc
        if r.returncode != 0 or not os.path.exists(state):
            raise RuntimeError("the scene failed (exit %d): %s" % (r.returncode, (r.stdout + r.stderr)[-1500:]))
    with open(result) as f:
        return state, json.load(f)


def time_pair(work, label, exe, style, own, mu_r, state, p, dv, cn, steps):
    """Seconds a step of one pair from `state` (LAMMPS's own loop time, setup excluded), with
    the scene's contact values, step and skin for the parameters `p` (their derived `dv`);
    mu_r > 0 adds pair granular's rolling spring.

    Returns
    -------
    float
    """
    tag = re.sub(r"[^a-z0-9]+", "_", label.lower())
    if own is None:
        own = lx.own_spin_reference_lines(work, p["mu_r"], dv["dt_s"], True)
    coeff = lx.pair_coeff("paper", dv["kn_target_N_m"], dv["kt_target_N_m"], cn, p["mu_s"], mu_r, dv["R_m"], style=style)
    lx.write_input(os.path.join(work, "in." + tag), os.path.abspath(state), tag + ".log", dv["dt_s"], p["gamma"],
                   steps, steps, coeff, 0.1 * dv["R_m"], thermo=lx.THERMO_SHEAR + (lx.THERMO_OWN_SPIN if own else ""),
                   extra=own, style=style)
    subprocess.run([exe, "-in", "in." + tag, "-screen", "none", "-log", tag + ".log"], cwd=work, check=True,
                   stdin=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    with open(os.path.join(work, tag + ".log")) as f:
        loops = LOOP.findall(f.read())
    seconds, n_steps, _ = loops[-1]
    return float(seconds) / int(n_steps)


def main(argv=None):
    """Time every pair, print the table, write --out.

    Returns
    -------
    int
        The exit code (1: the scene failed to make the cell, 2: bad input).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--state", default=None, help="a LAMMPS data file of a packed cell (the scene's state.data)")
    ap.add_argument("--cn", type=float, default=None, help="with --state: the normal dashpot (N s/m); default the"
                    " paper's at the paper's granules")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "bench_lammps", "bench_lammps.json"))
    a = ap.parse_args(argv)
    if a.steps < 10 or a.rounds < 1:
        print("granshear: --steps %d, --rounds %d: at least 10 steps and 1 round; nothing was run" % (a.steps, a.rounds))
        return 2
    if a.state is not None and not os.path.exists(a.state):
        print("granshear: --state %s: no such file; nothing was run" % a.state)
        return 2
    folder = os.path.dirname(os.path.abspath(a.out))
    os.makedirs(folder, exist_ok=True)
    failed = lx.ensure_granshear_lmp()
    if failed:
        print("granshear: build/lmp_granshear could not be built (`make setup-lammps`): %s" % failed)
        return 2
    p = P.validate(dict(SCENE_PARAMS))
    dv = P.derived(p)                                      # the scene's dt, contact values, radius
    if a.state is None:
        try:
            state, result = scene_state(folder, p)
        except RuntimeError as exc:
            print("granshear: the benchmark's cell could not be made in %s: %s; nothing was timed" % (folder, exc))
            return 1
        cn = result["contact"]["cn_N_s_m"]
    else:
        state, cn = a.state, a.cn or P.damping_coefficient(dv["kn_target_N_m"], dv["mass_kg"] / 2.0)
    with open(state) as f:
        n_atoms = int(next(line for line in f if line.strip().endswith("atoms")).split()[0])
    work = os.path.join(folder, "runs")
    os.makedirs(work, exist_ok=True)
    todo = pairs()
    times = {entry[0]: [] for entry in todo}
    t0 = time.time()
    for k in range(a.rounds):
        for label, exe, style, own, mu_r in todo:
            times[label].append(time_pair(work, label, exe, style, own, mu_r, state, p, dv, cn, a.steps))
            print("granshear: round %d/%d %-24s %.3f ms a step (%s elapsed)" % (
                k + 1, a.rounds, label, 1e3 * times[label][-1], harness._hms(time.time() - t0)), flush=True)
    base = statistics.median(times["granular"])
    rows = [{"pair": label, "pair_style": style, "ms_per_step": 1e3 * statistics.median(times[label]),
             "particle_steps_per_s": n_atoms / statistics.median(times[label]),
             "x_base": statistics.median(times[label]) / base, "rounds_ms": [1e3 * t for t in times[label]]}
            for label, _, style, _, _ in todo]
    print("BENCH LAMMPS pairs, N %d, %d steps x %d rounds (median), %s:" % (n_atoms, a.steps, a.rounds,
                                                                        harness.cpu_model()))
    for r in rows:
        print("  %-24s %7.3f ms a step  %.3g particle-steps/s  %.2f x granular" % (
            r["pair"], r["ms_per_step"], r["particle_steps_per_s"], r["x_base"]))
    files.write_atomic(a.out, json.dumps({"N": n_atoms, "steps": a.steps, "rounds": a.rounds, "state": state,
                                          "cpu_model": harness.cpu_model(), "measured_utc": time.strftime(
                                              "%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "pairs": rows}, indent=1))
    print("granshear: wrote %s" % a.out)
    return 0


if __name__ == "__main__":
    cli.run(main)
