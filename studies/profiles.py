"""Study profiles: which runs a study holds, as yade-batch table lines, and what they cost.

    /usr/bin/python3 studies/profiles.py table quick results/quick/study.table
    /usr/bin/python3 studies/profiles.py cost results/quick/study.table [--jobs 2]

Profiles
* paper  The Lees-Edwards study of Persson & Frenning (2013): mu_s {0.1,0.3,0.5,0.7,0.9} x
         mu_r {0,0.1,0.2} x phi {0.56..0.62} x gamma {10,100} 1/s, N = 2000, dt = tc/50,
         gamma*t to 12, averages over 6..12 (210 runs).
* quick  A reduced study that runs in minutes on 2 cores and still shows the trends:
         mu_s {0.3,0.7} x mu_r {0,0.1} x phi {0.56,0.58,0.60,0.62}, gamma = 100 1/s only,
         N = 250, dt = tc/10, gamma*t to 7.5, averages over 3..7.5 (16 runs).  Its numbers
         are not the paper's: smaller cell, coarser step, shorter window.  The setting is the
         error-against-run-time study's pick among its quick candidates (studies/settings.py
         QUICK_CANDIDATES, four seeds each): the least worst-case rms error of a single run
         (QUICK_PROFILE names it; docs/ACCURACY.md has the earlier picks).
* paper_equivalent  The paper's grid at the cheapest setting whose measured error stays
         within the statistical uncertainty of the paper's setting (the error-against-run-time
         study, issue 7): dt = tc/15, otherwise the paper's.  Measured on three of the four
         reference cases (c1, c2, c3, all at 100 1/s); tc/10 was the pick on c1 and c2 and
         missed the bound without rolling friction (c3).
* sbc_paper, sbc_quick  The baffled box (yade_scripts/sbc_shear.py): H/L = 1, 2, 4 with
         N = 2000, 4000, 8000, mu_s = 0.5, mu_r = 0.1, both shear rates, phi 0.56..0.62
         (42 runs); the quick variant H/L = 1, 2 with N = 250, 500 at 100 1/s (8 runs).
Every line is an independent job with its own result file, named by its description, so
any scheduler can run the same lines.
"""
import argparse
import itertools
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
from granshear_analysis import cli  # noqa: E402

import packing                       # noqa: E402  (pure-Python helpers only)
import parameters as P               # noqa: E402
from granshear_analysis.files import write_atomic  # noqa: E402

from settings import PAPER_SETTING, PHI_PAPER, QUICK_CANDIDATES, fixed_setting  # noqa: E402,F401  (re-exported)

QUICK_PROFILE = "q-t7.5"     # the quick candidate the quick profile runs (below)
PROFILES = {
    "paper": dict(grid=dict(mu_s=(0.1, 0.3, 0.5, 0.7, 0.9), mu_r=(0.0, 0.1, 0.2), phi=PHI_PAPER,
                            gamma=(10.0, 100.0)),
                  fixed=dict(PAPER_SETTING)),
    # the quick candidate whose single run is nearest the paper's setting (make error-vs-runtime,
    # studies/reference/frontier_quick.csv; tests/test_frontier.py holds this to it)
    "quick": dict(grid=dict(mu_s=(0.3, 0.7), mu_r=(0.0, 0.1), phi=(0.56, 0.58, 0.60, 0.62),
                            gamma=(100.0,)),
                  fixed=dict(QUICK_CANDIDATES[QUICK_PROFILE])),
    # the cheapest setting measured to stay within the paper setting's uncertainty
    # (make error-vs-runtime, studies/reference/frontier_recommended.csv; tests/test_frontier.py
    # checks that this profile is that measurement's): measured on cases c1, c2, c3 (100 1/s),
    # not yet at 10 1/s (c4)
    "paper_equivalent": dict(grid=dict(mu_s=(0.1, 0.3, 0.5, 0.7, 0.9), mu_r=(0.0, 0.1, 0.2), phi=PHI_PAPER,
                                       gamma=(10.0, 100.0)),
                             fixed=dict(PAPER_SETTING, dt_frac=1.0 / 15.0)),
    # Does the critical filling fraction move with the rate? Table 4 is at 10 1/s, the campaign at
    # 100 1/s, and phi_c is the second measure of the friction's scale in the gap's attribution
    # (docs/PAPER_COMPARISON.md): mu_s 0.5, mu_r 0, the seven phi at both rates, N 500 (phi_c's
    # shift between the rates, not its value at N 2000), in LAMMPS (the paper's model, ~10x
    # YADE's speed): `make study PROFILE=phic_rate SCENE=lammps`
    "phic_rate": dict(engine="lammps", grid=dict(mu_s=(0.5,), mu_r=(0.0,), phi=PHI_PAPER, gamma=(10.0, 100.0)),
                      fixed=dict(PAPER_SETTING, N=500, dt_frac=1.0 / 15.0, window_start=3.0)),
    # the baffled box (sbc_shear.py): H/L = 1, 2, 4 with N = 2000, 4000, 8000 (section 2.3.2)
    "sbc_paper": dict(scene="sbc",
                      grid=dict(size=((1.0, 2000), (2.0, 4000), (4.0, 8000)), mu_s=(0.5,), mu_r=(0.1,),
                                phi=PHI_PAPER, gamma=(10.0, 100.0)),
                      fixed={k: v for k, v in PAPER_SETTING.items() if k != "N"}),
    "sbc_quick": dict(scene="sbc",
                      grid=dict(size=((1.0, 250), (2.0, 500)), mu_s=(0.5,), mu_r=(0.1,),
                                phi=(0.56, 0.58, 0.60, 0.62), gamma=(100.0,)),
                      fixed=dict(dt_frac=1.0 / 25.0, strain_end=3.0, window_start=1.5,
                                 window_end=3.0, sample_strain=0.01)),
}

