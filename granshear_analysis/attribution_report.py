"""docs/PAPER_COMPARISON.md: why granshear's numbers differ from the paper's, one candidate
cause a row, generated from committed summary rows (the attribution screen's run table, the
campaign's run table, the contact-law comparison).

* attribution_rows(screen)         the screen's variants as rows of the attribution table:
                                   cause | reading | setting | effect on tau/sigma | on mu_i | SE | cost
* order_rows(rows)                 cause 7: the runs' Q6 against the crystal and disorder
* dashpot_rows, dashpot_loci       cause 6: the LAMMPS column against frictvisco, by phi and over the seven
* gap_over_mu_s(column, paper)     the mu_r 0 gap series by series: an offset in mu_i, or a shift in mu_s
* rolling_by_sigma(columns, paper)  the whole mu_r 0.1 series under each reading of sigma, each with its
                                   model's mu_r 0, against Table 5 on three numbers
* readings_figure_rows(...)        the readings of eq. 5 and the mu_r 0 of each one's model, for their figure
* write(screen, out, ...)          the page; returns a one-line summary
"""
import math

import numpy as np
import pandas as pd
from scipy.stats import chi2 as chi2_dist

from .campaign_report import paper_column
from .runtable import REFERENCE_ROLLING, SLIP_DROP, mu_r0_law
from .files import write_atomic
from .frontier import mean_se_over_runs

COLUMNS = ["cause", "reading", "setting", "effect on tau/sigma (phi 0.60)", "effect on mu_i", "SE", "z",
           "counts", "cost"]


def _f(x, fmt="%+.3f"):
    return fmt % x if isinstance(x, (int, float)) and math.isfinite(x) else ""


def attribution_rows(screen, setting_text, base="base"):
    """The attribution table's rows from the screen's analysis, one per variant but the base.

    Parameters
    ----------
    screen : DataFrame
        studies/attribution.py's analyse (per variant, against the base).
    setting_text : str
        The screen's setting, as the table's setting column says it.
    base : str
        The variant the others were compared with.

    Returns
    -------
    DataFrame
        COLUMNS: cause, reading, setting, the effects on tau/sigma and mu_i, SE, z, counts, cost;
        a variant compared with another than the base (analyse's compared_with) names it in
        its setting and cost.
    """
    out = []
    for r in screen.itertuples():
        if r.variant == base:
            continue
        against = getattr(r, "compared_with", base)
        out.append({"cause": r.cause, "reading": r.reading, "setting": setting_text + ", %d seed%s%s" % (
                        r.seeds, "s" if r.seeds > 1 else "", ", against `%s`" % against if against != base else ""),
                    "effect on tau/sigma (phi 0.60)": "%s +- %s" % (_f(r.d_mu_app_060), _f(r.d_mu_app_060_se, "%.3f")),
                    "effect on mu_i": _f(r.d_mu_i), "SE": _f(r.d_mu_i_se, "%.3f"), "z": _f(r.z_mu_i, "%+.1f"),
                    "counts": "yes" if r.counts else ("no" if getattr(r, "rule_met", r.meets_se_target) else
                                                      "not yet: one seed (its SE a floor)" if r.seeds < 2 else
                                                      "not yet: SE above 0.01 (this variant's or the base's)"),
                    "cost": "%.1f x %s per run" % (r.cost_x_base, "the base" if against == base else "`%s`" % against)})
    return pd.DataFrame(out, columns=COLUMNS)


Q6_FCC = 0.575      # the global Q6 of a perfect FCC crystal's 12 bonds a particle


def order_rows(rows):
    """Cause 7, order, from the runs' global Q6 of their contact normals: per label (a
    screen variant or a campaign law), N and phi, the mean over runs and its SD, beside two
    references, the perfect crystal (Q6_FCC) and the disordered value of N_b independent
    bonds, Q6_rand = 1 / sqrt(N_b) with N_b = N Z / 2 (the expected |Q6|^2 of N_b random unit
    vectors is 1 / N_b); and the drift of Q6 over the window (runtable.block_drift), which
    order growing under shear would make positive.

    Parameters
    ----------
    rows : DataFrame
        label, N, phi, Z, q6, q6_drift per run (runs without q6 are left out).

    Returns
    -------
    DataFrame
        label, N, phi, runs, Z, q6, q6_sd, q6_rand, q6_over_rand, q6_over_fcc, q6_drift,
        q6_drift_sd.
    """
    r = rows[rows.q6.notna()] if len(rows) and "q6" in rows else pd.DataFrame()
    cols = ["label", "N", "phi", "runs", "Z", "q6", "q6_sd", "q6_rand", "q6_over_rand", "q6_over_fcc", "q6_drift",
            "q6_drift_sd"]
    if not len(r):
        return pd.DataFrame(columns=cols)
    out = []
    for (label, n, phi), g in r.groupby(["label", "N", "phi"]):
        z, q = float(g.Z.mean()), float(g.q6.mean())
        q_rand = 1.0 / math.sqrt(n * z / 2.0) if n * z > 0 else math.nan
        out.append({"label": label, "N": int(n), "phi": phi, "runs": len(g), "Z": z, "q6": q,
                    "q6_sd": float(g.q6.std(ddof=1)) if len(g) > 1 else math.nan, "q6_rand": q_rand,
                    "q6_over_rand": q / q_rand, "q6_over_fcc": q / Q6_FCC, "q6_drift": float(g.q6_drift.mean()),
                    "q6_drift_sd": float(g.q6_drift.std(ddof=1)) if len(g) > 1 else math.nan})
    return pd.DataFrame(out, columns=cols)


def dashpot_rows(lammps, yade):
    """Cause 6 at full size: per (mu_s, phi) the campaign's LAMMPS runs (the paper's model,
    both dashpots) against its frictvisco runs (no tangential dashpot), tau/sigma of each
    averaged over its seeds (frontier.mean_se_over_runs: the seeds' SD / sqrt(n) from two
    seeds on, the run's own SE with one, a floor); diff_se = hypot(SEs), z = diff / diff_se.

    Parameters
    ----------
    lammps, yade : DataFrame
        runtable.read's rows of the two tables (mu_s, mu_r, phi, contact_law, mu_app,
        mu_app_se); only mu_r 0, the LAMMPS rows of the paper's model (contact_law
        lammps_paper: not another reading's, such as lammps_paper+keep) and yade's
        frictvisco rows are used.

    Returns
    -------
    DataFrame
        mu_s, phi, lammps_runs, lammps, lammps_se, frictvisco_runs, frictvisco,
        frictvisco_se, diff, diff_se, z.
    """
    cols = ["mu_s", "phi", "lammps_runs", "lammps", "lammps_se", "frictvisco_runs", "frictvisco", "frictvisco_se",
            "diff", "diff_se", "z"]
    if not len(lammps) or not len(yade):
        return pd.DataFrame(columns=cols)

    def means(t):
        return {key: (len(g),) + mean_se_over_runs(g.mu_app, g.mu_app_se)
                for key, g in t[t.mu_r == 0].groupby(["mu_s", "phi"])}
    a, b = means(lammps[lammps.contact_law == "lammps_paper"]), means(yade[yade.contact_law == "frictvisco"])
    out = []
    for key in sorted(set(a) & set(b)):
        (na, ma, sa), (nb, mb, sb) = a[key], b[key]
        se = math.hypot(sa, sb)
        out.append({"mu_s": key[0], "phi": key[1], "lammps_runs": na, "lammps": ma, "lammps_se": sa,
                    "frictvisco_runs": nb, "frictvisco": mb, "frictvisco_se": sb, "diff": ma - mb, "diff_se": se,
                    "z": (ma - mb) / se})
    return pd.DataFrame(out, columns=cols)


def dashpot_loci(column, n_phi=7):
    """Cause 6 over the seven phi: per mu_s the LAMMPS column's mu_i (the paper's model, both
    dashpots) against frictvisco's at mu_r 0, whole series only (Table 5's estimand);
    diff_se = hypot(SEs), z = diff / diff_se.

    Parameters
    ----------
    column : DataFrame
        runtable.column over both run tables (mu_s, mu_r, contact_law, n_phi, mu_i,
        mu_i_se, scatter_from).
    n_phi : int
        The phi of a whole series.

    Returns
    -------
    DataFrame
        mu_s, lammps, lammps_se, lammps_scatter_from, frictvisco, frictvisco_se,
        frictvisco_scatter_from, diff, diff_se, z.
    """
    cols = ["mu_s", "lammps", "lammps_se", "lammps_scatter_from", "frictvisco", "frictvisco_se",
            "frictvisco_scatter_from", "diff", "diff_se", "z"]
    if not len(column):
        return pd.DataFrame(columns=cols)
    whole = column[(column.mu_r == 0) & (column.n_phi >= n_phi)].set_index(["contact_law", "mu_s"])
    out = []
    for mu_s in sorted({m for law, m in whole.index if law == "lammps_paper"}):
        if ("frictvisco", mu_s) not in whole.index:
            continue
        a, b = whole.loc[("lammps_paper", mu_s)], whole.loc[("frictvisco", mu_s)]
        se = math.hypot(a.mu_i_se, b.mu_i_se)
        out.append({"mu_s": mu_s, "lammps": a.mu_i, "lammps_se": a.mu_i_se, "lammps_scatter_from": a.scatter_from,
                    "frictvisco": b.mu_i, "frictvisco_se": b.mu_i_se, "frictvisco_scatter_from": b.scatter_from,
                    "diff": a.mu_i - b.mu_i, "diff_se": se, "z": (a.mu_i - b.mu_i) / se})
    return pd.DataFrame(out, columns=cols)


def _constant_fit(values, ses):
    """One constant through values with SEs: (weighted mean, its SE, chi2, dof), weights 1 / SE^2;
    NaNs (and dof -1) without values."""
    if not len(values):
        return math.nan, math.nan, math.nan, -1
    w = 1.0 / np.asarray(ses, dtype=float) ** 2
    v = np.asarray(values, dtype=float)
    mean = float((w * v).sum() / w.sum())
    return mean, float(w.sum() ** -0.5), float((w * (v - mean) ** 2).sum()), len(v) - 1


def _interp_inside(at, x, y):
    """np.interp(at, x, y) where at lies within [x.min(), x.max()] (to 1e-9), NaN outside."""
    at = np.asarray(at, dtype=float)
    inside = (at >= x.min() - 1e-9) & (at <= x.max() + 1e-9)
    return np.where(inside, np.interp(at, x, y), math.nan)


