"""Is a checkpoint faithful?  The whole state of a sheared scene before O.save against the
state after O.load, attribute by attribute, then the two continuations.

SCENE: a scene file saved mid-shear (a checkpoint of lebc_shear.py), loaded here, run STEPS
steps (so that every engine has acted on the loaded scene), then:
  A = the state; save to a new file; continue MORE steps: C1 (the run never reloaded)
  load the new file: B = the state (compare with A); continue MORE steps: C2.
The state: every body's State and every real interaction's geometry and physics (all their
serialized attributes, by id pair), the cell, O.iter, O.time, O.dt and every engine's
attributes.  An attribute YADE lists but does not save (Attr::noSave: a rolling spring's
history, the velocity gradient's previous value, a tangential force, if they were) shows as
a difference of A and B; state kept in C++ members YADE does not list at all shows in the
continuations, which a lost history would part at once, not at round-off.
Writes OUT (JSON): the attributes that differ between A and B (kinds: their paths with the
ids starred; differences: the first 50 with values), the count of what was compared, the
physics attributes of an interaction, and the largest relative difference of body positions
and velocities and of interaction forces between C1 and C2 (round-off, if the state is
complete).
"""
import json
import math
import os
import re
import tempfile

from yade import O

SKIP = {"label", "dead"}      # names, not state


def flat(x, depth=0):
    """A YADE value as nested Python lists, dicts and floats."""
    if hasattr(x, "dict") and depth < 4:
        return {k: flat(v, depth + 1) for k, v in x.dict().items() if k not in SKIP}
    if isinstance(x, (bool, int, float, str)) or x is None:
        return x
    if isinstance(x, (list, tuple)):
        return [flat(v, depth + 1) for v in x]
    try:                                         # minieigen vectors, matrices, quaternions
        return [float(v) for v in x]
    except TypeError:
        pass
    if hasattr(x, "__len__") and hasattr(x, "__getitem__"):
        try:
            return [flat(x[i], depth + 1) for i in range(len(x))]
        except Exception:
            pass
    return repr(x)


def snapshot():
    s = {"iter": O.iter, "time": O.time, "dt": O.dt, "cell": flat(O.cell),
         "bodies": {b.id: flat(b.state) for b in O.bodies},
         "interactions": {"%d-%d" % (i.id1, i.id2): {"cellDist": flat(i.cellDist), "geom": flat(i.geom),
                                                     "phys": flat(i.phys)} for i in O.interactions if i.isReal},
         "engines": {"%d:%s" % (k, type(e).__name__): flat(e) for k, e in enumerate(O.engines)}}
    return s


def diffs(a, b, path=""):
    """Paths where a and b differ (floats compared exactly; NaN equals NaN)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = ["%s/%s: only before" % (path, k) for k in a if k not in b]
        out += ["%s/%s: only after" % (path, k) for k in b if k not in a]
        for k in a:
            if k in b:
                out += diffs(a[k], b[k], "%s/%s" % (path, k))
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in diffs(x, y, "%s[%d]" % (path, i))]
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return []
    return [] if a == b else ["%s: %r before, %r after" % (path, a, b)]


def count(x):
    if isinstance(x, dict):
        return sum(count(v) for v in x.values())
    if isinstance(x, list):
        return sum(count(v) for v in x)
    return 1


def motion():
    return ({b.id: list(b.state.pos) + list(b.state.vel) + list(b.state.angVel) for b in O.bodies},
            {(i.id1, i.id2): list(i.phys.normalForce) + list(i.phys.shearForce) for i in O.interactions if i.isReal})


def rel_max(u, v):
    num = max((abs(x - y) for k in u if k in v for x, y in zip(u[k], v[k])), default=0.0)
    scale = max((abs(x) for k in u for x in u[k]), default=1.0) or 1.0
    return num / scale


steps, more = int(os.environ.get("STEPS", "50")), int(os.environ.get("MORE", "2000"))
O.load(os.environ["SCENE"])
O.run(steps, True)
A = snapshot()
tmp = os.path.join(tempfile.mkdtemp(), "again.yade.bin.gz")
O.save(tmp)
O.run(more, True)
C1 = motion()
O.load(tmp)
B = snapshot()
O.run(more, True)
C2 = motion()
d = diffs(A, B)
common = set(C1[1]) & set(C2[1])
with open(os.environ["OUT"], "w") as f:
    kinds = sorted({re.sub(r"\[\d+\]|/\d+-\d+/|/\d+/", "/*/", x.split(":")[0]) for x in d})
    json.dump({"kinds": kinds, "differences": d[:50], "n_differences": len(d), "compared": count(A),
               "n_bodies": len(A["bodies"]), "n_interactions": len(A["interactions"]),
               "engines": sorted(A["engines"]),
               "phys_attributes": sorted(next(iter(A["interactions"].values()))["phys"]),
               "rel_diff_motion": rel_max(C1[0], C2[0]),
               "rel_diff_forces": rel_max({k: C1[1][k] for k in common}, {k: C2[1][k] for k in common}),
               "interactions_only_one": len(set(C1[1]) ^ set(C2[1]))}, f, indent=1)
