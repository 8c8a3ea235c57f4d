"""Contact-law fidelity (issue 3): each runnable YADE law against LAMMPS with the paper-like model.

    /usr/bin/python3 studies/lawcompare.py tables results/lawcompare     # yade, lammps, sbc tables
    /usr/bin/python3 studies/lawcompare.py analyse results/lawcompare [--reference-out studies/reference]

`make law-comparison` runs both tables through yade-batch (resumable: complete lines are
skipped) and then the analysis.

Cases: mu_s in {0.3, 0.5, 0.9} x mu_r in {0, 0.1} x phi in {0.58, 0.60, 0.62} at gamma =
100 1/s, N = 500, dt = tc/25, sheared to gamma*t = 3, averaged over 1..3 (SETTINGS; every
law at the same settings, so the comparison is of laws, not of resolutions).
Laws per case (LAWS_OF):
* lammps      the reference: LAMMPS pair_style granular, the paper-like model
              (yade_scripts/lammps_shear.py), started from the same YADE packing;
* cohfrict    every case (with its elastic-plastic rolling where mu_r > 0);
* frictvisco  mu_r = 0 only (it has no rolling resistance);
* viscel_fixed, viscel (stock, accept_lebc_defect=1)  mu_s = 0.5, mu_r = 0: ViscElPhys has
              no rolling law the project offers (its viscous mR within the stability bound is
              some 40 times weaker than eq. 5, docs/CONTACT_LAWS.md), and the corrected law is
              a Python loop, so a few cases show the defect and that the correction removes it.

The baffled box (sbc_shear.py, H/L = 1, N = 500, the same settings), where the velocity
gradient is zero and stock ViscElPhys is valid: viscel (the paper's springs and dashpots) is
the reference there, against frictvisco and cohfrict, at mu_r = 0 (ViscElPhys has no rolling
law): mu_s in {0.3, 0.5, 0.9} at phi = 0.60 and phi in {0.58, 0.62} at mu_s = 0.5 (SBC_CASES).
This measures the effect of the dashpots without the boundary question.
"""
import argparse
import datetime
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import pandas as pd  # noqa: E402

import parameters as P  # noqa: E402
import profiles  # noqa: E402
from granshear_analysis import cli, lawcompare as lc  # noqa: E402
from granshear_analysis import results  # noqa: E402
from granshear_analysis.files import save_figure, write_atomic, write_csv  # noqa: E402
from granshear_analysis.frontier import table_markdown  # noqa: E402

MU_S, MU_R, PHI = (0.3, 0.5, 0.9), (0.0, 0.1), (0.58, 0.60, 0.62)
SETTINGS = dict(N=500, gamma=100.0, dt_frac=1.0 / 25.0, strain_end=3.0, window_start=1.0, window_end=3.0,
                sample_strain=0.01, seed=1)
REFERENCE = "lammps"
SBC_CASES = [(0.3, 0.60), (0.5, 0.60), (0.9, 0.60), (0.5, 0.58), (0.5, 0.62)]
SBC_LAWS = ("viscel", "frictvisco", "cohfrict")
SBC_REFERENCE = "viscel"


def laws_of(mu_s, mu_r):
    """[(law name in the table, parameter overrides)] run for one case.

    Returns
    -------
    list of (str, dict)
    """
    out = [("lammps", {}), ("cohfrict", dict(contact_law="cohfrict"))]
    if mu_r == 0:
        out.append(("frictvisco", dict(contact_law="frictvisco")))
        if mu_s == 0.5:
            out += [("viscel_fixed", dict(contact_law="viscel_fixed")),
                    ("viscel", dict(contact_law="viscel", accept_lebc_defect=1))]
    return out


def lines():
    """[(table, description, params)]: table 'yade' (lebc_shear.py), 'lammps' (lammps_shear.py)
    or 'sbc' (sbc_shear.py).

    Returns
    -------
    list of (str, str, dict)
    """
    out = []
    for mu_s, phi in SBC_CASES:
        for law in SBC_LAWS:
            p = dict(SETTINGS, mu_s=mu_s, mu_r=0.0, phi=phi, contact_law=law, aspect=1.0)
            P.validate(p, "sbc")
            out.append(("sbc", "sbc_%s_mus%g_mur0_phi%.2f" % (law, mu_s, phi), p))
    for mu_r in MU_R:
        for mu_s in MU_S:
            for phi in PHI:
                for law, over in laws_of(mu_s, mu_r):
                    p = dict(SETTINGS, mu_s=mu_s, mu_r=mu_r, phi=phi, **over)
                    P.validate(p)
                    desc = "%s_mus%g_mur%g_phi%.2f" % (law, mu_s, mu_r, phi)
                    out.append(("lammps" if law == "lammps" else "yade", desc, p))
    return out


