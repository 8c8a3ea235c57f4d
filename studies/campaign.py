"""The Table 5 campaign: the 100 1/s column measured the paper's way, run by run (issue 19).

    /usr/bin/python3 studies/campaign.py cost    [--stages 1,2] [--jobs 2]
    /usr/bin/python3 studies/campaign.py table   PATH [--stages 1] [--time-left 2.5h] [--jobs 2]
    /usr/bin/python3 studies/campaign.py run     RESULTS [--stages 1] [--time-limit 2.5h] [--jobs 2]
                                                 [--backend slurm [--margin 1.5]]
    /usr/bin/python3 studies/campaign.py collect RESULTS
    /usr/bin/python3 studies/campaign.py report  [--out report/reproduce]

The setting is the paper-equivalent one (profiles.PROFILES["paper_equivalent"]: N = 2000,
dt = tc/15, gamma*t to 12), averaged over 3-12; every run also reports 3-6 and 6-12.  The
rolling stages' lines end at gamma*t 8, averaged over 3-8, with 3-6 and 6-8 (ROLLING_SHORT).
Stages, each a result on its own:
1. mu_r = 0: mu_s {0.5, 0.3, 0.7, 0.1, 0.9} x the seven phi, with both frictvisco (the
   default law at mu_r = 0) and cohfrict (the default at mu_r > 0, so that the rolling
   effect is measured within one law), plus a second seed at phi 0.61 and 0.62;
2. mu_r = 0.1 with cohfrict, the same lines;
3. more seeds wherever a whole series of stages 1, 2 and 4 is still above its SE target
   (SE_TARGET), where they lower SE(mu_i) most, in rounds (more_seeds; either engine);
4. mu_r = 0.2, as stages 2 and 3.
Stages 2-4 wait on the screening of eq. 5's readings (issue 20); the default is stage 1.
`--engine lammps` runs stages 1-4 in the LAMMPS reference scene (the paper's springs
and dashpots; at mu_r > 0 LAMMPS's rolling sds, the default reading of eq. 5, about ten times
cheaper here than YADE's cohfrict, then eq. 5 on the own spin at the paper's dt) into a table
of its own, and a stage 5 of its own: mu_r 0
at 0.6 x Table 5's mu_s, the test of a reading of the mu_r 0 gap with no free constant (the
paper's particle-wall share of the friction taken for its particle-particle contacts), a
stage 6: stage 1's column with the tangential spring kept on sliding (tangential_spring=keep),
and a stage 7: mu_r 0.1 with the spring kept and eq. 5 on the own spin, the one combination of
readings the N 500 screens put within Table 5's noise at mu_r 0, at mu_r 0.1 and in the
rolling effect together under sigma = p (docs/PAPER_COMPARISON.md), and a stage 8: the same
readings at mu_r 0.2, the test of that combination on Table 5's third column, which no screen
has seen.

A complete run's row goes into the committed run table RUN_TABLE
(granshear_analysis.runtable); a line that table holds is never run again.  `run` writes
the table of what it lacks, whole series first and only as many lines as fit the time left
at 1.3 x this machine's estimate, runs it from a clean git worktree of HEAD (a run never
picks up half-made edits, and its row's revision is the code that made it: run_batch
--pinned), collects, and plans again while time is left and the batch ran out of lines (run);
`table` only writes that table, with its lines' estimated seconds
beside it (PATH without its suffix + .estimates.json, for run_batch --estimates).
"""
import argparse
import functools
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import numpy as np  # noqa: E402

import screen  # noqa: E402
import harness  # noqa: E402
import lammps_export as lx  # noqa: E402
import parameters as P  # noqa: E402
import profiles  # noqa: E402
import run_batch  # noqa: E402
import settings  # noqa: E402
import species  # noqa: E402
from granshear_analysis import cli, files, paper as paper_tables, results as grs, runtable  # noqa: E402

SETTING = dict(profiles.PROFILES["paper_equivalent"]["fixed"], window_start=3.0)
GAMMA = 100.0
MU_S = (0.5, 0.3, 0.7, 0.1, 0.9)          # mu_s 0.5 first: the series whose gap was measured
PHI = profiles.PHI_PAPER
REPLICATE_PHI = (0.61, 0.62)              # the highest sigma: most of the slope's variance
# A stage's series as (mu_r, model), the model runtable.series_law's label.  The rolling stages
# run the default law and the own-spin reading of eq. 5 both: the screen measured that reading
# to move mu_i by |z| >= 3 at SE <= 0.01 (docs/PAPER_COMPARISON.md, 2026-12-17), the rule of
# issue 19 for running it beside the default.
STAGES = {1: [(0.0, "frictvisco"), (0.0, "cohfrict")],
          2: [(0.1, "cohfrict"), (0.1, "cohfrict+own_spin")],
          4: [(0.2, "cohfrict"), (0.2, "cohfrict+own_spin")]}
