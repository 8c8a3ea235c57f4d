"""Figures: thin matplotlib layers over the analysis tables (no computation of results here).

Each simulation figure function returns the PNG path it wrote, or None with nothing written
when the runs it needs do not exist (the report then says what is missing).
"""
import math
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402,F401
import numpy as np  # noqa: E402

from . import yieldlocus as yl  # noqa: E402
from .files import save_figure  # noqa: E402
from .runtable import mu_r0_law  # noqa: E402
from .simulation import REGIME_BOUNDARY_MU_I  # noqa: E402

COLORS = {0.1: "#1b9e77", 0.3: "#d95f02", 0.5: "#7570b3", 0.7: "#e7298a", 0.9: "#66a61e"}
MARK = {10.0: "o", 100.0: "s", 1000.0: "^"}


def _color(mu_s):
    return COLORS.get(round(mu_s, 2), "k")


def _save(fig, path, caption):
    width = int(fig.get_figwidth() * 17)
    text = textwrap.fill(caption, width)
    fig.text(0.01, 0.005, text, fontsize=7, color="0.35", ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.025 * (text.count("\n") + 1.5), 1, 1))
    save_figure(fig, path, dpi=130)
    plt.close(fig)
    return path


def ft4_locus(res_inc, res_ste, points, material, path):
    """Fig. 1/3 style: points, fitted locus, both Mohr circles and the effective locus, for the
    incipient (left) and steady-state (right) data of one material, replicate 1 highlighted.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.4))
    for ax, res, col, title in ((axes[0], res_inc, "tau_incipient", "incipient (maximum)"),
                                (axes[1], res_ste, "tau_steady", "steady state (last 10 %)")):
        sub = res[res.material == material]
        for _, r in sub.iterrows():
            g = points[(points.material == material) & (points.replicate == r.replicate)]
            tau = yl.prorate(g[col].to_numpy(), g["tau_pre"].to_numpy(), r.prorating)
            main = r.replicate == sub.replicate.min()
            alpha = 1.0 if main else 0.35
            ax.plot(g["sigma"], tau, "o", color="C0", alpha=alpha, ms=5,
                    label="shear points (prorated)" if main else None)
            ax.plot(r.sigma_p, r.tau_p, "D", color="C3", alpha=alpha, label="pre-shear point" if main else None)
            if not main:
                continue
            x = np.linspace(0, r.mps_centre + r.mps_radius, 200)
            ax.plot(x, r.tau_c + r.mu_i * x, "-", color="C0",
                    label=r"yield locus: $\tau_c$=%.2f kPa, $\mu_i$=%.3f" % (r.tau_c, r.mu_i))
            t = np.linspace(0, np.pi, 200)
            ax.plot(r.mps_centre + r.mps_radius * np.cos(t), r.mps_radius * np.sin(t), "-", color="C1",
                    label=r"MPS circle: $\sigma_1$=%.2f kPa%s" % (r.sigma1, " (end-point fallback)" if r.mps_method != "tangent" else ""))
            if r.sigma_c > 0:
                ax.plot(r.sigma_c / 2 * (1 + np.cos(t)), r.sigma_c / 2 * np.sin(t), "-", color="C2",
                        label=r"UYS circle: $\sigma_c$=%.2f kPa" % r.sigma_c)
            ax.plot(x, r.mu_e * x, "--", color="0.3", label=r"effective locus: $\mu_e$=%.3f" % r.mu_e)
        ax.set_title("%s, %s" % (material, title))
        ax.set_xlabel(r"normal stress $\sigma$ (kPa)")
        ax.set_ylabel(r"shear stress $\tau$ (kPa)")
        big = sub[sub.replicate == sub.replicate.min()].iloc[0]
        ax.set_xlim(0, 1.05 * (big.mps_centre + big.mps_radius))
        ax.set_ylim(0, 1.1 * big.mps_radius)
        ax.set_aspect("equal", adjustable="box")
        ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.02, 1.0))
        ax.grid(alpha=0.3)
    return _save(fig, path, "FT4 data: data/ft4/points.csv, DERIVED from the published fits of Persson & Frenning "
                            "(2013), not measured. Prorating: %s." % res_inc.prorating.iloc[0])


def ft4_loci_all(res, points, which, path):
    """Fig. 3: the yield loci of all materials (replicate means of the points).

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    col = "tau_incipient" if which == "incipient" else "tau_steady"
    for k, mat in enumerate(sorted(res.material.unique())):
        sub = res[res.material == mat]
        g = points[points.material == mat]
        for _, r in sub.iterrows():
            gg = g[g.replicate == r.replicate]
            ax.plot(gg["sigma"], yl.prorate(gg[col].to_numpy(), gg["tau_pre"].to_numpy(), r.prorating),
                    "o", color="C%d" % k, alpha=0.6, ms=4)
        x = np.linspace(0, 1.05 * float(res.sigma_p.max()), 50)        # up to the pre-shear: axes from the data
        ax.plot(x, sub.tau_c.mean() + sub.mu_i.mean() * x, "-", color="C%d" % k,
                label=r"%s: $\mu_i$ = %.2f, $\tau_c$ = %.2f kPa" % (mat, sub.mu_i.mean(), sub.tau_c.mean()))
    ax.set_xlabel(r"normal stress $\sigma$ (kPa)")
    ax.set_ylabel(r"shear stress $\tau$ (kPa)")
    ax.set_title("FT4 yield loci, %s" % which)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path, "data/ft4/points.csv: DERIVED from the published fits, not measured; 3 replicates each.")


