"""The Table 5 campaign's report: the 100 1/s column beside the paper, the paper's effects
with their significance, the window check, and Figs. 4, 5, 7 and 10, all from the
committed run table (runtable.read).

* paper_column(col, paper)   our mu_i per series beside Table 5: difference and z-score,
                             z = d / sqrt(SE^2 + SE_paper^2), SE_paper the paper's own
                             likely noise (runtable.column's mu_i_se_paper)
* effects(col, paper)        the paper's effects (mu_r 0 -> 0.1, 0.1 -> 0.2, the law at
                             mu_r 0, the mu_s trend) ours beside the paper's, with z-scores
* window_check(rows, col)    3-6 against 6 to the run's end, per run and per series
* as_points(rows)            the seed-averaged points in the layout of simulation.run_row
* write(rows, out, ...)      the page, its CSV tables and figures; returns a summary line
"""
import math
import os

import numpy as np
import pandas as pd

from . import html, runtable as rt
from .files import write_atomic, write_csv
from .simulation import critical_phi

LABEL_LAW = {"frictvisco": "frictvisco (normal dashpot, no tangential dashpot)",
             "cohfrict": "cohfrict (no dashpots; elastic-plastic rolling)",
             "lammps_paper": "LAMMPS reference: hooke + linear_history, both dashpots (the paper's model at mu_r 0)",
             "lammps_paper+keep": "the LAMMPS reference with the tangential spring kept on sliding, the force capped"
                                  " only (granshear/lsd keep: the other reading of eqs. 3-4)",
             "lammps_paper+own_spin": "the LAMMPS reference with eq. 5 on each particle's own spin (limited), at tc/50",
             "lammps_paper+own_spin+keep": "the LAMMPS reference with eq. 5 on each particle's own spin (limited) and"
                                           " the tangential spring kept on sliding, at tc/50",
             "cohfrict+own_spin": "cohfrict with eq. 5 on each particle's own spin (limited) instead of its rolling spring"}


def paper_column(col, paper, gamma=100.0, n_phi_full=7):
    """Our mu_i per series beside the paper's Table 5,

        diff = ours - paper,   z = diff / sqrt(mu_i_se^2 + mu_i_se_paper^2),

    mu_i_se_paper the paper's own likely noise (runtable.column), and whether the series
    meets its SE target (SE(mu_i) <= SE_TARGET[mu_r], from a measured seed scatter).  A
    series short of its n_phi_full filling fractions has a slope over those it has, not the
    paper's estimand: it is shown, with diff and z left blank.

    Parameters
    ----------
    col : DataFrame
        runtable.column's series.
    paper : DataFrame
        Table 5 (data/paper).
    gamma : float
    n_phi_full : int
        The filling fractions of a whole series (the paper's seven).

    Returns
    -------
    DataFrame
    """
    if col.empty:
        return col
    pub = paper[np.isclose(paper.gamma_1_s, gamma)][["mu_s", "mu_r", "mu_i"]].rename(columns={"mu_i": "mu_i_paper"})
    m = col.merge(pub, on=["mu_s", "mu_r"], how="left")
    m["complete"] = m.n_phi >= n_phi_full
    m["diff"] = (m.mu_i - m.mu_i_paper).where(m.complete)
    se_p = m["mu_i_se_paper"] if "mu_i_se_paper" in m else 0.0
    m["z"] = m["diff"] / np.sqrt(m.mu_i_se ** 2 + se_p ** 2)
    return m


def column_beside_table5(series, paper, gamma=100.0, n_phi_full=7):
    """Table 5's column at `gamma` beside every law's whole series: one row per Table 5 mu_s,
    per mu_r the paper's mu_i with its likely noise, then each law's mu_i +- SE and its z
    against the paper (paper_column: z = (ours - paper) / sqrt(SE^2 + SE_paper^2)).

    Parameters
    ----------
    series : DataFrame
        runtable.column's series of every engine (contact_law the series' model).
    paper : DataFrame
        Table 5.
    gamma : float
    n_phi_full : int
        The filling fractions of a whole series; shorter ones are left out.

    Returns
    -------
    DataFrame
        Columns mu_s, then per mu_r "mu_r R: Table 5" and "mu_r R: <law>", each a text cell
        "0.3658 +- 0.0009 (z +10.6)"; blank where a law has no whole series at that mu_s.
    """
    if series is None or not len(series):
        return pd.DataFrame()
    m = paper_column(series, paper, gamma, n_phi_full)
    m = m[m.complete & m.mu_i_paper.notna()]
    pub = paper[np.isclose(paper.gamma_1_s, gamma)]
    out = pd.DataFrame({"mu_s": sorted(set(pub.mu_s))})
    for mu_r in sorted(set(m.mu_r)):
        at = m[m.mu_r == mu_r]
        noise = at.groupby("mu_s").mu_i_se_paper.median()
        ref = pub[pub.mu_r == mu_r].set_index("mu_s").mu_i
        out["mu_r %g: Table 5" % mu_r] = [
            "%.3f +- %.3f" % (ref[v], noise[v]) if v in noise.index else "%.3f" % ref[v] if v in ref.index else ""
            for v in out.mu_s]
        for law in sorted(set(at.contact_law), key=lambda law: (len(law), law)):
            g = at[at.contact_law == law].set_index("mu_s")
            out["mu_r %g: %s" % (mu_r, law)] = [
                "%.4f +- %.4f (z %+.1f)" % (g.mu_i[v], g.mu_i_se[v], g.z[v]) if v in g.index else ""
                for v in out.mu_s]
    return out


