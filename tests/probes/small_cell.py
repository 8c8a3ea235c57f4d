"""A small sheared viscel_fixed cell for the probes (viscel_inner.py, viscel_cache.py)."""
import numpy as np

import packing
import parameters as P
import species

PHI, GAMMA, MU_S = 0.6, 100.0, 0.5


def sheared_viscel_fixed_cell(O, N, seed, shear_steps):
    """N spheres packed to PHI at tc/50 with viscel_fixed, sheared at GAMMA for shear_steps."""
    from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator
    R, m = P.DIAMETER_M / 2.0, P.particle_mass()
    dt = P.collision_time() / 50.0
    mat = species.material("viscel_fixed", "none", MU_S, 0.0, P.KN_N_PER_M, P.KT_N_PER_M, P.DAMPING_RATIO, m,
                           P.DENSITY_KG_M3, R)
    packing.lattice(O, N, 0.25, R, mat, np.random.default_rng(seed), 0.5)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * R),
                 species.interaction_loop("viscel_fixed")] + species.extra_engines("viscel_fixed", O, MU_S) + \
                [NewtonIntegrator(damping=0.0)]
    O.dt = dt
    packing.shrink(O, 0.25, PHI, 400.0, dt)
    packing.start_shear(O, GAMMA)
    O.run(shear_steps, True)