def gap_over_mu_s(column, paper, gamma=100.0, n_phi=7, wall_share=None):
    """The gap to Table 5 at mu_r 0, series by series, read three ways: as an offset in mu_i,
    constant over mu_s (its weighted mean and the chi2 of constancy); as a shift in mu_s: the
    paper's mu_s at which Table 5's own mu_r 0 curve reaches our mu_i,

        mu_s_paper_equiv = interp(mu_i, Table 5's mu_i(mu_s) at mu_r 0),

    (linear between Table 5's mu_s, blank outside its range), whose ratio to ours is tested for
    constancy the same way, its SE carried from the mu_i SEs (ours and the paper's noise)
    through the local slope of Table 5's curve,

        SE(mu_s_paper_equiv) = sqrt(mu_i_se^2 + mu_i_se_paper^2) / (d mu_i / d mu_s);

    and, given `wall_share`, as one ratio with no free constant: Table 5's mu_s read as
    mu_s / wall_share, the share the paper gives its particle-wall friction (section 2.3.2),

        mu_i_paper_wall = interp(mu_s / wall_share, Table 5's mu_s, its mu_i),
        z_wall = (mu_i - mu_i_paper_wall) / sqrt(mu_i_se^2 + mu_i_se_paper^2),

    chi2_wall = sum z_wall^2 on as many dof as series (nothing is fitted).  An offset that is
    the same at every mu_s points to a reading of the stress or of the fit; a ratio that is
    the same points to the contact's friction itself.

    Parameters
    ----------
    column : DataFrame
        runtable.column over the run tables (mu_s, mu_r, contact_law, n_phi, mu_i, mu_i_se,
        mu_i_se_paper).
    paper : DataFrame
        Table 5 (data/paper: mu_s, mu_r, gamma_1_s, mu_i).
    gamma : float
    n_phi : int
        The phi of a whole series (the estimand's).
    wall_share : float or None
        The particle-wall share of the friction coefficients (0.6 in the paper); None leaves
        the third reading out.

    Returns
    -------
    rows : DataFrame
        Per whole mu_r 0 series: contact_law, mu_s, mu_i, mu_i_se, one_minus_r2 (1 - the
        locus's R^2; the paper's loci have R^2 > 0.993), mu_i_paper, diff, z, mu_s_paper_equiv,
        mu_s_ratio, mu_s_ratio_se, and with wall_share mu_i_paper_wall, diff_wall, z_wall.  A
        series at a mu_s off Table 5's grid has only the third reading.
    summary : DataFrame
        Per law: n_series, gap (weighted by 1 / (mu_i_se^2 + mu_i_se_paper^2)), gap_se, chi2,
        dof of a constant gap; ratio (weighted by 1 / mu_s_ratio_se^2, over the series that
        have one), ratio_se, ratio_chi2, ratio_dof of a constant ratio; with wall_share
        wall_share, n_wall, chi2_wall.
    """
    wall_cols = ["mu_i_paper_wall", "diff_wall", "z_wall"] if wall_share else []
    cols = ["contact_law", "mu_s", "mu_i", "mu_i_se", "one_minus_r2", "mu_i_paper", "diff", "z", "mu_s_paper_equiv",
            "mu_s_ratio", "mu_s_ratio_se"] + wall_cols
    scols = ["contact_law", "n_series", "gap", "gap_se", "chi2", "dof", "ratio", "ratio_se", "ratio_chi2",
             "ratio_dof"] + (["wall_share", "n_wall", "chi2_wall"] if wall_share else [])
    empty = (pd.DataFrame(columns=cols), pd.DataFrame(columns=scols))
    curve = paper[(paper.mu_r == 0) & np.isclose(paper.gamma_1_s, gamma)].sort_values("mu_s")
    if not len(column) or len(curve) < 2:
        return empty
    m = paper_column(column[column.mu_r == 0], paper, gamma, n_phi)
    m["one_minus_r2"] = 1.0 - m["r2"] if "r2" in m else math.nan
    m = m[m.complete].sort_values(["contact_law", "mu_s"]).copy()
    x, y = curve.mu_i.to_numpy(float), curve.mu_s.to_numpy(float)
    m["mu_s_paper_equiv"] = _interp_inside(m.mu_i, x, y)
    m.loc[m["diff"].isna(), "mu_s_paper_equiv"] = math.nan          # off Table 5's grid: no shift read
    m["mu_s_ratio"] = m.mu_s_paper_equiv / m.mu_s
    k = np.clip(np.searchsorted(x, m.mu_i.to_numpy(float)) - 1, 0, len(x) - 2)      # the curve's segment
    local_slope = (x[k + 1] - x[k]) / (y[k + 1] - y[k])
    m["mu_s_ratio_se"] = np.hypot(m.mu_i_se, m.mu_i_se_paper) / local_slope / m.mu_s
    m.loc[m.mu_s_ratio.isna(), "mu_s_ratio_se"] = math.nan
    if wall_share:
        m["mu_i_paper_wall"] = _interp_inside(m.mu_s / wall_share, y, x)
        m["diff_wall"] = m.mu_i - m.mu_i_paper_wall
        m["z_wall"] = m.diff_wall / np.hypot(m.mu_i_se, m.mu_i_se_paper)
    m = m[m["diff"].notna() | (m["z_wall"].notna() if wall_share else False)]
    if not len(m):
        return empty
    summary = []
    for law, g_all in m.groupby("contact_law", sort=True):
        g = g_all[g_all["diff"].notna()]
        h = g.dropna(subset=["mu_s_ratio"])
        row = dict(zip(("gap", "gap_se", "chi2", "dof"), _constant_fit(g["diff"], np.hypot(g.mu_i_se, g.mu_i_se_paper))),
                   contact_law=law, n_series=len(g))
        row.update(zip(("ratio", "ratio_se", "ratio_chi2", "ratio_dof"), _constant_fit(h.mu_s_ratio, h.mu_s_ratio_se)))
        if wall_share:
            zw = g_all.z_wall.dropna()
            row.update({"wall_share": wall_share, "n_wall": len(zw),
                        "chi2_wall": float((zw ** 2).sum()) if len(zw) else math.nan})
        summary.append(row)
    return m[cols].reset_index(drop=True), pd.DataFrame(summary, columns=scols)


def stress_reading_gap(columns, paper, gamma=100.0, n_phi=7):
    """Table 5's mu_r 0 column under each reading of sigma (cause 5 over whole series): for
    each reading's runtable.column (runtable.reading_rows: every run's tau = -s_yz and sigma
    over its main window, its own statistics, the covariance of tau and p from its blocks),
    each series' gap to Table 5 and one
    offset per law fitted over mu_s (gap_over_mu_s),

        diff = mu_i(reading) - mu_i(Table 5),   z = diff / sqrt(mu_i_se^2 + mu_i_se_paper^2),

    and the chi2 of that constant; a reading of the stress that closed the gap would leave an
    offset of zero with chi2 about its dof.

    Parameters
    ----------
    columns : dict
        {reading name: runtable.column of runtable.reading_rows under it}.
    paper : DataFrame
        Table 5 (data/paper).
    gamma : float
    n_phi : int
        The phi of a whole series.

    Returns
    -------
    series : DataFrame
        One row per reading and whole mu_r 0 series: reading, contact_law, mu_s, mu_i,
        mu_i_se, mu_i_paper, diff, z.
    summary : DataFrame
        One row per reading and law: reading, contact_law, n_series, gap, gap_se, chi2, dof.
    """
    series, summary = [], []
    for name, col in columns.items():
        rows, summ = gap_over_mu_s(col, paper, gamma, n_phi)
        if len(rows):
            series.append(rows[["contact_law", "mu_s", "mu_i", "mu_i_se", "mu_i_paper", "diff", "z"]]
                          .assign(reading=name))
            summary.append(summ[["contact_law", "n_series", "gap", "gap_se", "chi2", "dof"]].assign(reading=name))
    if not series:
        return (pd.DataFrame(columns=["reading", "contact_law", "mu_s", "mu_i", "mu_i_se", "mu_i_paper", "diff", "z"]),
                pd.DataFrame(columns=["reading", "contact_law", "n_series", "gap", "gap_se", "chi2", "dof"]))
    s, m = pd.concat(series, ignore_index=True), pd.concat(summary, ignore_index=True)
    m["chi2"] = m.chi2.where(m.dof > 0)         # one series: no constancy to test
    return s[["reading"] + list(s.columns[:-1])], m[["reading"] + list(m.columns[:-1])]


def reading_agreement(series, z_counts=3.0):
    """Where each law and reading of sigma meets Table 5's mu_r 0 column, series by series
    (stress_reading_gap's series): the mu_s within the paper's noise (|z| < z_counts) and
    those off it, the combinations with the most series within it first (then the smaller
    sum of z^2).

    Parameters
    ----------
    series : DataFrame
        stress_reading_gap's series (reading, contact_law, mu_s, diff, z).
    z_counts : float

    Returns
    -------
    DataFrame
        reading, contact_law, n_series, n_within, within (the mu_s), off (the mu_s off, each
        with its diff and z), sum_z2.
    """
    cols = ["reading", "contact_law", "n_series", "n_within", "within", "off", "sum_z2"]
    out = []
    for (reading, law), g in series.dropna(subset=["z"]).groupby(["reading", "contact_law"], sort=False):
        g = g.sort_values("mu_s")
        ok = g.z.abs() < z_counts
        out.append({"reading": reading, "contact_law": law, "n_series": len(g), "n_within": int(ok.sum()),
                    "within": ", ".join("%g" % m for m in g.mu_s[ok]),
                    "off": ", ".join("%g (%+.3f, z %+.1f)" % (r.mu_s, r.diff, r.z) for r in g[~ok].itertuples()),
                    "sum_z2": float((g.z ** 2).sum())})
    t = pd.DataFrame(out, columns=cols)
    return t.sort_values(["n_within", "sum_z2"], ascending=[False, True], ignore_index=True)


TABLE4_ROUNDING_SD = 0.0005 / math.sqrt(3.0)     # Table 4 gives phi_c to 3 decimals: a uniform error


def phi_c_readings(crit, table4, wall_share, mu_r=0.0):
    """The critical filling fraction as a second measure of the friction's scale (phi_c falls
    as mu_s rises): each series' phi_c against Table 4 at its own mu_s and at mu_s / wall_share
    (the wall-share reading of gap_over_mu_s, linear between Table 4's mu_s),

        z = (phi_c - phi_c_table4) / sqrt(phi_c_boot_sd^2 + 0.0005^2 / 3),

    the second term Table 4's rounding to 3 decimals.  Table 4 is at its own rate (10 1/s):
    the construction's flowing branch moves with the rate, so a z here is a check, not a test.

    Parameters
    ----------
    crit : DataFrame
        simulation.critical_phi with n_boot (scene, mu_s, mu_r, phi_c, phi_c_boot_sd).
    table4 : DataFrame
        data/paper's Table 4 (mu_s, mu_r, gamma_1_s, phi_c).
    wall_share : float
    mu_r : float

    Returns
    -------
    DataFrame
        scene, mu_s, phi_c, phi_c_boot_sd, table4_gamma_1_s, phi_c_table4, z_table4,
        wall_share, phi_c_table4_wall, z_table4_wall.
    """
    cols = ["scene", "mu_s", "phi_c", "phi_c_boot_sd", "table4_gamma_1_s", "phi_c_table4", "z_table4",
            "wall_share", "phi_c_table4_wall", "z_table4_wall"]
    if crit is None or not len(crit) or "phi_c_boot_sd" not in crit:
        return pd.DataFrame(columns=cols)
    c = crit[np.isclose(crit.mu_r, mu_r) & crit.phi_c.notna()].copy()
    t = table4[np.isclose(table4.mu_r, mu_r) & table4.phi_c.notna()].sort_values("mu_s")
    if not len(c) or len(t) < 2:
        return pd.DataFrame(columns=cols)
    se = np.hypot(c.phi_c_boot_sd, TABLE4_ROUNDING_SD)
    at = dict(zip(t.mu_s.round(6), t.phi_c))
    c["table4_gamma_1_s"] = float(t.gamma_1_s.iloc[0])
    c["phi_c_table4"] = [at.get(round(m, 6), math.nan) for m in c.mu_s]
    c["z_table4"] = (c.phi_c - c.phi_c_table4) / se
    c["wall_share"] = wall_share
    c["phi_c_table4_wall"] = _interp_inside(c.mu_s / wall_share, t.mu_s.to_numpy(float), t.phi_c.to_numpy(float))
    c["z_table4_wall"] = (c.phi_c - c.phi_c_table4_wall) / se
    return c[cols].sort_values(["scene", "mu_s"]).reset_index(drop=True)