# Throughput (particle-steps per second, one core) used for cost estimates when no
# benchmark of this machine exists yet (results/bench.json, written by `make bench`).
# Measured on this platform (2-vCPU AMD EPYC, YADE 2023.02a, N = 500, phi = 0.60,
# gamma = 100 1/s, dt = tc/50, sampling on) by yade_scripts/bench.py on 2026-12-13 (12 rounds,
# medians; viscel not benchmarked, taken as frictvisco's).  Throughput falls slowly with N
# (SPEC.md: 1.8e6 at N = 250 to 1.4e6 at 2000 for frictvisco), so estimates for N = 2000-8000
# are optimistic by 10-40 %.
FRONTIER_CSV = os.path.join(HERE, "reference", "frontier.csv")
DEFAULT_THROUGHPUT = {"cohfrict": 1.03e6, "frictvisco": 1.33e6, "viscel": 1.3e6,
                      "viscel_fixed": 2.0e5, "lammps": 3.0e6}


def description(row, scene="lebc"):
    """The run name of a table line (parameters.run_name of the validated line).

    Returns
    -------
    str
    """
    return P.run_name(P.validate(row, scene))


def scene_of(profile):
    """'lebc' or 'sbc': which scene's parameters the profile's lines are.

    Returns
    -------
    str
    """
    return PROFILES[profile].get("scene", "lebc")


def cost_scene(profile):
    """The scene a profile's cost is estimated for: 'lammps' for a profile run in LAMMPS
    (engine 'lammps', SCENE=lammps), else scene_of's.

    Returns
    -------
    str
    """
    return "lammps" if PROFILES[profile].get("engine") == "lammps" else scene_of(profile)


def lines(profile):
    """The profile's runs as a list of parameter dicts (validated).

    Returns
    -------
    list of dict
    """
    spec = PROFILES[profile]
    names = list(spec["grid"])
    out = []
    for values in itertools.product(*(spec["grid"][n] for n in names)):
        row = dict(zip(names, values), **spec["fixed"])
        if "size" in row:                        # (aspect, N) pairs of the baffled box
            row["aspect"], row["N"] = row.pop("size")
        P.validate(row, scene_of(profile))
        out.append(row)
    return out


def write_lines(path, rows, cols, comment, scene="lebc", names=None):
    """A yade-batch table (atomically): a comment line, the header, one line per row named
    by parameters.run_name (or by `names`, one per row), the values of `cols` in Python's
    repr (the table's evaluation reads them back exactly).  The one writer of study tables.

    Returns
    -------
    None
    """
    names = [description(r, scene) for r in rows] if names is None else list(names)
    write_atomic(path, "".join(["# %s\n" % comment, " ".join(["description"] + list(cols)) + "\n"] + [
        " ".join([n] + [repr(r[c]) for c in cols]) + "\n" for n, r in zip(names, rows)]))