def to_target(rows, r):
    """(runs, "phi x runs, ...") a whole series of the column (a row `r` of paper_column with
    its target) still needs for its SE target at its measured seed scatter (runtable.
    runs_to_target); (0, "") where it meets it, (nan, "") where its scatter is not measured
    yet (one seed: its SE is a floor) or it is not whole."""
    if r.meets_target:
        return 0, ""
    if r.scatter_from == "none" or not r.complete:
        return math.nan, ""
    g = rt.series_rows(rows, [getattr(r, c) for c in rt.SERIES])
    added, _ = rt.more_runs(g, r.k2_tau, r.k2_sigma, r.target)
    return sum(added.values()), ", ".join("%.2f x%d" % kv for kv in added.items())


def _pair(a, b, what, setting, pa=None, pb=None, sea_p=None, seb_p=None):
    """One effect b - a with its SE and z; the paper's effect pb - pa beside it, with the
    z of ours against the paper's (both noises)."""
    d = b.mu_i - a.mu_i
    se = math.hypot(a.mu_i_se, b.mu_i_se)
    rec = {"effect": what, "at": setting, "ours": d, "se": se, "z": d / se}
    if pa is not None and pb is not None:
        dp = pb - pa
        sp = math.hypot(sea_p, seb_p) if sea_p is not None else math.nan
        rec.update(paper=dp, paper_se=sp, paper_z=dp / sp if sp else math.nan,
                   ours_minus_paper=d - dp, z_vs_paper=(d - dp) / math.hypot(se, sp) if math.isfinite(sp) else math.nan)
    return rec


def effect_pairs(laws):
    """The pairs of series effects() sets against each other: ((mu_r, law), (mu_r, law), name).
    Per law with rolling friction, its rolling effect from its model's mu_r 0
    (runtable.mu_r0_law: a reference reading of eq. 5 is its contact law at mu_r 0, where it
    has no torque), mu_r 0.1 -> 0.2 within it, and a reading against its model's default at
    mu_r 0.1; then the pairs across laws: the default laws (frictvisco at mu_r 0, cohfrict
    above), cohfrict - frictvisco at mu_r 0, the paper's model at mu_r 0 against frictvisco
    (the tangential dashpot, and the engine), and its dashpots at mu_r 0.1 against cohfrict.

    Parameters
    ----------
    laws : iterable of str
        The series laws with a series at mu_r > 0.

    Returns
    -------
    list of ((float, str), (float, str), str)
    """
    out = []
    for law in sorted(set(laws)):
        base = rt.mu_r0_law(law)
        out += [((0.0, base), (0.1, law), "mu_r 0 -> 0.1 (%s%s)" % (law, "" if base == law else ", from " + base)),
                ((0.1, law), (0.2, law), "mu_r 0.1 -> 0.2 (%s)" % law)]
        if base != law:
            out.append(((0.1, base), (0.1, law), "reading at mu_r 0.1: %s - %s" % (law, base)))
    return out + [((0.0, "frictvisco"), (0.1, "cohfrict"), "mu_r 0 -> 0.1 (default laws)"),
                  ((0.0, "frictvisco"), (0.0, "cohfrict"), "law at mu_r 0: cohfrict - frictvisco"),
                  ((0.0, "frictvisco"), (0.0, "lammps_paper"),
                   "paper's model at mu_r 0: lammps_paper - frictvisco (tangential dashpot, engine)"),
                  ((0.1, "cohfrict"), (0.1, "lammps_paper"), "dashpots at mu_r 0.1: lammps_paper - cohfrict")]