def phi_c_rolling(crit, table4, mu_r=0.1, outside_max=0.05):
    """The critical filling fraction of each whole series at mu_r > 0 beside Table 4 and beside
    its own model at mu_r 0 (runtable.mu_r0_law: the law without its reading of eq. 5), a
    second observable for the readings of eq. 5 (Table 4 has it fall a little with mu_r:
    0.589 -> 0.585 at mu_s 0.5),

        d_phi_c = phi_c(mu_r) - phi_c(mu_r 0),   SE = sqrt(sd(mu_r)^2 + sd(0)^2),
        z_table4 = (phi_c - phi_c_table4) / sqrt(sd^2 + 0.0005^2 / 3).

    A series whose two lines meet outside the simulated phi in more than `outside_max` of the
    bootstrap draws (phi_c_boot_outside; lines near parallel where most do) has no phi_c resolved
    in that range: its phi_c, d_phi_c and z are left blank, its note gives the estimate.  Table 4 is at 10 1/s: a check, as phi_c_readings.

    Parameters
    ----------
    crit : DataFrame
        simulation.critical_phi with n_boot, every mu_r (scene "lebc:<law>").
    table4 : DataFrame
        data/paper's Table 4 (mu_s, mu_r, gamma_1_s, phi_c).
    mu_r : float
    outside_max : float

    Returns
    -------
    DataFrame
        scene, mu_s, transition, phi_c, phi_c_boot_sd, phi_c_boot_outside, phi_c_table4,
        z_table4, phi_c_mu_r0, d_phi_c, d_phi_c_se, table4_d_phi_c, note.
    """
    cols = ["scene", "mu_s", "transition", "phi_c", "phi_c_boot_sd", "phi_c_boot_outside", "phi_c_table4",
            "z_table4", "phi_c_mu_r0", "d_phi_c", "d_phi_c_se", "table4_d_phi_c", "note"]
    if crit is None or not len(crit) or "phi_c_boot_sd" not in crit:
        return pd.DataFrame(columns=cols)
    t4 = {(round(r.mu_s, 6), round(r.mu_r, 6)): r.phi_c for r in table4.itertuples()}
    base = {(r.scene, round(r.mu_s, 6)): r for r in crit[np.isclose(crit.mu_r, 0.0)].itertuples()}
    out = []
    for r in crit[np.isclose(crit.mu_r, mu_r)].sort_values(["scene", "mu_s"]).itertuples():
        seen = bool(np.isfinite(r.phi_c)) and r.phi_c_boot_outside <= outside_max
        p4, p40 = t4.get((round(r.mu_s, 6), round(mu_r, 6)), math.nan), t4.get((round(r.mu_s, 6), 0.0), math.nan)
        b = base.get(("lebc:" + mu_r0_law(r.scene.split(":", 1)[1]), round(r.mu_s, 6)))
        b_ok = b is not None and np.isfinite(b.phi_c) and b.phi_c_boot_outside <= outside_max
        note = "" if seen else r.note if not np.isfinite(r.phi_c) else (
            "%sthe lines meet outside the simulated phi in %.0f %% of the bootstrap draws (phi_c %.3f +- %.3f)" % (
                "the two lines are near parallel (tau/sigma steps between the split's phi rather than bends): "
                if r.phi_c_boot_outside > 0.5 else "", 100 * r.phi_c_boot_outside, r.phi_c,
                r.phi_c_boot_sd))
        out.append({"scene": r.scene, "mu_s": r.mu_s, "transition": seen,
                    "phi_c": r.phi_c if seen else math.nan, "phi_c_boot_sd": r.phi_c_boot_sd if seen else math.nan,
                    "phi_c_boot_outside": r.phi_c_boot_outside, "phi_c_table4": p4,
                    "z_table4": (r.phi_c - p4) / math.hypot(r.phi_c_boot_sd, TABLE4_ROUNDING_SD) if seen
                    else math.nan,
                    "phi_c_mu_r0": b.phi_c if b_ok else math.nan,
                    "d_phi_c": r.phi_c - b.phi_c if seen and b_ok else math.nan,
                    "d_phi_c_se": math.hypot(r.phi_c_boot_sd, b.phi_c_boot_sd) if seen and b_ok else math.nan,
                    "table4_d_phi_c": p4 - p40, "note": note})
    return pd.DataFrame(out, columns=cols)


def rate_unit_reading(rows, paper, cell_side_m, jammed_phi=0.59):
    """Cause 8, the unit of the paper's shear rates ("0.1 and 0.01 ms-1"): per millisecond
    (SPEC.md: gamma 100 and 10 1/s) or a speed v of the images, gamma = v / H with H the
    cell's side (about 19.5 and 1.95 1/s at N 2000).  Bounds its effect on mu_i at mu_r 0
    from two measured facts: the inertial number I = gamma d / sqrt(sigma / rho) of the
    jammed runs, which carry the slope (quasi-static where I << 1e-2), and the paper's own
    change of mu_i between its two rates, a factor 10 (Table 5).

    Parameters
    ----------
    rows : DataFrame
        The campaign's rows (phi, mu_r, inertial_number, gamma).
    paper : DataFrame
        Table 5 (mu_s, mu_r, gamma_1_s, mu_i).
    cell_side_m : dict
        {phi: H} of the campaign's cells.
    jammed_phi : float
        The phi from which a run counts as jammed.

    Returns
    -------
    dict
        gamma_alt_1_s (min, max over phi) for 0.1 m/s, I_jammed (min, max), runs_jammed, and
        paper_d_mu_i_max, the largest |mu_i(100) - mu_i(10)| at mu_r 0 in Table 5.
    """
    h = list(cell_side_m.values())
    out = {"gamma_alt_1_s": (0.1 / max(h), 0.1 / min(h)) if h else (math.nan, math.nan)}
    j = rows[(rows.phi >= jammed_phi - 1e-9) & (rows.mu_r == 0)] if len(rows) else rows
    out["runs_jammed"] = len(j)
    out["I_jammed"] = (float(j.inertial_number.min()), float(j.inertial_number.max())) if len(j) else (math.nan,) * 2
    t = paper[paper.mu_r == 0].pivot(index="mu_s", columns="gamma_1_s", values="mu_i")
    out["paper_d_mu_i_max"] = float((t[100] - t[10]).abs().max()) if {10, 100} <= set(t.columns) else math.nan
    return out


READINGS = ("base", "own_spin", "R/2", "kr0.1")     # the screened readings of eq. 5 at mu_r 0.1


def readings_rows(screen, paper, paper_se, z_differs, readings=READINGS, baselines=None):
    """The readings of eq. 5 side by side against Table 5 at the screen's setting: each
    reading's mu_i at mu_r 0.1 against the paper's, and its rolling effect, mu_i minus the
    mu_r 0 of its own model and dt where the screen has it (`baselines`), else the screen's
    "mu_r0" (which cancels the gap at mu_r 0, common to every reading), against the paper's
    effect; z = difference / sqrt(ours^2 + the paper's noise^2), each difference
    "differs" at |z| >= z_differs (the screen's own rule), else "agrees"; "not yet" while the
    reading's SE misses the screen's target (meets_se_target), as the rule says.

    Parameters
    ----------
    screen : DataFrame
        studies/attribution.py's analyse (variant, reading, seeds, mu_i, mu_i_se,
        meets_se_target), with the mu_r 0 variant "mu_r0".
    paper : (float, float)
        Table 5's mu_i at mu_r 0.1 and at mu_r 0 (the screen's mu_s and rate).
    paper_se : (float, float)
        The paper's likely noise on each.
    z_differs : float
    readings : tuple of str
    baselines : dict or None
        {reading: the variant that is its mu_r 0}; "mu_r0" for the others.

    Returns
    -------
    DataFrame
        variant, reading, seeds, mu_i, mu_i_se, table5, table5_se (the paper's noise on it),
        z_value, value, rolling_effect, rolling_effect_se, effect_from (the mu_r 0 variant
        subtracted), mu_i_r0, mu_i_r0_se (its mu_i), table5_effect, z_effect, effect.
    """
    cols = ["variant", "reading", "seeds", "mu_i", "mu_i_se", "table5", "table5_se", "z_value", "value",
            "rolling_effect", "rolling_effect_se", "effect_from", "mu_i_r0", "mu_i_r0_se", "table5_effect", "z_effect",
            "effect"]
    have = set(screen.variant) if len(screen) else set()
    if "mu_r0" not in have:
        return pd.DataFrame(columns=cols)
    p_effect, p_effect_se = paper[0] - paper[1], math.hypot(*paper_se)
    out = []
    for v in readings:
        if v not in set(screen.variant):
            continue
        r = screen[screen.variant == v].iloc[0]
        b = (baselines or {}).get(v, "mu_r0")
        b = b if b in have else "mu_r0"
        r0 = screen[screen.variant == b].iloc[0]
        z_v = (r.mu_i - paper[0]) / math.hypot(r.mu_i_se, paper_se[0])
        eff, eff_se = r.mu_i - r0.mu_i, math.hypot(r.mu_i_se, r0.mu_i_se)
        z_e = (eff - p_effect) / math.hypot(eff_se, p_effect_se)

        def verdict(z):
            return "differs" if abs(z) >= z_differs else "agrees" if r.meets_se_target else "not yet: SE above target"
        out.append({"variant": v, "reading": "the default: elastic-plastic on the relative rotation, kr = 2 R^2 kt"
                    if v == "base" else r.reading, "seeds": int(r.seeds), "mu_i": r.mu_i, "mu_i_se": r.mu_i_se,
                    "table5": paper[0], "table5_se": paper_se[0], "z_value": z_v, "value": verdict(z_v),
                    "rolling_effect": eff, "rolling_effect_se": eff_se, "effect_from": b,
                    "mu_i_r0": r0.mu_i, "mu_i_r0_se": r0.mu_i_se, "table5_effect": p_effect, "z_effect": z_e,
                    "effect": verdict(z_e)})
    return pd.DataFrame(out, columns=cols)


def readings_by_sigma(by_sigma, paper_r0, z_differs):
    """Each reading of eq. 5 under each reading of sigma (cause 5 with causes 1-4 and 8), with
    its own mu_r 0 against Table 5 too, so that one combination can be judged on three
    numbers at the screen's mu_s: mu_i at mu_r 0, mu_i at mu_r 0.1 and the rolling effect,

        z_r0 = (mu_i_r0 - mu_i_table5(mu_r 0)) / sqrt(mu_i_r0_se^2 + noise^2),

    z_value and z_effect as readings_rows gives them; "differs" at |z| >= z_differs.

    Parameters
    ----------
    by_sigma : dict
        {reading of sigma: readings_rows under it}.
    paper_r0 : (float, float)
        Table 5's mu_i at mu_r 0 (the screen's mu_s and rate) and the paper's noise on it.
    z_differs : float

    Returns
    -------
    DataFrame
        sigma, variant, effect_from, mu_i_r0, mu_i_r0_se, z_r0, r0, mu_i, mu_i_se, z_value, value,
        rolling_effect, rolling_effect_se, z_effect, effect, n_agree (of the three), the most
        agreeing first.
    """
    cols = ["sigma", "variant", "effect_from", "mu_i_r0", "mu_i_r0_se", "z_r0", "r0", "mu_i", "mu_i_se", "z_value",
            "value", "rolling_effect", "rolling_effect_se", "z_effect", "effect", "n_agree"]
    parts = []
    for sigma, r in by_sigma.items():
        if r is None or not len(r):
            continue
        r = r.assign(sigma=sigma)
        r["z_r0"] = (r.mu_i_r0 - paper_r0[0]) / np.hypot(r.mu_i_r0_se, paper_r0[1])
        r["r0"] = np.where(r.z_r0.abs() >= z_differs, "differs", "agrees")
        r["n_agree"] = (r[["r0", "value", "effect"]] == "agrees").sum(axis=1)
        parts.append(r[cols])
    if not parts:
        return pd.DataFrame(columns=cols)
    t = pd.concat(parts, ignore_index=True)
    t["_z2"] = t.z_r0 ** 2 + t.z_value ** 2 + t.z_effect ** 2
    return t.sort_values(["n_agree", "_z2"], ascending=[False, True], ignore_index=True).drop(columns="_z2")


