"""Two-sphere tests of every offered contact law against the formulas of eqs. 2-5."""
import math

import numpy as np

import pytest
from scipy.optimize import brentq

import parameters as P
import species
from conftest import run_probe

M = P.particle_mass()
M_EFF = M / 2.0
KN, ZETA = P.KN_N_PER_M, P.DAMPING_RATIO
W0 = math.sqrt(KN / M_EFF)
WD = W0 * math.sqrt(1 - ZETA ** 2)
CN = P.damping_coefficient(KN, M_EFF, ZETA)


def clipped_lsd(m_eff=M_EFF):
    """Head-on linear spring-dashpot with the attractive force clipped (ViscElPhys).

    Overlap x(t) = (v0/wd) exp(-zeta w0 t) sin(wd t) until the force kn x + cn x' reaches
    zero at t*; then no force acts and the spheres fly apart at x'(t*), the overlap reaching
    zero at t* + x(t*)/(-x'(t*)).  Returns (restitution, duration) for v0 = 1.
    """
    W0 = math.sqrt(KN / m_eff)
    WD = W0 * math.sqrt(1 - ZETA ** 2)
    CN = P.damping_coefficient(KN, m_eff, ZETA)
    x = lambda t: math.exp(-ZETA * W0 * t) * math.sin(WD * t) / WD
    xd = lambda t: math.exp(-ZETA * W0 * t) * (math.cos(WD * t) - ZETA * W0 / WD * math.sin(WD * t))
    f = lambda t: KN * x(t) + CN * xd(t)
    t_star = brentq(f, 0.5 * math.pi / WD, math.pi / WD)
    return -xd(t_star), t_star + x(t_star) / (-xd(t_star))


def test_paper_values():
    """The paper's contact numbers (SPEC.md): cn = 0.02290 N s/m, tc = 2.514e-6 s, e = 0.372."""
    assert CN == pytest.approx(0.02290, rel=1e-3)
    assert P.collision_time() == pytest.approx(2.514e-6, rel=1e-3)
    assert P.restitution_coefficient() == pytest.approx(0.3723, rel=1e-3)
    e_clip, t_clip = clipped_lsd()
    assert e_clip > P.restitution_coefficient() and t_clip < P.collision_time()


# Expected head-on (restitution, duration) per law, from its force law
HEAD_ON = {
    "frictvisco": (P.restitution_coefficient(), P.collision_time()),   # no clipping of Fn
    "viscel": clipped_lsd(),                                             # Fn clipped at 0
    "viscel_fixed": clipped_lsd(),                                       # the same law inside
    "cohfrict": (1.0, math.pi / W0),                                     # no dashpot
}


@pytest.mark.parametrize("law", sorted(species.LAWS))
def test_head_on(tmp_path, law):
    r = run_probe(tmp_path, "two_sphere", PROBE="head_on", LAW=law)
    e, t = HEAD_ON[law]
    assert r["restitution"] == pytest.approx(e, rel=0.01)
    assert r["duration_s"] == pytest.approx(t, rel=0.01)
    yv = r["yade_values"]
    assert yv["kn"] == pytest.approx(KN, rel=1e-9) and yv["ks"] == pytest.approx(KN, rel=1e-9)
    if species.LAWS[law]["dashpots"] != "none":
        assert yv["cn"] == pytest.approx(CN, rel=1e-9)


@pytest.mark.parametrize("law", sorted(species.LAWS))
def test_tangential_spring_and_coulomb_cap(tmp_path, law):
    """Fs = kt * displacement until it reaches mu_s * Fn, then stays on the cap (eq. 4)."""
    r = run_probe(tmp_path, "two_sphere", PROBE="tangential", LAW=law, MU_S="0.5")
    hist = r["history"]
    t0, fs0, fn0, _ = hist[0]
    t1, fs1, _, _ = hist[3]
    kt_measured = (fs1 - fs0) / ((t1 - t0) * r["slide_speed"])
    assert kt_measured == pytest.approx(P.KT_N_PER_M, rel=0.01)
    ratios = [fs / fn for _, fs, fn, _ in hist]
    assert max(ratios) <= 0.5 * (1 + 1e-9)
    assert ratios[-1] == pytest.approx(0.5, rel=1e-6)


