"""Regenerate data/ft4/points.csv and data/ft4/timeseries_example.csv from the published fits.

    /usr/bin/python3 data/ft4/derive_from_published.py

THE DATA THIS WRITES ARE DERIVED, NOT MEASURED.  Persson & Frenning (2013) publish only the
fitted values of their FT4 shear tests (Tables 2 and 3: mean and standard deviation over 3
replicates of tau_c, mu_i, mu_e), not the shear points.  This script constructs, for each
material, three replicates of the paper's test programme (pre-shear at 9 kPa before every
point, shear points at 7, 6, 5, 4, 3 kPa) whose analysis by granshear_analysis reproduces the
published means and standard deviations.  It is deterministic; nothing in it is random.

How, for each material and each of Table 2 (incipient) and Table 3 (steady state):
1. Replicate values of tau_c, mu_i and mu_e are mean + sd * z_r with z a permutation of
   (-1, 0, +1) per quantity (ORDER below: the order that leaves the most room for mu_e).  For n = 3 these have exactly the
   published mean and sample standard deviation.  A printed sd of 0.00 is taken as 0.002
   (it rounds to 0.00 at the printed precision).
2. The prorated shear stresses are tau_c + mu_i sigma_i plus residuals orthogonal to the
   fit's design matrix (columns 1 and sigma_i), so the least-squares fit returns tau_c and
   mu_i exactly while R^2 < 1.  The residual pattern is a slight curvature (concave locus),
   amplitude RESIDUAL_kPa.
3. One pre-shear level tau_p per replicate serves both loci (it is one measurement): the
   value whose MPS circles (through (9 kPa, tau_p), tangent to each locus) give mu_e closest
   to the published incipient and steady mu_e, in least squares, searched within -10 %/+5 %
   of the extrapolated incipient locus at 9 kPa (steady flow at 9 kPa lies near it; a second,
   lower branch of solutions would put the pre-shear stress below the 7 kPa points).  Not every published mu_e
   can be reached: for C100 and C200 the published incipient mu_e exceeds the largest value
   the construction allows with the published tau_c and mu_i (P on the locus), and the steady
   locus then has P above it and takes the documented end-point fallback.  The round-trip
   test (tests/test_ft4.py) reports the entries that do not reproduce.
4. The five pre-shears before the points scatter by PRE_SCATTER (zero mean) around tau_p,
   and each measured (unprorated) shear stress is tau_pro * tau_pre,i / mean(tau_pre), the
   inverse of eq. 1.  The measured normal stresses are the targets plus SIGMA_OFFSETS_kPa.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from granshear_analysis import yieldlocus as yl

SIGMA_TARGET_kPa = np.array([7.0, 6.0, 5.0, 4.0, 3.0])
SIGMA_PRE_kPa = 9.0
SIGMA_OFFSETS_kPa = np.array([0.012, -0.008, 0.005, -0.010, 0.006])
PRE_SCATTER = np.array([0.006, -0.004, 0.002, -0.007, 0.003])     # relative, sums to 0
RESIDUAL_kPa = 0.006
SD_FLOOR = 0.002
ORDER = {"tau_c": (1, 0, -1), "mu_i": (-1, 0, 1), "mu_e": (-1, 0, 1)}


def orthogonal_residuals(sigma, amplitude):
    """A concave residual pattern orthogonal to the columns 1 and sigma."""
    x = sigma - sigma.mean()
    q = -(x ** 2)
    X = np.column_stack([np.ones_like(sigma), sigma])
    q = q - X @ np.linalg.lstsq(X, q, rcond=None)[0]
    return amplitude * q / np.abs(q).max()


def mu_e_of(tau_c, mu_i, tau_p):
    """mu_e of the MPS circle through (9 kPa, tau_p); the documented end-point fallback
    when P lies above the locus (as the analysis does)."""
    c = yl.mps_circle(tau_c, mu_i, SIGMA_PRE_kPa, tau_p, fallback="end-point")
    return yl.effective_locus(c.s, c.R)[0]


def best_tau_pre(inc, ste, r):
    """The pre-shear shear stress whose MPS circles best give the published mu_e of both
    loci of replicate r (least squares over the two)."""
    cost = lambda tp: ((mu_e_of(inc["tau_c"][r], inc["mu_i"][r], tp) - inc["mu_e"][r]) ** 2 +
                       (mu_e_of(ste["tau_c"][r], ste["mu_i"][r], tp) - ste["mu_e"][r]) ** 2)
    hi = inc["tau_c"][r] + inc["mu_i"][r] * SIGMA_PRE_kPa
    grid = np.linspace(0.9 * hi, 1.05 * hi, 2001)     # steady flow at 9 kPa: near the locus
    k = int(np.argmin([cost(t) for t in grid]))
    res = minimize_scalar(cost, bounds=(grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]),
                          method="bounded", options={"xatol": 1e-10})
    return float(res.x)


def replicate_values(pub, table, material):
    r = pub[(pub.table == table) & (pub.material == material)].iloc[0]
    vals = {}
    for q, col in (("tau_c", "tau_c_kPa"), ("mu_i", "mu_i"), ("mu_e", "mu_e")):
        sd = r[col.replace("_kPa", "") + "_sd" + ("_kPa" if col.endswith("_kPa") else "")]
        sd = sd if sd > 0 else SD_FLOOR
        vals[q] = [r[col] + sd * z for z in ORDER[q]]
    return vals


def derive(pub):
    rows = []
    sigma = SIGMA_TARGET_kPa + SIGMA_OFFSETS_kPa
    resid = orthogonal_residuals(sigma, RESIDUAL_kPa)
    for mat in sorted(pub.material.unique()):
        inc, ste = replicate_values(pub, 2, mat), replicate_values(pub, 3, mat)
        for r in range(3):
            tp = best_tau_pre(inc, ste, r)
            pre = tp * (1 + PRE_SCATTER)
            pro_inc = inc["tau_c"][r] + inc["mu_i"][r] * sigma + resid
            pro_ste = ste["tau_c"][r] + ste["mu_i"][r] * sigma + resid
            for k in range(5):
                rows.append({"material": mat, "replicate": r + 1, "point": k + 1,
                             "sigma_target_kPa": SIGMA_TARGET_kPa[k], "sigma_kPa": sigma[k],
                             "tau_incipient_kPa": pro_inc[k] * pre[k] / pre.mean(),
                             "tau_steady_kPa": pro_ste[k] * pre[k] / pre.mean(),
                             "sigma_pre_kPa": SIGMA_PRE_kPa, "tau_pre_kPa": pre[k]})
    return pd.DataFrame(rows)


HEADER = """# FT4 shear-test points, granshear schema 1 (data/ft4/SCHEMA.md).  Stresses in kPa.
# source: DERIVED from the published fits of Persson & Frenning (2013) Tables 2 and 3 (data/ft4/derive_from_published.py), not measured
# DERIVED FROM THE PUBLISHED FITS, NOT MEASURED: Persson & Frenning (2013) Tables 2 and 3
# give only fitted means and standard deviations.  These points were constructed by
# data/ft4/derive_from_published.py so that their analysis (EFCE prorating, linear locus,
# MPS circle through the pre-shear point) reproduces those tables; rerun it to regenerate.
# Test programme as in the paper: pre-shear at 9 kPa before every point; points at
# 7, 6, 5, 4, 3 kPa; 3 replicates per material (C100, C200, C350).
"""


def example_series(points, material="C350", replicate=1, n=200):
    """Synthetic raw step series of one replicate, built so that extraction gives back its
    points exactly: each pre-shear rises to its steady value, which the last 10 % holds; each
    shear step rises to its incipient maximum and relaxes to its steady value, held over the
    last 10 %; the normal stress ripples about its mean with whole periods (zero mean)."""
    g = points[(points.material == material) & (points.replicate == replicate)]
    t = np.linspace(0.0, 20.0, n)
    ripple = 0.01 * np.sin(2 * np.pi * 10 * np.arange(n) / n)   # period n/10: zero mean over the tail
    tail = int(np.ceil(0.1 * n))
    rows, step = [], 0
    for _, pt in g.iterrows():
        for kind in ("preshear", "shear"):
            step += 1
            if kind == "preshear":
                sig_t, sig, tau_end, tau_max = SIGMA_PRE_kPa, pt.sigma_pre_kPa, pt.tau_pre_kPa, None
            else:
                sig_t, sig, tau_end, tau_max = pt.sigma_target_kPa, pt.sigma_kPa, pt.tau_steady_kPa, pt.tau_incipient_kPa
            rise = 1 - np.exp(-t / 1.5)
            tau = tau_end * rise
            if tau_max is not None:            # peak at 1/3 of the step, then relax
                k = n // 3
                tau[:k] = tau_max * (t[:k] / t[k])
                tau[k:] = tau_end + (tau_max - tau_end) * np.exp(-(t[k:] - t[k]) / 2.0)
            tau[-tail:] = tau_end
            for j in range(n):
                rows.append({"material": material, "replicate": replicate, "step": step, "kind": kind,
                             "sigma_target_kPa": sig_t, "time_s": t[j], "sigma_kPa": sig + ripple[j],
                             "tau_kPa": tau[j]})
    return pd.DataFrame(rows)


def main():
    pub = pd.read_csv(os.path.join(HERE, "published_tables.csv"), comment="#")
    df = derive(pub)
    cols = ["material", "replicate", "point", "sigma_target_kPa", "sigma_kPa", "tau_incipient_kPa",
            "tau_steady_kPa", "sigma_pre_kPa", "tau_pre_kPa"]
    path = os.path.join(HERE, "points.csv")
    with open(path, "w") as f:
        f.write(HEADER)
        df[cols].to_csv(f, index=False, float_format="%.6f")
    print("wrote %s (%d points)" % (path, len(df)))
    ts = example_series(df)
    path = os.path.join(HERE, "timeseries_example.csv")
    with open(path, "w") as f:
        f.write("# Raw FT4 step series, granshear schema 1 (data/ft4/SCHEMA.md).  Stresses in kPa.\n"
                "# SYNTHETIC: made by data/ft4/derive_from_published.py from points.csv (C350,\n"
                "# replicate 1, itself derived from the published fits) to show the raw-series importer.\n")
        ts.to_csv(f, index=False, float_format="%.6f")
    print("wrote %s (%d samples)" % (path, len(ts)))


if __name__ == "__main__":
    main()