def rolling_by_sigma(columns, paper, gamma=100.0, n_phi=7, mu_r=0.1, z_differs=3.0):
    """The full-size counterpart of readings_by_sigma: each whole series at `mu_r` of each law
    (each reading of eq. 5 the campaign ran) under each reading of sigma, with its model's own
    whole mu_r 0 series at the same mu_s (runtable.mu_r0_law), judged against Table 5 on three
    numbers,

        z_r0     = (mu_i_r0 - mu_i_table5(0)) / sqrt(mu_i_r0_se^2 + noise_0^2),
        z_value  = (mu_i - mu_i_table5(mu_r)) / sqrt(mu_i_se^2 + noise_r^2),
        z_effect = ((mu_i - mu_i_r0) - (table5(mu_r) - table5(0)))
                   / sqrt(mu_i_se^2 + mu_i_r0_se^2 + noise_r^2 + noise_0^2),

    the noises each series' mu_i_se_paper (runtable.column); "differs" at |z| >= z_differs.  A
    series whose mu_r 0 is not whole yet has its value judged only (n_judged 1).

    Parameters
    ----------
    columns : dict
        {reading of sigma: runtable.column of runtable.reading_rows under it}.
    paper : DataFrame
        Table 5 (data/paper).
    gamma : float
    n_phi : int
        The phi of a whole series.
    mu_r : float
    z_differs : float

    Returns
    -------
    DataFrame
        sigma, contact_law, mu_s, effect_from (the mu_r 0 law), mu_i_r0, mu_i_r0_se, z_r0, mu_i,
        mu_i_se, table5, z_value, rolling_effect, rolling_effect_se, table5_effect, z_effect,
        n_judged, n_agree, the most agreeing first.
    """
    cols = ["sigma", "contact_law", "mu_s", "effect_from", "mu_i_r0", "mu_i_r0_se", "z_r0", "mu_i", "mu_i_se",
            "table5", "z_value", "rolling_effect", "rolling_effect_se", "table5_effect", "z_effect", "n_judged",
            "n_agree"]
    out = []
    for sigma, col in columns.items():
        if col is None or not len(col):
            continue
        whole = [paper_column(col[np.isclose(col.mu_r, m)], paper, gamma, n_phi) for m in (mu_r, 0.0)]
        top, r0s = (w[w.complete & w.mu_i_paper.notna()] if len(w) else w for w in whole)
        for r in top.itertuples():
            law0 = mu_r0_law(r.contact_law)
            b = r0s[(r0s.contact_law == law0) & np.isclose(r0s.mu_s, r.mu_s)] if len(r0s) else r0s
            rec = {"sigma": sigma, "contact_law": r.contact_law, "mu_s": r.mu_s, "effect_from": law0,
                   "mu_i": r.mu_i, "mu_i_se": r.mu_i_se, "table5": r.mu_i_paper,
                   "z_value": (r.mu_i - r.mu_i_paper) / math.hypot(r.mu_i_se, r.mu_i_se_paper)}
            if len(b):
                b = b.iloc[0]
                eff, eff_se = r.mu_i - b.mu_i, math.hypot(r.mu_i_se, b.mu_i_se)
                p_eff, p_eff_se = r.mu_i_paper - b.mu_i_paper, math.hypot(r.mu_i_se_paper, b.mu_i_se_paper)
                rec.update(mu_i_r0=b.mu_i, mu_i_r0_se=b.mu_i_se,
                           z_r0=(b.mu_i - b.mu_i_paper) / math.hypot(b.mu_i_se, b.mu_i_se_paper),
                           rolling_effect=eff, rolling_effect_se=eff_se, table5_effect=p_eff,
                           z_effect=(eff - p_eff) / math.hypot(eff_se, p_eff_se))
            zs = [rec[k] for k in ("z_r0", "z_value", "z_effect") if k in rec]
            rec.update(n_judged=len(zs), n_agree=sum(abs(z) < z_differs for z in zs))
            out.append(rec)
    if not out:
        return pd.DataFrame(columns=cols)
    t = pd.DataFrame(out).reindex(columns=cols)
    t["_z2"] = t[["z_r0", "z_value", "z_effect"]].pow(2).sum(axis=1)
    return t.sort_values(["n_agree", "n_judged", "_z2"], ascending=[False, False, True],
                         ignore_index=True).drop(columns="_z2")


def readings_figure_rows(readings, rolling, column, mu_s, yade_readings=READINGS):
    """The rows of the readings' figure (plots.readings_side_by_side): each screened reading of
    eq. 5 and each whole mu_r 0.1 series at the screen's mu_s, with the mu_r 0 of its own model
    (a screened reading: its effect_from; a whole series: the mu_r 0 series of its law without
    its reading of eq. 5, the same mu_s) and the paper's noise on Table 5's value as the row's
    own table takes it (a screened reading: readings_rows' table5_se; a whole series: its
    mu_i_se_paper).

    Parameters
    ----------
    readings : DataFrame or None
        readings_rows.
    rolling : DataFrame or None
        The whole mu_r 0.1 series (campaign_report.paper_column: contact_law, mu_s, mu_i,
        mu_i_se, mu_i_se_paper, scatter_from: "none" where one seed's own SEs make it, a floor).
    column : DataFrame or None
        runtable.column's series of every engine (for the mu_r 0 series).
    mu_s : float
        The screen's mu_s, where Table 5's value is the figure's line.
    yade_readings : tuple of str
        The readings screened in YADE; the others are LAMMPS's.

    Returns
    -------
    DataFrame
        label, group, mu_i, mu_i_se, mu_i_r0, mu_i_r0_se (NaN where the mu_r 0 is missing),
        paper_se.
    """
    cols = ["label", "group", "mu_i", "mu_i_se", "mu_i_r0", "mu_i_r0_se", "paper_se"]
    out = []
    for r in (readings.itertuples() if readings is not None and len(readings) else ()):
        yade = r.variant in yade_readings
        out.append({"label": "%s (%d seed%s)" % (r.variant, r.seeds, "" if r.seeds == 1 else "s"),
                    "group": "N 500 screen, %s" % ("YADE" if yade else "LAMMPS"),
                    "mu_i": r.mu_i, "mu_i_se": r.mu_i_se, "mu_i_r0": r.mu_i_r0, "mu_i_r0_se": r.mu_i_r0_se,
                    "paper_se": r.table5_se})
    full = rolling[np.isclose(rolling.mu_s, mu_s)] if rolling is not None and len(rolling) else ()
    for r in (full.itertuples() if len(full) else ()):
        base_law = mu_r0_law(r.contact_law)
        b = column[(column.contact_law == base_law) & np.isclose(column.mu_s, mu_s) & (column.mu_r == 0)
                   & (column.n_phi >= r.n_phi)] if column is not None and len(column) else ()
        floor = getattr(r, "scatter_from", "series") == "none"
        out.append({"label": r.contact_law + (" (rolling spring)" if base_law == r.contact_law else "")
                    + (", SE a floor" if floor else ""), "group": "N 2000, seven phi (LAMMPS)",
                    "mu_i": r.mu_i, "mu_i_se": r.mu_i_se,
                    "mu_i_r0": float(b.mu_i.iloc[0]) if len(b) else math.nan,
                    "mu_i_r0_se": float(b.mu_i_se.iloc[0]) if len(b) else math.nan,
                    "paper_se": r.mu_i_se_paper})
    return pd.DataFrame(out, columns=cols)


def _md(df, floatfmt=4):
    from .report import _md as md
    return md(df, floatfmt)


def _gap_section(source, table5_column):
    """The title, the rows' source, the gap as it was found and Table 5's column beside every
    law's whole series (campaign_report.column_beside_table5)."""
    md = ["# Why granshear's numbers differ from the paper's", "",
          "Generated by `studies/attribution.py analyse` from committed rows: the screen's `%s`, the Table 5 "
          "campaign's run table (cause 5) and the contact-law comparison (cause 6). Do not edit by hand." % source, "",
          "## The gap", "",
          "As the gap was found: at mu_s 0.5, 100 1/s, mu_r 0 gave mu_i 0.366 +- 0.003 against Table 5's 0.340 (a "
          "new user's seven-phi locus, N 2000, tc/15, window 3-8); at mu_r 0.1 the quick profile's mu_i at mu_s 0.3 "
          "was 0.463 against 0.365, and LAMMPS with the paper-like model agreed with YADE at both. The campaign "
          "(`make reproduce`, report/reproduce) measures the column at N 2000, tc/15, window 3-12 (the rolling "
          "stages' runs to 8, window 3-8); this page names "
          "the causes.", ""]
    if table5_column is not None and len(table5_column):
        md += ["Table 5 at 100 1/s beside every law's whole series so far (both engines' campaign run tables; N 2000, "
               "seven phi, seeds averaged first; sigma = s_zz, SPEC.md's reading; mu_i +- its SE propagated from the "
               "seed-scaled points, z against Table 5 counting the paper's likely noise, the +- beside its value). "
               "The laws: frictvisco YADE's at mu_r 0; lammps_paper the paper's springs and dashpots in LAMMPS, at mu_r "
               "0.1 with eq. 5 as a rolling spring on the relative rotation (the default reading); +own_spin eq. 5 on "
               "each particle's own spin; +keep the tangential spring kept on sliding. The readings are compared "
               "cause by cause below.", "", _md(table5_column), ""]
    return md


def _phi_c_text(phi_c):
    """The critical filling fraction beside Table 4, at our mu_s and under the wall-share reading."""
    if phi_c is None or not len(phi_c):
        return []
    md = ["The critical filling fraction is a second measure of the friction's scale: it falls as mu_s rises "
          "(Table 4: 0.596 at mu_s 0.3 to 0.583 at 0.9). Ours (the paper's construction, two regression lines "
          "of tau/sigma against phi, a bootstrap SD) against Table 4 at our mu_s (`phi_c_table4`) and at our "
          "mu_s / %g (`phi_c_table4_wall`, the wall-share reading). Table 4 is at %g 1/s, ours at 100 1/s, "
          "and the construction's flowing branch moves with the rate: a check, not a test." % (
              phi_c.wall_share.iloc[0], phi_c.table4_gamma_1_s.iloc[0]), "", _md(phi_c), ""]
    for scene, g in phi_c.groupby("scene", sort=False):     # each model (and reading) on its own
        nom, wall = g.z_table4.dropna(), g.z_table4_wall.dropna()
        if not len(nom):
            continue
        agree_nom, agree_wall = bool((nom.abs() < 3).all()), bool(len(wall)) and bool((wall.abs() < 3).all())
        if agree_nom and len(wall) and not agree_wall:
            verdict = ("phi_c agrees with Table 4 at the nominal mu_s and not under the wall-share reading, unless "
                       "phi_c moves with the rate; a series at Table 4's 10 1/s settles it")
        elif agree_nom:
            verdict = "phi_c agrees with Table 4 at this precision" + (" under both readings" if len(wall) else "")
        elif agree_wall:
            verdict = "phi_c agrees with Table 4 under the wall-share reading, not at the nominal mu_s"
        else:
            verdict = "phi_c differs from Table 4 at the nominal mu_s" + (
                " and under the wall-share reading" if len(wall) else "")
        wall_text = ("; under the wall-share reading, |z| %.1f-%.1f over %d" % (
            wall.abs().min(), wall.abs().max(), len(wall)) if len(wall) else "")
        md += ["- %s: at our own mu_s, |z| %.1f-%.1f over %d series%s: %s." % (
            scene, nom.abs().min(), nom.abs().max(), len(nom), wall_text, verdict)]
    md += [""]
    return md


