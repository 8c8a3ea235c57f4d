"""Yield-locus constructions of shear-cell testing, as pure functions.

Notation (compression positive): shear points (sigma_i, tau_i); the pre-shear (steady
state) point P = (sigma_p, tau_p); a Mohr circle has centre s and radius R, so
sigma_1 = s + R and sigma_2 = s - R.  Any stress unit works, as long as it is one unit.
Formulas: ../shared/notes/yield_locus_construction.md, section 1 (checked numerically).

* prorate            eq. 1 of Persson & Frenning (2013), EFCE (1989):
                     tau_pro,i = tau_shear,i * mean(tau_pre) / tau_pre,i
* fit_linear         tau = tau_c + mu_i sigma by least squares through the shear points
                     (not the pre-shear point): cohesion, internal friction, SEs, R^2
* uys_circle         unconfined yield strength, the circle through the origin tangent to
                     the locus: sigma_c = 2 tau_c (1 + sin phi)/cos phi, tan phi = mu_i
* mps_circle         major principal stress, the circle through P tangent to the locus,
                     on the smaller-centre root (tangent point at sigma <= sigma_p)
* effective_locus    the line through the origin tangent to the MPS circle:
                     sin phi_e = R/s, mu_e = tan phi_e
* flowability        ffc = sigma_1/sigma_c and its Jenike/Schulze class
* Warren-Spring      tau = C ((sigma + T)/T)^(1/n), with the tangencies solved numerically
"""
import math
from dataclasses import dataclass, asdict

import numpy as np
from scipy.optimize import brentq, curve_fit

from .stats import ols

PRORATE_METHODS = ("none", "efce")
# A pre-shear point whose tangency discriminant A^2 - B is negative by at most this share of
# A^2 lies on the locus within round-off (about 1e-11 relative when P is constructed on it):
# the circle through it is tangent there, not a fallback.
ON_LOCUS_REL_TOL = 1e-9


def prorate(tau_shear, tau_pre, method="efce"):
    """Prorated shear stresses (the paper's eq. 1; ASTM D7891):

        tau_pro,i = tau_shear,i mean(tau_pre) / tau_pre,i,

    tau_pre,i the pre-shear stress measured before shear point i; equal pre-shears leave
    the values unchanged.

    Parameters
    ----------
    tau_shear, tau_pre : array_like
    method : {'efce', 'none'}
        'none' returns the shear stresses unchanged.

    Returns
    -------
    ndarray
    """
    tau_shear = np.asarray(tau_shear, dtype=float)
    if method == "none":
        return tau_shear.copy()
    if method != "efce":
        raise ValueError("prorating method %r: allowed %s" % (method, ", ".join(PRORATE_METHODS)))
    tau_pre = np.asarray(tau_pre, dtype=float)
    if tau_pre.shape != tau_shear.shape:
        raise ValueError("prorating needs one pre-shear stress per shear point")
    if np.any(tau_pre <= 0):
        raise ValueError("prorating needs positive pre-shear stresses")
    return tau_shear * tau_pre.mean() / tau_pre


@dataclass
class LinearFit:
    tau_c: float          # cohesion (intercept)
    mu_i: float           # internal friction coefficient (slope)
    se_tau_c: float
    se_mu_i: float
    cov: float            # covariance of (tau_c, mu_i)
    r2: float
    n: int

    @property
    def phi_lin_deg(self):
        return math.degrees(math.atan(self.mu_i))

    def as_dict(self):
        d = asdict(self)
        d["phi_lin_deg"] = self.phi_lin_deg
        return d


def fit_linear(sigma, tau):
    """Ordinary least squares tau = tau_c + mu_i sigma, the linear yield locus (the paper's
    section 2.2 and Fig. 1; ASTM D7891 and D6773), with standard errors and R^2.

    Parameters
    ----------
    sigma, tau : array_like
        The shear points' normal and shear stresses, in one unit; at least 3 points with
        distinct sigma (2 would leave no residual to estimate the errors from).

    Returns
    -------
    LinearFit
        tau_c, mu_i, their SEs and covariance, R^2 and n.

    Raises
    ------
    ValueError
        Fewer than 3 points, or all at one sigma.
    """
    sigma = np.asarray(sigma, dtype=float)
    tau = np.asarray(tau, dtype=float)
    n = sigma.size
    if n < 3:
        raise ValueError("a yield locus needs at least 3 shear points, got %d" % n)
    if np.ptp(sigma) == 0:
        raise ValueError("the shear points all have the same normal stress")
    f = ols(sigma, tau)
    return LinearFit(f["a"], f["b"], f["se_a"], f["se_b"], f["cov_ab"], f["r2"], n)