def write_tables(folder):
    """The three study tables of the comparison (yade.table, lammps.table, sbc.table) in `folder`.

    Returns
    -------
    None
    """
    os.makedirs(folder, exist_ok=True)
    rows = lines()
    for table in ("yade", "lammps", "sbc"):
        cols = sorted(set().union(*(p.keys() for t, _, p in rows if t == table)))
        path = os.path.join(folder, table + ".table")
        # a column some lines leave out takes its default there
        mine = [(desc, dict(P.DEFAULTS, **p)) for t, desc, p in rows if t == table]
        profiles.write_lines(path, [p for _, p in mine], cols,
                             "granshear contact-law comparison (studies/lawcompare.py), %s scene" % table,
                             names=[d for d, _ in mine])
        print("wrote %s" % path)


def collect(folder):
    """The tidy table of the complete runs: case, law, quantities, cost, provenance.

    Returns
    -------
    DataFrame
    """
    rows = []
    for desc, r in results.complete(folder):
        p = r["params"]
        law = "lammps" if r["scene"] == "lammps_shear" else p["contact_law"]
        rows.append(dict(box=r["scene"] == "sbc_shear", mu_s=p["mu_s"], mu_r=p["mu_r"], phi=p["phi"], law=law, run=desc,
                         wall_s=r["cost"]["wall_s"], yade=r["provenance"]["yade_version"],
                         git=r["provenance"]["git_revision"], lammps=r["derived"].get("lammps_version", ""),
                         **lc.quantities(r)))
    return pd.DataFrame(rows)


def analyse(folder, reference_out=None):
    """The comparison's tables and figure from the complete runs of `folder`: deviations from LAMMPS per case and law, their summary, lawcompare.md (and into reference_out, to commit).

    Returns
    -------
    int
        The exit code (1: no complete runs, or no LAMMPS reference).
    """
    allruns = collect(folder)
    if allruns.empty or not (allruns.law == REFERENCE).any():
        print("granshear: no complete reference (LAMMPS) runs in %s yet" % folder)
        return 1
    runs, box = allruns[~allruns.box], allruns[allruns.box]
    dev = lc.deviations(runs, REFERENCE)
    if dev.empty:
        print("granshear: no YADE runs with a LAMMPS reference of the same case in %s yet" % folder)
        return 1
    summ = lc.summary(dev, by=("law", "mu_r"))
    default0 = lc.pick_default(summ[summ.mu_r == 0], ("frictvisco", "cohfrict"))
    default1 = lc.pick_default(summ[summ.mu_r > 0], ("cohfrict",))
    stamp = datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC")
    versions = (sorted(set(allruns.yade)), sorted(set(v for v in allruns.lammps if v)),
                sorted(set(g[:10] + ("+dirty" if g.endswith("+dirty") else "") for g in allruns.git)))
    md = ["# Contact-law fidelity: YADE laws against LAMMPS with the paper-like model", "",
          "Measured by `make law-comparison` (studies/lawcompare.py), %s, on this machine (2 vCPU), from %d"
          " complete runs in %s.  YADE %s; %s; git revisions %s (the runs' own records: results/lawcompare/*.json)." % (stamp, len(allruns), folder, ", ".join(versions[0]),
                                                            ", ".join(versions[1]), ", ".join(versions[2])),
          "Settings of every run: %s.  Reference: LAMMPS pair_style granular (hooke + normal dashpot,"
          " linear_history with the tangential dashpot, total normal force clipped at 0, rolling sds with"
          " the eq. 5 cap) from the same YADE packing.  diff = law - LAMMPS; z = diff / sqrt(se^2 +"
          " se_ref^2); standard errors are block-averaged." % ", ".join("%s=%g" % kv for kv in SETTINGS.items()),
          "", "## Per law (over its cases)", "",
          "Per quantity: `_median_rel` the median over the cases of (law - LAMMPS) / LAMMPS (the median,"
          " because below jamming the reference stress is near zero and relative deviations blow up),"
          " `_max_abs_z` the largest deviation in combined SEs, `_chi2_per_case` the mean of z^2 (about 1"
          " when the deviations are noise only).  Quantities: mu_app = tau/sigma, sigma_dkn = sigma d/kn,"
          " overlap_mean_d = the mean overlap over d, Z = the coordination number.", "",
          table_markdown(summ, ["law", "mu_r", "cases"] + [c for q in lc.QUANTITIES for c in
                                                           (q + "_median_rel", q + "_max_abs_z", q + "_chi2_per_case")]),
          "", "Default chosen from this table (smallest chi2 per case of tau/sigma): mu_r = 0: **%s**;"
          " mu_r > 0: **%s**." % (default0, default1), "", "## Every case", "",
          table_markdown(dev.sort_values(["mu_r", "mu_s", "phi", "law"]),
                         ["mu_s", "mu_r", "phi", "law", "mu_app", "mu_app_ref", "mu_app_diff", "mu_app_se_comb",
                          "mu_app_z", "sigma_dkn_rel", "sigma_dkn_z", "overlap_mean_d_rel", "Z_diff", "Z_z"]),
          "", "## The runs", "",
          table_markdown(runs.sort_values(["mu_r", "mu_s", "phi", "law"]),
                         ["mu_s", "mu_r", "phi", "law", "mu_app", "mu_app_se", "sigma_dkn", "sigma_dkn_se",
                          "overlap_mean_d", "Z", "wall_s"]), ""]
    if (box.law == SBC_REFERENCE).any():
        bdev = lc.deviations(box, SBC_REFERENCE)
        bsumm = lc.summary(bdev) if not bdev.empty else bdev
        md += ["## The baffled box: frictvisco and cohfrict against stock ViscElPhys (valid there)", "",
               "Velocity gradient zero, so ViscElPhys (the paper's springs and both dashpots) is right here;"
               " mu_r = 0; H/L = 1, N = 500, the same settings; the central-region contact stress.", "",
               table_markdown(bsumm, ["law", "cases"] + [c for q in lc.QUANTITIES for c in
                                                         (q + "_median_rel", q + "_max_abs_z", q + "_chi2_per_case")])
               if not bsumm.empty else "(no comparable runs yet)", "",
               table_markdown(bdev.sort_values(["mu_s", "phi", "law"]),
                              ["mu_s", "phi", "law", "mu_app", "mu_app_ref", "mu_app_diff", "mu_app_se_comb",
                               "mu_app_z", "sigma_dkn_rel", "sigma_dkn_z", "Z_diff", "Z_z"]) if not bdev.empty else "",
               ""]
    out = os.path.join(folder, "report")
    for d in [out] + ([reference_out] if reference_out else []):
        os.makedirs(d, exist_ok=True)
        write_csv(allruns, os.path.join(d, "lawcompare_runs.csv"))
        write_csv(dev, os.path.join(d, "lawcompare_deviations.csv"))
        write_csv(summ, os.path.join(d, "lawcompare_summary.csv"))
        write_atomic(os.path.join(d, "lawcompare.md"), "\n".join(md))
    plot(runs, dev, os.path.join(out, "lawcompare.png"))
    print("\n".join(md[:12]))
    return 0


