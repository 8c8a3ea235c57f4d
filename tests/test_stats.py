"""Block-averaged standard errors against series with a known answer."""
import math

import numpy as np
import pytest

from granshear_analysis.stats import block_se, mean_se, ratio_se, slope_two_series


def ar1(n, rho, rng):
    x = np.empty(n)
    x[0] = rng.normal()
    e = rng.normal(size=n) * math.sqrt(1 - rho ** 2)
    for k in range(1, n):
        x[k] = rho * x[k - 1] + e[k]
    return x


def test_white_noise_se_is_naive():
    rng = np.random.default_rng(1)
    x = rng.normal(size=4096)
    se, n_eff = block_se(x)
    assert se == pytest.approx(1 / math.sqrt(4096), rel=0.25)


def test_correlated_se_matches_theory():
    """AR(1) with rho: SE^2 = (1/n) (1+rho)/(1-rho) asymptotically; the naive SE is too small."""
    rng = np.random.default_rng(2)
    rho, n = 0.9, 2 ** 15
    x = ar1(n, rho, rng)
    se, n_eff = block_se(x)
    theory = math.sqrt((1 + rho) / (1 - rho) / n)
    assert se == pytest.approx(theory, rel=0.3)
    assert se > 3 * np.std(x) / math.sqrt(n)
    assert n_eff < n / 10


def test_ratio_se_delta_method():
    rng = np.random.default_rng(3)
    a = 0.4 * 10 + rng.normal(size=2000) * 0.1
    b = 10 + rng.normal(size=2000) * 0.1
    r = ratio_se(a, b)
    assert r["mean"] == pytest.approx(0.4, rel=1e-2)
    theory = math.sqrt(0.1 ** 2 + 0.4 ** 2 * 0.1 ** 2) / 10 / math.sqrt(2000)
    assert r["se"] == pytest.approx(theory, rel=0.3)
    assert math.isnan(mean_se([1.0])["se"])


def test_slope_two_series_closed_form():
    """Independent white noise: SE(m)^2 = (s_y^2 + m^2 s_x^2)(1/n_a + 1/n_b) / dx^2; and a
    y that follows x exactly within each run (correlated noise) has an SE near 0, far below
    what adding the SEs of the four means would give."""
    rng = np.random.default_rng(4)
    n, m, sx, sy = 4096, 0.35, 0.2, 0.1
    xa, xb = 10 + sx * rng.normal(size=n), 4 + sx * rng.normal(size=n)
    ya, yb = 1 + m * 10 + sy * rng.normal(size=n), 1 + m * 4 + sy * rng.normal(size=n)
    r = slope_two_series(ya, xa, yb, xb)
    assert r["mean"] == (ya.mean() - yb.mean()) / (xa.mean() - xb.mean())
    theory = math.sqrt((sy ** 2 + m ** 2 * sx ** 2) * 2 / n) / 6
    assert r["se"] == pytest.approx(theory, rel=0.3)
    r = slope_two_series(1 + m * xa + 1e-6 * rng.normal(size=n), xa, 1 + m * xb, xb)
    assert r["mean"] == pytest.approx(m, rel=1e-6)
    naive = math.hypot(m * sx, m * sx) / math.sqrt(n) / 6
    assert r["se"] < naive / 100


def test_iat_se_matches_ar1_with_known_integrated_time():
    """AR(1) of correlation time T samples (r = exp(-1/T)): tau_int = (1 + r)/(2 (1 - r)).
    Over 300 series of 900 samples (a 3-12 window), the mean of the autocorrelation
    variance estimate is within 10 % of the true variance of the mean, and its tau_int within
    15 %; the block SE's plateau reads low (the reason for the new estimator)."""
    from granshear_analysis.stats import iat, iat_se
    rng = np.random.default_rng(11)
    n = 900
    for T in (10.0, 20.0):
        r = math.exp(-1.0 / T)
        tau_true = (1 + r) / (2 * (1 - r))
        se_true = math.sqrt(2 * tau_true / n)          # unit-variance AR(1)
        v_iat, v_blk, taus = [], [], []
        for _ in range(300):
            x = ar1(n + 200, r, rng)[200:]
            v_iat.append(iat_se(x)[0] ** 2)
            v_blk.append(block_se(x)[0] ** 2)
            taus.append(iat(x)[0])
        assert math.sqrt(np.mean(v_iat)) / se_true == pytest.approx(1.0, abs=0.10)
        assert np.mean(taus) == pytest.approx(tau_true, rel=0.15)
        assert np.median(np.sqrt(v_blk)) < np.median(np.sqrt(v_iat))


def test_mean_cov_of_correlated_pair():
    """b = a + independent noise: cov(<a>, <b>) = var(<a>); with b = a it is iat_se(a)^2,
    and with b independent of a it is near 0 against var(<a>)."""
    from granshear_analysis.stats import iat_se, mean_cov
    rng = np.random.default_rng(12)
    a = ar1(20000, 0.8, rng)
    assert mean_cov(a, a) == pytest.approx(iat_se(a)[0] ** 2, rel=1e-9)
    b = a + rng.normal(size=a.size)
    assert mean_cov(a, b) == pytest.approx(iat_se(a)[0] ** 2, rel=0.2)
    c = ar1(20000, 0.8, rng)
    assert abs(mean_cov(a, c)) < 0.3 * iat_se(a)[0] ** 2


def test_iat_se_of_an_anticorrelated_short_series_is_the_naive_one():
    """x_t alternating about its mean: rho(1) near -1, tau_int below 1/2 (negative here); the
    SE is held at the naive sqrt(c(0)/n), not imaginary (it raised a math domain error)."""
    from granshear_analysis.stats import autocovariance, iat, iat_se
    x = np.array([1.0, -1.0] * 10) + 0.01 * np.arange(20)
    assert iat(x)[0] < 0.5
    se, tau = iat_se(x)
    assert tau == 0.5 and se == pytest.approx(math.sqrt(autocovariance(x)[0] / x.size))