MORE_SEEDS = 3                            # the stage of more seeds, either engine's (more_seeds)
COLUMN_STAGES = (1, 2, 4)                 # ... for the series of these stages: Table 5's column
MORE_SEEDS_ROUND = 10                     # ... at most this many runs per series per plan
MORE_SEEDS_ALL = 200                      # ... and every one the target needs (runtable.runs_to_target's cap)
YADE_STAGES = (1, 2, 3, 4)
SE_TARGET = {0.0: 0.004, 0.1: 0.01, 0.2: 0.01}
# The rolling stages' lines end at gamma*t 8 and average over 3-8 (issue 19's shorter run, a
# fair trade where it meets the targets): the first whole mu_r 0.1 series (LAMMPS, mu_s 0.5, to
# 12) gives mu_i 0.4138 over 3-8 against 0.4115 over 8-12 (z +0.28) and an SE over 3-8 of about
# 0.0064 (report/reproduce, "A shorter run"), inside the 0.01 target, for 8/12 of the steps.
# Its runs to 12, and the others made before, stay: each run's row is its own main window,
# 3 to its end (runtable.windows_for), and a row from a longer run holds its line (check_row).
ROLLING_SHORT = dict(strain_end=8.0, window_end=8.0)
START_FACTOR = run_batch.START_FACTOR     # start a run only if the time left is 1.3 x its estimate
PARTIAL_MIN_S = 900.0                     # ... or, one per slot, to checkpoint: less is mostly packing
RUN_TABLE = os.path.join(HERE, "reference", "table5_runs.jsonl")
# The engines a line can run in: YADE's scene, and the LAMMPS reference scene (packed in YADE,
# sheared in LAMMPS with hooke + linear_history and both dashpots: the paper's model at
# mu_r = 0), into a table of its own.  LAMMPS's shear keeps no checkpoint: a line cut by the
# time limit starts again, so none is planned that does not fit, and the driver starts none
# that no longer fits at the pace its batch runs (run_batch.BatchProgress.late_start).
# LAMMPS's series per stage as (mu_r, model: the YADE law its cell is packed with, joined by the
# rolling law of a reference reading, mu_s, the setting's changes from SETTING), run in that
# order, each series whole before the next.  At mu_r > 0 the pair adds pair granular's rolling
# sds (in granshear/lsd, its displacement kept the same from either atom), matched to cohfrict's
# spring and eq. 5's cap (lammps_export.pair_coeff): the default reading of eq. 5 with both
# dashpots, so its mu_r 0 -> 0.1 effect is measured within one law at about a tenth of
# cohfrict's cost here.  Beside it, as in YADE's STAGES (the rule of issue 19), eq. 5 on the own
# spin with the paper's dashpots (granshear/lsd own_spin) at the paper's dt, the one it needs
# (settings.LAMMPS_OWN_SPIN_DT_FRAC): 3.3 x the steps.  The default reading's series run at every
# mu_s before the own-spin reading's: the two readings have met at mu_s 0.5 (and 0.3 begun), the
# default's five series are issue 19's column, and the own-spin reading the screens put within
# Table 5's noise is stage 7's, with the spring kept.  Stage 3 (more seeds) is
# either engine's (more_seeds).  Stages 5 and 6 test readings of the mu_r 0 gap with no free constant (issue 20): 5,
# Table 5's mu_s as the particle-particle friction at the paper's particle-wall share, 0.6 x its
# mu_s (0.3 is stage 1's own series); 6, stage 1's column with the tangential spring kept on
# sliding (eqs. 3-4 read with u_t the whole tangential displacement; build/lmp_granshear, about
# 1.5 x the cost).
WALL_MU_S = tuple(m for m in (round(species.WALL_FRICTION_SHARE * v, 6) for v in MU_S) if m not in MU_S)
LAMMPS_OWN_SPIN = dict(dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC)
# stage 6's order: the screen's mu_s, then the ends, where the spring reset has no gap to
# Table 5, so that a reading that moves mu_i there makes one: 0.9 first (an N 500 probe at
# phi 0.60 moved tau/sigma by -0.027 there, -0.009 at 0.1), then 0.1, 0.3 (the largest gap), 0.7
KEEP_MU_S = (0.5, 0.9, 0.1, 0.3, 0.7)
# stage 7's order: the screen's mu_s, then Table 5's largest rolling effects (mu_s 0.3: +0.058, 0.1: +0.041)
KEEP_ROLLING_MU_S = (0.5, 0.3, 0.1, 0.7, 0.9)
LAMMPS_STAGES = {1: [(0.0, "frictvisco", MU_S, {})],
                 2: [(0.1, "cohfrict", MU_S, {}), (0.1, "cohfrict+own_spin", MU_S, LAMMPS_OWN_SPIN)],
                 4: [(0.2, "cohfrict", MU_S, {}), (0.2, "cohfrict+own_spin", MU_S, LAMMPS_OWN_SPIN)],
                 5: [(0.0, "frictvisco", WALL_MU_S, {})],
                 6: [(0.0, "frictvisco", KEEP_MU_S, {"tangential_spring": "keep"})],
                 7: [(0.1, "cohfrict+own_spin", KEEP_ROLLING_MU_S, dict(LAMMPS_OWN_SPIN, tangential_spring="keep"))],
                 8: [(0.2, "cohfrict+own_spin", KEEP_ROLLING_MU_S, dict(LAMMPS_OWN_SPIN, tangential_spring="keep"))]}
LAMMPS_STAGE_IDS = sorted(set(LAMMPS_STAGES) | {MORE_SEEDS})
ALL_STAGES = sorted(set(YADE_STAGES) | set(LAMMPS_STAGE_IDS))
ENGINES = {"yade": dict(table=RUN_TABLE, scene="lebc_shear.py", kind="lebc", results="reproduce",
                        checkpoints=run_batch.KEEPS_CHECKPOINTS["lebc"]),
           "lammps": dict(table=os.path.join(HERE, "reference", "table5_lammps_runs.jsonl"),
                          scene="lammps_shear.py", kind="lammps", results="reproduce_lammps",
                          checkpoints=run_batch.KEEPS_CHECKPOINTS["lammps"])}


def line(mu_s, mu_r, law, phi, seed, setting=None):
    """One validated run of the campaign; `law` a series' model, a contact law or
    "<contact law>+<rolling law>" (runtable.series_law); `setting` the series' changes
    from SETTING (LAMMPS_STAGES); at mu_r > 0 the run ends at gamma*t 8 (ROLLING_SHORT).

    Returns
    -------
    dict
    """
    contact, _, rolling = law.partition("+")
    short = ROLLING_SHORT if mu_r > 0 else {}
    return P.validate(dict(SETTING, **short, **(setting or {}), mu_s=mu_s, mu_r=mu_r, contact_law=contact, phi=phi,
                           gamma=GAMMA, seed=seed, **({"rolling_law": rolling} if rolling else {})))