def _phi_log_axes(ax, ylabel, title, legend_size=8):
    """The axes of a quantity against filling fraction on a log scale."""
    ax.set_yscale("log")
    ax.set_xlabel(r"filling fraction $\phi$")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=legend_size)


def _panels(runs, key, values):
    return [(v, runs[np.isclose(runs[key], v)]) for v in values]


def fig4_tau_vs_phi(runs, path, label):
    """Fig. 4: tau d/kn against phi per mu_s, one panel per mu_r (markers: shear rate).

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    mu_rs = sorted(runs.mu_r.unique())
    if runs.empty:
        return None
    fig, axes = plt.subplots(1, len(mu_rs), figsize=(4.6 * len(mu_rs), 4), sharey=True, squeeze=False)
    for ax, (mu_r, g) in zip(axes[0], _panels(runs, "mu_r", mu_rs)):
        for (mu_s, gamma), s in g.groupby(["mu_s", "gamma"]):
            ax.errorbar(s.phi, s.tau_dkn, yerr=s.tau_dkn_se, marker=MARK.get(gamma, "x"), color=_color(mu_s),
                        capsize=2, label=r"$\mu_s$=%g, %g 1/s" % (mu_s, gamma))
        ax.set_yscale("log")
        ax.set_title(r"$\mu_r$ = %g" % mu_r)
        ax.set_xlabel(r"filling fraction $\phi$")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel(r"$\tau d / k_n$ (-)")
    return _save(fig, path, label)


def fig5_friction_vs_phi(runs, crit, path, label):
    """Fig. 5: tau/sigma against phi with the two regression lines and the critical phi.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if runs.empty:
        return None
    mu_rs = sorted(runs.mu_r.unique())
    fig, axes = plt.subplots(1, len(mu_rs), figsize=(4.6 * len(mu_rs), 4), sharey=True, squeeze=False)
    for ax, (mu_r, g) in zip(axes[0], _panels(runs, "mu_r", mu_rs)):
        for (mu_s, gamma), s in g.groupby(["mu_s", "gamma"]):
            c = _color(mu_s)
            ax.errorbar(s.phi, s.mu_app, yerr=s.mu_app_se, fmt=MARK.get(gamma, "x"), color=c, capsize=2,
                        label=r"$\mu_s$=%g, %g 1/s" % (mu_s, gamma))
            cr = crit[np.isclose(crit.mu_s, mu_s) & np.isclose(crit.mu_r, mu_r) & np.isclose(crit.gamma, gamma)]
            if len(cr) and math.isfinite(cr.phi_c.iloc[0]):
                r = cr.iloc[0]
                x = np.linspace(s.phi.min(), s.phi.max(), 50)
                ax.plot(x, r.low_a + r.low_b * x, "-", color=c, lw=0.8)
                ax.plot(x, r.high_a + r.high_b * x, "--", color=c, lw=0.8)
                if s.phi.min() <= r.phi_c <= s.phi.max():
                    ax.axvline(r.phi_c, color=c, lw=0.6, alpha=0.6)
        ax.set_title(r"$\mu_r$ = %g" % mu_r)
        ax.set_xlabel(r"filling fraction $\phi$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel(r"apparent bulk friction $\tau/\sigma$ (-)")
    return _save(fig, path, label + "  Lines: regressions below/above the paper's split; vertical: critical phi.")


def fig6_rate_effect(runs, path, label, mu_s=0.7, mu_r=0.1):
    """Fig. 6: tau against phi at mu_s = 0.7, mu_r = 0.1 for each shear rate.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    g = runs[np.isclose(runs.mu_s, mu_s) & np.isclose(runs.mu_r, mu_r)]
    if g.empty:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for gamma, s in g.groupby("gamma"):
        ax.errorbar(s.phi, s.tau_dkn, yerr=s.tau_dkn_se, marker=MARK.get(gamma, "x"), capsize=2,
                    label=r"$\dot\gamma$ = %g 1/s (%g 1/ms)" % (gamma, gamma / 1000))
    _phi_log_axes(ax, "tau d / kn (-)", "shear-rate effect, mu_s = %g, mu_r = %g" % (mu_s, mu_r))
    return _save(fig, path, label)


def fig7_mu_i(loci, published, path, label):
    """Fig. 7: mu_i against mu_s per mu_r, one panel per shear rate, beside the paper's
    Table 5 (open symbols).

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if loci.empty:
        return None
    gammas = sorted(loci.gamma.unique())
    fig, axes = plt.subplots(1, len(gammas), figsize=(4.8 * len(gammas), 4), sharey=True, squeeze=False)
    for ax, gamma in zip(axes[0], gammas):
        g = loci[np.isclose(loci.gamma, gamma)]
        for k, (mu_r, s) in enumerate(g.groupby("mu_r")):
            ax.errorbar(s.mu_s, s.mu_i, yerr=s.mu_i_ci95, marker="o", color="C%d" % k, capsize=3,
                        label=r"this study, $\mu_r$=%g" % mu_r)
            p = published[np.isclose(published.gamma_1_s, gamma) & np.isclose(published.mu_r, mu_r)]
            if len(p):
                ax.plot(p.mu_s, p.mu_i, marker="o", mfc="none", ls=":", color="C%d" % k,
                        label=r"paper Table 5, $\mu_r$=%g" % mu_r)
        ax.axhline(REGIME_BOUNDARY_MU_I, color="0.4", lw=0.8, ls="--")
        ax.text(0.02, REGIME_BOUNDARY_MU_I + 0.002, "regime boundary %g" % REGIME_BOUNDARY_MU_I, fontsize=7,
                color="0.4", transform=ax.get_yaxis_transform())
        ax.set_title(r"$\dot\gamma$ = %g 1/s" % gamma)
        ax.set_xlabel(r"sliding friction $\mu_s$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14))    # below: the points stay clear
    axes[0][0].set_ylabel(r"internal friction $\mu_i$ (-)")
    return _save(fig, path, label + "  Error bars: 95 % CI of the slope.")


def fig7_column(col, published, path, label, gamma=100.0, n_phi_full=None, wall_share=None):
    """Fig. 7 of the campaign: mu_i against mu_s, one panel per contact law (three a row), error bars
    +- 1 SE (propagated, runtable.column), beside the paper's Table 5 at `gamma` with its own
    likely noise (+- mu_i_se_paper of the same series, where known).  A series with fewer than
    n_phi_full filling fractions is drawn apart, grey and hollow: not Table 5's estimand.
    With wall_share, Table 5's mu_r 0 curve is drawn again at wall_share x its mu_s (the
    paper's particle-wall share taken for every contact), dashed.  A panel of a reference
    reading of eq. 5, which has no mu_r 0 series of its own, has its model's whole mu_r 0
    series in grey (runtable.mu_r0_law): its rolling effect in view.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if col.empty:
        return None
    laws = sorted(col.contact_law.unique())
    ncol = min(3, len(laws))                 # three panels a row at most: each stays readable
    nrow = -(-len(laws) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.0 * ncol, 7.0 * nrow), sharey=True, squeeze=False)
    for ax in axes.flat[len(laws):]:
        ax.set_visible(False)
    for ax, law in zip(axes.flat, laws):
        g = col[col.contact_law == law]
        for k, (mu_r, s) in enumerate(g.groupby("mu_r")):
            c = "C%d" % int(round(mu_r * 10))
            s = s.sort_values("mu_s")
            part = s[s.n_phi < n_phi_full] if n_phi_full else s.iloc[:0]
            whole = s.drop(part.index)
            if len(whole):
                ax.errorbar(whole.mu_s, whole.mu_i, yerr=whole.mu_i_se, marker="o", color=c, capsize=3,
                            label=r"this study, $\mu_r$ = %g" % mu_r)
            if len(part):
                ax.errorbar(part.mu_s - 0.01, part.mu_i, yerr=part.mu_i_se, marker="s", mfc="none", ls="none",
                            color="0.55", capsize=3, label=r"$\mu_r$ = %g, series so far (%s of %d phi): not the "
                            "estimand" % (mu_r, "/".join(str(int(n)) for n in part.n_phi), n_phi_full))
            p = published[np.isclose(published.gamma_1_s, gamma) & np.isclose(published.mu_r, mu_r)]
            p = p[p.mu_s.isin(s.mu_s)] if len(s) < 3 else p
            if len(p):
                err = s.set_index("mu_s").reindex(p.mu_s).get("mu_i_se_paper")
                ax.errorbar(p.mu_s + 0.01, p.mu_i, yerr=None if err is None else err.to_numpy(), marker="o",
                            mfc="none", ls=":", color=c, capsize=2,
                            label=r"paper Table 5, $\mu_r$ = %g (bars: its likely noise)" % mu_r)
        base = mu_r0_law(law)                # a reference reading of eq. 5: its model's mu_r 0 in its panel too
        if base != law and not (g.mu_r == 0).any():
            b = col[(col.contact_law == base) & (col.mu_r == 0) & (col.n_phi >= (n_phi_full or 0))].sort_values("mu_s")
            if len(b):
                ax.errorbar(b.mu_s - 0.01, b.mu_i, yerr=b.mu_i_se, marker="o", mfc="none", color="0.45", capsize=3,
                            lw=0.8, label=r"its model's $\mu_r$ = 0 (%s)" % base)
        p0 = published[np.isclose(published.gamma_1_s, gamma) & np.isclose(published.mu_r, 0.0)].sort_values("mu_s")
        if wall_share and len(p0) and (g.mu_r == 0).any():
            ax.plot(wall_share * p0.mu_s, p0.mu_i, ls="--", color="k", lw=1.0, marker="x",
                    label=r"Table 5, $\mu_r$ = 0, at %g x its $\mu_s$ (the wall share for every contact)" % wall_share)
        ax.axhline(REGIME_BOUNDARY_MU_I, color="0.4", lw=0.8, ls="--", label="regime boundary %g" % REGIME_BOUNDARY_MU_I)
        ax.set_title("%s, %g 1/s" % (law, gamma))
        ax.set_xlim(0.0, 1.0)                # the paper's mu_s range, whatever is measured so far
        ax.set_xlabel(r"sliding friction $\mu_s$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14))    # below: the points stay clear
    for row in axes:
        row[0].set_ylabel(r"internal friction $\mu_i$ (-)")
    return _save(fig, path, label + "  Error bars: +- 1 SE.")


def fig8_overlap(runs, path, label, mu_s=0.3):
    """Fig. 8: mean overlap against mu_r and shear rate at mu_s = 0.3.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    g = runs[np.isclose(runs.mu_s, mu_s)]
    if g.empty:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for (mu_r, gamma), s in g.groupby(["mu_r", "gamma"]):
        ax.errorbar(s.phi, s.overlap_d, yerr=s.overlap_d_se, marker=MARK.get(gamma, "x"),
                    mfc="none" if gamma < 50 else None, capsize=2, label=r"$\mu_r$=%g, %g 1/s" % (mu_r, gamma))
    _phi_log_axes(ax, "mean overlap / d (-)", "particle overlap, mu_s = %g" % mu_s)
    return _save(fig, path, label)


def fig10_sim_loci(runs, loci, path, label, mu_s=0.3):
    """Fig. 10: simulated yield loci at mu_s = 0.3 (tau against sigma over phi).

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    g = runs[np.isclose(runs.mu_s, mu_s)]
    if g.empty:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for k, ((mu_r, gamma), s) in enumerate(g.groupby(["mu_r", "gamma"])):
        lc = loci[np.isclose(loci.mu_s, mu_s) & np.isclose(loci.mu_r, mu_r) & np.isclose(loci.gamma, gamma)]
        ax.errorbar(s.sigma_Pa / 1e6, s.tau_Pa / 1e6, xerr=s.sigma_se_Pa / 1e6, yerr=s.tau_se_Pa / 1e6,
                    fmt=MARK.get(gamma, "x"), color="C%d" % k, mfc="none" if gamma < 50 else None, capsize=2,
                    label=None if len(lc) else r"$\mu_r$=%g, %g 1/s: %d phi, no locus fitted" % (
                        mu_r, gamma, s.phi.nunique()))
        if len(lc):
            x = np.linspace(0, s.sigma_Pa.max(), 20)
            ax.plot(x / 1e6, (lc.tau0_Pa.iloc[0] + lc.mu_i.iloc[0] * x) / 1e6, "-", color="C%d" % k,
                    label=r"$\mu_r$=%g, %g 1/s: $\mu_i$=%.3f, $R^2$=%.3f" % (mu_r, gamma, lc.mu_i.iloc[0], lc.r2.iloc[0]))
    ax.set_xlabel(r"normal stress $\sigma$ (MPa)")
    ax.set_ylabel(r"shear stress $\tau$ (MPa)")
    ax.set_title(r"simulated yield loci, $\mu_s$ = %g" % mu_s)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, path, label)


def comparison(runs, loci, ft4_res, path, label, mu_s=0.3):
    """Simulation beside experiment, dimensionless: the yield loci scaled by the pre-shear
    normal stress (FT4) or the largest normal stress of the series (simulation), and mu_i
    simulated against mu_i measured (the paper compares C350 with its Fig. 10).

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
    for k, mat in enumerate(sorted(ft4_res.material.unique())):
        sub = ft4_res[ft4_res.material == mat]
        x = np.linspace(0, 1, 20)
        ax.plot(x, (sub.tau_c.mean() + sub.mu_i.mean() * x * sub.sigma_p.mean()) / sub.sigma_p.mean(), "-",
                color="C%d" % k, label=r"FT4 %s (steady), $\mu_i$=%.2f" % (mat, sub.mu_i.mean()))
    g = runs[np.isclose(runs.mu_s, mu_s)]
    for k, ((mu_r, gamma), s) in enumerate(g.groupby(["mu_r", "gamma"])):
        smax = s.sigma_Pa.max()
        ax.plot(s.sigma_Pa / smax, s.tau_Pa / smax, MARK.get(gamma, "x"), color="C%d" % (k + 3),
                label=r"DEM $\mu_s$=%g $\mu_r$=%g %g 1/s" % (mu_s, mu_r, gamma))
    ax.set_xlabel(r"$\sigma / \sigma_\mathrm{ref}$ (-)")
    ax.set_ylabel(r"$\tau / \sigma_\mathrm{ref}$ (-)")
    ax.set_title("yield loci, dimensionless")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    names, vals, errs, cols = [], [], [], []
    for mat in sorted(ft4_res.material.unique()):
        sub = ft4_res[ft4_res.material == mat]
        names.append("FT4 %s" % mat)
        vals.append(sub.mu_i.mean())
        errs.append(sub.mu_i.std(ddof=1))
        cols.append("C0")
    for _, r in loci.sort_values(["mu_r", "mu_s", "gamma"]).iterrows():
        names.append("DEM %g/%g/%g" % (r.mu_s, r.mu_r, r.gamma))
        vals.append(r.mu_i)
        errs.append(r.mu_i_ci95)
        cols.append("C1")
    bx.barh(range(len(vals)), vals, xerr=errs, color=cols, capsize=2)
    bx.set_yticks(range(len(vals)))
    bx.set_yticklabels(names, fontsize=7)
    bx.axvline(REGIME_BOUNDARY_MU_I, color="0.4", ls="--", lw=0.8)
    bx.set_xlabel("internal friction $\\mu_i$\n(FT4: steady state, mean $\\pm$ SD; DEM: slope $\\pm$ 95 % CI)")
    bx.set_title(r"$\mu_i$: DEM ($\mu_s$/$\mu_r$/$\dot\gamma$) against FT4")
    bx.grid(alpha=0.3, axis="x")
    return _save(fig, path, label + "  FT4 points DERIVED from the published fits.")


def fig9_boundaries(sbc, lebc, path, label, mu_s=0.5, mu_r=0.1):
    """Fig. 9: shear stress against phi in the baffled box (lid stress; one curve per H/L and
    N) beside the Lees-Edwards cell at the same friction, per shear rate.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if sbc.empty:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.3))
    for k, ((aspect, N, gamma), s) in enumerate(sbc.groupby(["aspect", "N", "gamma"])):
        ax.errorbar(s.phi, s.tau_dkn, yerr=s.tau_dkn_se, marker=MARK.get(gamma, "x"), color="C%d" % k,
                    capsize=2, label="SBC H/L=%g, N=%d, %g 1/s" % (aspect, N, gamma))
    le = lebc[np.isclose(lebc.mu_s, mu_s) & np.isclose(lebc.mu_r, mu_r)] if not lebc.empty else lebc
    for gamma, s in (le.groupby("gamma") if len(le) else []):
        ax.errorbar(s.phi, s.tau_dkn, yerr=s.tau_dkn_se, marker=MARK.get(gamma, "x"), color="k", ls="--",
                    capsize=2, label="LEBC N=%d, %g 1/s" % (s.N.iloc[0], gamma))
    _phi_log_axes(ax, "tau d / kn (-)", "boundaries and system size, mu_s = %g, mu_r = %g" % (mu_s, mu_r), 7)
    return _save(fig, path, label + ("" if len(le) else "  No Lees-Edwards runs at this friction in this profile."))


def shear_test_locus(res, points, material, level, which, path, source):
    """One material and consolidation level: each replicate's prorated shear points, the
    shown replicate's (the first) yield locus drawn up to its pre-shear point, its MPS
    circle (or the end-point fallback's, named), UYS circle, effective locus, the tangent
    points marked, and an inset on the UYS circle; axes from the data.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    sub = res[(res.material == material) & (res.level == level) & (res.which == which)]
    if sub.empty:
        return None
    col = "tau_incipient" if which == "incipient" else "tau_steady"
    fig, ax = plt.subplots(figsize=(8.0, 5.4))
    shown = sub.replicate.min()
    for _, r in sub.iterrows():
        g = points[(points.material == material) & (points.level == level) & (points.replicate == r.replicate)]
        tau = yl.prorate(g[col].to_numpy(), g["tau_pre"].to_numpy(), r.prorating)
        main = r.replicate == shown
        ax.plot(g["sigma"], tau, "o", color="C0", alpha=1.0 if main else 0.3, ms=5,
                label=("shear points, replicate %d (shown)" % r.replicate) if main else
                ("other replicates" if r.replicate == sub.replicate[sub.replicate != shown].min() else None))
    r = sub[sub.replicate == shown].iloc[0]
    ax.plot(r.sigma_p, r.tau_p, "D", color="C3", ms=6, label=r"pre-shear point ($\sigma_{pre}$, $\tau_{pre}$)")
    x = np.linspace(0, r.sigma_p, 100)
    ax.plot(x, r.tau_c + r.mu_i * x, "-", color="C0",
            label=r"yield locus: $\tau_c$ = %.3g kPa, $\mu_i$ = %.3f ($\varphi_{lin}$ = %.1f°)" % (r.tau_c, r.mu_i, r.phi_lin_deg))
    t = np.linspace(0, np.pi, 200)
    fb = r.mps_method != "tangent"
    ax.plot(r.mps_centre + r.mps_radius * np.cos(t), r.mps_radius * np.sin(t), "-", color="C1",
            label=(r"MPS circle, END-POINT FALLBACK: tangent at $\sigma_{pre}$, misses the pre-shear point; "
                   r"$\sigma_1$ = %.3g kPa" % r.sigma1) if fb else r"MPS circle: $\sigma_1$ = %.3g kPa" % r.sigma1)
    ax.plot(r.tangent_sigma, r.tangent_tau, "x", color="C1", ms=8, mew=2, label="tangent points")
    if r.sigma_c > 0:
        ax.plot(r.sigma_c / 2 * (1 + np.cos(t)), r.sigma_c / 2 * np.sin(t), "-", color="C2",
                label=r"UYS circle: $\sigma_c$ = %.3g kPa, ffc = %.3g" % (r.sigma_c, r.ffc))
        phi = math.atan(r.mu_i)
        xs, ys = r.sigma_c / 2 * (1 - math.sin(phi)), r.sigma_c / 2 * math.cos(phi)
        ax.plot(xs, ys, "x", color="C2", ms=8, mew=2)
    xe = np.linspace(0, r.mps_centre + r.mps_radius, 50)
    ax.plot(xe, r.mu_e * xe, "--", color="0.3", label=r"effective locus: $\varphi_e$ = %.1f°" % r.phi_e_deg)
    top = max(r.mps_radius, float(np.nanmax(points[col]))) * 1.15
    ax.set_xlim(0, 1.05 * (r.mps_centre + r.mps_radius))
    ax.set_ylim(0, top)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(r"normal stress $\sigma$ (kPa)")
    ax.set_ylabel(r"shear stress $\tau$ (kPa)")
    ax.set_title("%s, consolidation level %s, %s" % (material, level, which))
    ax.grid(alpha=0.3)
    if r.sigma_c > 0:
        ins = ax.inset_axes([0.03, 0.58, 0.26, 0.38])
        ins.plot(r.sigma_c / 2 * (1 + np.cos(t)), r.sigma_c / 2 * np.sin(t), "-", color="C2")
        xx = np.linspace(0, 1.2 * r.sigma_c, 20)
        ins.plot(xx, r.tau_c + r.mu_i * xx, "-", color="C0")
        ins.set_xlim(0, 1.15 * r.sigma_c)
        ins.set_ylim(0, 0.75 * r.sigma_c)
        ins.set_title("UYS circle (zoom)", fontsize=7)
        ins.tick_params(labelsize=6)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    return _save(fig, path, "Data: %s. Prorating: %s." % (source, r.prorating))


def flow_function(summary, path, source, rst=None):
    """The flow function: sigma_c against sigma_1 per material over its consolidation
    levels (error bars: SD over replicates where there are some, else the fit's SE), with
    the ffc = 1, 2, 4, 10 lines and the Jenike/Schulze class regions.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    fig, ax = plt.subplots(figsize=(7.4, 4.8))
    pts = []
    if summary is not None and len(summary):
        for k, ((mat, which), g) in enumerate(summary.groupby(["material", "which"])):
            g = g.sort_values("sigma1")
            xerr = np.where(np.isfinite(g.sigma1_sd), g.sigma1_sd, g.sigma1_se_fit)
            yerr = np.where(np.isfinite(g.sigma_c_sd), g.sigma_c_sd, g.sigma_c_se_fit)
            ax.errorbar(g.sigma1, g.sigma_c, xerr=xerr, yerr=yerr, marker="o" if which == "steady" else "^",
                        color="C%d" % (k % 10), capsize=2, label="%s (%s)" % (mat, which))
            pts += list(zip(g.sigma1, g.sigma_c))
    if rst is not None and len(rst):
        for k, (mat, g) in enumerate(rst.groupby("material")):
            g = g.sort_values("sigma_1_instrument")
            ax.plot(g.sigma_1_instrument, g.sigma_c_instrument, "s", mfc="none", color="C%d" % (k % 10),
                    label="%s (RST table)" % mat)
            ax.plot(g.sigma_1, g.sigma_c, "+", color="C%d" % (k % 10), label="%s (recomputed)" % mat)
            pts += list(zip(g.sigma_1, g.sigma_c))
    if not pts:
        plt.close(fig)
        return None
    xmax = 1.15 * max(p[0] for p in pts)
    ymax = 1.25 * max(max(p[1] for p in pts), xmax / 10)
    _flow_regions(ax, xmax, ymax)
    ax.set_xlim(0, xmax)
    ax.set_ylim(0, ymax)
    ax.set_xlabel(r"major principal stress $\sigma_1$ (kPa)")
    ax.set_ylabel(r"unconfined yield strength $\sigma_c$ (kPa)")
    ax.set_title("flow function")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return _save(fig, path, "Data: %s. Classes (Jenike, Schulze): ffc < 1 not flowing, 1-2 very cohesive, 2-4 cohesive,"
                            " 4-10 easy-flowing, > 10 free-flowing." % source)


def _flow_regions(ax, xmax, ymax):
    """The Jenike/Schulze classes (yieldlocus.FLOW_CLASSES) as shaded wedges between the
    lines sigma_c = sigma_1 / ffc, each named inside its wedge, from red (not flowing) to
    green (free-flowing)."""
    x = np.array([0.0, xmax])
    colours = ["#d73027", "#fc8d59", "#fee08b", "#d9ef8b", "#91cf60"]
    lower_ffc = [0.0] + [u for u, _ in yl.FLOW_CLASSES[:-1]]
    for (upper, name), lower, colour in zip(yl.FLOW_CLASSES, lower_ffc, colours):
        top = x / lower if lower > 0 else np.full(2, ymax * 10)
        bottom = x / upper if math.isfinite(upper) else np.zeros(2)
        ax.fill_between(x, np.minimum(top, ymax * 10), bottom, color=colour, alpha=0.13, lw=0)
        if math.isfinite(upper):
            ax.plot(x, x / upper, ":", color="0.4", lw=0.9)
        # the name on the wedge's middle ray (sigma_1 / sigma_c = mid), near the top edge
        # where that ray leaves through it, else near the right edge
        mid = (math.sqrt(lower * upper) if lower > 0 and math.isfinite(upper)
               else (0.5 * upper if lower == 0 else 2.0 * lower))
        xl = min(0.9 * ymax * mid, 0.9 * xmax)
        span = ("ffc < %g" % upper if lower == 0 else "ffc > %g" % lower if not math.isfinite(upper)
                else "ffc %g-%g" % (lower, upper))
        ax.text(xl, xl / mid, "%s\n(%s)" % (name, span), fontsize=7, color="0.25",
                ha="center" if xl < 0.9 * xmax else "right", va="center", linespacing=1.0)


def calibration_map(points, shape, post, region, gp, col, target, path, label):
    """The posterior over (mu_s, mu_r), its 95 % region, the surrogate's mu_i contours with
    the target's, and the simulated series as points.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    S, R = points[:, 0].reshape(shape), points[:, 1].reshape(shape)
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    im = ax.pcolormesh(S, R, post.reshape(shape), shading="auto", cmap="Blues")
    fig.colorbar(im, ax=ax, label="posterior (per grid cell)")
    ax.contour(S, R, region.reshape(shape).astype(float), levels=[0.5], colors="C3", linewidths=1.2)
    m, _ = gp.predict(points)
    cs = ax.contour(S, R, m.reshape(shape), levels=8, colors="0.4", linewidths=0.6)
    ax.clabel(cs, fontsize=6, fmt="%.3f")
    reachable = m.min() <= target[0] <= m.max()
    if reachable:
        ax.contour(S, R, m.reshape(shape), levels=[target[0]], colors="C1", linewidths=1.5, linestyles="--")
    ax.plot(col.mu_s, col.mu_r, "ko", ms=5, label="simulated series")
    ax.plot([], [], "-", color="C3", label="95 % credible region")
    ax.plot([], [], "--", color="C1", label=r"target $\mu_i$ = %.3f%s" % (
        target[0], "" if reachable else " (out of reach: above every simulated value)"
        if target[0] > m.max() else " (out of reach: below every simulated value)"))
    ax.set_xlabel(r"sliding friction $\mu_s$")
    ax.set_ylabel(r"rolling friction $\mu_r$")
    ax.legend(fontsize=7, loc="upper left")
    return _save(fig, path, label + "  Grey: the surrogate's mu_i.")


def readings_side_by_side(rows, paper, path, label):
    """The readings of eq. 5 against Table 5: each reading's mu_i at mu_r 0.1 (filled, +- 1 SE)
    and the mu_r 0 of its own model (open, grey), an arrow between them (the rolling effect),
    one row a reading, grouped by setting; Table 5's mu_i at mu_r 0.1 as a line, with behind each
    row a band of the paper's likely noise for that row's estimand (paper_se), its mu_r 0
    value dashed (the paper's rolling effect is the distance).

    Parameters
    ----------
    rows : DataFrame
        attribution_report.readings_figure_rows.
    paper : (float, float)
        Table 5's mu_i at mu_r 0.1 and at mu_r 0.
    path, label : str

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if rows is None or rows.empty:
        return None
    groups = list(dict.fromkeys(rows.group))
    fig, ax = plt.subplots(figsize=(7.6, 0.42 * len(rows) + 0.5 * len(groups) + 1.6))
    ax.axvline(paper[0], color="k", lw=1.6, label=r"Table 5, $\mu_r$ = 0.1 (band: its likely noise for the row's estimand)")
    ax.axvline(paper[1], color="k", lw=1.0, ls="--", label=r"Table 5, $\mu_r$ = 0")
    y, ticks, names = 0.0, [], []
    for c, grp in enumerate(groups):
        g = rows[rows.group == grp]
        for r in g.itertuples():
            if np.isfinite(r.paper_se):
                ax.fill_betweenx([y + 0.5, y - 0.5], paper[0] - r.paper_se, paper[0] + r.paper_se, color="0.85",
                                 zorder=0, lw=0)
            if np.isfinite(r.mu_i_r0):
                ax.annotate("", xy=(r.mu_i, y), xytext=(r.mu_i_r0, y),
                            arrowprops=dict(arrowstyle="->", color="0.6", lw=1.0))
                ax.errorbar(r.mu_i_r0, y, xerr=r.mu_i_r0_se if np.isfinite(r.mu_i_r0_se) else None, fmt="o",
                            mfc="none", color="0.5", capsize=2, ms=5)
            ax.errorbar(r.mu_i, y, xerr=r.mu_i_se, fmt="o", color=("C0", "C1", "C3", "C2", "C4")[c % 5], capsize=3, ms=6,
                        label=grp if r.Index == g.index[0] else None)
            ticks.append(y)
            names.append(r.label)
            y -= 1.0
        y -= 0.6
    ax.errorbar([], [], xerr=[], fmt="o", mfc="none", color="0.5", label=r"its own model at $\mu_r$ = 0")
    ax.set_yticks(ticks)
    ax.set_yticklabels(names, fontsize=8)
    ax.set_xlabel(r"internal friction $\mu_i$ (-)")
    ax.set_title(r"The readings of eq. 5 at $\mu_r$ = 0.1 against Table 5")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    return _save(fig, path, label + "  Error bars: +- 1 SE; the arrow is each reading's rolling effect within its "
                 "own model, to be set beside the distance between Table 5's two lines.")


def rolling_by_sigma_column(rows, published, path, label, gamma=100.0, mu_r=0.1):
    """Table 5's mu_r 0 and mu_r columns against mu_s beside each law's whole series at mu_r
    (attribution_report.rolling_by_sigma), one panel a reading of sigma: filled, the series at
    mu_r; hollow, its model's mu_r 0 (effect_from), joined by the rolling effect; one colour a
    law; error bars +- 1 SE; Table 5 in black (solid: mu_r, dashed: mu_r 0).

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if rows is None or not len(rows):
        return None
    readings = sorted(dict.fromkeys(rows.sigma), key=lambda n: n != "tau/s_zz")    # the project's first
    laws = sorted(set(rows.contact_law))
    fig, axes = plt.subplots(1, len(readings), figsize=(5.2 * len(readings), 5.0), sharey=True, squeeze=False)
    p = published[np.isclose(published.gamma_1_s, gamma)]
    for ax, name in zip(axes[0], readings):
        for m, ls, text in ((mu_r, "-", r"$\mu_r$ = %g" % mu_r), (0.0, "--", r"$\mu_r$ = 0")):
            t = p[np.isclose(p.mu_r, m)].sort_values("mu_s")
            ax.plot(t.mu_s, t.mu_i, "k" + ls, marker="D", ms=4, lw=1.6, label="paper Table 5, %s" % text)
        for c, law in enumerate(laws):
            g = rows[(rows.sigma == name) & (rows.contact_law == law)].sort_values("mu_s")
            x = g.mu_s + 0.012 * (c - (len(laws) - 1) / 2.0)
            ax.errorbar(x, g.mu_i, yerr=g.mu_i_se, color="C%d" % c, marker="o", ls="none", capsize=2,
                        label="%s, %s" % (law, r"$\mu_r$ = %g" % mu_r))
            ax.errorbar(x, g.mu_i_r0, yerr=g.mu_i_r0_se, color="C%d" % c, marker="o", mfc="none", ls="none",
                        capsize=2, label="its mu_r 0 (%s)" % ", ".join(sorted(set(g.effect_from.dropna()))))
            ax.vlines(x, g.mu_i_r0, g.mu_i, color="C%d" % c, lw=0.8, alpha=0.6)
        ax.set_xlim(0.0, 1.0)
        ax.set_xlabel(r"sliding friction $\mu_s$")
        ax.set_title(r"$\sigma$ read as %s" % name.split("/", 1)[-1])
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(r"internal friction $\mu_i$ (-)")
    axes[0][0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.16), ncol=2, handlelength=3)
    return _save(fig, path, label + "  Error bars: +- 1 SE (propagated from the seed-scaled points).")


def stress_readings_column(series, published, path, label, gamma=100.0):
    """Table 5's mu_r 0 column against mu_s beside each law's whole series under each reading
    of sigma (attribution_report.stress_reading_gap's series): one colour a law, the readings
    as marker and line style (filled and solid: the first reading given, the project's s_zz),
    error bars +- 1 SE; Table 5 in black.

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if series is None or series.empty:
        return None
    styles = [("o", "-", None), ("s", "--", "none"), ("^", ":", "none")]
    readings = list(dict.fromkeys(series.reading))
    fig, ax = plt.subplots(figsize=(7.0, 5.6))
    p = published[np.isclose(published.gamma_1_s, gamma) & np.isclose(published.mu_r, 0.0)].sort_values("mu_s")
    ax.plot(p.mu_s, p.mu_i, "k-", marker="D", lw=2.0, label=r"paper Table 5, $\mu_r$ = 0, %g 1/s" % gamma)
    for c, (law, g) in enumerate(series.groupby("contact_law", sort=True)):
        for k, name in enumerate(readings):
            s = g[g.reading == name].sort_values("mu_s")
            marker, ls, mfc = styles[k % len(styles)]
            if len(s):
                ax.errorbar(s.mu_s + 0.006 * (k - 0.5), s.mu_i, yerr=s.mu_i_se, color="C%d" % c, marker=marker,
                            ls=ls, mfc=mfc, capsize=2, label="%s, %s" % (law, name))
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel(r"sliding friction $\mu_s$")
    ax.set_ylabel(r"internal friction $\mu_i$ (-)")
    ax.set_title(r"$\mu_r$ = 0: Table 5 and each law under each reading of $\sigma$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    return _save(fig, path, label + "  Error bars: +- 1 SE (propagated from the seed-scaled points).")


def fluctuations(fluct, path, label):
    """How tau/sigma fluctuates in the jammed runs, law by law over mu_s (campaign_report.
    fluctuations): left, the blocks' robust SD of tau/sigma; right, the series' seed scatter
    factor max(k2_tau, k2_sigma) (1: the seeds scatter as their runs' own SEs say); a filled
    marker where a run of the series slips, an open one where none does.

    Parameters
    ----------
    fluct : DataFrame
        campaign_report.fluctuations.
    path, label : str

    Returns
    -------
    str or None
        The figure's path; None when there is nothing to draw.
    """
    if fluct is None or not len(fluct):
        return None
    fig, (a, b) = plt.subplots(1, 2, figsize=(10.0, 4.2))
    for c, ((law, mu_r), g) in enumerate(fluct.sort_values("mu_s").groupby(["contact_law", "mu_r"])):
        color, name = "C%d" % (c % 10), r"%s, $\mu_r$ = %g" % (law, mu_r)
        k2 = np.fmax(g.k2_tau.to_numpy(float), g.k2_sigma.to_numpy(float))
        for ax, y in ((a, g.block_rsd.to_numpy(float)), (b, k2)):
            ax.plot(g.mu_s, y, "-", color=color, lw=1.0, alpha=0.7, label=name if ax is a else None)
            slips = g.runs_slipping.to_numpy(float) > 0
            ax.plot(g.mu_s[slips], y[slips], "o", color=color, ms=7)
            ax.plot(g.mu_s[~slips], y[~slips], "o", mfc="white", color=color, ms=6)
    a.set_xlabel(r"$\mu_s$")
    a.set_ylabel(r"robust SD of $\tau/\sigma$ over blocks of 0.25 strain")
    a.set_ylim(bottom=0)
    a.plot([], [], "o", color="0.4", label="a run of the series slips")
    a.plot([], [], "o", mfc="white", color="0.4", label="none slips")
    a.legend(fontsize=7)
    b.set_xlabel(r"$\mu_s$")
    b.set_ylabel(r"seed scatter factor max($k^2_\tau$, $k^2_\sigma$)")
    b.set_yscale("log")
    b.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    b.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    b.set_yticks([1, 2, 3, 5, 10, 20])
    b.axhline(1.0, color="k", lw=0.8, ls=":")
    fig.suptitle(r"How $\tau/\sigma$ fluctuates in the jammed runs ($\phi \geq$ 0.60)", fontsize=10)
    return _save(fig, path, label)