def uys_circle(tau_c, mu_i):
    """The unconfined yield strength: the Mohr circle through the origin tangent to the locus,

        sigma_c = 2 tau_c (1 + sin phi) / cos phi = 2 tau_c (sqrt(1 + mu_i^2) + mu_i),

    with tan phi = mu_i.

    Parameters
    ----------
    tau_c, mu_i : float
        The locus's cohesion (a stress) and slope.

    Returns
    -------
    float
        sigma_c, in tau_c's unit; 0 when tau_c <= 0 (no such circle in compression: cohesionless).
    """
    if tau_c <= 0:
        return 0.0
    return 2.0 * tau_c * (math.sqrt(1.0 + mu_i ** 2) + mu_i)


@dataclass
class MohrCircle:
    s: float                  # centre
    R: float                  # radius
    sigma_T: float            # tangent point on the locus
    tau_T: float
    method: str               # 'tangent' or the fallback used
    flag: str                 # '' or why a fallback was needed

    @property
    def sigma1(self):
        return self.s + self.R

    @property
    def sigma2(self):
        return self.s - self.R


def mps_circle(tau_c, mu_i, sigma_p, tau_p, fallback="end-point"):
    """The major principal stress: the Mohr circle through the pre-shear point P = (sigma_p,
    tau_p) tangent to the locus tau = tau_c + mu_i sigma.

    Through P: R^2 = (sigma_p - s)^2 + tau_p^2; tangent: R = (mu s + c)/sqrt(1 + mu^2).
    So s^2 - 2 A s + B = 0 with A = (1+mu^2) sigma_p + mu c, B = (1+mu^2)(sigma_p^2 +
    tau_p^2) - c^2, and the standard root is the smaller centre s = A - sqrt(A^2 - B), whose
    tangent point sigma_T = s - R sin(phi) lies at or left of P (the locus ends at P); the
    larger root would touch the extrapolated locus beyond P.

    A discriminant below zero by at most ON_LOCUS_REL_TOL A^2 is round-off: P is on the locus.
    If P lies above the extrapolated locus (A^2 < B) no tangent circle exists.  That is never
    a silent NaN: with fallback='end-point' the circle tangent to the locus at sigma_p is
    returned (s = sigma_p + mu (c + mu sigma_p), R = (c + mu sigma_p) sqrt(1 + mu^2)) and
    flagged; fallback='raise' raises ValueError.

    Parameters
    ----------
    tau_c, mu_i : float
        The locus.
    sigma_p, tau_p : float
        The pre-shear point, in tau_c's unit.
    fallback : {'end-point', 'raise'}

    Returns
    -------
    MohrCircle
        Centre s, radius R, tangent point (sigma_T, tau_T), method ('tangent' or
        'end-point') and flag (why a fallback was needed, or '').
    """
    c, mu = tau_c, mu_i
    k = 1.0 + mu * mu
    A = k * sigma_p + mu * c
    B = k * (sigma_p ** 2 + tau_p ** 2) - c * c
    disc = A * A - B
    sin_phi = mu / math.sqrt(k)
    if -ON_LOCUS_REL_TOL * A * A <= disc < 0:
        disc = 0.0                           # P on the locus within round-off
    if disc >= 0:
        s = A - math.sqrt(disc)
        R = math.sqrt((sigma_p - s) ** 2 + tau_p ** 2)
        return MohrCircle(s, R, s - R * sin_phi, R / math.sqrt(k), "tangent", "")
    flag = ("pre-shear point (%.4g, %.4g) lies above the extrapolated yield locus (%.4g at"
            " sigma_p): no circle through it is tangent to the locus" % (sigma_p, tau_p, c + mu * sigma_p))
    if fallback == "raise":
        raise ValueError(flag)
    if fallback != "end-point":
        raise ValueError("fallback %r: allowed 'end-point' or 'raise'" % fallback)
    tau_end = c + mu * sigma_p
    s = sigma_p + mu * tau_end
    R = tau_end * math.sqrt(k)
    return MohrCircle(s, R, sigma_p, tau_end, "end-point", flag)


