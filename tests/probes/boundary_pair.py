"""The Lees-Edwards boundary-pair test (SPEC.md), for one contact law of species.py.

    LAW=<law> OUT=<file.json> yade -n -x boundary_pair.py

Two identical pairs of fixed spheres move with the affine shear field v_y = gamma z of a
sheared periodic cell (L = 2 mm, gamma = 100 1/s, 200 steps of 1e-8 s): one pair inside the
cell, one straddling the z boundary (cellDist z = 1).  Their relative motion is the same, so
a law that gives the periodic image the right velocity gives both pairs tangential forces of
equal magnitude.  Stock ViscElPhys in YADE 2023.02a does not: the boundary pair gets about
19 times the force (the sign of the image velocity is wrong).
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
from yade._minieigenHP import Matrix3
from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator

law = os.environ.get("LAW", "frictvisco")
R, L, gamma, gap = P.DIAMETER_M / 2.0, 2e-3, 100.0, 0.4e-3
m = P.particle_mass()

O.periodic = True
O.cell.hSize = Matrix3(L, 0, 0, 0, L, 0, 0, 0, L)
# no dashpots: the test is about the image velocity, and the elastic history shows it cleanly
mat = O.materials.append(species.material(law, "none", 0.5, 0.0, 1e5, 1e5, 0.0, m, P.DENSITY_KG_M3, R))
a = O.bodies.append(utils.sphere((0.5e-3, 1e-3, L - gap / 2), R, material=mat, fixed=True, color=(1, 1, 1)))
b = O.bodies.append(utils.sphere((0.5e-3, 1e-3, gap / 2), R, material=mat, fixed=True, color=(1, 1, 1)))
c = O.bodies.append(utils.sphere((1.5e-3, 1e-3, L / 2 + gap / 2), R, material=mat, fixed=True, color=(1, 1, 1)))
d = O.bodies.append(utils.sphere((1.5e-3, 1e-3, L / 2 - gap / 2), R, material=mat, fixed=True, color=(1, 1, 1)))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             species.interaction_loop(law)] + species.extra_engines(law, O, 0.5) + [NewtonIntegrator(damping=0.0)]
O.dt = 1e-8
O.cell.velGrad = Matrix3(0, 0, 0, 0, 0, gamma, 0, 0, 0)
O.run(200, True)

out = {"law": law}
for name, (p, q) in (("boundary", (a, b)), ("inner", (c, d))):
    i = O.interactions[p, q]
    out[name] = {"shear_force_N": list(i.phys.shearForce), "shear_force_norm_N": i.phys.shearForce.norm(),
                 "normal_force_N": i.phys.normalForce.norm(), "cellDist": list(i.cellDist)}
with open(os.environ["OUT"], "w") as f:
    json.dump(out, f)