def effects(col, paper, gamma=100.0):
    """The paper's effects, ours beside its own, each with an SE and a z-score: the pairs of
    effect_pairs (each law's rolling effects within its model, the readings of eq. 5 against
    the default, the laws and the dashpots against each other) at each mu_s, and the mu_s
    trend at each (mu_r, law): the weighted least-squares slope d mu_i / d mu_s over the
    series (weights 1 / SE^2).

    Parameters
    ----------
    col, paper : DataFrame
        As in paper_column.
    gamma : float

    Returns
    -------
    DataFrame
        One row per effect: effect, at, ours, se, z, and the paper's beside it.
    """
    if col.empty:
        return pd.DataFrame()
    pub = {(r.mu_s, r.mu_r): r.mu_i for r in paper[np.isclose(paper.gamma_1_s, gamma)].itertuples()}
    by = {(r.mu_s, r.mu_r, r.contact_law): r for r in col.itertuples()}
    pairs = effect_pairs(col.contact_law[col.mu_r > 0])
    out = []
    for mu_s in sorted(col.mu_s.unique()):
        for (ra, la), (rb, lb), what in pairs:
            a, b = by.get((mu_s, ra, la)), by.get((mu_s, rb, lb))
            if a is None or b is None:
                continue
            paper_pair = (pub.get((mu_s, ra)), pub.get((mu_s, rb))) if ra != rb else (None, None)
            out.append(_pair(a, b, what, "mu_s %g" % mu_s, *paper_pair,
                             getattr(a, "mu_i_se_paper", None), getattr(b, "mu_i_se_paper", None)))
    for (mu_r, law), g in col.groupby(["mu_r", "contact_law"]):
        if len(g) < 3:
            continue
        # the OLS slope, as the paper's beside it: where mu_i bends over mu_s a weighted slope
        # follows the best-measured mu_s and is not the paper's estimand
        x, y = g.mu_s.to_numpy(), g.mu_i.to_numpy()
        grad = (x - x.mean()) / np.sum((x - x.mean()) ** 2)
        slope, se = float(np.sum(grad * y)), float(np.sqrt(np.sum(grad ** 2 * g.mu_i_se.to_numpy() ** 2)))
        rec = {"effect": "mu_s trend d mu_i/d mu_s (%s)" % law, "at": "mu_r %g, mu_s %s" % (
            mu_r, ",".join("%g" % v for v in sorted(x))), "ours": slope, "se": se, "z": slope / se}
        pp = [pub.get((v, mu_r)) for v in x]
        if all(v is not None for v in pp):
            rec["paper"] = float(np.sum(grad * np.asarray(pp)))
            if "mu_i_se_paper" in g:
                rec["paper_se"] = float(np.sqrt(np.sum(grad ** 2 * g.mu_i_se_paper.to_numpy() ** 2)))
                rec["paper_z"] = rec["paper"] / rec["paper_se"]
                rec["ours_minus_paper"] = slope - rec["paper"]
                rec["z_vs_paper"] = rec["ours_minus_paper"] / math.hypot(se, rec["paper_se"])
        out.append(rec)
    return pd.DataFrame(out)


def window_check(rows, col):
    """The two non-overlapping windows against each other (runtable.SUB_WINDOWS: 3-6, and 6 to
    the run's end, 6-12 or 6-8): per run z = (mu_app(early) - mu_app(late)) / hypot(SE, SE),
    each SE the larger of block and autocorrelation SE; per series the same for mu_i.  Returns
    (summary dict, per-series DataFrame); rms z near 1 says the windows agree within their SEs,
    larger says a drift or SEs too small."""
    if not len(rows):
        return {}, pd.DataFrame()
    early, late = rt.SUB_WINDOWS
    se1 = np.maximum(rows["mu_app_se" + early], rows["mu_app_se_iat" + early])
    se2 = np.maximum(rows["mu_app_se" + late], rows["mu_app_se_iat" + late])
    d = rows["mu_app" + early] - rows["mu_app" + late]
    z = d / np.hypot(se1, se2)
    summary = {"runs": int(len(rows)), "mean_diff": float(d.mean()), "mean_diff_se": float(d.std(ddof=1) / math.sqrt(len(d)))
               if len(d) > 1 else math.nan, "rms_z": float(np.sqrt(np.mean(z ** 2))), "n_abs_z_gt_2": int((z.abs() > 2).sum())}
    per = pd.DataFrame()
    if len(col):
        per = col[rt.SERIES + ["mu_i" + early, "mu_i_se" + early, "mu_i" + late, "mu_i_se" + late]].copy()
        per["diff"] = per["mu_i" + early] - per["mu_i" + late]
        per["z"] = per["diff"] / np.hypot(per["mu_i_se" + early], per["mu_i_se" + late])
    return summary, per


