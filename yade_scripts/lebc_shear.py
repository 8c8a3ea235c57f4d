"""Lees-Edwards simple shear of monodisperse spheres (Persson & Frenning 2013, section 2.3.2).

    yade -n -x yade_scripts/lebc_shear.py [name=value ...]      # one run, defaults otherwise
    yade-batch ... studies/<table> yade_scripts/lebc_shear.py    # one table line per job

A fully periodic cubic cell, no walls, no gravity.  Flow along y, velocity gradient along z.
The run, in the order harness.run calls the hooks:

1. build   N spheres with random velocities on a simple-cubic lattice at filling fraction 0.25;
2. pack    shrink the cell isotropically to the target phi (exactly);
3. shear   at constant volume with the velocity gradient v_y = gamma z (Lees-Edwards images
           move with v = gamma L), up to gamma*t = strain_end, the cell flipped as needed;
4. sample  every sample_strain: the contact stress tensor of eq. 6 and the kinetic stress,
           coordination, overlap, sliding fraction, Q6; steady-state means over the window.

The framework (harness.Scene, harness.run) owns the loop, the guards, the checkpoints every
checkpoint_strain (started again with the same parameters, the run resumes from its last
one, bitwise identical at one thread), the stop signals and the result file.
Parameters: yade_scripts/parameters.py (`make params`).  Contact law: species.py.
Result file: docs/RESULT_FORMAT.md; it goes to $GRANSHEAR_RESULTS/<description>.json.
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


class LeesEdwardsShear(harness.Scene):
    name, kind = "lebc_shear", "lebc"
    TANGENTIAL_SPRINGS = ("truncate",)        # YADE's laws reset the spring on sliding (Cundall-Strack)

    def __init__(self):
        super().__init__()
        p, dv = self.p, self.dv
        if p["tangential_spring"] not in self.TANGENTIAL_SPRINGS:
            harness.refuse(P.ParameterError("tangential_spring=%r: %s has %s only (keep: yade_scripts/lammps_shear.py)"
                                            % (p["tangential_spring"], self.name, ", ".join(self.TANGENTIAL_SPRINGS))))
        self.lattice_phi = min(P.LATTICE_PHI, p["phi"])
        self.run.result["derived"] = dict(dv, lattice_phi=self.lattice_phi)
        self.run.result["contact"] = dict(self.contact_record(), fails_boundary_pair_test=not self.law["lebc_ok"])
        self.sampler = sampling.Sampler(self.O, p["contact_law"], self.law["stored_force_is_total"], P.DIAMETER_M,
                                        p["N"])

    def build(self):
        """N spheres on the lattice at 0.25 with random velocities; the engines of the law."""
        from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator
        O, p, dv = self.O, self.p, self.dv
        rng = np.random.default_rng(p["seed"])
        packing.lattice(O, p["N"], self.lattice_phi, dv["R_m"], species.material(*species.material_args(p, dv)), rng,
                        p["pack_v_rms"], p["polydispersity"])
        O.engines = [
            ForceResetter(),                                   # forces and torques to zero
            InsertionSortCollider([Bo1_Sphere_Aabb()],         # pairs whose boxes overlap, across the
                                  verletDist=0.1 * dv["R_m"]),  # periodic (Lees-Edwards) images too
            species.interaction_loop(p["contact_law"]),        # geometry, contact physics, the law (species.LAWS)
        ] + self.extra + [                                     # the law's own engines (Scene.extra_engines)
            NewtonIntegrator(damping=0.0),                     # leapfrog, no numerical damping; the cell's
        ]                                                      # velocity gradient adds the mean flow
        O.dt = dv["dt_s"]

    def pack(self):
        """Shrink isotropically to phi exactly (the guards checked between chunks), then switch
        the shear on: homoDeform adds the mean flow from the next step on."""
        O, p, run = self.O, self.p, self.run
        d = run.result["derived"]
        K = packing.shrink(O, self.lattice_phi, p["phi"], p["pack_rate"], self.dv["dt_s"], on_chunk=self.check_packing)
        packing.start_shear(O, p["gamma"])      # takes effect at the next step (the K-th shrink update)
        O.run(1, True)
        d.update(pack_steps=K, shear_iter0=O.iter, phi_after_pack=packing.solid_fraction(O))
        run.result["structure"]["after_pack"] = packing.structure_indicator(O)
        run.result["contact"]["yade_values"] = species.read_back(O)

    def restore(self, state):
        self.sampler.rows = state["rows"]

    def finish(self):
        O, d = self.O, self.run.result["derived"]
        trsf = O.cell.trsf
        d.update(cell_strain=trsf[1, 2] / trsf[2, 2],
                 strain_from_steps=self.p["gamma"] * d["dt_s"] * (O.iter - d["shear_iter0"]),
                 phi_end=packing.solid_fraction(O))
        self.run.result["structure"]["end"] = packing.structure_indicator(O)


if __name__ == "__main__":
    harness.run(LeesEdwardsShear())
