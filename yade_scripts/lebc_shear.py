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

The shear phase checkpoints every checkpoint_strain; started again with the same
parameters, the run resumes from its last checkpoint (bitwise identical at one thread).
Parameters: yade_scripts/parameters.py (`make params`).  Contact law: species.py.
Result file: docs/RESULT_FORMAT.md; it goes to $GRANSHEAR_RESULTS/<description>.json.
"""
import os
import sys

sys.path[:0] = [os.path.dirname(os.path.abspath(sys.argv[0])),
                os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))]

import harness
import packing
import parameters as P
import periodic
import sampling
import species

p, description, explicit = harness.read_params("lebc")     # refused here if invalid

from yade import O

dv = P.derived(p)                  # dt, the cell, the schedule, the guard's reference: computed once
cv, dt, shear_steps = dv, dv["dt_s"], dv["shear_steps"]
law = species.LAWS[p["contact_law"]]

run = harness.Run("lebc_shear", p, description, explicit)
checkpoint = harness.Checkpoint(run)
run.result["derived"] = dict(dv, lattice_phi=min(P.LATTICE_PHI, p["phi"]))
run.result["contact"] = {"law": p["contact_law"], "rolling_law": p["rolling_law"],
                         "deviation_from_paper": law["deviation"], "dashpots": law["dashpots"],
                         "fails_boundary_pair_test": not law["lebc_ok"],
                         "measured_deviation": species.measured_deviation(p["contact_law"], p["mu_r"])}
sampler = sampling.Sampler(O, p["contact_law"], law["stored_force_is_total"], P.DIAMETER_M, p["N"])
guards = harness.Guards(p["max_overlap"], p["max_ke_factor"], dv["ke_ref_J"])
run.series_fn = sampler.series
extra = species.extra_engines(p["contact_law"], O, p["mu_s"]) + species.rolling_engines(p, O, cv)  # re-armed after a restore


def build():
    """N spheres on the lattice at 0.25 with random velocities; the engines of the law."""
    periodic.build(O, p, cv, run.result["derived"]["lattice_phi"], extra)


def pack():
    """Shrink to phi exactly, then switch the shear on (homoDeform adds the mean flow)."""
    periodic.pack(O, p, cv, run, guards, sampler)
    run.result["contact"]["yade_values"] = species.read_back(O)


def restore(state):
    sampler.rows = state["rows"]


with run:
    start = harness.start_or_resume(O, run, checkpoint, p, build, pack, restore)
    run.phase("shear", start)
    harness.shear_loop(O, run, checkpoint, sampler, guards, p, dt, shear_steps, start)
    run.end_phase("shear", shear_steps - start)

    d = run.result["derived"]
    trsf = O.cell.trsf
    d.update(cell_strain=trsf[1, 2] / trsf[2, 2],
             strain_from_steps=p["gamma"] * dt * (O.iter - d["shear_iter0"]),
             phi_end=packing.solid_fraction(O))
    run.result["structure"]["end"] = packing.structure_indicator(O)
    harness.finish(run, checkpoint, p, sampler, d["pack_steps"] + 1 + shear_steps, shear_steps, start)