def series_lines(mu_s, mu_r, law, seeds=(1,), setting=None):
    """A series' seven phi at seed 1, then the replicates at REPLICATE_PHI.

    Returns
    -------
    list of dict
    """
    out = [line(mu_s, mu_r, law, phi, 1, setting) for phi in PHI]
    return out + [line(mu_s, mu_r, law, phi, s, setting) for s in seeds if s != 1 for phi in REPLICATE_PHI]


def more_seeds(rows, engine="yade", per_round=None):
    """Stage 3: for each whole series of COLUMN_STAGES (every phi) whose SE(mu_i) in the run
    table `rows` is above its target (SE_TARGET) at a measured seed scatter, the next runs
    where they lower it most (runtable.more_runs: one at a time at the phi whose point gains
    most from one more seed), at most `per_round` per series: the scatter is re-read as the
    runs come, so a later plan places the next round.  A phi's new runs take the seeds after
    the highest it holds.  In the column stages' order (series law, mu_s), each series from
    its highest phi down.

    Parameters
    ----------
    rows : DataFrame or None
        The engine's run table (runtable.read).
    engine : str
    per_round : int or None
        None: MORE_SEEDS_ROUND.

    Returns
    -------
    list of dict
        Validated lines.
    """
    if rows is None or not len(rows):
        return []
    per_round = MORE_SEEDS_ROUND if per_round is None else per_round
    scene_law = "lammps_paper" if engine == "lammps" else None
    base = {}
    for p in design(COLUMN_STAGES, engine=engine):
        if p["seed"] == 1:
            base.setdefault((p["mu_s"], p["mu_r"], p["gamma"], runtable.series_law(p, scene_law)), {})[p["phi"]] = p
    col = runtable.column(rows)
    if not len(col):
        return []
    col = col.set_index(runtable.SERIES)
    out = []
    for key, by_phi in base.items():
        if key not in col.index:
            continue
        r = col.loc[key]
        target = SE_TARGET[key[1]]
        if r.n_phi < len(PHI) or r.scatter_from == "none" or not r.mu_i_se > target:
            continue
        have = runtable.series_rows(rows, key)
        added, _ = runtable.more_runs(have, r.k2_tau, r.k2_sigma, target, per_round)
        for phi in sorted(added, reverse=True):
            top = int(have.seed[np.isclose(have.phi, phi)].max())
            out += [P.validate(dict(by_phi[phi], seed=s)) for s in range(top + 1, top + 1 + added[phi])]
    return out


def with_seeds(lines, seeds):
    """{run name: line} of `lines` and of each line at every seed of `seeds` (a more-seeds run
    is its line at another seed, stage 3): the design a run is checked against.

    Returns
    -------
    dict
    """
    out = {P.run_name(p): p for p in lines}
    for p in lines:
        for s in seeds:
            if s != p["seed"]:
                q = dict(p, seed=s)
                out.setdefault(P.run_name(q), q)
    return out


def design(stages, rows=None, engine="yade"):
    """The campaign's lines for `stages`, in the order they run: whole series first, mu_s by
    mu_s, each mu_s's laws in turn (the two readings of eq. 5 side by side at the screen's mu_s
    first).  The LAMMPS engine runs a stage's series law by law (LAMMPS_STAGES' order: the
    default reading of eq. 5 at every mu_s, issue 19's column, before the own-spin reading's),
    mu_s by mu_s, each from its highest phi down: the jammed tau/sigma carries mu_i, so a
    series cut short still holds most of it.  Stage 3 (MORE_SEEDS) is more_seeds over `rows`,
    the engine's run table.  Stages in their numbers' order; a line is listed once.

    Returns
    -------
    list of dict
        Validated lines.
    """
    out = []
    for st in sorted(stages):
        if st == MORE_SEEDS:
            out += more_seeds(rows, engine)
        elif engine == "lammps":
            ranked = [((k, rank, p["seed"] != 1, -p["phi"]), p)
                      for k, (mu_r, law, mus, setting) in enumerate(LAMMPS_STAGES[st])
                      for rank, mu_s in enumerate(mus) for p in series_lines(mu_s, mu_r, law, (1, 2), setting)]
            out += [p for _, p in sorted(ranked, key=lambda t: t[0])]
        else:
            out += [p for mu_s in MU_S for mu_r, law in STAGES[st] for p in series_lines(mu_s, mu_r, law, seeds=(1, 2))]
    return once(out)


def once(lines):
    """`lines` without a repeated run name, in order.

    Returns
    -------
    list of dict
    """
    seen = set()
    return [p for p in lines if not (P.run_name(p) in seen or seen.add(P.run_name(p)))]


def missing(lines, held):
    """The lines whose run name the run table does not hold.

    Returns
    -------
    list of dict
    """
    return [p for p in lines if P.run_name(p) not in held]


def estimate_s(p, throughput, done=0.0, engine="yade", slowdown=None, overhead=None):
    """Estimated wall seconds of one run at this machine's throughput (particle-steps/s of
    its law, or LAMMPS's), what is left of it if a checkpoint holds `done` of its shear,
    times the committed rows' slowdown at its phi, mu_r and mu_s (runtable.phi_slowdown; 1 where none),
    and a whole run times its law's measured overhead (runtable.wall_overhead: the packing and
    set-up; 1 where none, and for a resumed run, which does not pack).

    Returns
    -------
    float
        s.
    """
    steps = profiles.steps(p) if not done else P.shear_schedule(p, P.contact_values(p)["dt_s"])[0] * (1 - done)
    law = runtable.cost_law(p, "lammps_paper" if engine == "lammps" else None)
    factor = runtable.slowdown_at(slowdown, p["phi"], p["mu_r"], p["mu_s"]) * \
        (1.0 if done else (overhead or {}).get(law, 1.0))
    return steps * p["N"] / model_rate(throughput, law) * factor


