"""Standard-boundary (baffled box) shear of monodisperse spheres (Persson & Frenning 2013,
section 2.3.2, Fig. 2b, Fig. 9).

    yade -n -x yade_scripts/sbc_shear.py [aspect=2 N=4000 ...]

Periodic in x and y; a stationary base and a lid at fixed height H, both with baffles of
height 2 d across the flow (walls.py).  Flow along y, gradient along z.  The velocity
gradient of the cell stays zero throughout, so ViscElPhys's boundary defect does not apply
and every law of species.py may run here.  The run, in the order harness.run calls the hooks:

1. build   walls; N spheres with random velocities on a lattice between the baffles, with
           the lid raised so that the filling fraction is 0.25;
2. pack    the lid moves down to height H (phi exactly, free volume as defined in walls.py);
           compressing through the cell's velocity gradient would move the wall tiles without
           shrinking them (notes section 3), so this box is compressed by its lid, along z only;
           then every particle is brought to rest (the paper's SBC initial state);
3. shear   the lid moves along y at v = gamma H at fixed height, to gamma*t = strain_end;
4. sample  the lid and base forces over their area (as a shear cell measures), the contact
           stress tensor of the central region, coordination, overlap; escapes are a guard.

The framework (harness.Scene, harness.run) owns the loop, guards, checkpoints, stop signals
and the result file, as for the Lees-Edwards scene.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))   # the repository (yade -x: __file__ is yade's)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import numpy as np

import harness
import packing
import parameters as P
import sampling
import species
import walls


class BaffledBoxShear(harness.Scene):
    name, kind = "sbc_shear", "sbc"

    def __init__(self):
        super().__init__()
        p, dv = self.p, self.dv
        self.run.result["derived"] = dict(dv, lid_speed_m_s=dv["v_shear_m_s"], lattice_phi=min(P.LATTICE_PHI, p["phi"]))
        self.run.result["contact"] = dict(self.contact_record(), wall_friction_share=species.WALL_FRICTION_SHARE)
        self.box = None                        # walls.Box and the sampler: made in build, or reattached in restore

    def wall_sampler(self, ids):
        return sampling.WallSampler(self.O, self.p["contact_law"], self.law["stored_force_is_total"], P.DIAMETER_M,
                                    ids, self.box)

    def build(self):
        """Walls, then N spheres with random velocities on a lattice at filling fraction 0.25."""
        from yade import utils
        from yade._minieigenHP import Vector3
        from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Box_Aabb, NewtonIntegrator
        O, p, dv, d = self.O, self.p, self.dv, self.run.result["derived"]
        R, H = dv["R_m"], dv["H_m"]
        args = species.material_args(p, dv)
        particle_mat = O.materials.append(species.material(*args))
        wall_mat = O.materials.append(species.wall_material(*args))
        self.box = walls.Box(O, dv["L_m"], H, H * p["phi"] / d["lattice_phi"], P.DIAMETER_M, wall_mat)
        rng = np.random.default_rng(p["seed"])
        vel = rng.normal(0.0, p["pack_v_rms"] / np.sqrt(3.0), size=(p["N"], 3))
        ids = []
        for pos, v in zip(self.box.lattice_sites(p["N"], rng), vel - vel.mean(axis=0)):
            b = utils.sphere(pos, R, material=particle_mat, color=(0.6, 0.6, 0.6))
            b.state.vel = Vector3(*v)
            ids.append(O.bodies.append(b))
        O.engines = [
            ForceResetter(),                                     # forces and torques to zero
            InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()],   # pairs whose boxes overlap:
                                  verletDist=0.1 * R),           # spheres, base, lid, baffles
            species.interaction_loop(p["contact_law"], walls=True),  # sphere-sphere and sphere-box laws
        ] + self.extra + [                                       # the law's own engines (Scene.extra_engines)
            NewtonIntegrator(damping=0.0),                       # leapfrog, no numerical damping; the walls
        ]                                                        # are fixed bodies moved by their velocity
        O.dt = dv["dt_s"]
        self.sampler = self.wall_sampler(ids)
        d["particle_ids"] = [ids[0], ids[-1]]
        d["wall_ids"] = {"base": self.box.base, "lid": self.box.lid}

    def pack(self):
        """The lid moves down to H in K steps at about pack_rate * H, exactly; then rest."""
        from yade._minieigenHP import Vector3
        O, p, box, run = self.O, self.p, self.box, self.run
        dt, H, L = self.dv["dt_s"], self.dv["H_m"], self.dv["L_m"]
        travel = box.z_lid - (box.z_base + H)
        K = max(1, int(np.ceil(travel / (p["pack_rate"] * H * dt))))
        box.set_lid_velocity((0.0, 0.0, -travel / (K * dt)))
        harness.advance(O, K, 2000, self.check_packing)
        box.set_lid_velocity((0.0, 0.0, 0.0))
        for b in self.sampler.particles:
            O.bodies[b].state.vel = Vector3.Zero
            O.bodies[b].state.angVel = Vector3.Zero
        d = run.result["derived"]
        vol = packing.sphere_volume(O, self.sampler.particles)
        d.update(pack_steps=K, shear_iter0=O.iter, phi_after_pack=vol / box.free_volume(),
                 lid_height_error_m=box.z_lid - box.z_base - H, lid_y0_m=O.bodies[box.lid[0]].state.pos[1],
                 lattice_phi_actual=vol / (box.free_volume() + (box.z_lid0 - box.z_lid) * L * L))
        run.result["geometry"] = box.geometry()
        run.result["structure"]["after_pack"] = packing.structure_indicator(O, self.sampler.counted)
        ws = box.walls
        run.result["contact"]["yade_values"] = species.read_back(O, lambda i: i.id1 not in ws and i.id2 not in ws)
        run.result["contact"]["yade_values_wall"] = species.read_back(O, lambda i: i.id1 in ws or i.id2 in ws)

    def restore(self, state):
        """Re-attach the walls and the sampler to a scene loaded from a checkpoint."""
        d = state["result"]["derived"]
        self.box = walls.Box.reattach(self.O, state["result"]["geometry"], d["wall_ids"], self.dv["H_m"], P.DIAMETER_M)
        self.sampler = self.wall_sampler(range(d["particle_ids"][0], d["particle_ids"][1] + 1))
        self.sampler.rows = state["rows"]

    def shear(self):
        """The lid moves along y at v = gamma H (new or resumed run)."""
        self.box.set_lid_velocity((0.0, self.dv["v_shear_m_s"], 0.0))

    def finish(self):
        O, d, box = self.O, self.run.result["derived"], self.box
        vol = packing.sphere_volume(O, self.sampler.particles)
        d.update(lid_travel_m=O.bodies[box.lid[0]].state.pos[1] - d["lid_y0_m"],
                 lid_travel_expected_m=self.dv["v_shear_m_s"] * self.dv["dt_s"] * self.dv["shear_steps"],
                 strain_from_steps=self.p["gamma"] * self.dv["dt_s"] * (O.iter - d["shear_iter0"]),
                 phi_end=vol / box.free_volume())
        self.run.result["structure"]["end"] = packing.structure_indicator(O, self.sampler.counted)


if __name__ == "__main__":
    harness.run(BaffledBoxShear())
