"""FT4 shear-test analysis over the tidy point table (ft4_io): one yield locus per material
and replicate, then the replicate statistics in the layout of the paper's Tables 2 and 3.

The construction follows section 2.2.2 of Persson & Frenning (2013): prorated shear
stresses (eq. 1, EFCE 1989) by default; the linear yield locus through the shear points;
the large (MPS) circle through the pre-shear point (sigma_pre, mean tau_pre) tangent to the
locus; the effective yield locus through the origin tangent to that circle.
"""
import pandas as pd

from . import yieldlocus as yl

WHICH = {"incipient": "tau_incipient", "steady": "tau_steady"}
TABLE_OF = {"incipient": 2, "steady": 3}


LOCI = ("linear", "warren-spring")


def analyse_replicates(points, which="incipient", prorating="efce", fallback="end-point", locus="linear"):
    """The yield locus of each replicate of the paper's FT4 data.

    Parameters
    ----------
    points : DataFrame
        Tidy shear points (ft4_io.read_points), kPa.
    which : {'incipient', 'steady'}
    prorating : str
    fallback : {'end-point', 'raise'}
    locus : {'linear', 'warren-spring'}

    Returns
    -------
    DataFrame
        One row per (material, replicate): analyse_locus's values (or, with
        locus='warren-spring', analyse_warren_spring's), kPa.
    """
    if which not in WHICH:
        raise ValueError("which=%r: allowed %s" % (which, ", ".join(WHICH)))
    if locus not in LOCI:
        raise ValueError("locus=%r: allowed %s" % (locus, ", ".join(LOCI)))
    rows = []
    for (mat, rep), g in points.groupby(["material", "replicate"], sort=True):
        tau = yl.prorate(g[WHICH[which]].to_numpy(), g["tau_pre"].to_numpy(), prorating)
        args = (g["sigma"].to_numpy(), tau, float(g["sigma_pre"].mean()), float(g["tau_pre"].mean()))
        res = yl.analyse_locus(*args, fallback).as_dict() if locus == "linear" else yl.analyse_warren_spring(*args)
        if locus != "linear":
            res["mu_i"] = yl.fit_linear(args[0], args[1]).mu_i      # the linearised slope, for reference
        res.update({"material": mat, "replicate": int(rep), "which": which, "prorating": prorating,
                    "locus": locus})
        rows.append(res)
    return pd.DataFrame(rows)


def replicate_stats(results, columns=("tau_c", "mu_i", "mu_e", "sigma_c", "sigma1", "ffc")):
    """Mean and standard deviation (ddof 1) over the replicates of each material.

    Parameters
    ----------
    results : DataFrame
        analyse_replicates's rows.
    columns : tuple of str

    Returns
    -------
    DataFrame
        Per material: <column>_mean, <column>_std and <column>_n.
    """
    agg = results.groupby("material")[list(columns)].agg(["mean", "std", "count"])
    agg.columns = ["%s_%s" % (c, s if s != "count" else "n") for c, s in agg.columns]
    return agg.reset_index()


def paper_table(stats, which):
    """The layout of the paper's Table 2 (incipient) or 3 (steady): 'mean (sd)' to two decimals.

    Parameters
    ----------
    stats : DataFrame
        replicate_stats's table.
    which : {'incipient', 'steady'}

    Returns
    -------
    DataFrame
    """
    f = lambda m, s: "%.2f (%.2f)" % (m, s)
    return pd.DataFrame({"Material": stats["material"],
                         "tau_c (kPa)": [f(m, s) for m, s in zip(stats["tau_c_mean"], stats["tau_c_std"])],
                         "mu_i (-)": [f(m, s) for m, s in zip(stats["mu_i_mean"], stats["mu_i_std"])],
                         "mu_e (-)": [f(m, s) for m, s in zip(stats["mu_e_mean"], stats["mu_e_std"])]})


def read_published(path):
    """The published Tables 2 and 3 (data/ft4/published_tables.csv).

    Parameters
    ----------
    path : str

    Returns
    -------
    DataFrame
    """
    return pd.read_csv(path, comment="#")