def fit(lines, seconds, jobs, time_left_s, factor=START_FACTOR, partial=True):
    """The first lines, in order, that `jobs` parallel slots run within time_left_s: a line
    goes to the least loaded slot while the time left there exceeds `factor` x its estimate
    (seconds[i]).  A line that does not fit still starts there if that slot has at least
    PARTIAL_MIN_S left, and the slot takes nothing after it: it runs to the time limit and
    checkpoints, and the next `make reproduce` resumes it (else a slot would idle once its
    last fitting line ends, and a line longer than a session would never start).  With partial
    False (an engine without checkpoints: a line cut at the limit is lost) a line that does not
    fit is passed over and the later ones that do fit fill the slots; it heads the next
    session's plan.

    Returns
    -------
    list
    """
    if time_left_s is None:
        return list(lines)
    slots, out = [0.0] * max(jobs, 1), []
    for p, s in zip(lines, seconds):
        k = min(range(len(slots)), key=slots.__getitem__)
        free = time_left_s - slots[k]
        if free >= factor * s:
            slots[k] += s
        elif not partial:
            continue                         # no checkpoint: only what ends in time starts
        elif free >= PARTIAL_MIN_S:
            slots[k] = float("inf")          # runs to the limit, then checkpoints
        else:
            break
        out.append(p)
    return out


def makespan(seconds, jobs):
    """The wall time of `seconds` run in that order on `jobs` slots, each line to the first
    slot free (as yade-batch starts them)."""
    slots = [0.0] * max(jobs, 1)
    for s in seconds:
        slots[slots.index(min(slots))] += s
    return max(slots)


def slot_order(seconds, jobs, groups=None):
    """The order to start lines of estimated `seconds` in: longest first within each of the
    plan's groups (`groups[i]`, e.g. a line's series law; the groups in their planned order,
    so that where the pace runs behind and the last lines are not started, those are the
    lowest priority's), so that the batch's last lines are short and no slot idles long beside
    the other's last line; where that would end later than the planned order, the planned one.

    Returns
    -------
    list of int
        Indices into `seconds`.
    """
    groups = [0] * len(seconds) if groups is None else list(groups)
    rank = {g: k for k, g in reversed(list(enumerate(groups)))}
    longest = sorted(range(len(seconds)), key=lambda i: (rank[groups[i]], -seconds[i]))
    planned = list(range(len(seconds)))
    return longest if makespan([seconds[i] for i in longest], jobs) <= makespan(seconds, jobs) else planned


def throughput_here(results, slowdown=None, engine="yade"):
    """({law: particle-steps/s}, source): the shear throughput of this machine, from the best
    of (last wins): the defaults (profiles.throughput), its benchmark (results/bench.json), the
    committed rows of every engine made on this CPU model (runtable.committed_throughput, each
    at its own table's slowdown, a law not run on it from other models' rows scaled by its speed
    against them: a new machine's results/ is empty, and the defaults measured
    N 500 at one phi; the LAMMPS own-spin reading from the screen's N 500 rows until the
    campaign has its own, pessimistic at N 2000, where LAMMPS's share of a step is larger than
    the Python torque's), its complete runs in `results` (each scaled to a typical run by
    `slowdown`, the committed rows' runtable.phi_slowdown, so that runs made at flowing phi
    do not pass for jammed ones).  For YADE the source also says how the own-spin reading is
    costed until it runs here (model_rate).

    Returns
    -------
    (dict, str)
    """
    tp, source = profiles.throughput(os.path.join(ROOT, "results", "bench.json"))
    cpu = harness.cpu_model()
    committed, named_in_full = {}, False
    for table in [screen.LAMMPS_RUN_TABLE] + [eng["table"] for eng in ENGINES.values()]:   # the last wins
        rows = runtable.read(table)
        committed.update(runtable.committed_throughput(rows, cpu, runtable.phi_slowdown(rows)))
        named_in_full = named_in_full or (rows is not None and bool((rows.cpu_model == cpu).any()))
    if committed:
        tp.update(committed)
        source = "the committed rows made on this CPU model, %s (%s, a typical run's; a law with no row on it from" \
                 " other models' rows x its speed against them)" % (
            cpu if named_in_full else "%s (rows naming the model only)" % cpu.split(" (family")[0],
            ", ".join("%s %.3g" % kv for kv in sorted(committed.items())))
    seen = runtable.local_throughput(results, slowdown)
    tp.update(seen)
    if seen:
        source = "this machine's runs in %s (%s%s)" % (results, ", ".join("%s %.3g" % kv for kv in sorted(seen.items())),
                                                        ", a typical run's: each run's rate x the slowdown at its phi"
                                                        if slowdown else "")
    ratio = screen_cost_ratio("own_spin") if engine == "yade" else None
    if ratio and "cohfrict+own_spin" not in tp:
        source += "; cohfrict+own_spin at cohfrict's / %.1f (the screen's own_spin against its base)" % ratio
    return tp, source


@functools.lru_cache(maxsize=None)
def screen_cost_ratio(reading):
    """reading_cost_ratio of a rolling reading in the committed screen (its first value),
    None where the screen has no runs of it.

    Returns
    -------
    float or None
    """
    r = reading_cost_ratio(screen.rows_with_variant(), reading)
    return r[0] if r else None


# how many times a run with the rolling spring (mu_r > 0) costs its law's at mu_r 0 where none has
# run on this machine yet, by contact law: in LAMMPS granshear/lsd's rolling spring, 1.37 x in the
# committed screen (attribution_lammps_runs.jsonl at phi 0.58, N 500: 2.64e6 particle-steps/s against
# 3.62e6 without it; the rows at phi 0.60-0.62 ran beside other work) and 1.47 x in make bench-lammps;
# YADE's laws run their moment law at mu_r 0 too (1, the default)
ROLLING_SPRING_COST = {"lammps_paper": 1.4}


