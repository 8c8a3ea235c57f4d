"""Two-sphere probes of a contact law, run by the tests as `yade -n -x two_sphere.py`.

    PROBE=head_on|tangential|rolling LAW=<law> ROLLING=<rolling_law> OUT=<file.json>

* head_on     spheres approach at v0 along x, no other motion: restitution coefficient
              (separation speed over approach speed) and contact duration.
* tangential  fixed overlap, sphere 2 slides along y at constant speed: shear force history
              against the tangential displacement; initial slope kt and the Coulomb cap.
* rolling     fixed overlap, the spheres spin in opposite senses about z (pure rolling, no
              sliding at the contact point) at several spins: rolling torque on sphere 1.
The contact law and its material come from yade_scripts/species.py, as in the scenes.
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import parameters as P
import species
from yade import O, utils
from yade._minieigenHP import Vector3
from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator

probe = os.environ["PROBE"]
law = os.environ.get("LAW", "frictvisco")
rolling = os.environ.get("ROLLING", "none")
mu_s = float(os.environ.get("MU_S", "0.5"))
mu_r = float(os.environ.get("MU_R", "0.1" if rolling != "none" else "0"))
R = P.DIAMETER_M / 2.0
m = P.particle_mass()
tc = P.collision_time(P.KN_N_PER_M, m / 2.0, P.DAMPING_RATIO)


def scene(dt):
    O.reset()
    mat = O.materials.append(species.material(law, rolling, mu_s, mu_r, P.KN_N_PER_M, P.KT_N_PER_M,
                                              P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 species.interaction_loop(law)] + species.extra_engines(law, O, mu_s) + [NewtonIntegrator(damping=0.0)]
    O.dt = dt
    return mat


def collide(a, b, overlapping, max_steps):
    """Step until the contact a-b has opened again: (steps with geometric overlap, the
    contact values YADE used)."""
    steps_in_contact, started, phys = 0, False, None
    for _ in range(max_steps):
        O.step()
        if overlapping():
            started = True
            steps_in_contact += 1
            if phys is None and O.interactions.has(a, b) and O.interactions[a, b].isReal:
                phys = species.read_back(O)
        elif started:
            break
    return steps_in_contact, phys


out = {"law": law, "rolling": rolling, "mu_s": mu_s, "mu_r": mu_r, "R": R, "mass": m,
       "tc_paper": tc, "kn": P.KN_N_PER_M, "kt": P.KT_N_PER_M}

if probe == "head_on":
    dt = tc / 2000.0
    mat = scene(dt)
    v0 = 0.05
    a = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, color=(1, 1, 1)))
    b = O.bodies.append(utils.sphere((2 * R + 0.5 * v0 * dt * 10, 0, 0), R, material=mat, color=(1, 1, 1)))
    O.bodies[a].state.vel = Vector3(v0 / 2, 0, 0)
    O.bodies[b].state.vel = Vector3(-v0 / 2, 0, 0)
    steps_in_contact, phys = collide(
        a, b, lambda: (O.bodies[b].state.pos - O.bodies[a].state.pos).norm() < 2 * R, 200000)
    vrel = O.bodies[a].state.vel[0] - O.bodies[b].state.vel[0]
    out.update(restitution=-vrel / v0, duration_s=steps_in_contact * dt, dt=dt, yade_values=phys)

elif probe == "wall_bounce":
    # a sphere falling at v0 onto a fixed tile made of the wall material
    dt = tc / 2000.0
    O.reset()
    pm = O.materials.append(species.material(law, rolling, mu_s, mu_r, P.KN_N_PER_M, P.KT_N_PER_M,
                                             P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R))
    wm = O.materials.append(species.wall_material(law, rolling, mu_s, mu_r, P.KN_N_PER_M, P.KT_N_PER_M,
                                                  P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R))
    from yade.wrapper import Bo1_Box_Aabb
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
                 species.interaction_loop(law, walls=True)] + species.extra_engines(law, O, mu_s) + [NewtonIntegrator(damping=0.0)]
    O.dt = dt
    v0 = 0.05
    tile = O.bodies.append(utils.box((0, 0, -R / 2), (4 * R, 4 * R, R / 2), fixed=True, material=wm, color=(1, 1, 1)))
    s = O.bodies.append(utils.sphere((0, 0, R + 1e-8), R, material=pm, color=(1, 1, 1)))
    O.bodies[s].state.vel = Vector3(0, 0, -v0)
    steps_in_contact, phys = collide(tile, s, lambda: O.bodies[s].state.pos[2] < R, 400000)
    out.update(restitution=O.bodies[s].state.vel[2] / v0, duration_s=steps_in_contact * dt, dt=dt,
               yade_values=phys)

elif probe == "viscous_roll":
    # ViscElPhys's viscous rolling torque T = -mR |Fn| (w1 - w2), not offered by species.py:
    # two spheres held in place (rotation free), sphere 1 twisting about the contact normal
    # (no sliding at the contact point), so only the rolling torque acts on the spins.
    from yade.wrapper import ViscElMat
    dt = tc / 50.0
    O.reset()
    x = float(os.environ["MR_X"])                 # x = mR |Fn| dt / I, stable iff x <= 1
    overlap = 2e-6
    fn = P.KN_N_PER_M * overlap
    inertia = 0.4 * m * R * R
    mR = x * inertia / (fn * dt)
    mat = O.materials.append(ViscElMat(kn=2 * P.KN_N_PER_M, ks=2 * P.KT_N_PER_M, cn=0.0, cs=0.0, density=P.DENSITY_KG_M3,
                                       frictionAngle=math.atan(0.5), mR=mR, mRtype=1))   # phys.mR = 2/(1/mR1 + 1/mR2)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]), species.interaction_loop("viscel"),
                 NewtonIntegrator(damping=0.0)]
    O.dt = dt
    a = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, color=(1, 1, 1)))
    b = O.bodies.append(utils.sphere((2 * R - overlap, 0, 0), R, material=mat, color=(1, 1, 1)))
    for k in (a, b):
        O.bodies[k].state.blockedDOFs = "xyz"
    O.bodies[a].state.angVel = Vector3(1.0, 0, 0)
    O.step()
    hist = []
    for _ in range(40):
        O.step()
        hist.append(O.bodies[a].state.angVel[0] - O.bodies[b].state.angVel[0])
    out.update(x=x, mR=mR, fn=fn, inertia=inertia, dt=dt, rel_spin=hist, yade_values=species.read_back(O))

elif probe == "tangential":
    dt = tc / 200.0
    mat = scene(dt)
    overlap = 2e-6                      # Fn = kn * overlap = 0.1 N
    a = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, fixed=True, color=(1, 1, 1)))
    b = O.bodies.append(utils.sphere((2 * R - overlap, 0, 0), R, material=mat, fixed=True, color=(1, 1, 1)))
    vs = 0.5
    O.bodies[b].state.vel = Vector3(0, vs, 0)
    O.step()
    hist = []
    for _ in range(400):
        O.step()
        i = O.interactions[a, b]
        hist.append((O.time, i.phys.shearForce.norm(), i.phys.normalForce.norm(),
                     i.geom.penetrationDepth))
    out.update(history=hist, slide_speed=vs, dt=dt, yade_values=species.read_back(O))

elif probe == "rolling":
    dt = tc / 50.0
    res = []
    for w in (10.0, 100.0, 1000.0):
        mat = scene(dt)
        overlap = 2e-6
        a = O.bodies.append(utils.sphere((0, 0, 0), R, material=mat, fixed=True, color=(1, 1, 1)))
        b = O.bodies.append(utils.sphere((2 * R - overlap, 0, 0), R, material=mat, fixed=True, color=(1, 1, 1)))
        O.bodies[a].state.angVel = Vector3(0, 0, w)
        O.bodies[b].state.angVel = Vector3(0, 0, -w)
        torques = []
        for _ in range(1500):
            O.step()
            i = O.interactions[a, b]
            torques.append((O.time, O.forces.t(a)[2], O.forces.t(a).norm(), i.phys.normalForce.norm(),
                            i.phys.shearForce.norm()))
        res.append({"w": w, "history": torques})
    out.update(spins=res, dt=dt, yade_values=species.read_back(O))

with open(os.environ["OUT"], "w") as f:
    json.dump(out, f)
