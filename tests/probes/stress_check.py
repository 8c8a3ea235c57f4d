"""Stress check: the scene's contact stress against a hand sum over contacts, and the stored
contact forces against the forces YADE applied to the bodies (which include the dashpots).

    LAW=<law> ROLLING=<rolling> OUT=<file.json> yade -n -x stress_check.py

A small lattice is shrunk to phi = 0.62 and sheared for a few thousand steps with the scene's
own modules (packing, species, sampling; viscel_fixed's correction from the shear on,
small_cell.add_correction).  Then, for the same state:
* sigma_hand = -(1/V) sum_c F_c (x) l_c in numpy, F_c = normalForce + shearForce on body 2,
  l_c = x1 - x2 - hSize cellDist, against sampling.Sampler.contact_stress();
* for every body, the sum of its contact forces against O.forces.f (what Newton integrated),
  which shows that the stored forces are the totals, dashpot terms included.
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
sys.path.insert(0, HERE)                 # its sibling probes

import numpy as np
import packing
import parameters as P
import sampling
import small_cell
import species
from yade import O
from yade._minieigenHP import Vector3
from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator

law = os.environ.get("LAW", "frictvisco")
rolling = os.environ.get("ROLLING", "none")
mu_r = 0.1 if rolling != "none" else 0.0
N, phi, gamma = 125, 0.62, 100.0
R, m = P.DIAMETER_M / 2.0, P.particle_mass()
dt = P.collision_time(P.KN_N_PER_M, m / 2.0) / 50.0
mat = species.material(law, rolling, 0.5, mu_r, P.KN_N_PER_M, P.KT_N_PER_M, P.DAMPING_RATIO, m,
                       P.DENSITY_KG_M3, R)
packing.lattice(O, N, 0.25, R, mat, np.random.default_rng(3), 0.5)
from yade.wrapper import PyRunner

O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * R),
             species.interaction_loop(law), NewtonIntegrator(damping=0.0)]
O.dt = dt
packing.shrink(O, 0.25, phi, 400.0, dt)
small_cell.add_correction(O, law, 0.5)           # viscel_fixed's, for the shear (small_cell.py)
packing.start_shear(O, gamma)
O.run(3000, True)

# the last step is checked from inside: after the interaction loop (and any correction),
# before Newton moves the bodies, so that forces, positions and velocities belong together
sampler = sampling.Sampler(O, law, species.LAWS[law]["stored_force_is_total"], P.DIAMETER_M, N)
got = {}


def check():
    got["s_scene"] = sampler.contact_stress()
    hand = np.zeros((3, 3))
    per_body = np.zeros((N, 3))
    nc = 0
    for i in O.interactions:
        if not i.isReal:
            continue
        nc += 1
        f = np.array(tuple(species.contact_force_on_2(O, i, law)))
        l = np.array(O.bodies[i.id1].state.pos - O.bodies[i.id2].state.pos - O.cell.hSize * Vector3(*i.cellDist))
        hand += np.outer(f, l)
        per_body[i.id2] += f
        per_body[i.id1] -= f
    got.update(hand=-hand / O.cell.volume, per_body=per_body, nc=nc,
               applied=np.array([list(O.forces.f(k, sync=True)) for k in range(N)]))


O.engines = O.engines[:-1] + [PyRunner(command="check()", iterPeriod=1)] + O.engines[-1:]
O.run(1, True)
s_scene, hand, per_body, nc, applied = got["s_scene"], got["hand"], got["per_body"], got["nc"], got["applied"]
out = {"law": law, "rolling": rolling, "contacts": nc, "stress_scene": s_scene.tolist(),
       "stress_hand": hand.tolist(),
       "max_force_diff_N": float(np.abs(per_body - applied).max()),
       "max_force_N": float(np.abs(applied).max()),
       "cn": getattr(next(i for i in O.interactions if i.isReal).phys, "cn", 0.0)}
with open(os.environ["OUT"], "w") as f:
    json.dump(out, f)