def _gap_shape_section(gap, phi_c=None):
    """The mu_r 0 gap series by series: an offset in mu_i, or a shift along Table 5's mu_s;
    the critical filling fraction beside Table 4."""
    rows, summary = gap if gap is not None else (pd.DataFrame(), pd.DataFrame())
    if not len(rows):
        return []
    md = ["## The gap over mu_s at mu_r 0", "",
          "Each whole mu_r 0 series against Table 5 (z counts the paper's own noise too), and where on Table 5's own "
          "mu_r 0 curve our mu_i sits: `mu_s_paper_equiv` is the paper's mu_s that gives our mu_i (linear between its "
          "mu_s; blank above its mu_s 0.9); `one_minus_r2` is 1 - the locus's R^2 (the paper's R^2: above 0.993 for "
          "every locus, section 4). An offset that is the same at every mu_s points to a reading of the stress or of "
          "the fit; a ratio `mu_s_ratio` that is the same points to the contact's friction itself." + (
              " `mu_i_paper_wall` is one such ratio fixed in advance: Table 5 at our mu_s / %g, as if the paper's "
              "particle-particle contacts had had the share it gives its particle-wall contacts (section 2.3.2; "
              "a Lees-Edwards cell has no walls); `z_wall` sets ours against it." % summary.wall_share.iloc[0]
              if "wall_share" in summary and len(summary) else ""), "",
          _md(rows), "", _md(summary), ""]
    for r in summary.itertuples():
        if r.dof >= 1:
            p = float(chi2_dist.sf(r.chi2, r.dof))
            line = "- %s: the gap %+.4f +- %.4f over %d series, chi2 %.1f on %d dof (p %.2g): %s" % (
                r.contact_law, r.gap, r.gap_se, r.n_series, r.chi2, r.dof, p,
                "one offset fits every mu_s" if p >= 0.01 else "not one offset: the gap changes with mu_s")
            if r.ratio_dof >= 1:
                pr = float(chi2_dist.sf(r.ratio_chi2, r.ratio_dof))
                line += "; the ratio in mu_s %.2f +- %.2f over the %d series inside Table 5's range, chi2 %.1f on %d " \
                        "dof (p %.2g): %s" % (r.ratio, r.ratio_se, r.ratio_dof + 1, r.ratio_chi2, r.ratio_dof, pr,
                                              "one ratio fits" if pr >= 0.01 else "not one ratio")
            else:
                line += "; fewer than two series inside Table 5's range: no test of one ratio in mu_s"
            md.append(line + ".")
        else:
            md.append("- %s: one series so far: an offset and a shift in mu_s cannot be told apart yet." % r.contact_law)
        if getattr(r, "n_wall", 0):
            pw = float(chi2_dist.sf(r.chi2_wall, r.n_wall))
            md.append("  - %s, Table 5's mu_s read as the particle-wall share of ours (our mu_s / %g = the paper's; no "
                      "free constant): chi2 %.1f on %d series (p %.2g): %s." % (
                          r.contact_law, r.wall_share, r.chi2_wall, r.n_wall, pw,
                          "consistent with the column" if pw >= 0.01 else "ruled out"))
    return md + [""] + _phi_c_text(phi_c)


def _to_target_text(t):
    """The variants short of the SE target and what their measured scatter says they need
    (analyse's seeds_to_target, core_h_to_target), or "" when none is short."""
    if t is None or not len(t) or "seeds_to_target" not in t:
        return ""
    short = t[t.seeds_to_target > t.seeds]
    if not len(short):
        return ""
    return ("Short of the SE target, at SE ~ 1/sqrt(seeds) from each one's measured scatter (itself uncertain with "
            "so few seeds): %s; %.1f core-hours in all at the rows' wall time." % (
                ", ".join("%s %d -> %d seeds (+%.1f core-h)" % (r.variant, r.seeds, r.seeds_to_target,
                                                              r.core_h_to_target) for r in short.itertuples()),
                short.core_h_to_target.sum()))


def _screen_section(screen, setting, setting_text, se_target, z_counts, not_run=None):
    """The rule fixed before the screen, the variants defined and not run yet, and the
    attribution table: per variant and seed by seed."""
    md = ["## The rule, fixed before the screen", "",
          "- every screen reaches SE(mu_i) <= %g (seeds added until it does; a variant short of it is "
          "\"not yet\"), an SE from the seeds' own scatter: one seed's SE is its runs' own, a floor;" % se_target,
          "- an effect counts at |z| >= %g, z = (variant - base) / the combined SE;" % z_counts,
          "- causes tried so far: %d variants against the base, listed below with every result, not only "
          "those that count%s." % (max(len(screen) - 1, 0), "" if not not_run else
                                   "; defined and not run yet (no row): " + "; ".join(
                                       "`%s` (cause %s, %s)" % (v, c, r) for v, c, r in not_run)
                                   + " (`make attribution VARIANTS=<name>`, with SCENE=lammps for a `_lammps` one, runs it)"), "",
          "## The attribution table", "",
          "The screen: %s; mu_i is the slope over the three phi (seeds averaged first, each point's SE scaled "
          "by the variant's own seed scatter); every variant has the same seeds, one thing changed from the base "
          "(cohfrict, mu_r 0.1, elastic-plastic rolling kr = 2 R^2 kt, the default law at mu_r > 0)." % setting_text, ""]
    if not len(screen):
        return md + ["_(no screen rows committed yet)_", ""]
    md += [_md(attribution_rows(screen, "N %d, tc/%g" % (setting["N"], 1 / setting["dt_frac"]))), "",
           "Per variant (the measured values):", "",
           _md(screen[[c for c in ("variant", "seeds", "runs", "mu_app_060", "mu_app_060_se", "mu_i", "mu_i_se",
                                   "scatter_from", "meets_se_target", "seeds_to_target", "core_h_to_target",
                                   "wall_s_per_run", "particle_steps_per_s") if c in screen]]), "",
           _to_target_text(screen), "",
           "`scatter_from` none: one seed per phi, so each point's SE is its run's own (block or autocorrelation) "
           "SE, which understates the seed scatter by about 1.3x at this length: provisional until the seeds "
           "come in.", ""]
    if "paired_seeds" in screen and (screen.paired_seeds > 0).any():
        pair = screen[screen.paired_seeds > 0]
        md += ["Seed by seed (not the rule, which was fixed before the screen): the same seed starts a variant and "
               "the base from the same lattice and velocities, so their difference of three-point slopes may "
               "scatter less than either slope; the mean difference over the seeds both have, its SE sd/sqrt(n) "
               "(from 2 seeds on) and z:", "",
               _md(pair[["variant", "paired_seeds", "paired_d_mu_i", "paired_d_mu_i_se", "paired_z"]]), ""]
    return md


def _lammps_screen_section(lmp, base, setting_text):
    """The screen's variants in LAMMPS (the paper's springs and both dashpots) against their own
    base there, the paper's model at mu_r 0 and the same dt: the causes YADE's laws cannot run."""
    if lmp is None or not len(lmp) or "d_mu_i" not in lmp:
        return []
    b = lmp[lmp.variant == base].iloc[0]
    lmp_setting = "N %d, tc/%g" % (b.N, round(1 / b.dt_frac))       # the base's runs
    return ["### The screen in LAMMPS, against its own mu_r 0", "",
            "The same screen (%s), but at %s, in LAMMPS with the paper's springs and both dashpots, each variant against "
            "`%s` (the paper's model at mu_r 0, the same seeds and dt) unless its setting names another (causes 3 "
            "and 4 change the default reading, so they are set against it); the rule as above. The own-spin "
            "reading's row is its rolling effect in this model; the readings' section below sets its value beside "
            "Table 5." % (setting_text, lmp_setting, base), "",
            _md(attribution_rows(lmp, lmp_setting + " (LAMMPS)", base)), "",
            _md(lmp[[c for c in ("variant", "seeds", "runs", "mu_app_060", "mu_app_060_se", "mu_i", "mu_i_se",
                                 "scatter_from", "meets_se_target", "seeds_to_target", "core_h_to_target",
                                 "wall_s_per_run", "particle_steps_per_s", "paired_seeds", "paired_d_mu_i",
                                 "paired_d_mu_i_se", "paired_z") if c in lmp]]), "", _to_target_text(lmp), ""]


def reading_pairs(readings, pairs, z_differs, models=None):
    """Each reading run in another engine against its counterpart (the same reading, another
    contact model): the difference of their mu_i, its SE (the two in quadrature) and z.

    Parameters
    ----------
    readings : DataFrame
        readings_rows.
    pairs : sequence of (str, str)
        (variant, its counterpart).
    z_differs : float
    models : dict or None
        {variant: the model and step it ran with}, for the page.

    Returns
    -------
    DataFrame
        variant, counterpart, diff, diff_se, z, verdict ("differs" at |z| >= z_differs), model,
        counterpart_model.
    """
    models = models or {}
    cols = ["variant", "counterpart", "diff", "diff_se", "z", "verdict", "model", "counterpart_model"]
    have = readings.set_index("variant") if readings is not None and len(readings) else None
    out = []
    for a, b in pairs:
        if have is None or a not in have.index or b not in have.index:
            continue
        d, se = have.mu_i[a] - have.mu_i[b], math.hypot(have.mu_i_se[a], have.mu_i_se[b])
        out.append({"variant": a, "counterpart": b, "diff": d, "diff_se": se, "z": d / se,
                    "verdict": "differs" if abs(d / se) >= z_differs else "agrees",
                    "model": models.get(a, a), "counterpart_model": models.get(b, b)})
    return pd.DataFrame(out, columns=cols)


def _readings_section(readings, z_counts, paper_se_text, pairs=None, figure=None, phi_c=None):
    """The readings of eq. 5 side by side against Table 5 (and their figure), each engine's
    reading against its counterpart, the critical filling fraction of each reading's whole
    series (phi_c_rolling), and the finding where one agrees and another differs."""
    if readings is None or not len(readings):
        return []
    md = ["## The readings of eq. 5 side by side, against Table 5", "",
          "Each reading's mu_i at mu_r 0.1 against Table 5's at the screen's mu_s and rate, and its rolling "
          "effect (mu_i minus the mu_r 0 named in `effect_from`, the reading's own model and dt where the screen "
          "has it: the gap at mu_r 0, common to every reading, cancels) against the paper's; a difference counts "
          "at |z| >= %g, as in the rule. %s" % (z_counts, paper_se_text),
          "", _md(readings.drop(columns=["table5_se", "mu_i_r0", "mu_i_r0_se"])), ""]     # the figure's, in the text
    if figure:
        md += ["![The readings of eq. 5 at mu_r 0.1 against Table 5](%s)" % figure, ""]
    if pairs is not None and len(pairs):
        md += ["- %s - %s: %+.4f +- %.4f in mu_i (z %+.1f): %s. The same reading of eq. 5 in two models: %s "
               "against %s%s, so this is the models' and the steps' difference together." % (
                   r.variant, r.counterpart, r.diff, r.diff_se, r.z, r.verdict, r.model, r.counterpart_model,
                   "; the limited own-spin torque's limit I |w| / dt moves with the step by construction "
                   "(docs/CONTACT_LAWS.md)" if "own_spin" in r.variant else "")
               for r in pairs.itertuples()] + [""]
    if phi_c is not None and len(phi_c):
        md += ["A second observable, the critical filling fraction of each reading's whole series (the paper's "
               "construction and split, a bootstrap SD), against Table 4 at mu_r 0.1 and against the same model at "
               "mu_r 0 (`d_phi_c`; Table 4's own change: `table4_d_phi_c`). Table 4 is at 10 1/s, ours at 100 1/s: "
               "a check, not a test.", "", _md(phi_c), ""]
        md += ["- %s, mu_s %g: %s." % (r.scene.split(":", 1)[1], r.mu_s, (
            "phi_c %.4f +- %.4f against Table 4's %.3f (z %+.1f)%s" % (
                r.phi_c, r.phi_c_boot_sd, r.phi_c_table4, r.z_table4,
                ", %+.4f +- %.4f from its mu_r 0 (Table 4: %+.3f)" % (r.d_phi_c, r.d_phi_c_se, r.table4_d_phi_c)
                if np.isfinite(r.d_phi_c) else "") if r.transition else
            "no phi_c resolved in the simulated phi (Table 4: %.3f); %s" % (r.phi_c_table4, r.note)))
            for r in phi_c.itertuples()] + [""]
    agree = readings[(readings.value == "agrees") & (readings.effect == "agrees")]
    differ = readings[(readings.value == "differs") | (readings.effect == "differs")]
    if len(agree) and len(differ):
        md += ["**A finding about the paper's definitions** (at the screen's setting, one mu_s): %s agree%s with "
               "Table 5 in value and in rolling effect; %s. The default law stays until the campaign measures "
               "the readings at full size (`rolling_law=own_spin` is the option)." % (
                   " and ".join("%s (%s)" % (r.variant, r.reading) for r in agree.itertuples()),
                   "s" if len(agree) == 1 else "",
                   "; ".join("%s differs (value z %+.1f, effect z %+.1f)" % (r.variant, r.z_value, r.z_effect)
                             for r in differ.itertuples())), ""]
    return md


