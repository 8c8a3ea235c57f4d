"""Probe of the own-spin rolling torque (rolling_ref.py), run as `yade -n -x own_spin.py`.

    ROLLING=own_spin|own_spin_literal CASE=pair|plane OUT=<file.json>

pair:  two spheres held at a fixed overlap (translations blocked), spinning about different
       axes (w1 about z, w2 about x): each torque must oppose its own spin.
plane: one sphere pressed on a fixed box (a wall), spinning about y.
mu_s = 0, so no tangential force adds a torque: what is measured is the rolling torque alone.
One step at dt with a large spin (the torque's magnitude and direction), then, from rest
with a tiny spin, one step more (the limited variant stops it, the literal one reverses it).
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import parameters as P
import species
from yade import O, utils
from yade._minieigenHP import Vector3
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Box_Aabb,
                          NewtonIntegrator)

rolling = os.environ.get("ROLLING", "own_spin")
case = os.environ.get("CASE", "pair")
mu_r = 0.1
p = P.validate(dict(mu_r=mu_r, mu_s=0.0, rolling_law=rolling, contact_law="cohfrict"))
cv = P.contact_values(p)
R, m = cv["R_m"], cv["mass_kg"]
I = 0.4 * m * R ** 2
delta = 0.01 * 2 * R                         # 1 % of d overlap


def build(w_big):
    O.reset()
    mat = O.materials.append(species.material("cohfrict", rolling, 0.0, mu_r, P.KN_N_PER_M, P.KT_N_PER_M,
                                              P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
                 species.interaction_loop("cohfrict", walls=True)] + species.rolling_engines(p, O, cv) + \
        [NewtonIntegrator(damping=0.0)]
    O.dt = cv["dt_s"]
    if case == "pair":
        a = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat))
        b = O.bodies.append(utils.sphere((2 * R - delta, 0, 0), R, material=mat))
        spins = {a: Vector3(0, 0, w_big), b: Vector3(-0.5 * w_big, 0, 0)}
    else:
        O.bodies.append(utils.box((0, 0, -R), (4 * R, 4 * R, R), fixed=True, material=mat))
        a = O.bodies.append(utils.sphere((0, 0, R - delta), R, material=mat))
        spins = {a: Vector3(0, w_big, 0)}
    for i, w in spins.items():
        O.bodies[i].state.blockedDOFs = "xyz"
        O.bodies[i].state.angVel = w
    return spins


out = {"rolling": rolling, "case": case, "mu_r": mu_r, "R": R, "I": I, "dt": cv["dt_s"], "delta": delta}
spins = build(50.0)
O.step()
fn = [i.phys.normalForce.norm() for i in O.interactions if i.isReal]
out["Fn"] = fn[0]
out["torques"] = {str(i): list(O.forces.t(i)) for i in spins}
out["spins_before"] = {str(i): list(w) for i, w in spins.items()}
out["shear_force"] = max(i.phys.shearForce.norm() for i in O.interactions if i.isReal)
# a tiny spin: the torque would reverse it within the step unless limited
spins = build(1e-3)
O.step()
out["tiny_before"] = {str(i): list(w) for i, w in spins.items()}
out["tiny_after"] = {str(i): list(O.bodies[i].state.angVel) for i in spins}
with open(os.environ["OUT"], "w") as f:
    json.dump(out, f)