def effective_locus(s, R):
    """The effective yield locus, the line through the origin tangent to the steady-state circle
    (s, R):

        sin phi_e = R / s = (sigma_1 - sigma_2) / (sigma_1 + sigma_2).

    Parameters
    ----------
    s, R : float
        The circle's centre and radius, 0 < R < s.

    Returns
    -------
    (float, float)
        mu_e = tan phi_e, and phi_e in degrees.

    Raises
    ------
    ValueError
        A circle not in compression.
    """
    if not 0 < R < s:
        raise ValueError("the steady-state circle must lie in compression (0 < R < s)")
    phi_e = math.asin(R / s)
    return math.tan(phi_e), math.degrees(phi_e)


FLOW_CLASSES = ((1.0, "not flowing"), (2.0, "very cohesive"), (4.0, "cohesive"),
                (10.0, "easy-flowing"), (math.inf, "free-flowing"))


def flowability(sigma1, sigma_c):
    """The flow function's value ffc = sigma_1 / sigma_c and its Jenike/Schulze class
    (FLOW_CLASSES: < 1 not flowing, 1-2 very cohesive, 2-4 cohesive, 4-10 easy-flowing,
    >= 10 free-flowing; a boundary value takes the upper class).

    Parameters
    ----------
    sigma1, sigma_c : float
        The major principal stress and the unconfined yield strength, in one unit.

    Returns
    -------
    (float, str)
        ffc (inf when sigma_c <= 0, no cohesion) and its class.
    """
    ffc = math.inf if sigma_c <= 0 else sigma1 / sigma_c
    for upper, name in FLOW_CLASSES:
        if ffc < upper or upper == math.inf:
            return ffc, name


@dataclass
class LocusAnalysis:
    """Everything of one linear yield locus (analyse_locus), in the units of its inputs.

    The fit (LinearFit's tau_c, mu_i, their SEs, cov, r2, n) with the cohesion clamped at 0;
    the unconfined yield strength sigma_c and the major consolidation stress sigma1 (and
    sigma2) with their SEs; the MPS circle (centre, radius, tangent point, the method and
    its flag); the effective angle mu_e = sin(phi_e) (Jenike's effective yield locus through
    the origin tangent to the MPS circle); the steady-state angle phi_sf of the pre-shear
    point; ffc = sigma1 / sigma_c and its flow class.
    """
    tau_c: float
    mu_i: float
    se_tau_c: float
    se_mu_i: float
    cov: float
    r2: float
    n: int
    phi_lin_deg: float
    tau_c_raw: float          # the fit's own intercept, before the clamp
    sigma_c: float
    se_sigma_c: float
    sigma1: float
    se_sigma1: float
    sigma2: float
    mps_centre: float
    mps_radius: float
    tangent_sigma: float
    tangent_tau: float
    mps_method: str
    mps_flag: str
    mu_e: float
    se_mu_e: float
    phi_e_deg: float
    phi_sf_deg: float
    ffc: float
    se_ffc: float
    flow_class: str
    cohesion_flag: str
    sigma_p: float
    tau_p: float

    def as_dict(self):
        """The fields as a dict: one row of a results table."""
        return asdict(self)