def fluctuation_text(fluct):
    """How the campaign's jammed runs fluctuate, law by law (campaign_report.fluctuations): per
    (law, mu_r) the range of its series' block_rsd, its runs with a slip and at which mu_s, the
    largest seed scatter factor; and where a law at mu_r > 0 slips and a reference reading of
    eq. 5 (no rolling spring) does not, that contrast.

    Returns
    -------
    list of str
        Markdown lines ([] without rows).
    """
    if fluct is None or not len(fluct):
        return []
    lines, slipping, calm = [], [], []
    for (law, mu_r), g in fluct.sort_values("mu_s").groupby(["contact_law", "mu_r"]):
        n = int(g.n_runs.sum())
        k = int(round(float((g.n_runs * g.runs_slipping).sum())))
        at = ", ".join("%g" % m for m in g.mu_s[g.runs_slipping > 0])
        k2 = float(np.nanmax(g[["k2_tau", "k2_sigma"]].to_numpy())) if g[["k2_tau", "k2_sigma"]].notna().any().any() \
            else math.nan
        rsd = ("%.3f" % g.block_rsd.min()) + ("-%.3f" % g.block_rsd.max() if len(g) > 1 else "")
        both = g[g.n_phi_both > 0] if "n_phi_both" in g else g.iloc[:0]
        lines.append("%s at mu_r %g: robust SD %s over mu_s %s; slips in %d of %d runs%s%s%s" % (
            law, mu_r, rsd, "/".join("%g" % m for m in g.mu_s), k, n, " (mu_s %s)" % at if k else "",
            "".join("; at mu_s %g, where a phi has runs of both kinds, the slipping runs' tau/sigma %+.3f +- %.3f "
                    "from the steady ones' (%d phi)" % (r.mu_s, r.slip_effect, r.slip_effect_se, r.n_phi_both)
                    for r in both.itertuples()),
            "; k2 up to %.1f" % k2 if math.isfinite(k2) else ""))
        if mu_r > 0:
            (slipping if k else calm).append((law, k, n) if k else law)
    md = ["**How the jammed runs fluctuate** (the campaign's run tables, phi >= 0.60, tau/sigma over blocks of 0.25 "
          "of strain: the robust SD of the block values, and slips, a block more than %g below its run's median; "
          "report/reproduce has the table): " % SLIP_DROP + "; ".join(lines) + "."]
    own = [law for law in calm if any(r in law for r in REFERENCE_ROLLING)]
    if slipping and own:
        md[0] += (" Eq. 5 as a rolling spring (%s) makes the jammed flow intermittent and its seeds scatter; eq. 5 "
                  "on the own spin, a torque with no stored spring (%s), does not slip at any mu_s measured."
                  % (", ".join(law for law, _, _ in slipping), ", ".join(own)))
    return md + [""]


def _stress_section(stress, stress_source, reading_gap=None, reading_source="", figure=None):
    """Cause 5: the stress readings from the campaign's committed tensors, run by run, then
    over whole series per law against Table 5 (stress_reading_gap)."""
    md = ["## Cause 5: the stress reading", ""]
    if stress is None or not len(stress):
        md += ["_(no campaign rows yet)_", ""]
    else:
        md += ["From the campaign's committed stress tensors (%s; no new runs): tau = -s_yz throughout, the normal "
               "stress s_zz (the project's), or p = tr(s)/3, with and without the kinetic stress." % stress_source,
               "", _md(stress), ""]
    series, summary = reading_gap if reading_gap is not None else (pd.DataFrame(), pd.DataFrame())
    if not len(series):
        return md
    names = list(dict.fromkeys(series.reading))          # the readings in the order given
    agreement = reading_agreement(series)
    wide = series.pivot_table(index=["contact_law", "mu_s", "mu_i_paper"], columns="reading",
                              values=["mu_i", "mu_i_se", "z"], aggfunc="first")
    wide = wide[[(q, r) for r in names for q in ("mu_i", "mu_i_se", "z")]]
    wide.columns = ["%s (%s)" % (q, r) for q, r in wide.columns]
    md += ["Over whole series (%s): every run's tau and sigma over its main window, its row's own means and SEs "
           "(under p the covariance of tau and p from the row's committed block means, the row having none of its "
           "own; the SEs a floor scaled by the seed scatter as in the campaign), Table 5's estimand per reading of sigma, with z "
           "against Table 5 counting the paper's noise:" % reading_source, "", _md(wide.reset_index()), "",
           ] + (["![Table 5's mu_r 0 column and each law under each reading of sigma](%s)" % figure, ""] if figure else []) + [
           "One offset per law and reading over mu_s (weighted mean of diff; chi2 of a constant on dof):", "",
           _md(summary), "",
           "Series by series, where each law and reading is within the paper's noise (|z| < 3) and where it is off "
           "(the most series within first):", "", _md(agreement), ""]
    closes = _closing_readings(summary)
    md += ["%s. An offset that is one constant over mu_s (chi2 about its dof) but not zero is what a reading of "
           "the stress would make; LAMMPS rows carry no kinetic stress, which the YADE runs above put at %s "
           "in tau/sigma." % (
               "No reading of sigma gives Table 5's mu_r 0 column with any law (an offset within 3 SE of zero, "
               "chi2 p > 0.01)" if not len(closes) else "Within 3 SE of zero with chi2 p > 0.01: " + "; ".join(
                   "%s with %s (%+.4f +- %.4f, chi2 %.1f on %d)" % (r.reading, r.contact_law, r.gap, r.gap_se,
                                                                    r.chi2, r.dof) for r in closes.itertuples()),
               _kinetic_text(stress)), ""]
    closest = _closest_reading(agreement)
    if closest:
        md += ["Closest series by series: %s." % closest, ""]
    return md


def _closest_reading(agreement):
    """reading_agreement's first law and reading in a phrase ("" where none is within the noise anywhere)."""
    if agreement is None or not len(agreement) or agreement.n_within.iloc[0] == 0:
        return ""
    a = agreement.iloc[0]
    return "%s with %s, within the paper's noise at mu_s %s of its %d series%s" % (
        a.reading, a.contact_law, a.within, a.n_series, "; off at %s" % a.off if a.off else "")


def _readings_by_sigma_section(table, paper_r0, mu_s):
    """Causes 1-5 and 8 together: the screens' readings of eq. 5, each with its own mu_r 0,
    under each reading of sigma, against Table 5 on three numbers (readings_by_sigma)."""
    if table is None or not len(table):
        return []
    md = ["### The readings of eq. 5 under each reading of sigma", "",
          "The screens' rows read again with sigma = s_zz or p = tr(s)/3 (no new runs; runtable.reading_rows): "
          "each reading of eq. 5 and its own mu_r 0 (`effect_from`) against Table 5 at mu_s %g on three numbers: "
          "mu_i at mu_r 0 (Table 5 %.3f +- %.4f), at mu_r 0.1 and the rolling effect, z as above; `n_agree` counts "
          "the three within the paper's noise. One mu_s and N 500: a pointer for the full-size campaign, not a "
          "result." % ((mu_s,) + tuple(paper_r0)), "",
          _md(table), ""]
    best = table[table.n_agree == 3]
    md += [("Within the paper's noise on all three: %s (%d of the %d combinations tried; with that many, one "
            "agreeing by chance is not ruled out: the campaign's full-size series test it)." % ("; ".join(
                "%s under %s (mu_r 0 %.3f, mu_r 0.1 %.3f, rolling effect %+.3f)" % (
                    r.variant, r.sigma, r.mu_i_r0, r.mu_i, r.rolling_effect) for r in best.itertuples()),
                len(best), len(table)))
           if len(best) else "No reading is within the paper's noise on all three (%d combinations tried)." % len(table),
           ""]
    return md


def _full_size_verdict(table):
    """rolling_by_sigma's verdict in a phrase: the combinations within the paper's noise on all
    three numbers, else the closest ("" before any whole series at mu_r 0.1)."""
    if table is None or not len(table):
        return ""
    judged = table[table.n_judged == 3]
    best = judged[judged.n_agree == 3]
    if len(best):
        return "within the paper's noise on all three: %s (%d of %d combinations judged on all three)" % ("; ".join(
            "%s at mu_s %g under %s (mu_r 0 %.3f, mu_r 0.1 %.3f, rolling effect %+.3f)" % (
                r.contact_law, r.mu_s, r.sigma, r.mu_i_r0, r.mu_i, r.rolling_effect) for r in best.itertuples()),
            len(best), len(judged))
    if not len(judged):
        return "no whole mu_r 0.1 series has its model's whole mu_r 0 series yet"
    c = judged.iloc[0]
    return ("none within the paper's noise on all three (%d combination%s judged on all three); the closest, %s at "
            "mu_s %g under %s, %d of 3 (z %+.1f at mu_r 0, %+.1f at mu_r 0.1, %+.1f in the rolling effect)" % (
                len(judged), "s" if len(judged) > 1 else "", c.contact_law, c.mu_s, c.sigma, c.n_agree, c.z_r0,
                c.z_value, c.z_effect))


def _prediction_text(table, readings_sigma, screen_laws):
    """How the screen's combinations within the noise on all three (readings_by_sigma) fare in
    rolling_by_sigma's whole series: each named before its series ran, so a combination met
    is a prediction met, not one picked from many ("" where the screen named none or no
    series of its law is judged)."""
    if readings_sigma is None or not len(readings_sigma) or table is None or not len(table):
        return ""
    def mu_s_text(values):
        v = ["%g" % m for m in sorted(values)]
        return "mu_s " + (v[0] if len(v) == 1 else ", ".join(v[:-1]) + " and " + v[-1])
    out = []
    for r in readings_sigma[readings_sigma.n_agree == 3].itertuples():
        law = (screen_laws or {}).get(r.variant)
        full = table[(table.contact_law == law) & (table.sigma == r.sigma) & (table.n_judged == 3)]
        if len(full):
            met = [("all three" if k == 3 else "%d of 3" % k) + " at " + mu_s_text(g.mu_s)
                   for k, g in sorted(full.groupby("n_agree"), key=lambda kg: -kg[0])]
            out.append("%s under %s, which the N 500 screen named before the series ran, meets %s" % (
                r.variant, r.sigma, ", ".join(met)))
    return ("The screen's pointer: %s (a prediction tested, not a combination picked from those judged)."
            % "; ".join(out)) if out else ""


def _rolling_by_sigma_section(table, readings_sigma=None, screen_laws=None, figure=None):
    """The screens' pointer tested at full size: the whole mu_r 0.1 series under each reading of
    sigma, each with its model's mu_r 0, on three numbers (rolling_by_sigma), its figure, and
    how the screen's own pick fares (screen_laws: {screen variant: its series law})."""
    if table is None or not len(table):
        return []
    pred = _prediction_text(table, readings_sigma, screen_laws)
    return ["### The whole mu_r 0.1 series under each reading of sigma", "",
            "The campaign's whole mu_r 0.1 series (N 2000, seven phi, seeds averaged first), each with its model's "
            "whole mu_r 0 series at the same mu_s (`effect_from`; a law named without a reference reading of eq. 5 "
            "runs its default rolling spring at mu_r 0.1), read with sigma = s_zz or p = tr(s)/3 from the committed "
            "blocks, against Table 5 on the same three numbers, each z counting the paper's noise; `n_judged` counts "
            "the numbers whose series are whole. The own-spin series run at tc/50 and their mu_r 0 at tc/15, which "
            "the frontier puts within 0.003 of tc/50 in tau/sigma (docs/ACCURACY.md). This is the test of the "
            "pointer above.", "",
            _md(table), "", "At full size, %s." % _full_size_verdict(table), ""] + ([pred, ""] if pred else []) + (
        ["![Table 5's mu_r 0 and 0.1 columns and each whole mu_r 0.1 series with its mu_r 0, under each reading of"
         " sigma](%s)" % figure, ""] if figure else [])


def _kinetic_text(stress):
    """The kinetic stress's shift of tau/s_zz in the per-run readings (stress_readings)."""
    if stress is None or not len(stress):
        return "(no YADE rows)"
    k = stress.set_index("reading")
    name = "tau/s_zz (contact + kinetic)"
    if name not in k.index:
        return "(no YADE rows)"
    return "%+.4f (SD %.4f over %d runs)" % (k.diff_from_project[name], k.diff_sd[name], k.runs[name])


