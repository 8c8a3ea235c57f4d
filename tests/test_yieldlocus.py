"""The Mohr constructions against closed forms (notes/yield_locus_construction.md, sec. 1)."""
import math

import numpy as np
import pytest

from granshear_analysis import yieldlocus as yl


@pytest.mark.parametrize("phi_deg", [10.0, 30.0, 45.0])
def test_uys_closed_form(phi_deg):
    phi = math.radians(phi_deg)
    c = 0.4
    sc = yl.uys_circle(c, math.tan(phi))
    assert sc == pytest.approx(2 * c * (1 + math.sin(phi)) / math.cos(phi), rel=1e-12)
    assert sc == pytest.approx(2 * c * math.tan(math.radians(45 + phi_deg / 2)), rel=1e-12)
    # the circle (sc/2, sc/2) is tangent: distance from the centre to the line = radius
    d = (math.tan(phi) * sc / 2 + c) / math.sqrt(1 + math.tan(phi) ** 2)
    assert d == pytest.approx(sc / 2, rel=1e-12)


@pytest.mark.parametrize("tau_p", [6.40, 6.55, 6.73])
def test_mps_circle_through_P_tangent_and_smaller_root(tau_p):
    c, mu, sp = 0.5, 0.7, 9.0
    circ = yl.mps_circle(c, mu, sp, tau_p)
    assert circ.method == "tangent" and circ.flag == ""
    assert math.hypot(sp - circ.s, tau_p) == pytest.approx(circ.R, rel=1e-12)        # through P
    assert (mu * circ.s + c) / math.sqrt(1 + mu * mu) == pytest.approx(circ.R, rel=1e-12)  # tangent
    assert circ.sigma_T <= sp + 1e-12                                            # the right root
    assert circ.tau_T == pytest.approx(c + mu * circ.sigma_T, rel=1e-12)
    # the other root exists and touches the extrapolated locus beyond P, with a larger sigma_1
    k = 1 + mu * mu
    A, B = k * sp + mu * c, k * (sp ** 2 + tau_p ** 2) - c * c
    s_big = A + math.sqrt(A * A - B)
    R_big = math.hypot(sp - s_big, tau_p)
    assert s_big - R_big * mu / math.sqrt(k) > sp and s_big + R_big > circ.sigma1


def test_P_on_locus_is_the_end_point_circle():
    c, mu, sp = 0.3, 0.6, 9.0
    tp = c + mu * sp
    circ = yl.mps_circle(c, mu, sp, tp)
    assert circ.s == pytest.approx(sp + mu * tp, rel=1e-9)
    assert circ.R == pytest.approx(tp * math.sqrt(1 + mu * mu), rel=1e-9)


def test_P_above_locus_flagged_never_nan():
    circ = yl.mps_circle(0.3, 0.6, 9.0, 6.0)
    assert circ.method == "end-point" and "above the extrapolated yield locus" in circ.flag
    assert math.isfinite(circ.sigma1)
    with pytest.raises(ValueError, match="above the extrapolated"):
        yl.mps_circle(0.3, 0.6, 9.0, 6.0, fallback="raise")


def test_no_cohesion_effective_equals_internal():
    mu = 0.55
    sigma = np.array([3.0, 4, 5, 6, 7])
    r = yl.analyse_locus(sigma, mu * sigma, 9.0, mu * 9.0)
    assert r.tau_c == pytest.approx(0, abs=1e-12)
    assert r.mu_e == pytest.approx(mu, rel=1e-9)
    assert r.ffc == math.inf and r.flow_class == "free-flowing"
    assert r.sigma_c == 0 and "no cohesion" in r.cohesion_flag


def test_negative_cohesion_clamped_as_instruments_do():
    """A negative intercept: tau_c = 0 and the slope kept (sigma_c = 0, ffc infinite), flagged;
    the raw intercept and its SE kept; the MPS circle is the one of the clamped locus."""
    sigma = np.array([3.0, 4, 5, 6, 7])
    r = yl.analyse_locus(sigma, -0.05 + 0.5 * sigma, 9.0, 4.3)
    assert r.tau_c == 0 and r.tau_c_raw == pytest.approx(-0.05) and r.se_tau_c >= 0
    assert r.mu_i == pytest.approx(0.5) and r.sigma_c == 0 and r.ffc == math.inf
    assert "clamped" in r.cohesion_flag
    c = yl.mps_circle(0.0, 0.5, 9.0, 4.3)
    assert r.sigma1 == pytest.approx(c.sigma1)


