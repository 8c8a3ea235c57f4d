"""Standard-boundary (baffled box) shear of monodisperse spheres (Persson & Frenning 2013,
section 2.3.2, Fig. 2b, Fig. 9).

    yade -n -x yade_scripts/sbc_shear.py [aspect=2 N=4000 ...]

Periodic in x and y; a stationary base and a lid at fixed height H, both with baffles of
height 2 d across the flow (walls.py).  Flow along y, gradient along z.  The velocity
gradient of the cell stays zero throughout, so ViscElPhys's boundary defect does not apply
and every law of species.py may run here.  Phases:

1. build   walls; N spheres with random velocities on a lattice between the baffles, with
           the lid raised so that the filling fraction is 0.25;
2. pack    the lid moves down to height H (phi exactly, free volume as defined in walls.py);
           compressing through the cell's velocity gradient would move the wall tiles without
           shrinking them (notes section 3), so this box is compressed by its lid, along z only;
           then every particle is brought to rest (the paper's SBC initial state);
3. shear   the lid moves along y at v = gamma H at fixed height, to gamma*t = strain_end;
4. sample  the lid and base forces over their area (as a shear cell measures), the contact
           stress tensor of the central region, coordination, overlap; escapes are a guard.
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
import walls

p, description, explicit = harness.read_params("sbc")      # refused here if invalid

import numpy as np
from yade import O, utils
from yade._minieigenHP import Vector3
from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Box_Aabb, NewtonIntegrator

dv = P.derived(p, "sbc")           # dt, the box, the lid's speed, the schedule, the guard's reference
cv = dv
R, m, kn, kt, dt = cv["R_m"], cv["mass_kg"], cv["kn_target_N_m"], cv["kt_target_N_m"], cv["dt_s"]
L, H, v_lid, shear_steps = dv["L_m"], dv["H_m"], dv["v_shear_m_s"], dv["shear_steps"]
law = species.LAWS[p["contact_law"]]

run = harness.Run("sbc_shear", p, description, explicit)
checkpoint = harness.Checkpoint(run)
run.result["derived"] = dict(dv, lid_speed_m_s=v_lid, lattice_phi=min(P.LATTICE_PHI, p["phi"]))
run.result["contact"] = {"law": p["contact_law"], "rolling_law": p["rolling_law"],
                         "deviation_from_paper": law["deviation"], "dashpots": law["dashpots"],
                         "wall_friction_share": species.WALL_FRICTION_SHARE,
                         "measured_deviation": species.measured_deviation(p["contact_law"], p["mu_r"])}
guards = harness.Guards(p["max_overlap"], p["max_ke_factor"], dv["ke_ref_J"])
args = (p["contact_law"], p["rolling_law"], p["mu_s"], p["mu_r"], kn, kt, P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R,
        p["kr_scale"])
box = None
sampler = None
extra = species.extra_engines(p["contact_law"], O, p["mu_s"]) + species.rolling_engines(p, O, cv)  # re-armed after a restore


def build():
    """Walls, then N spheres with random velocities on a lattice at filling fraction 0.25."""
    global box, sampler
    particle_mat = O.materials.append(species.material(*args))
    wall_mat = O.materials.append(species.wall_material(*args))
    H0 = H * p["phi"] / run.result["derived"]["lattice_phi"]
    box = walls.Box(O, L, H, H0, P.DIAMETER_M, wall_mat)
    rng = np.random.default_rng(p["seed"])
    vel = rng.normal(0.0, p["pack_v_rms"] / np.sqrt(3.0), size=(p["N"], 3))
    ids = []
    for pos, v in zip(box.lattice_sites(p["N"], rng), vel - vel.mean(axis=0)):
        b = utils.sphere(pos, R, material=particle_mat, color=(0.6, 0.6, 0.6))
        b.state.vel = Vector3(*v)
        ids.append(O.bodies.append(b))
    O.engines = [ForceResetter(),
                 InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()], verletDist=0.1 * R),
                 species.interaction_loop(p["contact_law"], walls=True)] + extra + [NewtonIntegrator(damping=0.0)]
    O.dt = dt
    sampler = sampling.WallSampler(O, p["contact_law"], law["stored_force_is_total"], P.DIAMETER_M, ids, box)
    run.series_fn = sampler.series
    run.result["derived"]["particle_ids"] = [ids[0], ids[-1]]
    run.result["derived"]["wall_ids"] = {"base": box.base, "lid": box.lid}


def pack():
    """The lid moves down to H in K steps at about pack_rate * H, exactly; then rest."""
    travel = box.z_lid - (box.z_base + H)
    K = max(1, int(np.ceil(travel / (p["pack_rate"] * H * dt))))
    box.set_lid_velocity((0.0, 0.0, -travel / (K * dt)))

    def check(done):
        run.where = "packing, step %d" % done
        guards.check(sampler.measure(0.0))

    harness.advance(O, K, 2000, check)
    box.set_lid_velocity((0.0, 0.0, 0.0))
    for b in sampler.particles:
        O.bodies[b].state.vel = Vector3.Zero
        O.bodies[b].state.angVel = Vector3.Zero
    d = run.result["derived"]
    vol = packing.sphere_volume(O, sampler.particles)
    d.update(pack_steps=K, shear_iter0=O.iter, phi_after_pack=vol / box.free_volume(),
             lid_height_error_m=box.z_lid - box.z_base - H, lid_y0_m=O.bodies[box.lid[0]].state.pos[1],
             lattice_phi_actual=vol / (box.free_volume() + (box.z_lid0 - box.z_lid) * L * L))
    run.result["geometry"] = box.geometry()
    run.result["structure"]["after_pack"] = packing.structure_indicator(O, sampler.counted)
    walls_ = box.walls
    run.result["contact"]["yade_values"] = species.read_back(O, lambda i: i.id1 not in walls_ and i.id2 not in walls_)
    run.result["contact"]["yade_values_wall"] = species.read_back(O, lambda i: i.id1 in walls_ or i.id2 in walls_)


def restore(state):
    """Re-attach the walls and the sampler to a scene loaded from a checkpoint."""
    global box, sampler
    d = state["result"]["derived"]
    box = walls.Box.reattach(O, state["result"]["geometry"], d["wall_ids"], H, P.DIAMETER_M)
    ids = range(d["particle_ids"][0], d["particle_ids"][1] + 1)
    sampler = sampling.WallSampler(O, p["contact_law"], law["stored_force_is_total"], P.DIAMETER_M, ids, box)
    sampler.rows = state["rows"]
    run.series_fn = sampler.series


with run:
    start = harness.start_or_resume(O, run, checkpoint, p, build, pack, restore)
    run.phase("shear", start)
    box.set_lid_velocity((0.0, v_lid, 0.0))
    harness.shear_loop(O, run, checkpoint, sampler, guards, p, dt, shear_steps, start)
    run.end_phase("shear", shear_steps - start)

    d = run.result["derived"]
    vol = packing.sphere_volume(O, sampler.particles)
    d.update(lid_travel_m=O.bodies[box.lid[0]].state.pos[1] - d["lid_y0_m"],
             lid_travel_expected_m=v_lid * dt * shear_steps,
             strain_from_steps=p["gamma"] * dt * (O.iter - d["shear_iter0"]), phi_end=vol / box.free_volume())
    run.result["structure"]["end"] = packing.structure_indicator(O, sampler.counted)
    harness.finish(run, checkpoint, p, sampler, d["pack_steps"] + shear_steps, shear_steps, start)
