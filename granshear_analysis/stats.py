"""Means and standard errors of correlated time series (steady-state averages).

Pure numpy.  The scenes import this module too, so a run's steady-state averages and any
later re-analysis of its time series use the same estimator.
"""
import math

import numpy as np

MIN_BLOCKS = 8


def block_levels(x):
    """The Flyvbjerg-Petersen blocking levels of a correlated series: the series averaged over
    neighbouring pairs again and again; at each level the naive SE of the mean,

        se = std(blocks, ddof=1) / sqrt(n_blocks),   se_error = se / sqrt(2 (n_blocks - 1)).

    Parameters
    ----------
    x : array_like
        The series, equally spaced in time.

    Returns
    -------
    list of (int, int, float, float)
        (block_length, n_blocks, se, se_error) per level, block length 1 first.
    """
    blocks = np.asarray(x, dtype=float)
    out, length = [], 1
    while blocks.size >= 2:
        nb = blocks.size
        se = float(np.std(blocks, ddof=1)) / math.sqrt(nb)
        out.append((length, nb, se, se / math.sqrt(2.0 * (nb - 1))))
        m = nb // 2
        blocks = 0.5 * (blocks[: 2 * m : 2] + blocks[1 : 2 * m : 2])
        length *= 2
    return out


def block_se(x, min_blocks=MIN_BLOCKS):
    """Standard error of the mean of a correlated series by block averaging.

    Flyvbjerg & Petersen (1989): the naive SE of the block means grows with the block
    length until the blocks are longer than the correlation time, then plateaus.  The
    estimate is the SE of the first level whose next level is not larger by more than
    two standard errors (the plateau); if none is found while at least `min_blocks` blocks
    remain, the largest SE of those levels is returned (conservative, not converged).
    Returns (se, n_eff), n_eff = var(x)/se^2 the effective number of independent samples.
    Fewer than 2 samples gives (nan, 0).
    """
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return float("nan"), 0.0
    levels = [lv for lv in block_levels(x) if lv[1] >= min_blocks]
    se = None
    for (_, _, s0, e0), (_, _, s1, _) in zip(levels, levels[1:]):
        if s1 <= s0 + 2.0 * e0:
            se = max(s0, s1)
            break
    if se is None:
        se = max(lv[2] for lv in levels) if levels else block_levels(x)[0][2]
    var = float(np.var(x, ddof=1))
    n_eff = var / se ** 2 if se > 0 else float(x.size)
    return se, n_eff


def mean_se(x):
    """The mean of a correlated series with its blocking SE (block_se).

    Parameters
    ----------
    x : array_like

    Returns
    -------
    dict
        mean, se, n (samples), n_eff (the effective number of independent samples).
    """
    x = np.asarray(x, dtype=float)
    se, n_eff = block_se(x)
    return {"mean": float(np.mean(x)) if x.size else float("nan"), "se": se,
            "n": int(x.size), "n_eff": n_eff}