def test_pre_shear_point_on_the_locus_is_not_a_fallback():
    """P constructed on the locus itself (the end-point circle's touching point) is tangent
    within round-off: no fallback, no flag (the discriminant came out about -1e-11 before)."""
    c, mu = 0.4, 0.55
    for sigma_p in (3.0, 6.1, 9.7, 15.3):
        tau_p = c + mu * sigma_p
        circ = yl.mps_circle(c, mu, sigma_p, tau_p)
        assert circ.method == "tangent" and circ.flag == ""
        assert circ.sigma_T == pytest.approx(sigma_p, rel=1e-6)


def test_fit_errors_and_r2():
    sigma = np.array([3.0, 4, 5, 6, 7])
    tau = 0.3 + 0.6 * sigma + np.array([0.01, -0.02, 0.0, 0.02, -0.01])
    f = yl.fit_linear(sigma, tau)
    X = np.column_stack([np.ones(5), sigma])
    coef = np.linalg.lstsq(X, tau, rcond=None)[0]
    assert (f.tau_c, f.mu_i) == pytest.approx(tuple(coef), rel=1e-12)
    assert 0.99 < f.r2 < 1 and f.se_mu_i > 0 and f.se_tau_c > f.se_mu_i
    with pytest.raises(ValueError, match="at least 3"):
        yl.fit_linear([3.0, 4.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="same normal stress"):
        yl.fit_linear([3.0, 3.0, 3.0], [1.0, 2.0, 3.0])


def test_uncertainty_propagation_against_monte_carlo():
    """Delta-method SEs of sigma_c, sigma_1 and mu_e against resampling the fit (tau_c, mu_i)."""
    sigma = np.array([3.0, 4, 5, 6, 7])
    tau = 0.4 + 0.6 * sigma + np.array([0.03, -0.05, 0.0, 0.05, -0.03])
    r = yl.analyse_locus(sigma, tau, 9.0, 5.6)
    f = yl.fit_linear(sigma, tau)
    rng = np.random.default_rng(0)
    cov = [[f.se_tau_c ** 2, f.cov], [f.cov, f.se_mu_i ** 2]]
    draws = rng.multivariate_normal([f.tau_c, f.mu_i], cov, size=4000)
    sc = [yl.uys_circle(c, m) for c, m in draws]
    mue = [yl.effective_locus(*(lambda q: (q.s, q.R))(yl.mps_circle(c, m, 9.0, 5.6)))[0] for c, m in draws]
    assert r.se_sigma_c == pytest.approx(np.std(sc), rel=0.1)
    assert r.se_mu_e == pytest.approx(np.std(mue), rel=0.15)


def test_prorating():
    tau = np.array([4.0, 3.5, 3.0, 2.5, 2.0])
    same = yl.prorate(tau, np.full(5, 5.0))
    assert np.array_equal(same, tau)
    pre = np.array([5.1, 4.9, 5.0, 5.05, 4.95])
    pro = yl.prorate(tau, pre)
    assert pro == pytest.approx(tau * pre.mean() / pre, rel=1e-15)
    assert np.array_equal(yl.prorate(tau, pre, "none"), tau)
    with pytest.raises(ValueError, match="prorating method"):
        yl.prorate(tau, pre, "astm")


def test_warren_spring_linear_case_agrees():
    """n = 1 makes Warren-Spring a straight line tau = C + (C/T) sigma: its numerical
    tangencies must reproduce the closed forms."""
    C, T = 0.4, 0.4 / 0.6
    mu = C / T
    assert yl.ws_uys(C, T, 1.0, 9.0) == pytest.approx(yl.uys_circle(C, mu), rel=1e-8)
    s1, a, R, method = yl.ws_mps(C, T, 1.0, 9.0, 5.6)
    assert method == "tangent"
    circ = yl.mps_circle(C, mu, 9.0, 5.6)
    assert s1 == pytest.approx(circ.sigma1, rel=1e-8)
    sigma = np.array([3.0, 4, 5, 6, 7])
    Cf, Tf, nf = yl.fit_warren_spring(sigma, yl.warren_spring(sigma, 0.3, 0.35, 1.1))
    assert (Cf, Tf, nf) == pytest.approx((0.3, 0.35, 1.1), rel=1e-4)


def test_flow_classes():
    assert yl.flowability(10.0, 5.0) == (2.0, "cohesive")
    assert yl.flowability(10.0, 0.5)[1] == "free-flowing"
    assert yl.flowability(10.0, 20.0)[1] == "not flowing"