def analyse_locus(sigma, tau, sigma_p, tau_p, fallback="end-point"):
    """Everything of one linear yield locus: fit, sigma_c, sigma_1, mu_e, ffc, with the
    uncertainties of tau_c and mu_i propagated by the delta method (numerical gradients
    and the fit's covariance).  A negative least-squares cohesion is clamped to tau_c = 0,
    the fitted slope kept, as instrument software does (sigma_c = 0, ffc infinite), and
    flagged; tau_c_raw and se_tau_c keep the fit's own intercept and its SE.

    Parameters
    ----------
    sigma, tau : array_like
        The shear points (normal stress, prorated shear stress), at least 3, sigma not all equal.
    sigma_p, tau_p : float
        The pre-shear point (sigma_pre, tau_pre).
    fallback : {'end-point', 'raise'}
        What to do when the pre-shear point lies above the extrapolated locus (mps_circle).

    Returns
    -------
    LocusAnalysis
    """
    fit = fit_linear(sigma, tau)
    if abs(fit.tau_c) <= 1e-12 * float(np.max(np.abs(tau))):
        fit.tau_c = 0.0                      # a cohesion at round-off level is no cohesion
    tau_c_raw = fit.tau_c

    def derived(c, mu):
        c = max(c, 0.0)                      # the clamp: a negative cohesion is no cohesion
        circ = mps_circle(c, mu, sigma_p, tau_p, fallback)
        mu_e, phi_e = effective_locus(circ.s, circ.R)
        sc = uys_circle(c, mu)
        ffc, _ = flowability(circ.sigma1, sc)
        return {"sigma_c": sc, "sigma1": circ.sigma1, "mu_e": mu_e, "ffc": ffc}, circ, phi_e

    base, circle, phi_e = derived(fit.tau_c, fit.mu_i)
    cov = np.array([[fit.se_tau_c ** 2, fit.cov], [fit.cov, fit.se_mu_i ** 2]])
    hc = 1e-6 * max(abs(fit.tau_c), abs(sigma_p) * 1e-3, 1e-12)
    hm = 1e-6 * max(abs(fit.mu_i), 1e-3)
    up_c, _, _ = derived(fit.tau_c + hc, fit.mu_i)
    dn_c, _, _ = derived(fit.tau_c - hc, fit.mu_i)
    up_m, _, _ = derived(fit.tau_c, fit.mu_i + hm)
    dn_m, _, _ = derived(fit.tau_c, fit.mu_i - hm)
    se = {}
    for key, val in base.items():
        if not math.isfinite(val):
            se[key] = math.nan
            continue
        g = np.array([(up_c[key] - dn_c[key]) / (2 * hc), (up_m[key] - dn_m[key]) / (2 * hm)])
        se[key] = float(math.sqrt(max(g @ cov @ g, 0.0))) if np.all(np.isfinite(g)) else math.nan
    ffc, cls = flowability(circle.sigma1, base["sigma_c"])
    out = fit.as_dict()
    out.update({"tau_c": max(tau_c_raw, 0.0), "tau_c_raw": tau_c_raw,
                "sigma_c": base["sigma_c"], "se_sigma_c": se["sigma_c"],
                "sigma1": circle.sigma1, "se_sigma1": se["sigma1"], "sigma2": circle.sigma2,
                "mps_centre": circle.s, "mps_radius": circle.R,
                "tangent_sigma": circle.sigma_T, "tangent_tau": circle.tau_T,
                "mps_method": circle.method, "mps_flag": circle.flag,
                "mu_e": base["mu_e"], "se_mu_e": se["mu_e"], "phi_e_deg": phi_e,
                "phi_sf_deg": math.degrees(math.atan2(tau_p, sigma_p)),
                "ffc": ffc, "se_ffc": se["ffc"], "flow_class": cls,
                "cohesion_flag": "" if tau_c_raw > 0 else (
                    "tau_c = 0: no cohesion, sigma_c = 0, ffc = inf" if tau_c_raw == 0 else
                    "negative cohesion %.3g clamped to 0 (slope kept): sigma_c = 0, ffc = inf" % tau_c_raw),
                "sigma_p": sigma_p, "tau_p": tau_p})
    return LocusAnalysis(**out)


# --------------------------------------------------------------------------------------
# Warren-Spring curved locus: (tau/C)^n = (sigma + T)/T
# --------------------------------------------------------------------------------------
def warren_spring(sigma, C, T, n):
    """The Warren-Spring curved locus, (tau / C)^n = (sigma + T) / T, solved for tau:

        tau = C ((sigma + T) / T)^(1/n).

    Parameters
    ----------
    sigma : array_like
        Normal stresses.
    C, T, n : float
        Cohesion (tau at sigma = 0), tensile strength and shear index (n = 1: linear).

    Returns
    -------
    ndarray
        tau at each sigma.
    """
    return C * ((np.asarray(sigma, dtype=float) + T) / T) ** (1.0 / n)


def fit_warren_spring(sigma, tau, p0=None):
    """Least-squares Warren-Spring fit (warren_spring) through the shear points, started from
    the linear fit (C = tau_c, T = tau_c / mu_i, n = 1), n bounded to [0.3, 5].

    Parameters
    ----------
    sigma, tau : array_like
        At least 4 shear points.
    p0 : (C, T, n) or None
        The start; default from fit_linear.

    Returns
    -------
    (float, float, float)
        C, T, n.
    """
    sigma = np.asarray(sigma, dtype=float)
    tau = np.asarray(tau, dtype=float)
    if sigma.size < 4:
        raise ValueError("a Warren-Spring fit needs at least 4 points, got %d" % sigma.size)
    if p0 is None:
        lin = fit_linear(sigma, tau)
        c0 = max(lin.tau_c, 1e-3 * tau.mean())
        p0 = (c0, c0 / lin.mu_i, 1.0)
    popt, _ = curve_fit(warren_spring, sigma, tau, p0=p0,
                        bounds=([1e-12, 1e-12, 0.3], [np.inf, np.inf, 5.0]), maxfev=20000)
    return tuple(float(v) for v in popt)