def test_rolling_elastic_plastic(tmp_path):
    """cohfrict rolling: M = min(kr * theta, mu_r R |Fn|), theta = relative rolling angle,
    kr = ALPHA_KR R^2 kt; the cap is eq. 5's magnitude, the same at every spin."""
    mu_r = 0.1
    r = run_probe(tmp_path, "two_sphere", PROBE="rolling", LAW="cohfrict", ROLLING="elastic_plastic",
                  MU_R=str(mu_r))
    R = r["R"]
    kr = species.ALPHA_KR * R * R * P.KT_N_PER_M
    assert r["yade_values"]["kr"] == pytest.approx(kr, rel=1e-9)
    for spin in r["spins"]:
        w = spin["w"]
        for t, tz, tnorm, fn, fs in spin["history"]:
            expected = min(kr * 2 * w * t, mu_r * R * fn)
            assert tnorm == pytest.approx(expected, rel=1e-6)
            assert tz < 0                     # opposes the spin w of sphere 1 about +z
            assert fs < 1e-12                 # pure rolling: no sliding at the contact
        assert spin["history"][-1][2] == pytest.approx(mu_r * R * spin["history"][-1][3], rel=1e-9)


@pytest.mark.parametrize("law", ["frictvisco", "cohfrict"])
def test_no_rolling_law_no_torque(tmp_path, law):
    """Where mu_r = 0 no rolling law is built: pure rolling meets no torque at all."""
    r = run_probe(tmp_path, "two_sphere", PROBE="rolling", LAW=law, ROLLING="none")
    for spin in r["spins"]:
        assert all(tnorm == 0.0 for _, _, tnorm, _, _ in spin["history"])


# A sphere on a fixed tile: effective mass m (the wall's is infinite), damping ratio 0.3
W0_WALL = math.sqrt(KN / M)
WALL = {
    "frictvisco": (P.restitution_coefficient(), P.collision_time(KN, M, ZETA)),
    "viscel": clipped_lsd(m_eff=M),
    "viscel_fixed": clipped_lsd(m_eff=M),
    "cohfrict": (1.0, math.pi / W0_WALL),
}


@pytest.mark.parametrize("law", sorted(species.LAWS))
def test_wall_contact_damping_and_friction(tmp_path, law):
    """Wall contacts: kn as for particles, damping ratio 0.3 with the particle mass as the
    effective mass (ViscElMat's naive setting would give 0.3/sqrt(2)), friction 60 %."""
    rolling = "elastic_plastic" if law == "cohfrict" else "none"
    r = run_probe(tmp_path, "two_sphere", PROBE="wall_bounce", LAW=law, ROLLING=rolling, MU_S="0.5")
    e, t = WALL[law]
    assert r["restitution"] == pytest.approx(e, rel=0.01)
    assert r["duration_s"] == pytest.approx(t, rel=0.01)
    yv = r["yade_values"]
    assert yv["kn"] == pytest.approx(KN, rel=1e-9)
    assert yv["tangensOfFrictionAngle"] == pytest.approx(0.6 * 0.5, rel=1e-9)
    if species.LAWS[law]["dashpots"] != "none":
        assert yv["cn"] == pytest.approx(P.damping_coefficient(KN, M, ZETA), rel=1e-9)
    if rolling != "none":
        assert yv["maxRollPl"] == pytest.approx(0.6 * 0.1 * P.DIAMETER_M / 2, rel=1e-9)


@pytest.mark.parametrize("x", [0.45, 0.95, 1.05])
def test_viscous_rolling_stability_bound(tmp_path, x):
    """ViscElPhys's viscous rolling (mRtype=1) on one contact: the relative spin obeys
    dw/dt = -2 mR |Fn| w / I, which YADE's explicit step turns into w <- (1 - 2x) w with
    x = mR |Fn| dt / I: stable iff x <= 1.  In a packing the torques of all contacts of a
    particle add up, so the bound is mR <= I / (dt max_i sum_c |Fn_c|) (docs/CONTACT_LAWS.md)."""
    r = run_probe(tmp_path, "two_sphere", PROBE="viscous_roll", MR_X=str(x))
    assert r["yade_values"]["mR"] == pytest.approx(r["mR"], rel=1e-9)
    w = r["rel_spin"]
    ratios = [b / a for a, b in zip(w[:7], w[1:8])]          # while far above round-off
    assert np.allclose(ratios, 1 - 2 * x, rtol=1e-6)
    if x <= 1:
        assert abs(w[-1]) < abs(w[0])
    else:
        assert abs(w[-1]) > 10 * abs(w[0])
