"""Lees-Edwards simple shear of monodisperse spheres (Persson & Frenning 2013, section 2.3.2).

    yade -n -x yade_scripts/lebc_shear.py [name=value ...]      # one run, defaults otherwise
    yade-batch ... studies/<table> yade_scripts/lebc_shear.py    # one table line per job

A fully periodic cubic cell, no walls, no gravity.  Flow along y, velocity gradient along z.
Phases, as in the paper's method section:

1. build   N spheres with random velocities on a simple-cubic lattice at filling fraction 0.25;
2. pack    shrink the cell isotropically to the target phi (exactly);
3. shear   at constant volume with the velocity gradient v_y = gamma z (Lees-Edwards images
           move with v = gamma L), up to gamma*t = strain_end, the cell flipped as needed;
4. sample  every sample_strain: the contact stress tensor of eq. 6 and the kinetic stress,
           coordination, overlap, sliding fraction; steady-state means over the window.

Parameters: yade_scripts/parameters.py (or `make params`).  Contact law: species.py.
Result file: docs/RESULT_FORMAT.md; it goes to $GRANSHEAR_RESULTS/<description>.json.
"""
import os
import sys

sys.path[:0] = [os.path.dirname(os.path.abspath(sys.argv[0])),
                os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))]

import harness
import packing
import parameters as P
import sampling
import species

p, description, explicit = harness.read_params("lebc")     # refused here if invalid

import numpy as np
from yade import O
from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator

R = P.DIAMETER_M / 2.0
m = P.particle_mass()
tc = P.collision_time(P.KN_N_PER_M, m / 2.0, P.DAMPING_RATIO)
dt = p["dt_frac"] * tc
L = P.cell_side(p["N"], p["phi"])
shear_steps = int(round(p["strain_end"] / (p["gamma"] * dt)))
sample_every = max(1, int(round(p["sample_strain"] / (p["gamma"] * dt))))
law = species.LAWS[p["contact_law"]]

run = harness.Run("lebc_shear", p, description, explicit)
run.result["derived"] = {"d_m": P.DIAMETER_M, "R_m": R, "density_kg_m3": P.DENSITY_KG_M3,
                         "mass_kg": m, "kn_target_N_m": P.KN_N_PER_M, "kt_target_N_m": P.KT_N_PER_M,
                         "damping_ratio": P.DAMPING_RATIO, "tc_s": tc, "dt_s": dt,
                         "L_m": L, "H_m": L, "lattice_phi": min(P.LATTICE_PHI, p["phi"]),
                         "shear_steps": shear_steps, "sample_every_steps": sample_every}
run.result["contact"] = {"law": p["contact_law"], "rolling_law": p["rolling_law"],
                         "deviation_from_paper": law["deviation"], "dashpots": law["dashpots"]}

with run:
    # --- 1. build --------------------------------------------------------------------
    run.phase("build")
    rng = np.random.default_rng(p["seed"])
    mat = species.material(p["contact_law"], p["rolling_law"], p["mu_s"], p["mu_r"],
                           P.KN_N_PER_M, P.KT_N_PER_M, P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R)
    packing.lattice(O, p["N"], run.result["derived"]["lattice_phi"], R, mat, rng, p["pack_v_rms"])
    O.engines = [ForceResetter(),
                 InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * R),
                 species.interaction_loop(p["contact_law"]),
                 NewtonIntegrator(damping=0.0)]
    O.dt = dt
    sampler = sampling.Sampler(O, p["contact_law"], law["stored_force_is_total"], P.DIAMETER_M, p["N"])
    ke_ref = 0.5 * p["N"] * m * ((p["gamma"] * L) ** 2 + p["pack_v_rms"] ** 2)
    guards = harness.Guards(p["max_overlap"], p["max_ke_factor"], ke_ref)
    run.series_fn = sampler.series
    run.end_phase("build", 0)

    # --- 2. pack -----------------------------------------------------------------------
    run.phase("pack")

    def check_packing(done):
        run.where = "packing, step %d" % done
        guards.check(sampler.measure(0.0))

    K = packing.shrink(O, run.result["derived"]["lattice_phi"], p["phi"], p["pack_rate"], dt,
                       on_chunk=check_packing)
    packing.start_shear(O, p["gamma"])      # takes effect at the next step (the K-th shrink update)
    O.run(1, True)
    shear_iter0 = O.iter                     # first step sheared with gamma (deferred velGrad)
    run.result["derived"]["pack_steps"] = K
    run.result["derived"]["phi_after_pack"] = packing.solid_fraction(O)
    run.result["structure"]["after_pack"] = packing.structure_indicator(O)
    run.result["contact"]["yade_values"] = species.read_back(O)
    run.end_phase("pack", K)

    # --- 3. shear and 4. sample --------------------------------------------------------
    run.phase("shear")
    sampler.sample(0.0)

    def on_sample(done):
        strain = p["gamma"] * dt * done
        run.where = "shear, gamma*t = %.4f" % strain
        guards.check(sampler.sample(strain))
        run.tick(strain, p["strain_end"], done, shear_steps, p["N"])

    harness.advance(O, shear_steps, sample_every, on_sample)
    run.end_phase("shear", shear_steps)

    trsf = O.cell.trsf
    run.result["derived"].update({
        "cell_strain": trsf[1, 2] / trsf[2, 2], "strain_from_steps": p["gamma"] * dt * (O.iter - shear_iter0),
        "phi_end": packing.solid_fraction(O)})
    run.result["structure"]["end"] = packing.structure_indicator(O)
    run.result["structure"]["indicator"] = "<max_i |n_i|> of contact normals: 1 crystal, 0.83 isotropic"
    run.result["steady"] = sampling.steady_state(sampler.series(), p["window_start"], p["window_end"])
    total_steps = K + 1 + shear_steps
    wall_shear = run.result["cost"]["phases_s"]["shear"]
    run.result["cost"].update({"steps": total_steps,
                               "shear_particle_steps_per_s": p["N"] * shear_steps / wall_shear,
                               "particle_steps": p["N"] * total_steps})