def fluctuations(rows, col, phi_min=0.60):
    """Per series, how tau/sigma fluctuates in its jammed runs (phi >= phi_min), from the
    block means (runtable.block_fluctuation): the median over runs of the blocks' robust SD
    (block_rsd), the mean share of blocks that slip (slip_share: more than runtable.SLIP_DROP
    below the run's median), the share of runs with a slip; beside the series' seed scatter
    factors k2 (column).  Large fluctuations make the seeds scatter beyond their runs' own
    SEs, and the series needs more seeds for its target (runs_to_target).  Where a phi has
    runs that slip and runs that do not, the two states' tau/sigma differ by

        slip_effect = < <mu_app>_slipping - <mu_app>_steady >_phi,

    averaged over those phi (n_phi_both), its SE from the runs' own SEs (each mean's
    <se^2>/n, summed over the phi, over n_phi_both^2).

    Parameters
    ----------
    rows : DataFrame
        The run table (runtable.read).
    col : DataFrame
        runtable.column of it.
    phi_min : float

    Returns
    -------
    DataFrame
        SERIES, n_runs, block_rsd, slip_share, runs_slipping, slip_effect, slip_effect_se,
        n_phi_both, k2_tau, k2_sigma.
    """
    if not len(rows) or "block_rsd" not in rows:
        return pd.DataFrame()
    jam = rows[rows.phi >= phi_min - 1e-9]
    if not len(jam):
        return pd.DataFrame()
    g = jam.groupby(rt.SERIES)
    out = pd.DataFrame({"n_runs": g.size(), "block_rsd": g.block_rsd.median(), "slip_share": g.slip_share.mean(),
                        "runs_slipping": g.slip_share.apply(lambda x: float((x > 0).mean()))}).reset_index()
    effect = {key: _slip_effect(h) for key, h in g}
    out["slip_effect"], out["slip_effect_se"], out["n_phi_both"] = zip(*[effect[tuple(k)] for k in
                                                                          out[rt.SERIES].itertuples(index=False)])
    if len(col):
        return out.merge(col[rt.SERIES + ["k2_tau", "k2_sigma"]], on=rt.SERIES, how="left")
    return out.assign(k2_tau=math.nan, k2_sigma=math.nan)       # no series fitted yet


def _slip_effect(h):
    """(slip_effect, its SE, n_phi_both) of one series' jammed runs `h` (fluctuations)."""
    d, var = [], []
    for _, p in h.groupby("phi"):
        slip, steady = p[p.slip_share > 0], p[p.slip_share == 0]
        if len(slip) and len(steady):
            d.append(slip.mu_app.mean() - steady.mu_app.mean())
            var.append(sum(float(np.mean(np.maximum(s.mu_app_se, s.mu_app_se_iat) ** 2)) / len(s)
                           for s in (slip, steady)))
    if not d:
        return math.nan, math.nan, 0
    return float(np.mean(d)), math.sqrt(sum(var)) / len(d), len(d)


