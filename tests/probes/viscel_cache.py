"""viscel_fixed with its cached list of boundary candidates gives bit for bit what the full
scan of every interaction gives, and how much faster it is.

    OUT=<file.json> STEPS=3000 yade -n -j1 -x viscel_cache.py

A small cell is packed and sheared with viscel_fixed, saved, and from the loaded state it is
run STEPS steps twice: looking at every interaction every step (full_scan) and with the
candidate list rebuilt only when the collider runs.  Positions, velocities and spins of all
bodies must be identical; the wall times of the two are reported."""
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))   # the repository
import granshear_path  # noqa: E402,F401  (its folders on sys.path)
sys.path.insert(0, HERE)                 # its sibling probes

import numpy as np
import small_cell
import viscel_fix
from yade import O

N = int(os.environ.get("N", "150"))
steps = int(os.environ.get("STEPS", "3000"))
small_cell.sheared_viscel_fixed_cell(O, N, seed=5, shear_steps=500)
O.saveTmp("state")


def run(full_scan):
    O.loadTmp("state")
    viscel_fix.install(O, 0.5)                      # fresh engine state, as after a restore
    viscel_fix._ACTIVE["fix"].full_scan = full_scan
    t0 = time.time()
    O.run(steps, True)
    wall = time.time() - t0
    state = [list(b.state.pos) + list(b.state.vel) + list(b.state.angVel) for b in O.bodies]
    return state, wall, viscel_fix._ACTIVE["fix"].corrected


full, t_full, n_full = run(True)
cached, t_cached, n_cached = run(False)
out = {"identical": full == cached, "max_diff": float(np.max(np.abs(np.array(full) - np.array(cached)))),
       "wall_full_s": t_full, "wall_cached_s": t_cached, "corrected_full": n_full, "corrected_cached": n_cached,
       "N": N, "steps": steps}
with open(os.environ["OUT"], "w") as f:
    json.dump(out, f)
print("VISCEL_CACHE", json.dumps(out))
