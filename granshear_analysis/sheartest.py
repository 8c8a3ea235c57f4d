"""A shear-cell test's constructions per material, consolidation level and replicate, their
replicate statistics, the flow function, and a ring-shear-tester table checked against the
constructions recomputed from its own values.

Standards: the FT4 shear test is ASTM D7891 (rotational shear cell, pre-shear before every
point); the ring shear tester is ASTM D6773 (Schulze).  Both give the same constructions,
yieldlocus.py: the linear locus through the shear points, the UYS circle (sigma_c), the MPS
circle through the pre-shear point tangent to the locus (sigma_1), the effective locus
(phi_e), ffc = sigma_1/sigma_c.  The RST software linearises the locus itself (phi_lin, tau_c)
and gives the pre-shear point's angle phi_sf (tau_pre = sigma_pre tan phi_sf).

* analyse(points, prorating, fallback)    one row per (material, level, replicate, which)
* summary(results)                         per (material, level, which): replicate means and
                                           SDs; ffc's SE from the fit (one test) and its SD
                                           over replicates, labelled
* rst_check(rst)                           the RST table's sigma_c, sigma_1, ffc, phi_e and
                                           ffrho against their recomputation
* flow_class(ffc)                          the Jenike/Schulze class of a flow function value
"""
import math

import numpy as np
import pandas as pd

from . import yieldlocus as yl

WHICH = {"incipient": "tau_incipient", "steady": "tau_steady"}
R2_WARN = 0.9
WATER_KG_M3 = 1000.0


def flow_class(ffc):
    """The Jenike/Schulze class of ffc (yieldlocus.FLOW_CLASSES: < 1 not flowing, 1-2 very
    cohesive, 2-4 cohesive, 4-10 easy-flowing, >= 10 free-flowing; a boundary value takes the
    upper class).

    Parameters
    ----------
    ffc : float
        NaN or inf count as free-flowing (no cohesion).

    Returns
    -------
    str
    """
    return yl.flowability(ffc, 1.0)[1] if math.isfinite(ffc) else "free-flowing"


def analyse(points, prorating="efce", fallback="end-point"):
    """The yield locus of every replicate of every consolidation level (ASTM D7891: the linear
    locus, the UYS and MPS circles, the effective locus; yieldlocus.analyse_locus).

    Parameters
    ----------
    points : DataFrame
        Tidy shear points (shearcell_io.read_input), stresses in kPa.
    prorating : str
        The prorating of the shear points to the pre-shear stress (yieldlocus).
    fallback : {'end-point', 'raise'}
        The MPS circle when the pre-shear point lies above the locus; 'raise' turns a fallback
        into a ValueError that names the replicate.

    Returns
    -------
    results : DataFrame
        One row per material, level, replicate and `which` (incipient, steady: the tau columns
        the data have) with analyse_locus's values (kPa), phi_lin, phi_e and phi_sf in degrees
        and the fallback named.
    warnings : list of str
        R^2 < 0.9, a negative slope or cohesion, and every end-point fallback.
    """
    rows, warnings = [], []
    for which, col in WHICH.items():
        if col not in points or points[col].isna().all():
            continue
        for (mat, lev, rep), g in points.groupby(["material", "level", "replicate"], sort=True):
            name = "%s level %s replicate %d, %s" % (mat, lev, rep, which)
            tau = yl.prorate(g[col].to_numpy(), g["tau_pre"].to_numpy(), prorating)
            try:
                r = yl.analyse_locus(g["sigma"].to_numpy(), tau, float(g["sigma_pre"].mean()),
                                     float(g["tau_pre"].mean()), fallback).as_dict()
            except ValueError as exc:
                raise ValueError("%s: %s" % (name, exc))
            r.update(material=mat, level=lev, replicate=int(rep), which=which, prorating=prorating,
                     phi_lin_deg=math.degrees(math.atan(r["mu_i"])))
            if r["r2"] < R2_WARN:
                warnings.append("%s: R^2 %.3f below %g (a poor straight line)" % (name, r["r2"], R2_WARN))
            if r["mu_i"] < 0:
                warnings.append("%s: negative slope mu_i %.3f" % (name, r["mu_i"]))
            if r["tau_c_raw"] < 0:
                warnings.append("%s: %s" % (name, r["cohesion_flag"]))
            if r["mps_method"] != "tangent":
                warnings.append("%s: end-point fallback (the pre-shear point lies above the locus; the MPS circle is"
                                " tangent to the locus at sigma_pre and misses the measured point)" % name)
            rows.append(r)
    return pd.DataFrame(rows), warnings


