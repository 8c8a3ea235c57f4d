# ViscElPhys rolling resistance (mRtype=1): is the torque constant in magnitude (Zhou et al. 1999,
# T = -mu_r R |Fn| w_hat) or proportional to the relative angular velocity?
# Two spheres pressed together at a fixed overlap (translations blocked, no gravity), no sliding
# friction (so no tangential force adds a torque); sphere 1 rolls about z (normal to the line of
# centres) at w, sphere 2 is at rest.
# Prints |T1| / (mR |Fn|) for w = 1, 10, 100, 1000 rad/s.  If w_hat were the unit vector the ratio
# would stay at 1 (mR multiplying a unit vector); it grows with w.  Run: yade -n -x viscel_rolling_check.py
from yade import *
import math
R = 0.2125e-3
mR = 0.05
for mRtype in (1, 2):
    for w in (1.0, 10.0, 100.0, 1000.0):
        O.reset()
        mat = O.materials.append(ViscElMat(kn=1e5, ks=1e5, cn=0.0, cs=0.0, frictionAngle=0.0, density=1450,
                                           mR=mR, mRtype=mRtype))
        O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                     InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                                     [Law2_ScGeom_ViscElPhys_Basic()]),
                     NewtonIntegrator(damping=0.0)]
        O.dt = 1e-9
        a = O.bodies.append(sphere((0, 0, 0), R, material=mat))
        b = O.bodies.append(sphere((2 * R - 0.01 * R, 0, 0), R, material=mat))
        for i in (a, b):
            O.bodies[i].state.blockedDOFs = "xyz"
        O.bodies[a].state.angVel = Vector3(0, 0, w)
        O.step()
        i = O.interactions[a, b]
        fn = i.phys.normalForce.norm()
        t1 = O.forces.t(a)
        print("mRtype=%d w=%7.1f rad/s  |Fn|=%.4g N  T1=(%.3g, %.3g, %.3g) N m  |T1|/(mR |Fn|)=%.4g" % (
            mRtype, w, fn, t1[0], t1[1], t1[2], t1.norm() / (mR * fn)))