def _dashpot_section(law_rows, campaign_col, dashpot, loci):
    """Cause 6: the law comparison at N 500, then the campaign's LAMMPS column against frictvisco,
    phi by phi and over the seven phi."""
    md = ["## Cause 6: the tangential dashpot", ""]
    if law_rows is not None and len(law_rows):
        md += ["frictvisco has no tangential dashpot. Against LAMMPS with both dashpots (the paper's model at "
               "mu_r 0), its tau/sigma deviates by the median relative amount below (law - LAMMPS, over LAMMPS) "
               "over %d cases (N 500, studies/reference/lawcompare.md): that bounds the dashpot's effect at the "
               "quick setting. The campaign's LAMMPS column at mu_r 0 measures it at full size." % int(
                   law_rows.cases.max()), "", _md(law_rows), ""]
        fv = law_rows[(law_rows.law == "frictvisco") & (law_rows.mu_r == 0)]
        if len(fv):
            r, chi2 = float(fv.mu_app_median_rel.iloc[0]), float(fv.mu_app_chi2_per_case.iloc[0])
            ours = campaign_col[(campaign_col.contact_law == "frictvisco") & (campaign_col.mu_r == 0)] \
                if campaign_col is not None and len(campaign_col) else pd.DataFrame()
            md += ["So the paper's model gives tau/sigma %.1f %% %s frictvisco's (chi2 per case %.2f%s): if anything "
                   "the dashpot moves mu_i %s the paper's at mu_r 0%s." % (
                       100 * abs(r), "above" if r < 0 else "below", chi2,
                       ", within the comparison's noise" if chi2 < 2 else "", "away from" if r < 0 else "toward",
                       " (about %+.3f on the campaign's %.3f)" % (-r * ours.mu_i.iloc[0] / (1 + r), ours.mu_i.iloc[0])
                       if len(ours) else ""), ""]
    if dashpot is not None and len(dashpot):
        md += ["At full size (the campaign's LAMMPS column, studies/reference/table5_lammps_runs.jsonl: N 2000, "
               "tc/15, window 3-12, packed in YADE, sheared in LAMMPS with both dashpots) against frictvisco at the "
               "same phi, each averaged over its seeds:", "", _md(dashpot), ""]
    if loci is not None and len(loci):
        md += ["Over the seven phi, Table 5's estimand (each series' mu_i as the campaign's report fits it; its SE "
               "from the series' own seed scatter where `scatter_from` says so, else its runs' own SEs, a floor):",
               "", _md(loci), ""]
    return md


def _order_section(order, poly_run):
    """Cause 7: Q6 of the runs against the crystal's and disorder's, and the polydisperse control."""
    md = ["## Cause 7: order in the monodisperse cell", "",
          "Every run made from revision 7d6c1aa on samples the global Q6 of its contact normals (%.3f for FCC; "
          "Q6_rand = 1/sqrt(N Z/2) for as many independent random bonds); the run tables keep its window mean and "
          "its blocks, and q6_drift is the second half of the window minus the first (order growing under shear "
          "makes it positive). The campaign's rows before that revision lack it." % Q6_FCC, ""]
    if order is not None and len(order):
        jam = order[order.phi >= 0.60 - 1e-9]
        md += [_md(order), ""]
        if len(jam):
            md += ["At phi >= 0.60 (%d groups of runs) Q6 is at most %.0f %% of the crystal's, %.1f-%.1f x Q6_rand, "
                   "and its drift over the window is %+.4f (SD %.4f over the groups): no order grows under shear. "
                   "What Q6 has above Q6_rand is the contacts' correlation (bonds share particles), the shear "
                   "fabric's l = 6 part or ordered patches; only the polydisperse control tells order from the "
                   "other two." % (len(jam), 100 * jam.q6_over_fcc.max(), jam.q6_over_rand.min(),
                                   jam.q6_over_rand.max(), jam.q6_drift.mean(), jam.q6_drift.std(ddof=1)
                                   if len(jam) > 1 else math.nan), ""]
        base, poly = (jam[jam.label == v].set_index("phi") for v in ("base", "poly5"))
        phis = sorted(set(base.index) & set(poly.index))
        if phis:
            same = all(abs(poly.q6[f] - base.q6[f]) <= 2 * base.q6_sd[f] for f in phis)
            md += ["The polydisperse control, which cannot order, against its monodisperse base (Q6; the base's SD "
                   "over seeds in brackets): %s%s." % ("; ".join("%.4f against %.4f (%.4f) at phi %g" % (
                       poly.q6[f], base.q6[f], base.q6_sd[f], f) for f in phis),
                       ": within twice that SD everywhere, so Q6's excess over Q6_rand is the contacts' correlation and "
                       "the fabric, not order" if same else ": not within twice that SD everywhere"), ""]
    return md + [
        "The polydisperse control (`poly5`: diameters uniform in d (1 +- 5 %%), the lattice cell sized to their "
        "total volume so the shrink still ends at phi exactly; kn = E R then varies by +-5 %% as YADE combines "
        "the radii) %s." % ("is in the attribution table above: its effect on mu_i is the effect of order, "
                            "whatever Q6 says" if poly_run else "is the screen's `poly5` variant, not yet run"), ""]


def _other_readings_section(rate_unit):
    """Cause 8: the shear rate's unit, and the readings SPEC.md lists."""
    md = ["## Cause 8: other passages with two readings", ""]
    if rate_unit is not None and rate_unit["runs_jammed"]:
        g, i = rate_unit["gamma_alt_1_s"], rate_unit["I_jammed"]
        md += ["- **The unit of the shear rates**, \"0.1 and 0.01 ms-1\": SPEC.md reads it per millisecond "
               "(gamma 100 and 10 1/s); read as the images' speed v = gamma H, 0.1 m/s is gamma %.1f-%.1f 1/s in "
               "the campaign's cells. It cannot move mu_i at mu_r 0 by the gap: the jammed runs, which carry the "
               "slope, are quasi-static (inertial number %.4f-%.4f over %d runs at phi >= 0.59), and the paper's "
               "own Table 5 moves mu_i at mu_r 0 by at most %.3f for a factor 10 in rate." % (
                   g[0], g[1], i[0], i[1], rate_unit["runs_jammed"], rate_unit["paper_d_mu_i_max"])]
    return md + ["- **Which contacts have the 60 % share.** Section 2.3.2: \"whenever confining surfaces were included "
                 "in the simulation domain (see below), the values of mu_s and mu_r for the particle-wall interactions were "
                 "chosen as 60% of the values assigned to the particle-particle interactions\". A code that applied "
                 "the share to every contact would have sheared its Lees-Edwards cells at 0.6 x the mu_s of Table 5; "
                 "the gap over mu_s (above) tests that reading with no free constant, and the campaign's LAMMPS "
                 "stage 5 measures it directly (mu_r 0 at 0.6 x Table 5's mu_s).",
                 "- Others: SPEC.md lists the readings chosen so far (the damping as a ratio to critical on both "
                 "springs, kt = kn per contact, R in eq. 5, the window 6-12).", ""]


def _rolling_gap_text(rolling):
    """The gap at mu_r 0.1 at full size: each whole mu_r 0.1 series against Table 5."""
    if rolling is None or not len(rolling):
        return ("at full size the gap is what Table 5 minus the campaign's mu_r 0.1 column leaves, and no "
                "whole mu_r 0.1 series has run yet")
    return "at full size (whole series, seven phi): " + "; ".join(
        "%s at mu_s %g: %.3f +- %.3f%s against Table 5's %.3f (%+.3f, z %+.1f)" % (
            r.contact_law, r.mu_s, r.mu_i, r.mu_i_se, " (one seed a phi: its SE a floor)"
            if getattr(r, "scatter_from", "") == "none" else "", r.mu_i_paper, r.diff, r.z) for r in rolling.itertuples())


def _stress_reading_text(reading_gap):
    """Cause 5 over whole series in a clause: each law's one offset to Table 5 under each
    reading of sigma (stress_reading_gap's summary), with its chi2."""
    summary = reading_gap[1] if reading_gap is not None else pd.DataFrame()
    if not len(summary):
        return "no stress reading lowers mu_i (cause 5: sigma = p = tr(s)/3 is below s_zz)"
    closes = _closing_readings(summary)
    return "%s (cause 5, each law's one offset over mu_s: %s)" % (
        "no reading of sigma closes it" if not len(closes) else "only " + ", ".join(
            "%s with %s" % (r.reading, r.contact_law) for r in closes.itertuples()) + " closes it", "; ".join(
        "%s %s" % (law, ", ".join("%s %+.3f +- %.3f%s" % (r.reading, r.gap, r.gap_se, " (chi2 %.1f on %d)" % (
            r.chi2, r.dof) if r.dof > 0 else "") for r in g.itertuples()))
        for law, g in summary.groupby("contact_law", sort=True)))


def _closing_readings(summary):
    """The (reading, law) offsets of stress_reading_gap's summary that close Table 5's column:
    within 3 SE of zero, and one constant over mu_s (chi2 p > 0.01 on dof >= 1)."""
    fits = summary[summary.dof > 0]
    return fits[(np.abs(fits.gap) < 3 * fits.gap_se) & (chi2_dist.sf(fits.chi2, fits.dof) > 0.01)]


def _unexplained_section(screen, counted, setting, z_counts, paper_mu_i, dashpot, loci, gap=None, rolling=None,
                         phi_c=None, readings=None, lammps_mu_r0=(), reading_gap=None, readings_sigma=None,
                         rolling_sigma=None):
    """What remains unexplained: the effects that count, the provisional ones, the gap at mu_r 0
    and 0.1, and the readings that together come closest (reading_agreement, readings_by_sigma)."""
    md = ["## What remains unexplained", ""]
    if len(counted):
        md += ["Effects that count under the rule: " + "; ".join(
            "%s (%s): %+.3f +- %.3f in mu_i" % (r.variant, r.reading, r.d_mu_i, r.d_mu_i_se) for r in counted.itertuples()),
               ""]
    else:
        md += ["No screened cause counts yet under the rule.", ""]
    large = screen[(screen.variant != "base") & (screen.z_mu_i.abs() >= z_counts) & ~screen.counts] \
        if len(screen) and "z_mu_i" in screen else pd.DataFrame()
    if len(large):
        md += ["Provisional, short of the rule's SE%s: " % (
            " (Table 5 at the screen's mu_s %g, mu_r 0.1, 100 1/s: %.3f)" % (setting["mu_s"], paper_mu_i)
            if paper_mu_i is not None else "") + "; ".join(
            "%s (%s): mu_i %.3f +- %.3f against the base's %.3f, %+.3f (z %+.1f, %d seed%s)" % (
                r.variant, r.reading, r.mu_i, r.mu_i_se, r.mu_i - r.d_mu_i, r.d_mu_i, r.z_mu_i, r.seeds,
                "s" if r.seeds > 1 else "") for r in large.itertuples()), ""]
    if dashpot is not None and len(dashpot):
        dash = "changes tau/sigma by %s at full size (the campaign's LAMMPS column)" % ", ".join(
            "%+.4f +- %.4f at phi %g" % (r.diff, r.diff_se, r.phi) for r in dashpot.itertuples())
        if loci is not None and len(loci):
            dash += "; over the seven phi, %s" % "; ".join(
                "mu_s %g: %+.4f +- %.4f in mu_i (z %+.1f)" % (r.mu_s, r.diff, r.diff_se, r.z) for r in loci.itertuples())
    else:
        dash = "is bounded at N 500 and waits for the campaign's LAMMPS column at full size"
    summary = gap[1] if gap is not None else pd.DataFrame()
    series = gap[0].dropna(subset=["diff"]) if gap is not None and len(gap[0]) else pd.DataFrame()
    size = ("the gap (%s)" % "; ".join(
        "%s: %s" % (law, ", ".join("%+.3f (z %+.1f) at mu_s %g" % (r.diff, r.z, r.mu_s) for r in g.itertuples()))
        for law, g in series.groupby("contact_law", sort=False))) if len(series) else "the gap"
    return md + [
        "- **mu_r 0:** causes 1-4 are readings of eq. 5 and cannot act at mu_r 0, and no model measured at "
        "mu_r 0 closes %s (each model's, its sign included): %s, no order grows (cause 7), the rate's unit "
        "cannot (cause 8); the tangential dashpot (cause 6) %s." % (size, _stress_reading_text(reading_gap), dash),
        ] + list(lammps_mu_r0) + _wall_reading_text(summary, phi_c) + [
        "- **mu_r 0.1:** at the screen's setting %s (the readings side by side, above); %s." % (
            _readings_verdicts(readings), _rolling_gap_text(rolling))] \
        + _together_text(reading_gap, readings_sigma, rolling_sigma) + [""]