def write_table(profile, path):
    """The profile's study table at `path` (write_lines).

    Returns
    -------
    list of dict
        Its lines.
    """
    rows = lines(profile)
    write_lines(path, rows, list(rows[0]), "granshear study table, profile %r: generated by studies/profiles.py;"
                " one line per independent run" % profile, scene_of(profile))
    return rows


def steps(p, scene="lebc"):
    """Time steps of one run: the packing (isotropic shrink, or the baffled box's lid
    travelling (phi/0.25 - 1) H at pack_rate H) plus the shear to strain_end.

    Returns
    -------
    int
    """
    dt = P.contact_values(p)["dt_s"]
    if scene == "sbc":
        pack = (p["phi"] / P.LATTICE_PHI - 1.0) / (p["pack_rate"] * dt)
        return int(pack) + P.shear_schedule(p, dt)[0]
    K, _ = packing.shrink_steps(min(P.LATTICE_PHI, p["phi"]), p["phi"], p["pack_rate"], dt) \
        if p["phi"] > P.LATTICE_PHI else (0, 0)
    return K + 1 + P.shear_schedule(p, dt)[0]


def throughput(bench_path=None):
    """{law: particle-steps/s}: this machine's benchmark if there is one, else the defaults.

    Returns
    -------
    (dict, str)
        The throughputs and where they come from.
    """
    tp = dict(DEFAULT_THROUGHPUT)
    source = "another machine's defaults (2026-12-13, studies/profiles.py; `make bench` measures this one)"
    if bench_path and os.path.exists(bench_path):
        with open(bench_path) as f:
            b = json.load(f)
        for law, r in b.get("laws", {}).items():
            tp[law] = r["scene_particle_steps_per_s"]
        source = "%s (N=%s, %s)" % (bench_path, b.get("N"), b["provenance"].get("started_utc"))
    return tp, source


def line_seconds(p, throughput_of, scene="lebc", done=0.0):
    """Estimated wall seconds of one run on one core: its steps (steps(), or what is left of its
    shear if a checkpoint holds the share `done` of it, its packing done too) x N over the
    throughput of its law ({law: particle-steps/s}; LAMMPS's for the LAMMPS scene).

    Returns
    -------
    float
    """
    law = "lammps" if scene == "lammps" else p["contact_law"]
    left = steps(p, "lebc" if scene == "lammps" else scene) if not done else \
        P.shear_schedule(p, P.contact_values(p)["dt_s"])[0] * (1.0 - done)
    return left * p["N"] / throughput_of[law]


def cost(rows, jobs, bench_path=None, scene="lebc", done=None):
    """Estimated cost of a list of validated parameter dicts: core-hours and wall time at
    `jobs` parallel single-thread jobs (line_seconds per run; the longest runs are not packed
    optimally, so the wall time is total/jobs bounded below by the longest run).
    done: per run, the share of its shear phase a checkpoint holds (its packing done too), so
    that a resumed run costs what is left of it.

    Returns
    -------
    dict
        runs, core_hours, wall_hours, longest_run_hours, jobs, throughput_source, and
        default_core_hours, default_wall_hours at the default throughput.
    """
    tp, source = throughput(bench_path)
    done = done or [0.0] * len(rows)

    def seconds(throughput_of):
        return [line_seconds(p, throughput_of, scene, f) for p, f in zip(rows, done)]

    return cost_of(seconds(tp), jobs, source, seconds(DEFAULT_THROUGHPUT))


def cost_of(secs, jobs, source, secs_default=None):
    """The cost of runs estimated at secs[i] wall seconds each on one core: core-hours, and
    the wall time on `jobs` parallel jobs, max(sum / jobs, the longest run).

    Returns
    -------
    dict
        runs, core_hours, wall_hours, longest_run_hours, jobs, throughput_source (`source`),
        and default_core_hours, default_wall_hours from secs_default (None without it).
    """
    def wall_hours(s):
        return max(sum(s) / max(jobs, 1), max(s) if s else 0.0) / 3600.0

    return {"default_core_hours": None if secs_default is None else sum(secs_default) / 3600.0,
            "default_wall_hours": None if secs_default is None else wall_hours(secs_default),
            "runs": len(secs), "core_hours": sum(secs) / 3600.0, "wall_hours": wall_hours(secs),
            "longest_run_hours": (max(secs) if secs else 0.0) / 3600.0, "jobs": jobs,
            "throughput_source": source}