def shorter_run(rows, strain_end=12.0, cut=8.0):
    """The trade of a shorter run (gamma*t to `cut`, window 3-`cut`) against the campaign's
    3-`strain_end`, from the committed block means (runtable.BLOCK_WINDOWS): per series with
    3 or more phi, mu_i over 3-8 and over 8-12 (non-overlapping windows, so their z =
    (mu_i(3-8) - mu_i(8-12)) / hypot(SE, SE) tests for a drift), and mu_i over 3-12 from the
    same blocks, so that the SE ratio SE(3-8)/SE(3-12) compares like with like (the runs to
    `strain_end` only; a series' runs to 8 are left out of it).  The SEs are
    the points' block-mean SEs scaled by the main window's seed scatter (scatter_factors);
    mu_i_se_main is the campaign's own SE of 3-12 (from every sample), which the coarse
    blocks understate: SE(3-8) is about se_ratio x mu_i_se_main.  A run to 8 costs about
    8/12 of the shear steps of one to 12.

    Returns
    -------
    DataFrame
        mu_s, mu_r, contact_law, n_phi, mu_i_se_main, mu_i_3_12, mu_i_se_3_12, mu_i_3_8,
        mu_i_se_3_8, mu_i_8_12, mu_i_se_8_12, z_3_8_vs_8_12, se_ratio, mu_i_se_3_8_est
        (se_ratio x mu_i_se_main: the estimate to hold against the target).
    """
    if not len(rows) or "tau_Pa_b3_8" not in rows:
        return pd.DataFrame()
    rows = rows[rows.strain_end >= strain_end]        # the runs to 12 only: the others have no 8-12
    factors = rt.scatter_factors(rows)
    out = []
    for key, g in rows.groupby(rt.SERIES, sort=True):
        if g.phi.nunique() < 3:
            continue
        k2t, k2s = factors[key][:2]
        fit = {}
        for ws, we in ((3.0, cut), (cut, strain_end), (3.0, strain_end)):
            pts = rt.series_points(g, k2t, k2s, "_b%g_%g" % (ws, we))
            fit[ws, we] = rt.locus_fit(pts.sigma_Pa, pts.tau_Pa, pts.var_sigma, pts.var_tau, pts.cov_Pa2)
        short, late, full = fit[3.0, cut], fit[cut, strain_end], fit[3.0, strain_end]
        main = rt.locus_fit(*(lambda p: (p.sigma_Pa, p.tau_Pa, p.var_sigma, p.var_tau, p.cov_Pa2))(
            rt.series_points(g, k2t, k2s)))
        out.append({"mu_s": key[0], "mu_r": key[1], "contact_law": key[3], "n_phi": g.phi.nunique(),
                    "mu_i_se_main": main["mu_i_se"], "mu_i_3_12": full["mu_i"], "mu_i_se_3_12": full["mu_i_se"],
                    "mu_i_3_8": short["mu_i"], "mu_i_se_3_8": short["mu_i_se"],
                    "mu_i_8_12": late["mu_i"], "mu_i_se_8_12": late["mu_i_se"],
                    "z_3_8_vs_8_12": (short["mu_i"] - late["mu_i"]) / math.hypot(short["mu_i_se"], late["mu_i_se"]),
                    "se_ratio": short["mu_i_se"] / full["mu_i_se"],
                    "mu_i_se_3_8_est": short["mu_i_se"] / full["mu_i_se"] * main["mu_i_se"]})
    return pd.DataFrame(out)


def as_points(rows):
    """The seed-averaged points per series and phi in the columns of simulation.run_row (scene
    carries the law, so that its SERIES grouping keeps the laws apart): tau, sigma and
    tau/sigma with their scaled SEs (runtable.series_points), tau d/kn, the overlap.

    Parameters
    ----------
    rows : DataFrame
        Run-table rows.

    Returns
    -------
    DataFrame
    """
    if not len(rows):
        return pd.DataFrame()
    factors = rt.scatter_factors(rows)
    out = []
    for key, g in rows.groupby(rt.SERIES, sort=True):
        kt, ks, _, _ = factors[key]
        d_over_kn = float((g.sigma_dkn / g.sigma_Pa).iloc[0])
        pts = rt.series_points(g, kt, ks)
        for p in pts.itertuples():
            h = g[g.phi == p.phi]
            t, s = p.tau_Pa, p.sigma_Pa
            var_mu = p.var_tau / s ** 2 + t ** 2 * p.var_sigma / s ** 4 - 2 * t * p.cov_Pa2 / s ** 3
            out.append({"scene": "lebc:" + key[3], "mu_s": key[0], "mu_r": key[1], "gamma": key[2],
                        "contact_law": key[3], "phi": p.phi, "n_seeds": p.n_seeds,
                        "tau_Pa": t, "tau_se_Pa": math.sqrt(p.var_tau), "sigma_Pa": s, "sigma_se_Pa": math.sqrt(p.var_sigma),
                        "mu_app": t / s, "mu_app_se": math.sqrt(max(var_mu, 0.0)),
                        "tau_dkn": t * d_over_kn, "tau_dkn_se": math.sqrt(p.var_tau) * d_over_kn,
                        "overlap_d": float(h.overlap_mean_d.mean()), "overlap_d_se": math.nan,
                        "Z": float(h.Z.mean()), "inertial_number": float(h.inertial_number.mean())})
    return pd.DataFrame(out)


def _md(df, floatfmt=4):
    from .report import _md as md
    return md(df, floatfmt)


