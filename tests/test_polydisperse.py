"""The polydisperse control (parameters polydispersity, packing.radii): radii uniform in
R (1 +- w), the cell packed to phi exactly, and a monodisperse run that draws as before."""
import json
import os

import numpy as np

import packing
import parameters as P
from conftest import SCRIPTS, run_yade


def test_radii_draw_nothing_when_monodisperse():
    rng_a, rng_b = np.random.default_rng(4), np.random.default_rng(4)
    r = packing.radii(100, 2e-4, 0.0, rng_a)
    assert np.all(r == 2e-4) and rng_a.random() == rng_b.random()     # the generator untouched
    w = packing.radii(10000, 2e-4, 0.05, rng_a)
    assert w.min() >= 2e-4 * 0.95 and w.max() <= 2e-4 * 1.05 and abs(w.mean() / 2e-4 - 1) < 0.002


def test_names_and_ranges():
    assert P.run_name(P.validate(dict(mu_r=0.0, polydispersity=0.05))).endswith("_frictvisco_pd0.05_s1")
    assert "pd" not in P.run_name(P.validate(dict(mu_r=0.0)))
    for bad, scene in ((0.3, "lebc"), (0.05, "sbc")):
        try:
            P.validate(dict(mu_r=0.0, polydispersity=bad, N=250), scene)
            raise AssertionError("accepted %r in %s" % (bad, scene))
        except P.ParameterError as exc:
            assert "polydispersity" in str(exc)


def test_a_polydisperse_cell_packs_to_phi(tmp_path):
    run_yade(os.path.join(SCRIPTS, "lebc_shear.py"),
             ["N=150", "phi=0.6", "mu_r=0", "strain_end=0.1", "window_start=0.05", "window_end=0.1",
              "sample_strain=0.005", "polydispersity=0.05"], env={"GRANSHEAR_RESULTS": str(tmp_path)})
    (f,) = [x for x in os.listdir(tmp_path) if x.endswith(".json")]
    r = json.load(open(tmp_path / f))
    assert r["status"] == "complete" and "_pd0.05_" in f
    assert abs(r["derived"]["phi_after_pack"] - 0.6) < 1e-9 and r["params"]["polydispersity"] == 0.05
