"""A small sheared viscel_fixed cell for the probes (viscel_inner.py, viscel_cache.py), and
how the probes switch viscel_fixed's boundary correction on after the packing (also
stress_check.py)."""
import numpy as np

import packing
import parameters as P
import species

PHI, GAMMA, MU_S = 0.6, 100.0, 0.5


def add_correction(O, law, mu_s):
    """Put `law`'s extra engines (viscel_fixed's boundary correction; none for the other laws)
    before the NewtonIntegrator, the last engine.  The probes pack with the stock law and call
    this at the start of the shear: they test the correction while the cell is sheared, and
    during the isotropic shrink it corrects every pair across any boundary, at 40 x the stock
    law's cost (N 150: 190 s against 5 s for the pack alone).  At the switch the boundary
    contacts start their shear history afresh, as newly made contacts do."""
    O.engines = O.engines[:-1] + species.extra_engines(law, O, mu_s) + O.engines[-1:]


def sheared_viscel_fixed_cell(O, N, seed, shear_steps):
    """N spheres packed to PHI at tc/50 with the stock viscel law, then sheared at GAMMA for
    shear_steps with viscel_fixed (add_correction)."""
    from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator
    R, m = P.DIAMETER_M / 2.0, P.particle_mass()
    dt = P.collision_time() / 50.0
    mat = species.material("viscel_fixed", "none", MU_S, 0.0, P.KN_N_PER_M, P.KT_N_PER_M, P.DAMPING_RATIO, m,
                           P.DENSITY_KG_M3, R)
    packing.lattice(O, N, 0.25, R, mat, np.random.default_rng(seed), 0.5)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * R),
                 species.interaction_loop("viscel_fixed"), NewtonIntegrator(damping=0.0)]
    O.dt = dt
    packing.shrink(O, 0.25, PHI, 400.0, dt)
    add_correction(O, "viscel_fixed", MU_S)
    packing.start_shear(O, GAMMA)
    O.run(shear_steps, True)