def _together_text(reading_gap, readings_sigma, rolling_sigma=None):
    """The readings that come closest together: of sigma with a law over the whole mu_r 0
    column, of eq. 5 with sigma on the screen's three numbers, and the same at full size."""
    closest = _closest_reading(reading_agreement(reading_gap[0])) if reading_gap is not None else ""
    out = ["over Table 5's mu_r 0 column (full size), " + closest] if closest else []
    best = readings_sigma[readings_sigma.n_agree == 3] if readings_sigma is not None and len(readings_sigma) else ()
    if len(best):
        out.append("at the screen's mu_s, %s (%d of %d combinations) within it at mu_r 0, at mu_r 0.1 and in the "
                   "rolling effect" % (", ".join("%s under %s" % (r.variant, r.sigma) for r in best.itertuples()),
                                       len(best), len(readings_sigma)))
    full = _full_size_verdict(rolling_sigma)
    if full:
        out.append("over the whole mu_r 0.1 series at full size, " + full)
    return ["- **Readings together** (causes 5 and 8, with eq. 5's): %s; stage 7 of the campaign (`make "
            "reproduce-lammps STAGES=7`) measures the kept spring with the own-spin reading at full size." %
            "; ".join(out)] if out else []


def _lammps_mu_r0_text(lmp, names, base, paper_mu_r0, z_counts):
    """The mu_r 0 readings screened in LAMMPS against the paper's model there and against Table 5
    (paper_mu_r0: its mu_i at the screen's mu_s and rate, and that value's noise)."""
    if lmp is None or not len(lmp) or "d_mu_i" not in lmp:
        return []
    out, b = [], lmp[lmp.variant == base].iloc[0]
    for r in lmp[lmp.variant.isin(names)].itertuples():
        verdict = ("counts" if r.counts else "does not count" if r.rule_met else "not yet resolved (SE above the"
                   " target, this variant's or its base's)")
        vs = ""
        if paper_mu_r0 is not None:
            z = (r.mu_i - paper_mu_r0[0]) / math.hypot(r.mu_i_se, paper_mu_r0[1])
            vs = "; against Table 5's %.3f: %+.3f (z %+.1f, %s)" % (
                paper_mu_r0[0], r.mu_i - paper_mu_r0[0], z, "off" if abs(z) >= z_counts else "within its noise")
        out.append("- **mu_r 0, %s** (cause %s; the screen in LAMMPS, %d seeds): mu_i %.3f +- %.3f against the paper's "
                   "model's %.3f +- %.3f (%s): %+.3f +- %.3f (z %+.1f), %s%s." % (
                       r.reading, r.cause, r.seeds, r.mu_i, r.mu_i_se, b.mu_i, b.mu_i_se, base, r.d_mu_i,
                       r.d_mu_i_se, r.z_mu_i, verdict, vs))
    return out


def _readings_verdicts(readings):
    """Each reading of eq. 5 against Table 5 at the screen's setting, in a phrase."""
    if readings is None or not len(readings):
        return "no reading of eq. 5 has been set beside Table 5 yet"
    return "; ".join("%s is %s Table 5 (mu_i %.3f +- %.3f, z %+.1f)" % (
        r.variant, {"differs": "off", "agrees": "within"}.get(r.value, "not yet resolved against"), r.mu_i, r.mu_i_se,
        r.z_value) for r in readings.itertuples())


def _wall_reading_text(summary, phi_c):
    """Where the wall-share reading of the mu_r 0 gap stands: mu_i's verdict, phi_c's check."""
    if summary is None or not len(summary) or "n_wall" not in summary:
        return []
    out = []
    for r in summary.itertuples():
        if not r.n_wall:
            continue
        p = float(chi2_dist.sf(r.chi2_wall, r.n_wall))
        line = ("- **mu_r 0, a reading with no free constant** (%s): Table 5's mu_s as our mu_s / %g, the "
                "particle-wall share taken for every contact (cause 8), gives chi2 %.1f on %d series (p %.2g): %s" % (
                    r.contact_law, r.wall_share, r.chi2_wall, r.n_wall, p,
                    "Table 5's mu_r 0 column at 100 1/s is what this law gives at %g x its mu_s, so far"
                    % r.wall_share
                    if p >= 0.01 else "ruled out by mu_i"))
        mine = phi_c[phi_c.scene.str.endswith(":" + r.contact_law)] if phi_c is not None and len(phi_c) else None
        if p >= 0.01 and mine is not None and mine.z_table4_wall.notna().any():
            zw = float(mine.z_table4_wall.abs().max())
            line += ("; the critical filling fraction %s (|z| up to %.1f against Table 4 at 10 1/s, ours at 100 1/s), "
                     "%s" % ("does not follow it" if zw >= 3 else "follows it", zw,
                             "unless phi_c moves with the rate (`make study PROFILE=phic_rate SCENE=lammps` measures "
                             "that): a candidate, not yet an explanation" if zw >= 3 else "at this precision"))
        out.append(line + ".")
    return out


def write(screen, out, setting, phi, se_target, z_counts, source, *, stress=None, stress_source="", law_rows=None,
          campaign_col=None, paper_mu_i=None, order=None, rate_unit=None, readings=None, paper_se_text="",
          dashpot=None, dashpot_loci=None, gap=None, rolling=None, phi_c=None, pairs=None, lammps_screen=None,
          lammps_base="mu_r0_lammps", lammps_mu_r0=(), paper_mu_r0=None, reading_gap=None, reading_source="",
          reading_figure=None, readings_figure=None, not_run=(), phi_c_rolling=None, readings_sigma=None,
          rolling_sigma=None, screen_laws=None, rolling_figure=None, table5_column=None, fluctuations=None):
    """docs/PAPER_COMPARISON.md from the committed rows, one section function each: the gap
    and its shape over mu_s, the rule and the attribution table, the readings of eq. 5, the stress readings (cause 5),
    the dashpot (cause 6), order (cause 7), other readings (cause 8), what remains unexplained.

    Parameters
    ----------
    screen : DataFrame
        studies/attribution.py's analyse.
    out : str
        The page's path.
    setting, phi, se_target, z_counts, source
        The screen's setting, its phi, the rule's SE target and |z|, the rows' source.
    stress, law_rows, campaign_col : DataFrame or None
        The stress readings, the law comparison's summary, the campaign's series.
    table5_column : DataFrame or None
        campaign_report.column_beside_table5: Table 5's column beside every law's whole series, the page's
        first table.
    fluctuations : DataFrame or None
        campaign_report.fluctuations over both engines' run tables (fluctuation_text).
    stress_source : str
    reading_gap : (DataFrame, DataFrame) or None
        stress_reading_gap: Table 5's mu_r 0 column under each reading of sigma, per law.
    reading_source : str
        The run tables behind reading_gap.
    reading_figure : str or None
        Its figure's path relative to the page (plots.stress_readings_column).
    readings_figure : str or None
        The readings of eq. 5's figure, relative to the page (plots.readings_side_by_side).
    paper_mu_i : float or None
        Table 5's mu_i at the screen's setting.
    order : DataFrame or None
        order_rows over the screen's and the campaign's runs (cause 7).
    rate_unit : dict or None
        rate_unit_reading (cause 8).
    readings : DataFrame or None
        readings_rows: the readings of eq. 5 against Table 5.
    paper_se_text : str
        Where the paper's noise in `readings` comes from, and how the screen's estimand
        compares with Table 5's.
    dashpot : DataFrame or None
        dashpot_rows: the campaign's LAMMPS column against frictvisco (cause 6 at full size).
    dashpot_loci : DataFrame or None
        dashpot_loci: the same over the seven phi, each series' mu_i.
    gap : (DataFrame, DataFrame) or None
        gap_over_mu_s: the mu_r 0 gap series by series, and per law.
    rolling : DataFrame or None
        campaign_report.paper_column's whole mu_r 0.1 series (contact_law, mu_s, mu_i, mu_i_se,
        mu_i_paper, diff, z), every engine's.
    phi_c : DataFrame or None
        phi_c_readings: the critical filling fraction beside Table 4.
    pairs : DataFrame or None
        reading_pairs: a reading in LAMMPS against the same reading in YADE.
    lammps_screen : DataFrame or None
        studies/attribution.py's analyse of the LAMMPS variants, against `lammps_base`.
    lammps_base : str
    lammps_mu_r0 : tuple of str
        The LAMMPS variants that are readings at mu_r 0 (what remains: against the base and Table 5).
    paper_mu_r0 : (float, float) or None
        Table 5's mu_i at the screen's mu_s and rate at mu_r 0, and its noise.
    phi_c_rolling : DataFrame or None
        phi_c_rolling: each whole mu_r 0.1 series' critical filling fraction.
    readings_sigma : DataFrame or None
        readings_by_sigma: the readings of eq. 5 under each reading of sigma (needs paper_mu_r0).
    rolling_sigma : DataFrame or None
        rolling_by_sigma: the same test over the campaign's whole mu_r 0.1 series.
    screen_laws : dict or None
        {screen variant: the series law its full-size runs have (runtable.series_law)}.
    rolling_figure : str or None
        rolling_sigma's figure, relative to the page (plots.rolling_by_sigma_column).
    not_run : sequence of (str, str, str)
        The variants defined and without a row yet: (name, cause, reading).

    Returns
    -------
    str
        A one-line summary ("wrote ... (k variants screened, m count)").
    """
    setting_text = "mu_s %g, N %d, tc/%g, gamma*t to %g, window %g-%g, phi %s" % (
        setting["mu_s"], setting["N"], 1 / setting["dt_frac"], setting["strain_end"], setting["window_start"],
        setting["window_end"], "/".join("%g" % p for p in phi))
    counted = screen[screen.counts] if len(screen) and "counts" in screen else pd.DataFrame()
    md = (_gap_section(source, table5_column)
          + _gap_shape_section(gap, phi_c)
          + _screen_section(screen, setting, setting_text, se_target, z_counts, not_run)
          + _lammps_screen_section(lammps_screen, lammps_base, setting_text)
          + _readings_section(readings, z_counts, paper_se_text, pairs, readings_figure, phi_c_rolling)
          + fluctuation_text(fluctuations)
          + _stress_section(stress, stress_source, reading_gap, reading_source, reading_figure)
          + (_readings_by_sigma_section(readings_sigma, paper_mu_r0, setting["mu_s"]) if paper_mu_r0 is not None else [])
          + _rolling_by_sigma_section(rolling_sigma, readings_sigma, screen_laws, rolling_figure)
          + _dashpot_section(law_rows, campaign_col, dashpot, dashpot_loci)
          + _order_section(order, bool(len(screen)) and "poly5" in set(screen.variant))
          + _other_readings_section(rate_unit)
          + _unexplained_section(screen, counted, setting, z_counts, paper_mu_i, dashpot, dashpot_loci, gap, rolling,
                                 phi_c, readings, _lammps_mu_r0_text(lammps_screen, lammps_mu_r0, lammps_base,
                                                                     paper_mu_r0, z_counts), reading_gap,
                                 readings_sigma, rolling_sigma))
    write_atomic(out, "\n".join(md))
    return "wrote %s (%d variants screened, %d count)" % (out, max(len(screen) - 1, 0), len(counted))