def model_rate(throughput, law):
    """The particle-steps/s of a run's cost law (runtable.cost_law): the throughput table's
    where it has one, else (a rolling spring not yet measured) its series law's over its
    contact law's ROLLING_SPRING_COST; for LAMMPS's model the LAMMPS rate, for a reference
    rolling reading its contact law's rate over the screen's measured cost ratio (1 without
    one).

    Returns
    -------
    float
    """
    if law in throughput:
        return throughput[law]
    if law.endswith("+rolling"):          # no run of the rolling spring measured yet
        base = law[:-len("+rolling")]
        return model_rate(throughput, base) / ROLLING_SPRING_COST.get(base.partition("+")[0], 1.0)
    contact, _, rolling = law.partition("+")
    # LAMMPS's own-spin torque (granshear/lsd own_spin) is costed with YADE's screen ratio until
    # its runs are in the throughput table
    base = throughput["lammps"] if contact == "lammps_paper" else throughput[contact]
    return base / ((screen_cost_ratio(rolling) if rolling else None) or 1.0)


def write_table(path, lines, what=None, engine="yade"):
    """The yade-batch table of `lines` (named by parameters.run_name); `what` says what they are
    (by default: what the `engine`'s run table lacks).
    Its columns are the campaign's parameters and every other one that a line sets away from
    its default (the own-spin series' rolling_law), so that the run is the line it is named after.

    Returns
    -------
    None
    """
    cols = ["mu_s", "mu_r", "contact_law", "phi", "gamma", "seed"] + sorted(SETTING)
    cols += sorted({k for p in lines for k, v in p.items() if k not in cols and v != P.DEFAULTS[k]})
    profiles.write_lines(path, lines, cols, "granshear Table 5 campaign (studies/campaign.py): %s" % (
        what or "what %s lacks, whole series first" % os.path.relpath(ENGINES[engine]["table"], ROOT)))


def plan(stages, results, jobs, time_left_s, engine="yade"):
    """(lines to run now, their estimated seconds, every line still missing, theirs, throughput
    source): what the engine's run table lacks for `stages`, resumed runs first (their
    checkpoints are here), sized to the time (fit); where the engine keeps no checkpoint (so
    every line planned fits whole), each series law's lines started longest first where that
    ends no later (slot_order).

    Returns
    -------
    (list, list of float, list, list of float, str)
        The lines to run now and their estimated seconds, every missing line and theirs, the
        throughput's source.
    """
    rows = runtable.read(ENGINES[engine]["table"])
    held = runtable.held_keys(rows)
    yade_rows = runtable.read(RUN_TABLE)
    todo = missing(design(stages, rows if len(rows) else None, engine), held)
    done = [run_batch.checkpoint_share(results, P.run_name(p), p) for p in todo]
    order = sorted(range(len(todo)), key=lambda i: (done[i] == 0, i))
    todo, done = [todo[i] for i in order], [done[i] for i in order]
    secs, source = line_seconds_here(todo, results, engine, yade_rows, done)
    now = fit(range(len(todo)), secs, jobs, time_left_s, partial=ENGINES[engine]["checkpoints"])
    if time_left_s is not None and not ENGINES[engine]["checkpoints"]:
        law = [runtable.series_law(todo[i], "lammps_paper" if engine == "lammps" else None) for i in now]
        now = [now[k] for k in slot_order([secs[i] for i in now], jobs, law)]
    return [todo[i] for i in now], [secs[i] for i in now], todo, secs, source


def write_estimates(path, lines, seconds, source):
    """The planner's estimates of `lines` for run_batch --estimates: {"source", "seconds":
    {run name: s}}, written atomically.

    Returns
    -------
    None
    """
    files.write_atomic(path, json.dumps({"source": source, "seconds": {
        P.run_name(p): s for p, s in zip(lines, seconds)}}, indent=1))


def engine_slowdown(rows, fallback=None):
    """runtable.phi_slowdown of an engine's run table `rows`, each class it has no rows of
    taken from `fallback` (another phi_slowdown: the YADE table's).

    Returns
    -------
    dict
    """
    return dict(fallback or {}, **runtable.phi_slowdown(rows))


def line_seconds_here(lines, results, engine="yade", slowdown_rows=None, done=None):
    """(seconds, source): each line's estimated wall seconds at this machine's throughput
    (throughput_here, estimate_s), what is left of it where a checkpoint holds `done` of its
    shear, times the committed rows' slowdown by phi (each class's from the engine's run table,
    else from `slowdown_rows`).

    Returns
    -------
    (list of float, str)
    """
    table = runtable.read(ENGINES[engine]["table"])
    slow = engine_slowdown(table, runtable.phi_slowdown(slowdown_rows) if slowdown_rows is not None else None)
    tp, source = throughput_here(results, slow, engine)
    over = runtable.wall_overhead(table)
    return [estimate_s(p, tp, f, engine, slow, over) for p, f in zip(lines, done or [0.0] * len(lines))], \
        source + overhead_text(over)


def overhead_factors(overhead):
    """runtable.wall_overhead's factors above 1 as "law 1.06, ..." ("" where every one is 1)."""
    return ", ".join("%s %.2f" % kv for kv in sorted(overhead.items()) if kv[1] > 1.005)


def overhead_text(overhead):
    """The estimates' source clause for runtable.wall_overhead's factors ("" where every one is 1)."""
    factors = overhead_factors(overhead)
    return "; a whole run x its law's packing and set-up overhead (%s)" % factors if factors else ""


def collect(results, engine="yade"):
    """Append the complete runs of `results` that the engine's run table lacks and the design
    holds, at any seed of a design line (stage 3's runs; with_seeds); returns the keys added.

    Returns
    -------
    list of str
    """
    table_path = ENGINES[engine]["table"]
    seeds = {int(r["params"]["seed"]) for _, r in grs.complete(results)}
    design_lines = with_seeds(design(sorted(LAMMPS_STAGES) if engine == "lammps" else COLUMN_STAGES,
                                     engine=engine), seeds)
    added = runtable.collect(results, table_path, design_lines, defect=lx.result_defect)
    for key in added:
        print("granshear: run table + %s" % key)
    print("granshear: %s holds %d runs (%d added)" % (os.path.relpath(table_path, ROOT),
                                                       len(runtable.read(table_path)), len(added)))
    return added


