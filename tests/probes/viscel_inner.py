"""viscel_fixed leaves the inner contacts bit for bit as the stock law has them.

    OUT=<file.json> yade -n -j1 -x viscel_inner.py

A small sheared cell with viscel_fixed; from one saved state, one step with the stock law
alone and one step with the boundary correction: every contact not across the sheared
boundary, and every body without such a contact, must come out identical."""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
sys.path.insert(0, HERE)                 # its sibling probes

import small_cell
from yade import O
from yade._minieigenHP import Vector3
from yade.wrapper import PyRunner

N = 150
small_cell.sheared_viscel_fixed_cell(O, N, seed=4, shear_steps=2000)
O.saveTmp("state")


def snapshot():
    gv = O.cell.velGrad * O.cell.prevHSize
    contacts = {}
    for i in O.interactions:
        if i.isReal:
            boundary = (gv * Vector3(*i.cellDist)).squaredNorm() > 0
            contacts["%d-%d" % (i.id1, i.id2)] = (boundary, list(i.phys.normalForce) + list(i.phys.shearForce))
    return contacts, [list(O.forces.f(k, sync=True)) + list(O.forces.t(k, sync=True)) for k in range(N)]


stock_engines = [e for e in O.engines if not isinstance(e, PyRunner)]
O.engines = stock_engines
O.run(1, True)
stock = snapshot()
O.loadTmp("state")
O.run(1, True)
fixed = snapshot()
boundary_bodies = set()
for key, (b, _) in fixed[0].items():
    if b:
        boundary_bodies.update(int(x) for x in key.split("-"))
out = {"inner_same": all(stock[0][k][1] == v[1] for k, v in fixed[0].items() if not v[0] and k in stock[0]),
       "n_inner": sum(1 for v in fixed[0].values() if not v[0]),
       "n_boundary": sum(1 for v in fixed[0].values() if v[0]),
       "boundary_changed": sum(1 for k, v in fixed[0].items() if v[0] and stock[0].get(k, (0, None))[1] != v[1]),
       "free_bodies_same": all(stock[1][k] == fixed[1][k] for k in range(N) if k not in boundary_bodies),
       "n_free_bodies": N - len(boundary_bodies)}
with open(os.environ["OUT"], "w") as f:
    json.dump(out, f)
