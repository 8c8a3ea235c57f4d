"""How far each contact law is from the reference: pure functions over tidy tables.

One row per run: its case (mu_s, mu_r, phi), its law and, for each quantity q, the
steady-state mean q and its standard error q_se.  Against the reference law's run of the
same case:

    diff = q - q_ref,   se_comb = sqrt(se^2 + se_ref^2),   z = diff / se_comb

and per law over its cases: the mean relative deviation, the largest |z|, and
chi2 = sum z^2 over n cases (about n if the law agrees with the reference within noise).
"""
import math

import numpy as np
import pandas as pd

# the compared quantities: tau/sigma, the dimensionless normal stress sigma d/kn, the mean
# overlap over d, the coordination number
QUANTITIES = ("mu_app", "sigma_dkn", "overlap_mean_d", "Z")
CASE_KEYS = ("mu_s", "mu_r", "phi")


def quantities(result):
    """The steady-state means and SEs of one result file (QUANTITIES).

    Parameters
    ----------
    result : dict
        A loaded result file.

    Returns
    -------
    dict
        {q: mean, q_se: se}.
    """
    s, d = result["steady"], result["derived"]
    scale = d["d_m"] / d["kn_target_N_m"]
    out = {"mu_app": s["mu_app"]["mean"], "mu_app_se": s["mu_app"]["se"],
           "sigma_dkn": s["sigma_Pa"]["mean"] * scale, "sigma_dkn_se": s["sigma_Pa"]["se"] * scale}
    for q in ("overlap_mean_d", "Z"):
        out[q], out[q + "_se"] = s[q]["mean"], s[q]["se"]
    return out


def deviations(runs, reference):
    """Each law against the reference engine's run of the same case.

    Parameters
    ----------
    runs : DataFrame
        Columns CASE_KEYS, 'law', and q, q_se for q in QUANTITIES.
    reference : str
        The reference law ('lammps'); cases without its run are left out.

    Returns
    -------
    DataFrame
        A row per (case, other law): per quantity q_diff, q_rel (diff / q_ref), q_se_comb
        (the two SEs combined) and q_z = q_diff / q_se_comb.
    """
    ref = runs[runs.law == reference].set_index(list(CASE_KEYS))
    rows = []
    for _, r in runs[runs.law != reference].iterrows():
        key = tuple(r[k] for k in CASE_KEYS)
        if key not in ref.index:
            continue
        f = ref.loc[key]
        row = {k: r[k] for k in CASE_KEYS}
        row["law"] = r["law"]
        for q in QUANTITIES:
            diff = r[q] - f[q]
            comb = math.hypot(r[q + "_se"], f[q + "_se"])
            row.update({q: r[q], q + "_ref": f[q], q + "_diff": diff,
                        q + "_rel": diff / f[q] if f[q] else math.nan,
                        q + "_se_comb": comb, q + "_z": diff / comb if comb > 0 else math.nan})
        rows.append(row)
    return pd.DataFrame(rows)


def summary(dev, by=("law",)):
    """The deviations of each law over the cases.

    Parameters
    ----------
    dev : DataFrame
        deviations's rows.
    by : tuple of str
        The grouping (the law, and e.g. mu_r).

    Returns
    -------
    DataFrame
        Per group: the number of cases and, per quantity, the mean and the median relative
        deviation (the median is robust where a reference is near zero, e.g. the stress of an
        unjammed cell), the spread over cases, the largest |z| and chi2 / n (about 1 when the
        deviations are noise).
    """
    rows = []
    for key, g in dev.groupby(list(by) if len(by) > 1 else by[0]):
        key = key if isinstance(key, tuple) else (key,)
        row = dict(zip(by, key))
        row["cases"] = len(g)
        for q in QUANTITIES:
            rel = g[q + "_rel"].to_numpy(dtype=float)
            z = g[q + "_z"].to_numpy(dtype=float)
            row[q + "_mean_rel"] = float(np.mean(rel))
            row[q + "_median_rel"] = float(np.median(rel))     # robust where a reference is near 0
            row[q + "_rel_spread"] = float(np.std(rel, ddof=1)) if len(rel) > 1 else math.nan
            row[q + "_max_abs_z"] = float(np.max(np.abs(z)))
            row[q + "_chi2_per_case"] = float(np.mean(z ** 2))
        rows.append(row)
    return pd.DataFrame(rows)


def pick_default(summ, candidates, quantity="mu_app"):
    """The candidate law closest to the reference in units of the noise.

    Parameters
    ----------
    summ : DataFrame
        summary's table.
    candidates : sequence of str
    quantity : str

    Returns
    -------
    str or None
        The candidate with the smallest chi2 per case of `quantity`; None if none was measured.
    """
    s = summ[summ.law.isin(candidates)]
    if s.empty:
        return None
    return str(s.loc[s[quantity + "_chi2_per_case"].idxmin(), "law"])