def measured_cost_ratio(profile, table=FRONTIER_CSV):
    """(median, n) of measured wall time / estimated wall time (default throughput) over the
    frontier's runs of the profile's own setting, any seed (a frontier table or its path, by
    default the committed studies/reference/frontier.csv: runs made two at a time on this
    2-core machine), or None if no run of that setting was measured.  The estimate comes
    from a lone N = 500 benchmark; this says how far real runs of the setting were from it.

    Returns
    -------
    (float, int) or None
    """
    import pandas as pd
    if scene_of(profile) != "lebc" or (isinstance(table, str) and not os.path.exists(table)):
        return None
    t = pd.read_csv(table) if isinstance(table, str) else table
    if "estimated_wall_s" not in t.columns:
        return None
    t = t[t.kind.isin(["run", "quick"])]
    mine = t[[fixed_setting(s) == PROFILES[profile]["fixed"] for s in t.setting]]
    if mine.empty:
        return None
    return float((mine.wall_s / mine.estimated_wall_s).median()), len(mine)


def format_cost(c, measured=None):
    """One line on a cost estimate; with measured = (ratio, n) from measured_cost_ratio, also
    the estimate corrected by the ratio measured on n runs of the same setting.

    Returns
    -------
    str
    """
    line = ("%d runs, %.2f core-hours; about %s wall time on %d parallel jobs (longest run %s);"
            " throughput from %s" % (c["runs"], c["core_hours"], duration(c["wall_hours"]), c["jobs"],
                                    duration(c["longest_run_hours"]), c["throughput_source"]))
    if measured:
        ratio, n = measured
        line += ("; runs of this setting measured in the frontier study took %.2f x the default-throughput"
                 " estimate (median of %d), i.e. about %s core-hours, %s on %d jobs" % (
                     ratio, n, _num(c["default_core_hours"] * ratio), duration(c["default_wall_hours"] * ratio), c["jobs"]))
    return line


def _num(x):
    return "%.0f" % x if x >= 10 else "%.2g" % x


def duration(hours):
    """A number of hours as days (from 48 h), hours (from 1 h) or minutes.

    Returns
    -------
    str
    """
    if hours >= 48:
        return "%.1f days" % (hours / 24.0)
    if hours >= 1:
        return "%.1f h" % hours
    return "%.0f min" % max(1.0, hours * 60.0)


def expected_error(profile):
    """The measured expected error of a profile (studies/reference, from make error-vs-runtime).

    Returns
    -------
    str
        One sentence.
    """
    from granshear_analysis.frontier import expected_error_text, load_recommended
    if scene_of(profile) != "lebc":
        return "Expected error of profile %s: the frontier measures the Lees-Edwards cell only." % profile
    return expected_error_text(profile, load_recommended())


def main(argv=None):
    """The profiles' CLI: table, cost, expected-error.

    Returns
    -------
    int
        The exit code.
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sc = sub.add_parser("scene", help="print the scene (lebc or sbc) of a profile")
    sc.add_argument("profile", choices=sorted(PROFILES))
    t = sub.add_parser("table", help="write the yade-batch table of a profile")
    t.add_argument("profile", choices=sorted(PROFILES))
    t.add_argument("path")
    e = sub.add_parser("expected-error", help="print the measured expected error of a profile")
    e.add_argument("profile", choices=sorted(PROFILES))
    c = sub.add_parser("cost", help="print the estimated cost of every profile")
    c.add_argument("--jobs", type=int, default=2)
    c.add_argument("--bench", default=os.path.join("results", "bench.json"))
    a = ap.parse_args(argv)
    if a.cmd == "scene":
        print(scene_of(a.profile))
    elif a.cmd == "expected-error":
        print("granshear: " + expected_error(a.profile))
    elif a.cmd == "table":
        rows = write_table(a.profile, a.path)
        print("wrote %s (%d lines)" % (a.path, len(rows)))
    else:
        for prof in sorted(PROFILES):
            rows = [P.validate(r, scene_of(prof)) for r in lines(prof)]
            print("%-9s %s" % (prof, format_cost(cost(rows, a.jobs, a.bench, cost_scene(prof)),
                                                 measured_cost_ratio(prof))))
    return 0


if __name__ == "__main__":
    cli.run(main)