def cost_lines(stages, results, jobs):
    """The campaign's cost: every stage's lines, what the run table lacks, at this machine's
    throughput and at the default one; the LAMMPS column of stage 1 too.

    Returns
    -------
    list of str
    """
    tables = {e: runtable.read(eng["table"]) for e, eng in ENGINES.items()}
    rows = tables["yade"]
    yade_slow = runtable.phi_slowdown(rows)
    tp, source = throughput_here(results, yade_slow)
    out = []
    held = {e: runtable.held_keys(t) for e, t in tables.items()}
    slow = {e: engine_slowdown(t, yade_slow) for e, t in tables.items()}
    over = {e: runtable.wall_overhead(t) for e, t in tables.items()}
    for engine, st in [("yade", s) for s in sorted(stages) if s in YADE_STAGES] + \
            [("lammps", s) for s in sorted(stages) if s in LAMMPS_STAGE_IDS]:
        lines = design([st], tables[engine] if len(tables[engine]) else None, engine)
        todo = missing(lines, held[engine])
        secs = [estimate_s(p, tp, 0.0, engine, slow[engine], over[engine]) for p in todo]
        here = sum(secs) / 3600.0
        dflt = sum(estimate_s(p, profiles.DEFAULT_THROUGHPUT, 0.0, engine, slow[engine], over[engine])
                   for p in todo) / 3600.0
        longest = ""
        if secs:
            longest = "; its longest line %.1f h here" % (max(secs) / 3600.0)
            if not ENGINES[engine]["checkpoints"]:        # no checkpoint: it starts only with START_FACTOR x it left
                longest += ", a stretch of %.1f h to start it" % (START_FACTOR * max(secs) / 3600.0)
        out.append("stage %d%s: %d lines, %d in the run table, %d to run: %.1f core-hours here (%.1f h on %d cores),"
                   " %.1f at the default throughput%s" % (
                       st, " (LAMMPS, --engine lammps)" if engine == "lammps" else "", len(lines),
                       len(lines) - len(todo), len(todo), here, here / jobs, jobs, dflt, longest))
        if st == MORE_SEEDS and todo:       # a round; the whole of it at the scatter measured so far
            every = more_seeds(tables[engine], engine, per_round=MORE_SEEDS_ALL)
            out.append("stage %d%s to every target at the seed scatter measured so far: %d runs, %.1f core-hours here"
                       " (%d per series per round; the scatter is re-read as they come)" % (
                           st, " (LAMMPS)" if engine == "lammps" else "", len(every), sum(
                               estimate_s(p, tp, 0.0, engine, slow[engine], over[engine]) for p in every) / 3600.0,
                           MORE_SEEDS_ROUND))
    out.append("throughput: " + source)
    out += ["%s overhead: %s" % (e, overhead_factors(o)) for e, o in sorted(over.items()) if overhead_factors(o)]
    if yade_slow:
        out.append("slowdown by phi (committed rows, every law of a class; each mu_s its own where it ran,"
                   " runtable.phi_slowdown): " + "; ".join(
            "%s: %s" % (k, ", ".join("%.2f x%.2f" % kv for kv in sorted(shape.items())))
            for k, shape in sorted(yade_slow.items()) if k in runtable.SLOWDOWN_CLASSES))
    return out


def reading_cost_ratio(screen, variant="own_spin"):
    """(ratio, n_phi): how many times the default law's cost a run of a screened reading
    costs, the median over phi of the base's median particle-steps/s over the variant's
    (the screen runs both on the same seeds and phi); None without both.

    Returns
    -------
    (float, int) or None
    """
    if not len(screen) or "variant" not in screen:
        return None
    base, alt = screen[screen.variant == "base"], screen[screen.variant == variant]
    r = [base[base.phi == phi].particle_steps_per_s.median() / g.particle_steps_per_s.median()
         for phi, g in alt.groupby("phi") if (base.phi == phi).any()]
    return (float(np.median(r)), len(r)) if r else None


BLOCK_SE_UNDERSTATES = 1.3      # a short run's block SE against the seed scatter of tau/sigma (frontier)


def paper_rel_sd(frontier_csv=profiles.FRONTIER_CSV):
    """{mu_r: r}, the relative SD of one run's tau/sigma at the paper's setting (N 2000,
    tc/50, window 6-12), from the committed frontier references: at mu_r > 0 case c1's
    scatter over its realizations (0.017 / 0.431), at mu_r = 0 case c3's one run, its block
    SE x BLOCK_SE_UNDERSTATES (no replicate yet).  Taken as the relative noise of each of the
    paper's tau values at its sigma (runtable.column); {} without the table.

    Returns
    -------
    dict
        {mu_r: r}; empty without the frontier table.
    """
    import pandas as pd
    if not os.path.exists(frontier_csv):
        return {}
    t = pd.read_csv(frontier_csv)
    out = {}
    for case, mu_rs in (("c1", (0.1, 0.2)), ("c3", (0.0,))):
        ref = t[(t.case == case) & (t.setting == "fin")]
        if ref.empty:
            continue
        r = ref.iloc[0]
        rel = r.ref_se_mu_app / r.ref_mu_app * (1.0 if r.ref_runs >= 2 else BLOCK_SE_UNDERSTATES)
        out.update({m: float(rel) for m in mu_rs})
    return out


def rest_cost(jobs):
    """What the 10 1/s column and Table 4 (at 10 1/s) would cost at the campaign's setting,
    and the command that runs them on a cluster.

    Returns
    -------
    list of str
    """
    tp, source = profiles.throughput(os.path.join(ROOT, "results", "bench.json"))
    lines10 = [dict(p, gamma=10.0) for p in design([1, 2, 4])]
    hours = sum(estimate_s(p, tp) for p in lines10) / 3600.0
    return ["the 10 1/s column (Table 5's other half, which also gives Table 4's phi_c): %d runs, about %.0f"
            " core-hours (%.0f h a run: ten times the steps of a 100 1/s run) at %s" % (
                len(lines10), hours, hours / len(lines10), source),
            "on a SLURM cluster: `make study PROFILE=paper_equivalent BACKEND=slurm SLURM_PARTITION=...` runs the"
            " paper-equivalent grid at both rates (window 6-12; its 100 1/s lines overlap this campaign's)"]