def figures(points, col, crit, paper, out, label, n_phi_full=7, wall_share=None):
    """Figs. 4, 5, 7 and 10 of the paper from the campaign's points.

    Parameters
    ----------
    points : DataFrame
        as_points's.
    col, crit, paper : DataFrame
        The series (runtable.column), the critical phi, Table 5.
    out : str
    label : str
        The caption's setting.
    n_phi_full : int
        The filling fractions of a whole series; Fig. 7 draws shorter ones apart.
    wall_share : float or None
        Fig. 7 also draws Table 5's mu_r 0 curve at wall_share x its mu_s (the wall-share
        reading of the gap, attribution_report.gap_over_mu_s).

    Returns
    -------
    dict
        {name: path} of the figures drawn.
    """
    from . import plots
    made = {}
    for law, g in points.groupby("contact_law"):
        lab = "%s Law: %s." % (label, law)
        made["fig4_%s" % law] = plots.fig4_tau_vs_phi(g, os.path.join(out, "fig4_tau_vs_phi_%s.png" % law), lab)
        made["fig5_%s" % law] = plots.fig5_friction_vs_phi(
            g, crit[crit.scene == "lebc:" + law] if len(crit) else crit, os.path.join(out, "fig5_friction_vs_phi_%s.png" % law), lab)
        lc = col[col.contact_law == law]
        for mu_s in sorted(g.mu_s.unique()):
            made["fig10_%s_mus%g" % (law, mu_s)] = plots.fig10_sim_loci(
                g, lc, os.path.join(out, "fig10_loci_%s_mus%g.png" % (law, mu_s)), lab, mu_s=mu_s)
    made["fig7"] = plots.fig7_column(col, paper, os.path.join(out, "fig7_mu_i_column.png"), label,
                                     n_phi_full=n_phi_full, wall_share=wall_share)
    return {k: v for k, v in made.items() if v}


def progress(pc, paper, gamma=100.0, begun=()):
    """How much of Table 5's column each law has: per (contact_law, mu_r), the mu_s of Table 5
    at `gamma` whose series is whole and meets its target (paper_column with meets_target),
    whole but short of it, begun (fitted, or in `begun` with too few phi to fit), and not begun.

    Parameters
    ----------
    pc : DataFrame or None
        paper_column's rows with meets_target.
    paper : DataFrame
        Table 5.
    gamma : float
    begun : iterable of (str, float, float)
        (contact_law, mu_r, mu_s) of every series with a run, fitted or not.

    Returns
    -------
    DataFrame
        contact_law, mu_r, of (Table 5's mu_s at that mu_r), at_target, whole_short, begun,
        not_begun (the last four as lists of mu_s, joined by "/").
    """
    def key(law, mu_r, mu_s):
        return law, round(float(mu_r), 6), round(float(mu_s), 6)
    fitted = {key(r.contact_law, r.mu_r, r.mu_s): r for r in pc.itertuples()} if pc is not None and len(pc) else {}
    started = {key(*b) for b in begun} | set(fitted)

    def state(k):
        r = fitted.get(k)
        if r is not None:
            return "at_target" if r.meets_target else "whole_short" if r.complete else "begun"
        return "begun" if k in started else "not_begun"
    pub = paper[np.isclose(paper.gamma_1_s, gamma)]
    out = []
    for law, mu_r in sorted({k[:2] for k in started}):
        want = sorted(pub.mu_s[np.isclose(pub.mu_r, mu_r)])
        if want:
            kind = {"at_target": [], "whole_short": [], "begun": [], "not_begun": []}
            for m in want:
                kind[state(key(law, mu_r, m))].append("%g" % m)
            out.append(dict(contact_law=law, mu_r=mu_r, of=len(want), **{k: "/".join(v) for k, v in kind.items()}))
    return pd.DataFrame(out)


