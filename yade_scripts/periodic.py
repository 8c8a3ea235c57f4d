"""The build and pack phases of the fully periodic cell (section 2.3.2), shared by the
Lees-Edwards scene and the LAMMPS reference scene (which packs here and shears in LAMMPS).

build: N spheres on the simple-cubic lattice at min(0.25, phi), random velocities (seeded),
       the engines of the contact law, dt.
pack:  shrink isotropically to phi exactly, then switch the shear v_y = gamma z on.
"""
import numpy as np

import packing
import parameters as P
import species


def build(O, p, cv, lattice_phi, extra_engines=()):
    from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator
    rng = np.random.default_rng(p["seed"])
    mat = species.material(p["contact_law"], p["rolling_law"], p["mu_s"], p["mu_r"],
                           cv["kn_target_N_m"], cv["kt_target_N_m"], P.DAMPING_RATIO, cv["mass_kg"],
                           P.DENSITY_KG_M3, cv["R_m"], p["kr_scale"])
    packing.lattice(O, p["N"], lattice_phi, cv["R_m"], mat, rng, p["pack_v_rms"], p["polydispersity"])
    O.engines = [ForceResetter(),
                 InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * cv["R_m"]),
                 species.interaction_loop(p["contact_law"])] + list(extra_engines) + [NewtonIntegrator(damping=0.0)]
    O.dt = cv["dt_s"]


def pack(O, p, cv, run, guards, sampler):
    """Shrink to phi exactly (the guards checked between chunks), then switch the shear on
    (homoDeform adds the mean flow); the phase's derived values and the structure after
    packing go into run.result."""
    def check(done):
        run.where = "packing, step %d" % done
        guards.check(sampler.measure(0.0))

    d = run.result["derived"]
    K = packing.shrink(O, d["lattice_phi"], p["phi"], p["pack_rate"], cv["dt_s"], on_chunk=check)
    packing.start_shear(O, p["gamma"])      # takes effect at the next step (the K-th shrink update)
    O.run(1, True)
    d.update(pack_steps=K, shear_iter0=O.iter, phi_after_pack=packing.solid_fraction(O))
    run.result["structure"]["after_pack"] = packing.structure_indicator(O)