def summary(results):
    """The replicates of each consolidation level taken together.

    Parameters
    ----------
    results : DataFrame
        analyse's results.

    Returns
    -------
    DataFrame
        Per (material, level, which): the replicate means and SDs (ddof 1) of tau_c, mu_i,
        phi_lin, phi_e, sigma_c, sigma_1 and ffc; *_se_fit, the fit's propagated SE of one test
        (the mean over replicates); ffc_sd_reps, the SD over replicates (NaN with one); the
        fallbacks used; the flow class.
    """
    out = []
    for (mat, lev, which), g in results.groupby(["material", "level", "which"], sort=True):
        rec = {"material": mat, "level": lev, "which": which, "replicates": len(g),
               "sigma_pre": g.sigma_p.mean()}
        for c in ("tau_c", "mu_i", "phi_lin_deg", "mu_e", "phi_e_deg", "phi_sf_deg", "sigma_c", "sigma1", "ffc"):
            v = g[c].to_numpy(float)
            rec[c] = float(np.mean(v))
            rec[c + "_sd"] = float(np.std(v, ddof=1)) if len(v) > 1 and np.all(np.isfinite(v)) else math.nan
        for c in ("tau_c", "mu_i", "sigma_c", "sigma1"):
            rec[c + "_se_fit"] = float(np.mean(g["se_" + c]))
        rec["ffc_se_fit"] = float(np.mean(g.se_ffc))
        rec["ffc_sd_reps"] = rec.pop("ffc_sd")
        rec["flow_class"] = flow_class(rec["ffc"])
        rec["fallbacks"] = int((g.mps_method != "tangent").sum())
        out.append(rec)
    return pd.DataFrame(out)


def rst_check(rst, rel_tol=0.02):
    """A ring-shear-tester results table (ASTM D6773, RST-CONTROL style) recomputed from its own
    (tau_c, phi_lin, sigma_pre, phi_sf): the locus tau = tau_c + tan(phi_lin) sigma, the
    pre-shear point (sigma_pre, sigma_pre tan phi_sf), then sigma_c, sigma_1, phi_e, ffc and
    ffrho = ffc rho_b / 1000 kg/m^3.

    Parameters
    ----------
    rst : DataFrame
        The table (shearcell_io.read_input, kind 'rst').
    rel_tol : float
        The relative difference within which a recomputed value agrees with the instrument's
        (the table's rounding is well inside 2 %).

    Returns
    -------
    DataFrame
        Per row: each recomputed value beside the instrument's with its relative difference,
        and 'agrees' when every one is within rel_tol.
    """
    rows = []
    for _, r in rst.iterrows():
        mu = math.tan(math.radians(r.phi_lin))
        tau_pre = r.sigma_pre * math.tan(math.radians(r.phi_sf))
        c = yl.mps_circle(max(r.tau_c, 0.0), mu, r.sigma_pre, tau_pre)
        sc = yl.uys_circle(r.tau_c, mu)
        _, phi_e = yl.effective_locus(c.s, c.R)
        ffc = c.sigma1 / sc if sc > 0 else math.inf
        rec = {"material": r.material, "line": int(r._line), "sigma_pre": r.sigma_pre, "tau_pre": tau_pre,
               "sigma_c": sc, "sigma_c_instrument": r.sigma_c, "sigma_1": c.sigma1, "sigma_1_instrument": r.sigma_1,
               "phi_e": phi_e, "phi_e_instrument": r.phi_e, "ffc": ffc, "ffc_instrument": r.ffc,
               "mps_method": c.method, "flow_class": flow_class(ffc)}
        if "rho_b" in rst and math.isfinite(r.get("rho_b", math.nan)):
            rec["ffrho"] = ffc * r.rho_b / WATER_KG_M3
            rec["ffrho_instrument"] = r.get("ffrho", math.nan)
        worst = 0.0
        for q in ("sigma_c", "sigma_1", "phi_e", "ffc", "ffrho"):
            if q in rec and math.isfinite(rec.get(q + "_instrument", math.nan)) and math.isfinite(rec[q]):
                d = (rec[q] - rec[q + "_instrument"]) / rec[q + "_instrument"]
                rec[q + "_rel_diff"] = d
                worst = max(worst, abs(d))
        rec["agrees"] = worst <= rel_tol
        rows.append(rec)
    return pd.DataFrame(rows)