def write(rows, out, paper, paper_rel_sd=None, setting_text="", cost_text=(), source="", targets=None,
          n_phi_full=7, table4=None, wall_share=None):
    """The campaign's page (index.md), its tables (CSV) and figures, in `out`.  Returns a
    one-line summary.  The comparison with the paper and the effects take whole series only
    (n_phi_full filling fractions); `table4` (data/paper's Table 4: mu_s, mu_r, gamma_1_s,
    phi_c) is set beside the critical filling fractions; `wall_share` is figures'."""
    os.makedirs(out, exist_ok=True)
    if not len(rows):
        write_atomic(os.path.join(out, "index.md"),
                     "# Table 5 at 100 1/s: the campaign\n\nThe run table (%s) holds no runs yet.\n" % source)
        return "wrote %s (no runs yet)" % os.path.join(out, "index.md")
    col = rt.column(rows, paper_rel_sd)
    pc = paper_column(col, paper, n_phi_full=n_phi_full)
    if len(pc) and targets:
        pc["target"] = [targets.get(m, math.nan) for m in pc.mu_r]
        pc["meets_target"] = (pc.mu_i_se <= pc.target) & (pc.scatter_from != "none") & pc.complete   # one seed: a floor
        pc["runs_to_target"], pc["where_phi"] = zip(*[to_target(rows, r) for r in pc.itertuples()])
    eff = effects(col[col.n_phi >= n_phi_full] if len(col) else col, paper)
    summary, per = window_check(rows, col)
    pts = as_points(rows)
    crit = critical_phi(pts, split="paper", n_boot=2000) if len(pts) else pd.DataFrame()
    if len(crit) and table4 is not None and len(table4):
        t4 = table4.rename(columns={"phi_c": "phi_c_table4", "gamma_1_s": "table4_gamma_1_s"})
        crit = crit.merge(t4, on=["mu_s", "mu_r"], how="left")
    label = "Campaign: %s. Points: seeds averaged per phi, error bars the seed-scaled SE." % setting_text
    figs = figures(pts, col, crit, paper, out, label, n_phi_full, wall_share)
    trade = shorter_run(rows)
    fluct = fluctuations(rows, col)
    for name, df in (("column", pc), ("effects", eff), ("windows", per), ("points", pts), ("critical_phi", crit),
                     ("shorter_run", trade), ("fluctuations", fluct)):
        write_csv(df, os.path.join(out, name + ".csv"))
    md = ["# Table 5 at 100 1/s: the campaign", "",
          "From the committed run table `%s`: %d runs, %d series. Setting: %s." % (
              source, len(rows), rows.groupby(rt.SERIES).ngroups, setting_text), "",
          "mu_i is the OLS slope of tau against sigma over the phi (with an intercept), the seeds at one phi "
          "averaged first. SE(mu_i) is the points' uncertainty propagated through the slope (tau and sigma "
          "with their covariance); each point's uncertainty is its runs' own SE (the larger of block and "
          "autocorrelation SE) scaled by the seed scatter measured at replicated phi (`scatter_from`: the "
          "series itself, or pooled over the series of the same mu_r and law). `mu_i_se_resid` is the "
          "fit's residual SE, shown for contrast only. `mu_i_se_paper` is the paper's own likely noise on "
          "its value (one run per phi, each tau off by the relative scatter of one run's tau/sigma at its "
          "setting: %s); z uses both. `meets_target` needs the SE within its target and from a measured seed "
          "scatter (`scatter_from` none: the runs' own SEs, a floor). `runs_to_target` is what a whole series short "
          "of it still needs at its measured scatter, and `where_phi` where (one run at a time where it lowers "
          "SE(mu_i) most); a scatter measured on few seed pairs is itself uncertain, so it is re-read as runs come." % (", ".join("%.4f at mu_r %g" % (v, k) for k, v in sorted(paper_rel_sd.items()))
                                           if isinstance(paper_rel_sd, dict) else paper_rel_sd), ""]
    if len(pc):
        show = pc[[c for c in ("mu_s", "mu_r", "contact_law", "n_phi", "complete", "n_runs", "mu_i", "mu_i_se", "mu_i_se_resid",
                               "mu_i_paper", "mu_i_se_paper", "diff", "z", "target", "meets_target",
                               "runs_to_target", "where_phi", "chi2", "scatter_from") if c in pc]]
        done = progress(pc, paper, begun=rows[["contact_law", "mu_r", "mu_s"]].drop_duplicates().itertuples(
            index=False)) if "meets_target" in pc else pd.DataFrame()
        beside = column_beside_table5(col, paper, n_phi_full=n_phi_full)
        if len(beside):
            md += ["## Table 5 beside every law's whole series", "", "mu_i +- its SE (z against Table 5 counting "
                   "the paper's likely noise, the +- beside its value); the laws are described under the column.",
                   "", _md(beside), ""]
        if len(done):
            md += ["## Progress", "", "Table 5's mu_s at each (law, mu_r): whole series (%d phi) at their SE target, "
                   "whole but short of it, begun, not begun." % n_phi_full, "", _md(done), ""]
        md += ["## The column", "", _md(show), ""]
        missing = rows.groupby(rt.SERIES).phi.nunique()
        short = missing[missing < 3]
        if len(short):
            md += ["Series with fewer than 3 phi, not fitted yet: " + ", ".join(
                "mu_s %g mu_r %g %s (%d phi)" % (k[0], k[1], k[3], v) for k, v in short.items()), ""]
        for law in sorted(pc.contact_law.unique()):
            md += ["- **%s**: %s" % (law, LABEL_LAW.get(law, law))]
        md += [""]
    if len(eff):
        md += ["## The paper's effects, with their significance", "",
               "An effect counts at |z| >= 3. `paper_z` is the paper's own effect over its own likely noise.", "",
               _md(eff), ""]
    md += ["## The two windows against each other (3-6 and 6 to the run's end: 6-12, or 6-8 for a run to 8)", ""]
    if summary:
        md += ["Over %d runs: mean difference of tau/sigma %+.4f +- %.4f, rms z %.2f, %d with |z| > 2." % (
            summary["runs"], summary["mean_diff"], summary["mean_diff_se"], summary["rms_z"], summary["n_abs_z_gt_2"]), ""]
    if len(per):
        md += [_md(per), ""]
    if len(fluct):
        md += ["## How tau/sigma fluctuates in the jammed runs (phi >= 0.60)", "",
               "From the committed block means (every 0.25 of strain, the main window): `block_rsd` the median over "
               "runs of the blocks' robust SD of tau/sigma (1.4826 x the median absolute deviation), `slip_share` the "
               "mean share of blocks that slip (tau/sigma more than %g below the run's median), `runs_slipping` the "
               "share of runs with a slip; `slip_effect` (with its SE, over the `n_phi_both` phi that have runs of "
               "both kinds) the slipping runs' tau/sigma less the steady runs' at the same phi; `k2_tau`, `k2_sigma` "
               "the series' seed scatter over its runs' own SEs (1: none beyond them). A series whose runs slip, "
               "or fall in two states, scatters from seed to seed and needs more seeds for its target."
               % rt.SLIP_DROP, "", _md(fluct), ""]
        from . import plots
        ffig = plots.fluctuations(fluct, os.path.join(out, "fluctuations.png"), "Campaign: %s. Each series' runs at "
                                  "phi >= 0.60, tau/sigma over its blocks of 0.25 of strain; a slip: a block more than "
                                  "%g below its run's median." % (setting_text, rt.SLIP_DROP))
        if ffig:
            md += ["![How tau/sigma fluctuates in the jammed runs](%s)" % os.path.basename(ffig), ""]
    md += ["## A shorter run: gamma*t to 8, window 3-8", ""]
    if len(trade):
        md += ["From the committed block means (every 0.25 of strain): mu_i over 3-8 against 8-12 (independent"
               " windows: z tests for a drift after 8) and the SE of 3-8 against that of 3-12 from the same blocks."
               " The blocks' SEs are floors (a coarse grain): mu_i_se_3_8_est = se_ratio x the campaign's own"
               " SE (mu_i_se_main) is the one to hold against the target. A run to 8 costs 8/12 of a run to 12's"
               " shear steps; the trade is fair where z stays within 2 and mu_i_se_3_8_est meets the target (%s)." % (", ".join("%g at mu_r %g" % (v, k) for k, v in sorted(
                   (targets or {}).items())) or "none given"), "", _md(trade), ""]
    else:
        md += ["No series with 3 phi yet.", ""]
    if len(crit):
        cshow = crit[[c for c in ("scene", "mu_s", "mu_r", "phi_c", "phi_c_boot_sd", "phi_c_ci95_lo", "phi_c_ci95_hi",
                                  "phi_c_boot_outside", "phi_c_table4", "table4_gamma_1_s", "note") if c in crit]]
        md += ["## Critical filling fraction (Table 4 layout, at 100 1/s)", "",
               "Uncertainty by a parametric bootstrap of the points (robust SD, 95 %% interval). `phi_c_table4` is "
               "the paper's Table 4, at %s 1/s: not this column's rate, so a check of the friction's scale (phi_c "
               "falls with mu_s), not a reproduction." % (
                   "/".join("%g" % g for g in sorted(crit.table4_gamma_1_s.dropna().unique())) or "10")
               if "phi_c_table4" in crit else
               "Uncertainty by a parametric bootstrap of the points (robust SD, 95 % interval); the paper's "
               "Table 4 is at 10 1/s, so this is not its column.", "", _md(cshow), ""]
    md += ["## Figures", ""] + ["![%s](%s)" % (k, os.path.basename(v)) for k, v in sorted(figs.items())] + [""]
    if cost_text:
        md += ["## What the rest would cost", ""] + ["- " + c for c in cost_text] + [""]
    write_atomic(os.path.join(out, "index.md"), "\n".join(md))
    html.write_beside(os.path.join(out, "index.md"))
    return "wrote %s (%d runs, %d series fitted, %d figures)" % (os.path.join(out, "index.md"), len(rows), len(col), len(figs))