def report(out, jobs=2):
    """The campaign's report from the committed run table (granshear_analysis.campaign_report).

    Returns
    -------
    str
        campaign_report.write's summary line.
    """
    import pandas as pd
    from granshear_analysis import campaign_report
    setting = "N = %d, dt = tc/%g, gamma*t to %g, window %g-%g, %g 1/s; at mu_r > 0 to %g, window %g-%g (a run made " \
        "before that to 12 is averaged over 3-12)" % (
            SETTING["N"], 1 / SETTING["dt_frac"], SETTING["strain_end"], SETTING["window_start"], SETTING["window_end"],
            GAMMA, ROLLING_SHORT["strain_end"], SETTING["window_start"], ROLLING_SHORT["window_end"])
    rows = runtable.read(RUN_TABLE)
    lmp = runtable.read(ENGINES["lammps"]["table"])
    if len(lmp):
        rows = pd.concat([rows, lmp], ignore_index=True)
    return campaign_report.write(rows, out, paper_tables.table5(), paper_rel_sd(), setting,
                                 cost_lines(ALL_STAGES, os.path.join(ROOT, "results", "reproduce"), jobs) + rest_cost(jobs),
                                 os.path.relpath(RUN_TABLE, ROOT), SE_TARGET, n_phi_full=len(PHI),
                                 table4=paper_tables.table4(), wall_share=species.WALL_FRICTION_SHARE)


def next_runs(proposals, path, law="cohfrict", jobs=2):
    """The calibration's proposals (mu_s, mu_r) as whole series at the campaign's setting
    (the seven phi, seed 1), written as a study table, with their cost; `make runs
    TABLE=path` runs them.  Exit 2 on a proposal outside the parameters' ranges.

    Returns
    -------
    int
        The exit code.
    """
    import pandas as pd
    try:
        t = pd.read_csv(proposals)
        lines = [line(float(r.mu_s), float(r.mu_r), law, phi, 1) for r in t.itertuples() for phi in PHI]
    except (OSError, ValueError, AttributeError) as exc:
        print("granshear: %s: %s; nothing was written" % (proposals, exc))
        return 2
    write_table(path, lines, "the calibration's proposed series (%s) at the campaign's setting" % proposals)
    tp, source = throughput_here(os.path.dirname(os.path.abspath(path)))
    hours = sum(estimate_s(p, tp) for p in lines) / 3600.0
    print("granshear: wrote %s: %d series, %d runs at the campaign's setting, about %.1f core-hours (%.1f h on %d"
          " cores) at %s; run them with `make runs TABLE=%s`" % (path, len(t), len(lines), hours, hours / jobs, jobs,
                                                                source, path))
    return 0


def plan_text(stages, now, todo, secs, source, left_s):
    """The planner's line: what the run table lacks for `stages`, its cost, what fits the time left."""
    return "granshear: campaign stages %s: %d lines missing from the run table (%.1f core-hours at %s); %d fit %s" % (
        ",".join(map(str, stages)), len(todo), sum(secs) / 3600.0, source, len(now),
        "the time left (%s, each started with %.1f x its estimate to spare)" % (harness._hms(left_s), START_FACTOR)
        if left_s is not None else "(no time limit)")


def run(results, stages, jobs, time_limit_s, engine="yade"):
    """Run what the run table lacks for `stages` within `time_limit_s`, batch after batch: plan
    what fits the time left, run it from a clean worktree of HEAD (run_batch --pinned),
    collect its rows, and plan again while time is left, so that a batch whose lines end early
    (its estimates are 1.3 x to spare, and a LAMMPS line that does not fit is passed over)
    does not leave the cores idle to the limit.  Another batch starts only after one whose
    every line completed, that added rows, and that no drain file or stop signal wound down
    (run_batch's batch_end); a time_limit file's new deadline holds for the batches after.

    Returns
    -------
    int
        run_batch's exit code of the last batch (1: lines left undone), 0 where none ran.
    """
    deadline = None if time_limit_s is None else time.time() + time_limit_s
    eng, rc = ENGINES[engine], 0
    while True:
        collect(results, engine)
        left_s = None if deadline is None else deadline - time.time()
        now, now_secs, todo, secs, source = plan(stages, results, jobs, left_s, engine)
        print(plan_text(stages, now, todo, secs, source, left_s), flush=True)
        if not now:
            return rc
        path = os.path.join(results, "study.table")
        write_table(path, now, engine=engine)
        estimates = os.path.join(results, "study.estimates.json")
        write_estimates(estimates, now, now_secs, source)
        cmd = [sys.executable, os.path.join(HERE, "run_batch.py"), path, results, "--jobs", str(jobs), "--pinned",
               "--estimates", estimates,
               "--scene", os.path.join(ROOT, "yade_scripts", eng["scene"]), "--scene-kind", eng["kind"]]
        if left_s is not None:
            cmd += ["--time-limit", "%.0f" % left_s]
        end_path = os.path.join(results, run_batch.END_FILE)
        if os.path.exists(end_path):
            os.remove(end_path)                  # an earlier batch's
        rc = run_batch.call_forwarding(cmd)
        added = collect(results, engine)
        end = run_batch.read_batch_end(results)
        why = ("no time limit: the batch held every line that fits" if deadline is None else
               "a line of the batch is not complete" if rc != 0 else
               "a drain was asked" if end.get("drained") else
               "stopped by %s" % end["stopped"] if end.get("stopped") else
               "the batch added no row to the run table" if not added else None)
        if why:
            if deadline is not None:
                print("granshear: campaign: no further batch (%s)" % why, flush=True)
            return rc
        if end.get("limit_reset") and end.get("deadline_s") is not None:
            deadline = float(end["deadline_s"])
        print("granshear: campaign: the batch ended with %s left; planning the next" % harness._hms(
            max(0.0, deadline - time.time())), flush=True)


