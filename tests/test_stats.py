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
