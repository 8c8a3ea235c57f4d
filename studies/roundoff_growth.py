"""How fast a round-off difference grows in the sheared cell: the strain after which a run
resumed off its regular checkpoints is another realization (README, checkpoints).

    yade -n -j1 -x studies/roundoff_growth.py SCENE=<a lebc_shear checkpoint scene> OUT=out.json
                                             [STRAIN=3] [EVERY=0.02] [WARM=3000]

The scene (a checkpoint kept with keep_checkpoint=1) is loaded and run WARM steps (so that the
collider has run since the load), saved to a new file, and then continued twice over STRAIN
of shear: once as it is, once reloaded from that file (all that a SIGTERM checkpoint does).
Every EVERY of strain both record the contact shear stress tau = sigma_yz (yade.utils.getStress)
and the body positions; OUT gets, per sample, the strain since the save, |tau_1 - tau_2| / |tau|
and max |x_1 - x_2| / d.  The two start equal at round-off and part exponentially until the
difference is as large as the stress's own fluctuation: the e-folding strain is printed.
"""
import json
import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))   # the repository (yade -x: __file__ is yade's)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

from yade import O, utils  # noqa: E402

import parameters as P  # noqa: E402
from granshear_analysis.files import write_atomic  # noqa: E402

strain, every, warm = (float(os.environ.get("STRAIN", 3.0)), float(os.environ.get("EVERY", 0.02)),
                       int(os.environ.get("WARM", 3000)))
O.load(os.environ["SCENE"])
O.run(warm, True)
gamma = O.cell.velGrad[1, 2]
chunk = max(1, int(round(every / (gamma * O.dt))))
n = int(round(strain / every))
path = os.path.join(tempfile.mkdtemp(), "fork.yade.bin.gz")
O.save(path)


def record():
    """Run n chunks, recording after each the stress s_yz and every position.

    Returns
    -------
    list of (float, list of tuple)
    """
    out = []
    for _ in range(n):
        O.run(chunk, True)
        out.append((float(utils.getStress()[1][2]), [tuple(b.state.pos) for b in O.bodies]))
    return out


a = record()
O.load(path)
b = record()
d = P.DIAMETER_M
rows = []
for k, ((ta, xa), (tb, xb)) in enumerate(zip(a, b)):
    dx = max(max(abs(u - v) for u, v in zip(p, q)) for p, q in zip(xa, xb)) / d
    rows.append({"strain": (k + 1) * chunk * gamma * O.dt, "rel_diff_tau": abs(ta - tb) / abs(ta), "max_dx_d": dx})
pos = [(r["strain"], math.log(r["max_dx_d"])) for r in rows if 0 < r["max_dx_d"] < 1e-3]
slope = float(np.polyfit(*zip(*pos), 1)[0]) if len(pos) >= 2 else None      # d ln|dx| / d strain
res = {"scene": os.environ["SCENE"], "N": len(O.bodies), "dt_s": O.dt, "gamma": gamma, "rows": rows,
       "growth_per_strain": slope, "efold_strain": 1.0 / slope if slope else None}
write_atomic(os.environ["OUT"], json.dumps(res, indent=1))
print("roundoff_growth: N %d, e-folding strain %s; max |dx|/d and |dtau|/tau per 0.5 of strain:" % (
    len(O.bodies), "%.3g" % res["efold_strain"] if slope else "?"))
for r in rows[::max(1, int(round(0.5 / every)))]:
    print("  %.2f  %.3g  %.3g" % (r["strain"], r["max_dx_d"], r["rel_diff_tau"]))