def run_slurm(results, stages, margin, engine="yade"):
    """Submit what the run table lacks for `stages` to a SLURM cluster as one job array
    (studies/slurm.py submit --pinned --wait: a task a line, each running the scene of a clean
    worktree of HEAD, a task near its time limit (the estimate x `margin` + 10 min) stopping at
    a checkpoint and requeueing itself), wait for it, and collect the rows.  Stage 3 is a round
    (more_seeds): the next submission places the next.

    Returns
    -------
    int
        slurm.py's exit code (1: lines not complete, 2: refused).
    """
    import slurm
    if engine not in slurm.SCENE_KINDS_BY_ENGINE:
        print("granshear: the %s engine has no SLURM scene (its shear keeps no checkpoint to requeue from);"
              " run it here with `make reproduce-lammps`; nothing was submitted" % engine)
        return 2
    collect(results, engine)
    now, now_secs, todo, secs, source = plan(stages, results, 1, None, engine)
    print(plan_text(stages, now, todo, secs, source, None), flush=True)
    if not now:
        return 0
    path = os.path.join(results, "study.table")
    write_table(path, now, engine=engine)
    write_estimates(os.path.join(results, "study.estimates.json"), now, now_secs, source)
    rc = slurm.main(["submit", path, results, "--scene-kind", slurm.SCENE_KINDS_BY_ENGINE[engine], "--pinned",
                     "--margin", "%g" % margin, "--wait"])
    collect(results, engine)
    return rc


def main(argv=None):
    """The campaign's CLI: run, collect, report, cost, next-runs.

    Returns
    -------
    int
        The exit code (1: lines left undone, 2: bad input).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    stages = dict(type=lambda s: [int(x) for x in s.split(",")], default=[1],
                  help="stages, comma separated (1 mu_r 0; 2 mu_r 0.1; 3 more seeds where a whole series of 1, 2, 4"
                       " is short of its SE target; 4 mu_r 0.2; LAMMPS only: 5"
                       " mu_r 0 at 0.6 x Table 5's mu_s, 6 mu_r 0 with the tangential spring kept, 7 and 8 mu_r"
                       " 0.1 and 0.2 with the spring kept and eq. 5 on the own spin)")
    c = sub.add_parser("cost")
    c.add_argument("--stages", **dict(stages, default=ALL_STAGES))
    c.add_argument("--results", default=os.path.join(ROOT, "results", "reproduce"))
    c.add_argument("--jobs", type=int, default=2)
    t = sub.add_parser("table")
    t.add_argument("path")
    t.add_argument("--stages", **stages)
    t.add_argument("--time-left", default=None)
    t.add_argument("--jobs", type=int, default=2)
    t.add_argument("--engine", default="yade", choices=sorted(ENGINES))
    r = sub.add_parser("run")
    r.add_argument("results")
    r.add_argument("--engine", default="yade", choices=sorted(ENGINES))
    r.add_argument("--stages", **stages)
    r.add_argument("--time-limit", default=None)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--backend", default="local", choices=("local", "slurm"),
                   help="slurm: one job array of every line missing, waited for (run_slurm); no --time-limit")
    r.add_argument("--margin", type=float, default=1.5, help="slurm: a task's time limit = estimate x margin + 10 min")
    k = sub.add_parser("collect")
    k.add_argument("results")
    k.add_argument("--engine", default="yade", choices=sorted(ENGINES))
    nr = sub.add_parser("next-runs", help="the calibration's proposed series as a study table at the campaign's setting")
    nr.add_argument("proposals", help="next_runs.csv of `python3 -m granshear_analysis calibrate`")
    nr.add_argument("path")
    nr.add_argument("--law", default="cohfrict")
    nr.add_argument("--jobs", type=int, default=2)
    rp = sub.add_parser("report")
    rp.add_argument("--out", default=os.path.join(ROOT, "report", "reproduce"))
    rp.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    try:
        allowed = LAMMPS_STAGE_IDS if getattr(a, "engine", "yade") == "lammps" else \
            (ALL_STAGES if a.cmd == "cost" else YADE_STAGES)
        for s in getattr(a, "stages", []):
            if s not in allowed:
                raise ValueError("--stages: %r is not a stage of %s; its stages are %s" % (
                    s, "the LAMMPS engine" if allowed is LAMMPS_STAGE_IDS else "the campaign",
                    ", ".join(map(str, sorted(allowed)))))
        if getattr(a, "backend", "local") == "slurm" and not a.margin > 0:
            raise ValueError("--margin %g: allowed > 0 (a task's time limit = estimate x margin + 10 min)" % a.margin)
        left = getattr(a, "time_left", None) or getattr(a, "time_limit", None)
        left_s = None if left is None else run_batch.duration_s(left)
    except ValueError as exc:
        print("granshear: %s; nothing was run" % exc)
        return 2
    if a.cmd == "cost":
        print("\n".join("granshear: " + s for s in cost_lines(a.stages, a.results, a.jobs)))
        return 0
    if a.cmd == "collect":
        collect(a.results, a.engine)
        return 0
    if a.cmd == "next-runs":
        return next_runs(a.proposals, a.path, a.law, a.jobs)
    if a.cmd == "report":
        print("granshear: " + report(a.out, a.jobs))
        return 0
    if a.cmd == "run" and a.backend == "slurm":
        if left_s is not None:
            print("granshear: --time-limit has no meaning on SLURM (each task has its own); left out")
        return run_slurm(a.results, a.stages, a.margin, a.engine)
    if a.cmd == "run":
        return run(a.results, a.stages, a.jobs, left_s, a.engine)
    now, now_secs, todo, secs, source = plan(a.stages, os.path.dirname(os.path.abspath(a.path)), a.jobs, left_s,
                                             a.engine)
    print(plan_text(a.stages, now, todo, secs, source, left_s))
    write_table(a.path, now, engine=a.engine)
    write_estimates(os.path.splitext(a.path)[0] + ".estimates.json", now, now_secs, source)   # for run_batch
    return 0


if __name__ == "__main__":
    cli.run(main)
