"""Why the numbers differ from the paper: each candidate cause screened as a controlled
comparison at a small cell (issue 20), its rows committed, its table in docs/PAPER_COMPARISON.md.

    /usr/bin/python3 studies/attribution.py table   RESULTS/study.table [--seeds 1,2]
    /usr/bin/python3 studies/attribution.py collect RESULTS
    /usr/bin/python3 studies/attribution.py analyse [--out docs/PAPER_COMPARISON.md]

The screen's setting, its variants and their lines are studies/screen.py's (the causes they
read, one thing changed at a time from the base).

Decision rule, fixed before the screen: every variant's SE(mu_i) <= 0.01 (seeds added until
it is); an effect counts at |z| >= 3; the number of causes tried is stated beside the table.
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import lammps_export as lx  # noqa: E402
import parameters as P  # noqa: E402
import profiles  # noqa: E402
import settings  # noqa: E402
import species  # noqa: E402
from granshear_analysis import cli, paper as paper_tables, runtable  # noqa: E402

from screen import (BASE, LAMMPS_RUN_TABLE, LAMMPS_VARIANTS, PHI, RUN_TABLE, SETTING, VARIANTS,  # noqa: E402,F401
                    WINDOWS, design, design_index, lammps_design_index, rows_with_variant)

LAMMPS_BASE = "mu_r0_lammps"     # the LAMMPS variants' comparisons: the paper's model at mu_r 0, tc/50
# causes 3 and 4 change the default reading (the rolling spring kr = 2 R^2 kt, capped with R): each is
# compared with that reading in the same model and dt, as YADE's kr0.1 and R/2 are with the base
LAMMPS_COMPARED_WITH = {"kr0.1_lammps": "rolling_lammps", "kr10_lammps": "rolling_lammps",
                        "R/2_lammps": "rolling_lammps"}
LAMMPS_MU_R0_READINGS = ("keep_lammps",)     # readings of the paper at mu_r 0 (set beside Table 5's mu_r 0)
LAMMPS_PAIRS = (("own_spin_lammps", "own_spin"), ("rolling_lammps", "base"), ("kr0.1_lammps", "kr0.1"),
                ("R/2_lammps", "R/2"))     # (LAMMPS reading, its YADE counterpart)
# the readings of eq. 5 at mu_r 0.1 among them: {reset, kept} tangential spring x {own spin, rolling spring}
# (and cause 2's literal own-spin torque)
LAMMPS_READINGS = ("own_spin_lammps", "keep_own_spin_lammps", "rolling_lammps", "keep_rolling_lammps",
                   "own_spin_literal_lammps", "kr0.1_lammps", "kr10_lammps", "R/2_lammps")
# each reading's mu_r 0 in the same model and dt, its rolling effect's baseline ("mu_r0" otherwise)
ROLLING_BASELINE = {"own_spin_lammps": "mu_r0_lammps", "keep_own_spin_lammps": "keep_lammps",
                    "own_spin_literal_lammps": "mu_r0_lammps",
                    "rolling_lammps": "mu_r0_lammps", "keep_rolling_lammps": "keep_lammps",
                    "kr0.1_lammps": "mu_r0_lammps", "kr10_lammps": "mu_r0_lammps", "R/2_lammps": "mu_r0_lammps"}
SE_TARGET = 0.01
Z_COUNTS = 3.0
DOC = os.path.join(ROOT, "docs", "PAPER_COMPARISON.md")


def analyse(rows, variants=VARIANTS, base="base", compared_with=None):
    """Per variant: the three-point mu_i (runtable.column, seeds averaged first, point SEs
    scaled by the seed scatter of the variant itself) and tau/sigma at phi 0.60 (the mean
    over seeds, SE from the seed scatter where there are 2 or more seeds); then each variant
    against the base (or the variant `compared_with` names for it, where that has rows):
    differences, SEs, z and whether the effect counts.

    Parameters
    ----------
    rows : DataFrame
        rows_with_variant's.
    variants : dict
        VARIANTS, or LAMMPS_VARIANTS.
    base : str
        The variant the others are compared with ("base"; LAMMPS_BASE for LAMMPS_VARIANTS);
        without its rows, no comparison columns.
    compared_with : dict or None
        {variant: the variant it is compared with instead of the base} (LAMMPS_COMPARED_WITH).

    Returns
    -------
    DataFrame
        One row per variant: seeds, runs, N and dt_frac (the runs' median), mu_app_060 and its SE, mu_i and its SE,
        meets_se_target, scatter_from, cost, seeds_to_target (n x (SE / SE_TARGET)^2 from a measured
        scatter, rounded up) and core_h_to_target (the runs those add at the rows' median wall time);
        compared_with (the base or the variant's own), and against it d_mu_app_060, d_mu_i with
        SEs, z_mu_i, counts, rule_met, cost_x_base, and the paired effect.
    """
    if not len(rows):
        return pd.DataFrame()
    col = runtable.column(rows, series=["variant"], pool_by=["variant"])
    col = col.set_index("variant") if len(col) else col
    out = []
    for v, (cause, reading, change) in variants.items():
        g = rows[rows.variant == v]
        if g.empty or v not in col.index:
            continue
        mid = g[np.isclose(g.phi, 0.60)]
        se_mid = (mid.mu_app.std(ddof=1) / math.sqrt(len(mid)) if len(mid) > 1
                  else np.maximum(mid.mu_app_se, mid.mu_app_se_iat).iloc[0])
        c = col.loc[v]
        n, wall = int(g.seed.nunique()), float(g.wall_s.median())
        # the seeds its measured scatter needs for the target, SE ~ 1/sqrt(seeds), and their cost
        need = n if c.mu_i_se <= SE_TARGET or c.scatter_from == "none" else math.ceil(n * (c.mu_i_se / SE_TARGET) ** 2)
        out.append({"variant": v, "cause": cause, "reading": reading, "seeds": n,
                    "runs": len(g), "N": int(g.N.median()), "dt_frac": float(g.dt_frac.median()), "mu_app_060": float(mid.mu_app.mean()), "mu_app_060_se": float(se_mid),
                    # a one-seed SE is the runs' own, a floor: the target is met only by a measured scatter
                    "mu_i": c.mu_i, "mu_i_se": c.mu_i_se,
                    "meets_se_target": bool(c.mu_i_se <= SE_TARGET and c.scatter_from != "none"),
                    "scatter_from": c.scatter_from,
                    "seeds_to_target": int(need), "core_h_to_target": (need - n) * len(g) / n * wall / 3600.0,
                    "wall_s_per_run": wall,
                    "particle_steps_per_s": float(g.particle_steps_per_s.median())})
    t = pd.DataFrame(out)
    if t.empty or base not in set(t.variant):
        return t
    own = dict(compared_with or {})
    t["compared_with"] = [own[v] if own.get(v) in set(t.variant) else base for v in t.variant]
    b = t.set_index("variant").loc[t.compared_with].reset_index(drop=True)     # each row's own base
    t["d_mu_app_060"] = t.mu_app_060 - b.mu_app_060
    t["d_mu_app_060_se"] = np.hypot(t.mu_app_060_se, b.mu_app_060_se)
    t["d_mu_i"] = t.mu_i - b.mu_i
    t["d_mu_i_se"] = np.hypot(t.mu_i_se, b.mu_i_se)
    t["z_mu_i"] = t.d_mu_i / t.d_mu_i_se
    # the rule: both the variant and its base at SE(mu_i) <= SE_TARGET, and |z| >= Z_COUNTS
    t["rule_met"] = t.meets_se_target & b.meets_se_target.astype(bool)
    t["counts"] = (t.z_mu_i.abs() >= Z_COUNTS) & t.rule_met & (t.variant != base)
    t["cost_x_base"] = t.wall_s_per_run / b.wall_s_per_run
    t.loc[t.variant == base, ["d_mu_app_060_se", "d_mu_i_se", "z_mu_i"]] = np.nan
    paired = pd.DataFrame([dict(variant=v, **paired_effect(rows, v, cw)) for v, cw in zip(t.variant, t.compared_with)])
    return t.merge(paired, on="variant", how="left")


def screen_analysis(engine="yade"):
    """analyse of one engine's committed screen rows (the LAMMPS readings' with "lammps").

    Returns
    -------
    DataFrame
    """
    if engine == "lammps":
        return analyse(rows_with_variant(LAMMPS_RUN_TABLE, lammps_design_index()), LAMMPS_VARIANTS, LAMMPS_BASE,
                       LAMMPS_COMPARED_WITH)
    return analyse(rows_with_variant())


def seeds_to_target(analysis, variants, seeds):
    """{variant: its seeds}: each of `variants` with rows whose SE(mu_i) is above SE_TARGET
    gets seeds 1 to its seeds_to_target (at least 2, so that a variant of one seed measures
    its scatter); one without rows gets `seeds`; one at its target none.

    Parameters
    ----------
    analysis : DataFrame
        analyse's (or screen_analysis's).
    variants : list of str
    seeds : list of int

    Returns
    -------
    dict
    """
    an = analysis.set_index("variant") if len(analysis) else pd.DataFrame()
    out = {}
    for v in variants:
        if v not in an.index:
            out[v] = list(seeds)
        elif not an.loc[v, "meets_se_target"]:
            out[v] = list(range(1, max(int(an.loc[v, "seeds_to_target"]), 2) + 1))
    return out


def screens_under(normal):
    """The YADE screen's and the LAMMPS screen's analyse with sigma read as `normal` ("s_zz" or
    "p"), every row's tau and sigma over its main window (runtable.reading_rows: its own
    statistics, under p the covariance of tau and p from its committed blocks): no new runs.

    Returns
    -------
    (DataFrame, DataFrame)
    """
    out = []
    for table, index, variants, base, own in ((RUN_TABLE, design_index(), VARIANTS, "base", None),
                                              (LAMMPS_RUN_TABLE, lammps_design_index(), LAMMPS_VARIANTS, LAMMPS_BASE,
                                               LAMMPS_COMPARED_WITH)):
        r = runtable.reading_rows(runtable.read_rows(table), normal)
        if len(r):
            r["variant"] = [index[k][0] for k in r.key]
        out.append(analyse(r, variants, base, own))
    return tuple(out)


def paired_effect(rows, variant, base="base"):
    """The effect on mu_i seed by seed: for each seed that the variant and the base both have
    at every phi of the screen, the difference of their three-point slopes (plain OLS of tau
    on sigma, one run per phi); the mean difference and its SE sd/sqrt(n) over n >= 2 seeds.
    The same seed starts both from the same lattice and velocities, so the difference can
    scatter less than either slope; shown beside the rule's unpaired z, not instead of it
    (the rule was fixed before the screen).  Returns paired_seeds, paired_d_mu_i,
    paired_d_mu_i_se, paired_z (NaN while fewer than 2 seeds)."""
    def slopes(g):
        out = {}
        for seed, h in g.groupby("seed"):
            if h.phi.nunique() == len(PHI) == len(h):
                out[seed] = runtable.locus_gradient(h.sigma_Pa, h.tau_Pa)[0]
        return out
    if variant == base:
        return dict(paired_seeds=0, paired_d_mu_i=math.nan, paired_d_mu_i_se=math.nan, paired_z=math.nan)
    a, b = slopes(rows[rows.variant == variant]), slopes(rows[rows.variant == base])
    d = np.array([a[s] - b[s] for s in sorted(set(a) & set(b))])
    se = float(d.std(ddof=1) / math.sqrt(d.size)) if d.size > 1 else math.nan
    return dict(paired_seeds=int(d.size), paired_d_mu_i=float(d.mean()) if d.size else math.nan,
                paired_d_mu_i_se=se, paired_z=float(d.mean()) / se if d.size > 1 and se > 0 else math.nan)


def stress_readings(campaign_rows):
    """Cause 5 from the campaign's committed rows (no new runs): tau/sigma with sigma = s_zz
    (the project's), with sigma = p = tr(s)/3, each with and without the kinetic stress;
    per run, then the mean over runs per (mu_r, law) with the SD over runs.

    Returns
    -------
    DataFrame
    """
    if not len(campaign_rows):
        return pd.DataFrame()
    r = campaign_rows
    tau = -r.s_yz_Pa
    readings = {"tau/s_zz (contact)": tau / r.s_zz_Pa, "tau/p (contact)": tau / ((r.s_xx_Pa + r.s_yy_Pa + r.s_zz_Pa) / 3),
                "tau/s_zz (contact + kinetic)": (tau + r.k_yz_Pa) / (r.s_zz_Pa + r.k_zz_Pa),
                "tau/p (contact + kinetic)": (tau + r.k_yz_Pa) / ((r.s_xx_Pa + r.s_yy_Pa + r.s_zz_Pa + r.k_xx_Pa + r.k_yy_Pa
                                                                   + r.k_zz_Pa) / 3),
                "tau_zy/s_zz (the other shear component)": -r.s_zy_Pa / r.s_zz_Pa}
    p = (r.s_xx_Pa + r.s_yy_Pa + r.s_zz_Pa) / 3
    pk = p + (r.k_xx_Pa + r.k_yy_Pa + r.k_zz_Pa) / 3
    pairs = {"tau/s_zz (contact)": (tau, r.s_zz_Pa), "tau/p (contact)": (tau, p),
             "tau/s_zz (contact + kinetic)": (tau + r.k_yz_Pa, r.s_zz_Pa + r.k_zz_Pa),
             "tau/p (contact + kinetic)": (tau + r.k_yz_Pa, pk), "tau_zy/s_zz (the other shear component)": (-r.s_zy_Pa, r.s_zz_Pa)}
    out = []
    for name, v in readings.items():
        d = (v - readings["tau/s_zz (contact)"])
        rec = {"reading": name, "mean_over_runs": float(v.mean()), "diff_from_project": float(d.mean()),
               "diff_sd": float(d.std(ddof=1)) if len(d) > 1 else math.nan, "runs": len(v)}
        # mu_i under this reading: the OLS slope over phi of each series with 3 or more phi (seeds averaged)
        y, x = pairs[name]
        t = pd.DataFrame({"y": y, "x": x, "phi": r.phi, "mu_s": r.mu_s, "mu_r": r.mu_r, "law": r.contact_law})
        for key, g in t.groupby(["mu_s", "mu_r", "law"]):
            m = g.groupby("phi")[["x", "y"]].mean()
            if len(m) >= 3:
                rec["mu_i mu_s %g mu_r %g %s" % key] = float(np.polyfit(m.x, m.y, 1)[0])
        out.append(rec)
    return pd.DataFrame(out)


def main(argv=None):
    """The screen's CLI: table, collect, analyse.

    Returns
    -------
    int
        The exit code (2: bad input).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("table")
    t.add_argument("path", help="the yade-batch table to write; its lines' estimated seconds go beside it (PATH without its suffix + .estimates.json)")
    t.add_argument("--seeds", default="1,2")
    t.add_argument("--variants", default=None, help="comma-separated (default: every variant of the engine)")
    t.add_argument("--to-target", action="store_true", help="each variant short of the SE target (%g on mu_i) to"
                   " the seeds its measured scatter needs (seeds_to_target), a variant without rows to --seeds;"
                   " a variant at its target none" % SE_TARGET)
    t.add_argument("--engine", choices=("yade", "lammps"), default="yade",
                   help="lammps: the readings in LAMMPS (LAMMPS_VARIANTS), for lammps_shear.py")
    k = sub.add_parser("collect")
    k.add_argument("results")
    k.add_argument("--engine", choices=("yade", "lammps"), default="yade",
                   help="lammps: the LAMMPS readings (results of `make attribution SCENE=lammps`)")
    a_ = sub.add_parser("analyse")
    a_.add_argument("--out", default=DOC)
    a = ap.parse_args(argv)
    if a.cmd == "table":
        known, table = (LAMMPS_VARIANTS, LAMMPS_RUN_TABLE) if a.engine == "lammps" else (VARIANTS, RUN_TABLE)
        try:
            seeds = [int(s) for s in a.seeds.split(",")]
            wanted = a.variants.split(",") if a.variants else list(known)
            bad = [v for v in wanted if v not in known]
            if bad:
                raise ValueError("--variants: unknown %s for --engine %s; known: %s" % (
                    ", ".join(bad), a.engine, ", ".join(known)))
        except ValueError as exc:
            print("granshear: %s; nothing was written" % exc)
            return 2
        held = runtable.held_keys(runtable.read(table))
        per = seeds_to_target(screen_analysis(a.engine), wanted, seeds) if a.to_target else {v: seeds for v in wanted}
        if a.to_target:
            print("granshear: to the SE target (%g on mu_i): %s" % (SE_TARGET, "; ".join(
                "%s seeds %s" % (v, "%d-%d" % (ss[0], ss[-1]) if ss == list(range(ss[0], ss[-1] + 1)) and len(ss) > 1
                                 else ",".join(map(str, ss))) for v, ss in per.items()) or "every variant named is at it"))
        top = max([max(ss) for ss in per.values()] + [1])
        lines = [p for v, p in design(range(1, top + 1), list(per)) if p["seed"] in per[v] and P.run_name(p) not in held]
        cols = sorted(set().union(*[set(dict(dict(SETTING, **BASE), **known[v][2])) for v in known])) + ["phi", "seed"]
        profiles.write_lines(a.path, lines, cols, "granshear attribution screen (studies/attribution.py): what %s lacks"
                             % os.path.relpath(table, ROOT))
        import campaign
        results = os.path.dirname(os.path.abspath(a.path))
        secs, source = campaign.line_seconds_here(lines, results, a.engine, runtable.read(table))
        campaign.write_estimates(os.path.splitext(a.path)[0] + ".estimates.json", lines, secs, source)
        print("granshear: wrote %s (%d lines, %.1f core-hours at %s)" % (a.path, len(lines), sum(secs) / 3600.0, source))
        return 0
    if a.cmd == "collect":
        collect(a.results, a.engine)
        return 0
    print("granshear: " + write_doc(a.out))
    return 0


def collect(results, engine="yade"):
    """Append the complete screen runs of `results` that the screen's run table lacks (the
    LAMMPS readings' table with engine 'lammps'); returns the keys added.

    Returns
    -------
    list of str
    """
    table, index = (LAMMPS_RUN_TABLE, lammps_design_index()) if engine == "lammps" else (RUN_TABLE, design_index())
    added = runtable.collect(results, table, {k: p for k, (_, p) in index.items()}, WINDOWS, defect=lx.result_defect)
    print("granshear: %s + %d rows (%s)" % (os.path.relpath(table, ROOT), len(added), ", ".join(added)))
    return added


def write_doc(out=DOC):
    """docs/PAPER_COMPARISON.md from the committed rows (granshear_analysis.attribution_report).

    Returns
    -------
    str
        attribution_report.write's summary line.
    """
    import campaign
    from granshear_analysis import attribution_report, campaign_report, plots
    camp = runtable.read(campaign.RUN_TABLE)
    lmp = runtable.read(campaign.ENGINES["lammps"]["table"])
    rel = campaign.paper_rel_sd()
    every = pd.concat([camp, lmp], ignore_index=True)     # every engine's runs
    tables = (campaign.RUN_TABLE, campaign.ENGINES["lammps"]["table"])
    raw = [row for t in tables for row in runtable.read_rows(t)]
    by_reading = {n: runtable.reading_rows(raw, n) for n in runtable.NORMAL_STRESS} if raw else {}
    col = runtable.column(camp, rel) if len(camp) else pd.DataFrame()
    series = runtable.column(every, rel) if len(every) else pd.DataFrame()
    if len(col):     # whole series only: a slope over fewer phi is not Table 5's estimand
        col = col[col.n_phi >= len(campaign.PHI)]
    laws = pd.read_csv(os.path.join(HERE, "reference", "lawcompare_summary.csv"))
    laws = laws[laws.law.isin(["frictvisco", "cohfrict"])][["law", "mu_r", "cases", "mu_app_median_rel",
                                                            "mu_app_chi2_per_case"]]
    paper = paper_tables.table5()

    def paper_mu_i(mu_r):          # Table 5 at the screen's mu_s and rate, None where it has none
        m = paper[(paper.mu_s == SETTING["mu_s"]) & (paper.mu_r == mu_r) & (paper.gamma_1_s == SETTING["gamma"])]
        return float(m.mu_i.iloc[0]) if len(m) else None
    p1, p0 = paper_mu_i(BASE["mu_r"]), paper_mu_i(0.0)
    screen = rows_with_variant()
    an, an_lmp = analyse(screen), screen_analysis("lammps")
    readings, readings_text, readings_sigma = None, "", None
    ref = col[(col.mu_s == SETTING["mu_s"]) & (col.mu_r == 0) & (col.contact_law == "frictvisco")] if len(col) else col
    if len(ref) and p1 is not None and p0 is not None and {0.0, BASE["mu_r"]} <= set(rel):
        # the paper's noise: the campaign's propagation at mu_r 0 (one run per phi, each tau off by
        # the relative scatter of one run at the paper's setting); at mu_r 0.1 scaled by that scatter
        # and by mu_i (SE_paper = r sqrt(sum w_i^2 tau_i^2), tau_i ~ mu_i sigma_i)
        se0 = float(ref.mu_i_se_paper.iloc[0])
        se1 = se0 * rel[BASE["mu_r"]] / rel[0.0] * p1 / p0
        def readings_of(screens):          # the readings of eq. 5 from both screens' analyses
            return attribution_report.readings_rows(pd.concat(screens, ignore_index=True), (p1, p0), (se1, se0),
                                                    Z_COUNTS, attribution_report.READINGS + LAMMPS_READINGS,
                                                    ROLLING_BASELINE)
        readings = readings_of([an, an_lmp])
        readings_sigma = attribution_report.readings_by_sigma(
            {"tau/s_zz": readings, "tau/p": readings_of(screens_under("p"))}, (p0, se0), Z_COUNTS)
        r0 = an[an.variant == "mu_r0"]
        readings_text = (
            "The paper's noise on its mu_i: %.4f at mu_r 0 (the campaign's propagation: one run per phi, each tau "
            "off by one run's relative scatter at the paper's setting, %.4f), %.4f at mu_r 0.1 (the same scaled by "
            "that scatter, %.4f, and by mu_i; it assumes the mu_r 0.1 series' sigmas spread as mu_r 0's). The screen "
            "is N 500 and three phi, not Table 5's estimand (N 2000, seven phi); at mu_r 0 the two give %s and %.3f."
            % (se0, rel[0.0], se1, rel[BASE["mu_r"]], "%.3f" % r0.mu_i.iloc[0] if len(r0) else "(no screen row)",
               float(ref.mu_i.iloc[0])))
    sigma_columns = {"tau/" + n: runtable.column(r, rel) for n, r in by_reading.items()}
    reading_gap = attribution_report.stress_reading_gap(sigma_columns, paper, SETTING["gamma"], len(campaign.PHI))
    rolling_sigma = attribution_report.rolling_by_sigma(sigma_columns, paper, SETTING["gamma"], len(campaign.PHI),
                                                        BASE["mu_r"], Z_COUNTS)
    rolling = rolling_series(series, paper)
    phi_c = phi_c_beside_table4(every)
    readings_figure = plots.readings_side_by_side(
        attribution_report.readings_figure_rows(readings, rolling, series, SETTING["mu_s"]), (p1, p0),
        os.path.join(os.path.dirname(out), "figures", "readings_eq5.png"),
        "mu_s %g, 100 1/s. The N 500 screens: three phi, seeds averaged first; N 2000: the campaign's whole series "
        "(LAMMPS, seven phi). Table 5's band: the paper's likely noise as each row's table takes it (the screens': the "
        "readings table's; a whole series': the campaign column's)."
        % SETTING["mu_s"]) if readings is not None else None
    figure = plots.stress_readings_column(
        reading_gap[0], paper, os.path.join(os.path.dirname(out), "figures", "mu_r0_stress_readings.png"),
        "Whole mu_r 0 series of the campaign's run tables (N 2000, tc/15, window 3-12, 100 1/s), each reading of sigma "
        "from the committed rows (runtable.reading_rows).", SETTING["gamma"])
    rolling_figure = plots.rolling_by_sigma_column(
        rolling_sigma, paper, os.path.join(os.path.dirname(out), "figures", "rolling_by_sigma.png"),
        "Whole mu_r %g series of the campaign's run tables (N 2000, seven phi, 100 1/s), each with its model's whole"
        " mu_r 0 series, each reading of sigma from the committed rows (runtable.reading_rows)." % BASE["mu_r"], SETTING["gamma"],
        BASE["mu_r"])
    cols_camp = ["mu_s", "mu_r", "contact_law", "n_phi", "n_runs", "mu_i", "mu_i_se"]
    cols = ["label", "N", "phi", "Z", "q6", "q6_drift"]
    parts = [t.assign(label=label(t))[cols] for t, label in ((screen, lambda t: t.variant),
                                                              (camp, lambda t: "campaign " + t.contact_law)) if len(t)]
    order = pd.concat(parts) if parts else pd.DataFrame(columns=cols)
    return attribution_report.write(
        an, out, SETTING, PHI, SE_TARGET, Z_COUNTS, os.path.relpath(RUN_TABLE, ROOT),
        stress=stress_readings(camp),
        stress_source="%s, %d runs" % (os.path.relpath(campaign.RUN_TABLE, ROOT), len(camp)),
        law_rows=laws, campaign_col=col[cols_camp] if len(col) else col, paper_mu_i=p1,
        table5_column=campaign_report.column_beside_table5(series, paper, SETTING["gamma"], len(campaign.PHI)),
        fluctuations=campaign_report.fluctuations(every, series),
        order=attribution_report.order_rows(order),
        rate_unit=attribution_report.rate_unit_reading(camp, paper, {
            phi: P.cell_side(2000, phi) for phi in campaign.PHI}) if len(camp) else None,
        readings=readings, paper_se_text=readings_text,
        pairs=attribution_report.reading_pairs(readings, LAMMPS_PAIRS, Z_COUNTS, {
            b: "cohfrict's springs without dashpots at tc/%g (YADE)" % round(1 / SETTING["dt_frac"])
            for _, b in LAMMPS_PAIRS} | {
            a: "the paper's springs and dashpots at tc/%g (LAMMPS)" % round(1 / settings.LAMMPS_OWN_SPIN_DT_FRAC)
            for a, _ in LAMMPS_PAIRS}),
        dashpot=attribution_report.dashpot_rows(lmp, camp),
        dashpot_loci=attribution_report.dashpot_loci(series, len(campaign.PHI)),
        gap=attribution_report.gap_over_mu_s(series, paper, SETTING["gamma"], len(campaign.PHI),
                                             species.WALL_FRICTION_SHARE),
        rolling=rolling, phi_c=phi_c[0], phi_c_rolling=phi_c[1], lammps_screen=an_lmp,
        lammps_base=LAMMPS_BASE, lammps_mu_r0=LAMMPS_MU_R0_READINGS,
        paper_mu_r0=(p0, float(ref.mu_i_se_paper.iloc[0])) if p0 is not None and len(ref) else None,
        reading_gap=reading_gap, reading_figure=os.path.relpath(figure, os.path.dirname(out)) if figure else None,
        readings_figure=os.path.relpath(readings_figure, os.path.dirname(out)) if readings_figure else None,
        readings_sigma=readings_sigma, rolling_sigma=rolling_sigma,
        rolling_figure=os.path.relpath(rolling_figure, os.path.dirname(out)) if rolling_figure else None,
        screen_laws={v: runtable.series_law(dict(BASE, **params), "lammps_paper")
                     for v, (_, _, params) in LAMMPS_VARIANTS.items()},
        not_run=[(v, c, r) for variants, done in ((VARIANTS, an), (LAMMPS_VARIANTS, an_lmp))
                 for v, (c, r, _) in variants.items() if v not in set(done.variant if len(done) else ())],
        reading_source=" and ".join("%s, %d runs" % (os.path.relpath(t, ROOT), len(runtable.read_rows(t)))
                                    for t in tables))


def phi_c_beside_table4(rows):
    """The campaign's critical filling fractions (every engine, the paper's split, a bootstrap
    SD) beside Table 4: at mu_r 0 (attribution_report.phi_c_readings) and at the screen's
    mu_r, each reading's whole series, seven phi (attribution_report.phi_c_rolling).

    Returns
    -------
    (DataFrame, DataFrame)
    """
    from granshear_analysis import attribution_report, campaign_report, simulation
    if not len(rows):
        return pd.DataFrame(), pd.DataFrame()
    import campaign
    pts = campaign_report.as_points(rows[rows.mu_r.isin([0.0, BASE["mu_r"]])])
    whole = pts.groupby(simulation.SERIES).phi.transform("nunique") >= len(campaign.PHI) if len(pts) else None
    pts = pts[(pts.mu_r == 0) | whole] if len(pts) else pts         # at mu_r 0.1 whole series only
    crit = simulation.critical_phi(pts, split="paper", n_boot=2000) if len(pts) else pd.DataFrame()
    t4 = paper_tables.table4()
    return (attribution_report.phi_c_readings(crit, t4, species.WALL_FRICTION_SHARE),
            attribution_report.phi_c_rolling(crit, t4, BASE["mu_r"]))


def rolling_series(column, paper):
    """The whole mu_r 0.1 series of every engine beside Table 5 (campaign_report.paper_column).

    Returns
    -------
    DataFrame
    """
    import campaign
    from granshear_analysis import campaign_report
    if not len(column):
        return column
    m = campaign_report.paper_column(column[column.mu_r == BASE["mu_r"]], paper, SETTING["gamma"], len(campaign.PHI))
    return m[m.complete & m["diff"].notna()].sort_values(["contact_law", "mu_s"]) if len(m) else m


if __name__ == "__main__":
    cli.run(main)
