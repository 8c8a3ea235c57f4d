"""Cross-check against LAMMPS: the same sheared state, the same physics, the same dt and
sampling, in both engines.

    yade -n -j1 -x yade_scripts/crosscheck_lammps.py OUT_DIR [N=150 phi=0.62 steps=80000 every=400
                                                             pre_strain=0.05 mu_s=0.5 gamma=100]

1. pack and pre-shear a frictvisco cell as the Lees-Edwards scene does (packing, species);
2. export it (lammps_export): data file, input, and the YADE contact count of that state;
3. YADE goes on for `steps` steps, sampling the contact stress every `every` steps;
4. LAMMPS (if `lmp` is installed) reads the state, writes it back (to check the export),
   and runs the same steps with pair_style granular of the same physics;
5. OUT_DIR/crosscheck.json holds both series and their means over the second half with
   block-averaged SEs.  LAMMPS's data file cannot carry the tangential contact history, so
   its shear stress starts low and needs about 0.01 of strain to rebuild (measured); the
   means are therefore taken after it, over the second half of the run (0.2 of strain).
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))   # the repository (yade -x: __file__ is yade's)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import numpy as np

import harness
import lammps_export as lx
import packing
import parameters as P
import species
from granshear_analysis.stats import mean_se

out = os.path.abspath(sys.argv[1])
args = dict(N=150, phi=0.62, steps=80000, every=400, pre_strain=0.05, mu_s=0.5, gamma=100.0)
for a in sys.argv[2:]:
    k, v = a.split("=")
    args[k] = type(args[k])(float(v)) if not isinstance(args[k], int) else int(v)
os.makedirs(out, exist_ok=True)

from yade import O, utils
from yade.wrapper import ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, NewtonIntegrator

p = P.validate({"N": args["N"], "phi": args["phi"], "mu_s": args["mu_s"], "mu_r": 0.0, "gamma": args["gamma"]})
cv = P.contact_values(p)
R, m, dt = cv["R_m"], cv["mass_kg"], cv["dt_s"]
cn = P.damping_coefficient(cv["kn_target_N_m"], m / 2.0)
mat = species.material("frictvisco", "none", p["mu_s"], 0.0, cv["kn_target_N_m"], cv["kt_target_N_m"],
                       P.DAMPING_RATIO, m, P.DENSITY_KG_M3, R)
packing.lattice(O, p["N"], P.LATTICE_PHI, R, mat, np.random.default_rng(p["seed"]), p["pack_v_rms"])
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.1 * R),
             species.interaction_loop("frictvisco"), NewtonIntegrator(damping=0.0)]
O.dt = dt
packing.shrink(O, P.LATTICE_PHI, p["phi"], p["pack_rate"], dt)
packing.start_shear(O, p["gamma"])
O.run(1 + int(round(args["pre_strain"] / (p["gamma"] * dt))), True)

# --- export --------------------------------------------------------------------------
h, pos, vel, spin, rad, mass = lx.wrapped_state(O, p["gamma"])
lx.write_data(os.path.join(out, "state.data"), h, pos, vel, spin, rad, mass)
contacts0 = sum(1 for i in O.interactions if i.isReal and i.geom.penetrationDepth > 0)
lx.write_input(os.path.join(out, "in.granshear"), "state.data", "lammps.log", dt, p["gamma"],
               args["steps"], args["every"],
               lx.pair_coeff("frictvisco", cv["kn_target_N_m"], cv["kt_target_N_m"], cn, p["mu_s"]),
               skin=0.1 * R)
with open(os.path.join(out, "in.granshear")) as f:        # check the export: write it back first
    text = f.read().replace("run %d\n" % args["steps"], "run 0\nwrite_data readback.data\nrun %d\n" % args["steps"])
with open(os.path.join(out, "in.granshear"), "w") as f:
    f.write(text)

# --- YADE ------------------------------------------------------------------------------
rows = []


def sample(done):
    """Record one sample of the YADE side of the cross-check in `rows`: (step, s_zz, s_zy,
    s_yz, contacts), the stress compression-positive.

    Parameters
    ----------
    done : int
        Steps done.

    Returns
    -------
    None
    """
    s = -np.array(utils.getStress())
    rows.append((done, s[2, 2], s[2, 1], s[1, 2], sum(1 for i in O.interactions if i.isReal)))


sample(0)
harness.advance(O, args["steps"], args["every"], sample)
yade_series = {"step": [r[0] for r in rows], "sigma_Pa": [r[1] for r in rows], "s_zy_Pa": [r[2] for r in rows],
               "s_yz_Pa": [r[3] for r in rows], "contacts": [r[4] for r in rows]}

# --- LAMMPS -----------------------------------------------------------------------------
result = {"params": args, "dt_s": dt, "cn": cn, "yade_version": __import__("yade.config").config.version,
          "export": {"N": len(pos), "L_m": float(h[0, 0]), "tilt_yz_m": float(h[1, 2]), "contacts": contacts0,
                     "positions": pos.tolist()},
          "yade": yade_series, "lammps": None}
lmp = shutil.which("lmp")
if lmp:
    proc = subprocess.run(harness.dies_with_this_process([lmp, "-in", "in.granshear", "-screen", "none"]), cwd=out,
                          capture_output=True, text=True)
    result["lammps_returncode"] = proc.returncode
    if proc.returncode == 0:
        thermo = lx.read_thermo(os.path.join(out, "lammps.log"))
        first, shear = thermo[0], thermo[1:]
        result["lammps"] = {"contacts_step0": first[5] / 2.0,
                            "step": [r[0] for r in shear], "sigma_Pa": [r[1] for r in shear],
                            "s_zy_Pa": [r[2] for r in shear], "contacts": [r[5] / 2.0 for r in shear]}
        with open(os.path.join(out, "readback.data")) as f:
            result["readback"] = f.read()
    else:
        result["lammps_error"] = (proc.stdout + proc.stderr)[-3000:]
for eng in ("yade", "lammps"):
    s = result[eng]
    if s:
        half = len(s["step"]) // 2
        s["mean"] = {"sigma_Pa": mean_se(s["sigma_Pa"][half:]), "tau_zy_Pa": mean_se(-np.array(s["s_zy_Pa"][half:])),
                     "contacts": mean_se(s["contacts"][half:])}
harness.write_json_atomic(os.path.join(out, "crosscheck.json"), result)
print("CROSSCHECK written %s" % os.path.join(out, "crosscheck.json"))
for eng in ("yade", "lammps"):
    if result[eng]:
        mm = result[eng]["mean"]
        print("CROSSCHECK %-6s sigma %.4g +- %.2g Pa  tau %.4g +- %.2g Pa  contacts %.1f" % (
            eng, mm["sigma_Pa"]["mean"], mm["sigma_Pa"]["se"], mm["tau_zy_Pa"]["mean"], mm["tau_zy_Pa"]["se"],
            mm["contacts"]["mean"]))
