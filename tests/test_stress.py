"""The contact stress tensor of eq. 6 against a hand sum, and the stored contact forces
against the forces applied to the bodies (so the dashpot terms are in the stress)."""
import numpy as np
import pytest

from conftest import run_probe


@pytest.mark.parametrize("law,rolling", [("frictvisco", "none"), ("cohfrict", "elastic_plastic"),
                                         ("viscel_fixed", "none")])
def test_stress_equals_hand_sum(tmp_path, law, rolling):
    r = run_probe(tmp_path, "stress_check", LAW=law, ROLLING=rolling)
    assert r["contacts"] > 100
    scene, hand = np.array(r["stress_scene"]), np.array(r["stress_hand"])
    assert np.abs(scene - hand).max() <= 1e-9 * np.abs(hand).max()
    assert np.trace(hand) > 0                           # compression positive
    # every body's contact forces add up to what Newton integrated: nothing is missing (for
    # viscel_fixed: the tangential dashpot recomputed here, and the boundary corrections)
    tol = 1e-12 if law != "viscel_fixed" else 1e-9       # the recomputed dashpot: round-off
    assert r["max_force_diff_N"] <= tol * r["max_force_N"] + 1e-18
    if law != "cohfrict":
        assert r["cn"] > 0                              # ... and this law has a dashpot