def _ws_f(C, T, n):
    f = lambda x: C * ((x + T) / T) ** (1.0 / n)
    fp = lambda x: C / (n * T) * ((x + T) / T) ** (1.0 / n - 1.0)
    return f, fp


def ws_uys(C, T, n, sigma_max):
    """sigma_c of a Warren-Spring locus: the circle through the origin with centre
    a = x + f f'(x) touching the curve at x, where f^2 = x^2 + 2 x f f'; sigma_c = 2a.

    Parameters
    ----------
    C, T, n : float
        The locus (warren_spring).
    sigma_max : float
        The upper end of the bracket searched for the tangent point.

    Returns
    -------
    float
        sigma_c.

    Raises
    ------
    ValueError
        No tangent circle with its tangent point in [0, sigma_max].
    """
    f, fp = _ws_f(C, T, n)
    g = lambda x: f(x) ** 2 - x ** 2 - 2 * x * f(x) * fp(x)    # g(0) = C^2 > 0
    lo, hi = 0.0, sigma_max
    if g(lo) * g(hi) > 0:
        raise ValueError("no tangent unconfined-yield circle in [0, %g]" % sigma_max)
    x = brentq(g, lo, hi, xtol=1e-14)
    return 2.0 * (x + f(x) * fp(x))


def analyse_warren_spring(sigma, tau, sigma_p, tau_p):
    """The curved-locus variant of analyse_locus: a Warren-Spring fit through the shear points,
    sigma_c (ws_uys) and sigma_1 (ws_mps) by numerical tangency, mu_e from the MPS circle
    (effective_locus), ffc.

    Parameters
    ----------
    sigma, tau : array_like
        At least 4 shear points.
    sigma_p, tau_p : float
        The pre-shear point.

    Returns
    -------
    dict
        ws_C, ws_T, ws_n, tau_c (= C), sigma_c, sigma1, sigma2, mps_centre, mps_radius, mu_e,
        phi_e_deg, ffc, flow_class, mps_method, mps_flag, sigma_p, tau_p.
    """
    C, T, n = fit_warren_spring(sigma, tau)
    sc = ws_uys(C, T, n, float(np.max(sigma)) + abs(sigma_p))
    s1, a, R, method = ws_mps(C, T, n, sigma_p, tau_p)
    mu_e, phi_e = effective_locus(a, R)
    ffc, cls = flowability(s1, sc)
    return {"ws_C": C, "ws_T": T, "ws_n": n, "tau_c": C, "sigma_c": sc, "sigma1": s1, "sigma2": a - R,
            "mps_centre": a, "mps_radius": R, "mu_e": mu_e, "phi_e_deg": phi_e, "ffc": ffc, "flow_class": cls,
            "mps_method": method, "mps_flag": "" if method == "tangent" else "pre-shear point above the curve",
            "sigma_p": sigma_p, "tau_p": tau_p}


def ws_mps(C, T, n, sigma_p, tau_p, fallback="end-point"):
    """sigma_1 of a Warren-Spring locus: the circle through P tangent to the curve at
    x <= sigma_p, a = x + f f', (f f')^2 + f^2 = (sigma_p - a)^2 + tau_p^2; sigma_1 = a + R.
    Returns (sigma_1, a, R, method); P above the curve gives the end-point circle (tangent
    at sigma_p, method 'end-point') or, with fallback='raise', a ValueError."""
    f, fp = _ws_f(C, T, n)

    def g(x):
        a = x + f(x) * fp(x)
        return (f(x) * fp(x)) ** 2 + f(x) ** 2 - (sigma_p - a) ** 2 - tau_p ** 2

    xs = np.linspace(-T * (1 - 1e-9), sigma_p, 2001)
    gs = np.array([g(x) for x in xs])
    idx = np.where(np.sign(gs[:-1]) * np.sign(gs[1:]) <= 0)[0]
    if idx.size == 0:
        if fallback == "raise":
            raise ValueError("pre-shear point above the Warren-Spring locus: no tangent circle")
        x = sigma_p                                 # end-point circle: tangent at sigma_p
        method = "end-point"
    else:
        k = idx[-1]                                 # the root nearest P (smaller centre)
        x = brentq(g, xs[k], xs[k + 1], xtol=1e-14)
        method = "tangent"
    a = x + f(x) * fp(x)
    R = math.sqrt((f(x) * fp(x)) ** 2 + f(x) ** 2)
    return a + R, a, R, method