def plot(runs, dev, path):
    """tau/sigma of every case and law with its standard error (top) and each law's
    deviation from LAMMPS in combined SEs (bottom).

    Returns
    -------
    None
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = runs[["mu_r", "mu_s", "phi"]].drop_duplicates().sort_values(["mu_r", "mu_s", "phi"]).reset_index(drop=True)
    pos = {tuple(r): k for k, r in cases.iterrows()}
    laws = [REFERENCE] + sorted(set(runs.law) - {REFERENCE})
    fig, (ax, az) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for j, law in enumerate(laws):
        g = runs[runs.law == law]
        x = [pos[(r.mu_r, r.mu_s, r.phi)] + 0.12 * (j - len(laws) / 2) for r in g.itertuples()]
        ax.errorbar(x, g.mu_app, yerr=g.mu_app_se, fmt="o" if law == REFERENCE else ".", ms=6 if law == REFERENCE else 5,
                    capsize=2, label=law, color="k" if law == REFERENCE else "C%d" % j)
        d = dev[dev.law == law]
        if len(d):
            xd = [pos[(r.mu_r, r.mu_s, r.phi)] + 0.12 * (j - len(laws) / 2) for r in d.itertuples()]
            az.plot(xd, d.mu_app_z, "o", color="C%d" % j, label=law)
    for a in (ax, az):
        a.grid(alpha=0.3)
    az.axhspan(-2, 2, color="0.9", zorder=0)
    az.set_ylabel("(law - LAMMPS) / SE")
    ax.set_ylabel("tau / sigma")
    ax.set_title("contact laws against LAMMPS with the paper-like model (N = %d, %g 1/s)" % (SETTINGS["N"], SETTINGS["gamma"]))
    ax.legend(fontsize=8, ncol=3)
    az.set_xticks(range(len(cases)))
    az.set_xticklabels(["mu_r %g\nmu_s %g\nphi %.2f" % tuple(r) for r in cases.itertuples(index=False)], fontsize=6)
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def main(argv=None):
    """The comparison's CLI: tables, analyse.

    Returns
    -------
    int
        The exit code.
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("tables")
    t.add_argument("folder")
    a_ = sub.add_parser("analyse")
    a_.add_argument("folder")
    a_.add_argument("--reference-out", default=None)
    a = ap.parse_args(argv)
    if a.cmd == "tables":
        write_tables(a.folder)
        return 0
    return analyse(a.folder, a.reference_out)


if __name__ == "__main__":
    cli.run(main)