def ratio_se(a, b):
    """The ratio of means R = <a>/<b> with its SE by the delta method, correlations included:
    the SE of R is the block SE of the mean of u_t = (a_t - R b_t) / <b>, whose mean is 0.

    Parameters
    ----------
    a, b : array_like
        Two series sampled together (tau and sigma of one run).

    Returns
    -------
    dict
        mean (R), se, n, n_eff.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    mb = float(np.mean(b))
    R = float(np.mean(a)) / mb
    se, n_eff = block_se((a - R * b) / mb)
    return {"mean": R, "se": se, "n": int(a.size), "n_eff": n_eff}


def slope_two_series(y_a, x_a, y_b, x_b):
    """The slope m = (<y_a> - <y_b>) / (<x_a> - <x_b>) of the line through two runs' means (a
    two-point yield locus: y = tau, x = sigma, m = mu_i), with its SE by the delta method,
    correlations within each run included: dm = (d<y_a - m x_a> - d<y_b - m x_b>) / dx, so

        SE(m) = hypot(SE<y_a - m x_a>, SE<y_b - m x_b>) / |<x_a> - <x_b>|,

    each SE by blocking.  The two runs are independent.

    Parameters
    ----------
    y_a, x_a, y_b, x_b : array_like
        The two runs' series.

    Returns
    -------
    dict
        mean (m) and se.
    """
    y_a, x_a, y_b, x_b = (np.asarray(v, dtype=float) for v in (y_a, x_a, y_b, x_b))
    dx = float(np.mean(x_a) - np.mean(x_b))
    m = float(np.mean(y_a) - np.mean(y_b)) / dx
    se_a, _ = block_se(y_a - m * x_a)
    se_b, _ = block_se(y_b - m * x_b)
    return {"mean": m, "se": math.hypot(se_a, se_b) / abs(dx)}


def ols(x, y):
    """Ordinary least squares y = a + b x, with the parameters' covariance from the residual
    variance s^2 = sum r^2 / (n - 2).

    Parameters
    ----------
    x, y : array_like
        At least 2 points (with 2 the line is exact and its errors are NaN).

    Returns
    -------
    dict
        a, b, se_a, se_b, cov_ab, r2, n, ci95_b (the 95 % half-width of b from Student t
        with n - 2 degrees of freedom).
    """
    from scipy import stats as sps
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    X = np.column_stack([np.ones(n), x])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    dof = n - 2
    s2 = float(resid @ resid) / dof if dof > 0 else math.nan
    cov = s2 * np.linalg.inv(X.T @ X) if dof > 0 else np.full((2, 2), math.nan)
    ss = float(((y - y.mean()) ** 2).sum())
    r2 = 1 - float(resid @ resid) / ss if ss > 0 else 1.0
    t = sps.t.ppf(0.975, dof) if dof > 0 else math.nan
    return {"a": float(coef[0]), "b": float(coef[1]), "se_a": math.sqrt(cov[0, 0]), "se_b": math.sqrt(cov[1, 1]),
            "cov_ab": float(cov[0, 1]), "r2": r2, "n": n, "ci95_b": t * math.sqrt(cov[1, 1])}


def autocovariance(a, b=None):
    """The cross-covariance by FFT (the biased estimator),

        c_ab(t) = (1/n) sum_s (a_s - <a>)(b_{s+t} - <b>),   t = 0 .. n-1.

    Parameters
    ----------
    a : array_like
    b : array_like or None
        Sampled with a; None (or a itself) gives the autocovariance.

    Returns
    -------
    ndarray
        c_ab(t), length n.
    """
    a = np.asarray(a, dtype=float) - np.mean(a)
    b = a if b is None else np.asarray(b, dtype=float) - np.mean(b)
    n = a.size
    size = 1 << (2 * n - 1).bit_length()
    fa, fb = np.fft.rfft(a, size), np.fft.rfft(b, size)
    return np.fft.irfft(np.conj(fa) * fb, size)[:n] / n


def iat(x, c=5.0):
    """Integrated autocorrelation time tau_int = 1/2 + sum_{t=1}^{M} rho(t), in samples, with
    Sokal's automatic window: the smallest M with M >= c tau_int(M) (Sokal 1997, c = 5).
    Then var(<x>) = 2 tau_int var(x) / n; an AR(1) series x_t = r x_{t-1} + e_t has
    tau_int = (1 + r) / (2 (1 - r)).  Returns (tau_int, M)."""
    x = np.asarray(x, dtype=float)
    acov = autocovariance(x)
    if x.size < 2 or acov[0] <= 0:
        return 0.5, 0
    rho = acov / acov[0]
    taus = 0.5 + np.cumsum(rho[1:])
    for m in range(1, taus.size + 1):
        if m >= c * taus[m - 1]:
            return float(taus[m - 1]), m
    return float(taus[-1]), taus.size


def iat_se(x, c=5.0):
    """Standard error of the mean from the integrated autocorrelation time (iat):
    SE = sqrt(2 tau_int c(0) / n), c(0) the variance, with tau_int held at 1/2 or more (an
    apparent anti-correlation of a short series, down to a negative tau_int, gives the naive
    SE, never a smaller or an imaginary one).  Returns (se, tau_int)."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return float("nan"), float("nan")
    tau = max(iat(x, c)[0], 0.5)
    return math.sqrt(2.0 * tau * float(autocovariance(x)[0]) / x.size), tau


def mean_cov(a, b, c=5.0):
    """The covariance of the means of two series sampled together (tau and sigma of one run),

        cov(<a>, <b>) = (1/n) [c_ab(0) + sum_{t=1}^{M} (c_ab(t) + c_ba(t))],

    the window M the larger of the two series' Sokal windows (iat); with b = a it is
    iat_se(a)^2.

    Parameters
    ----------
    a, b : array_like
        Of equal length.
    c : float
        Sokal's window constant.

    Returns
    -------
    float
        cov(<a>, <b>); NaN for series shorter than 2.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size < 2:
        return float("nan")
    return _window_sum(a, b, max(iat(a, c)[1], iat(b, c)[1])) / a.size


def _window_sum(x, y, m):
    """c_xy(0) + sum_{t=1}^{m} (c_xy(t) + c_yx(t)): n times the covariance of the means."""
    cxy, cyx = autocovariance(x, y), autocovariance(y, x)
    return float(cxy[0] + np.sum(cxy[1:m + 1]) + np.sum(cyx[1:m + 1]))


def mean_corr(a, b, c=5.0):
    """The correlation of the means of two series sampled together,

        rho = C_ab / sqrt(C_aa C_bb),   C_xy = c_xy(0) + sum_{t=1}^{M} (c_xy(t) + c_yx(t)),

    all three sums over one window M (the larger of the two Sokal windows, as mean_cov), held
    to [-1, 1]; where a windowed variance sums below zero, the lag-0 correlation (M = 0).
    Times two SEs from iat_se it gives a covariance consistent with them: iat_se
    floors tau_int at 1/2 and mean_cov does not, so their plain ratio can fall far below the
    series' correlation.

    Parameters
    ----------
    a, b : array_like
        Of equal length.
    c : float
        Sokal's window constant.

    Returns
    -------
    float
        NaN for series shorter than 2 or without variance.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size < 2:
        return float("nan")
    for m in (max(iat(a, c)[1], iat(b, c)[1]), 0):      # 0: the windowed variances summed below zero
        caa, cbb = _window_sum(a, a, m), _window_sum(b, b, m)
        if caa > 0 and cbb > 0:
            return float(np.clip(_window_sum(a, b, m) / math.sqrt(caa * cbb), -1.0, 1.0))
    return float("nan")
