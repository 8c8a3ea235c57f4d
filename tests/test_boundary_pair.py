"""The Lees-Edwards boundary-pair test (SPEC.md; tests/probes/boundary_pair.py).

The laws species.py marks as valid under Lees-Edwards must pass it; stock ViscElPhys is a
documented expected failure (strict), so a YADE that fixes the image velocity is noticed.
"""
import pytest

import species
from conftest import run_probe


def forces(tmp_path, law):
    r = run_probe(tmp_path, "boundary_pair", LAW=law)
    assert r["boundary"]["cellDist"][2] != 0 and r["inner"]["cellDist"] == [0, 0, 0]
    return r["boundary"]["shear_force_norm_N"], r["inner"]["shear_force_norm_N"]


@pytest.mark.parametrize("law", species.LEBC_OK)
def test_boundary_pair_passes(tmp_path, law):
    fb, fi = forces(tmp_path, law)
    assert fi > 1e-3                              # the pair is really sheared
    assert fb == pytest.approx(fi, rel=1e-6)


@pytest.mark.xfail(strict=True, reason="YADE 2023.02a ViscElPhys: wrong sign of the image "
                   "velocity across the sheared boundary (SPEC.md); measured 19x the inner force")
def test_boundary_pair_viscel_stock(tmp_path):
    assert not species.LAWS["viscel"]["lebc_ok"]
    fb, fi = forces(tmp_path, "viscel")
    assert fb == pytest.approx(fi, rel=1e-6)


def test_viscel_fixed_leaves_inner_contacts_bitwise(tmp_path):
    r = run_probe(tmp_path, "viscel_inner")
    assert r["n_inner"] > 100 and r["n_boundary"] > 5
    assert r["inner_same"] and r["free_bodies_same"] and r["n_free_bodies"] > 50
    assert r["boundary_changed"] == r["n_boundary"]          # and it does change the others


def test_viscel_fixed_candidate_cache_is_bitwise(tmp_path):
    """The list of boundary candidates, rebuilt only when the collider runs, gives the same
    trajectory as looking at every interaction every step (2000 steps: several collider runs,
    contacts made and lost across the boundary)."""
    r = run_probe(tmp_path, "viscel_cache", STEPS="2000")
    assert r["corrected_full"] > 10
    assert r["identical"], "max difference %g" % r["max_diff"]
