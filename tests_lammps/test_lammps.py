"""LAMMPS as the reference engine: the exporter and a tiny run of the same physics.
Run by `make crosscheck` (which installs Debian's lammps if it is missing)."""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "yade_scripts", "crosscheck_lammps.py")


@pytest.fixture(scope="module")
def xc(tmp_path_factory):
    assert shutil.which("lmp"), "LAMMPS (lmp) is not installed: make crosscheck installs it"
    out = tmp_path_factory.mktemp("xc")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.pop("DISPLAY", None)
    p = subprocess.run(["yade", "-n", "-j1", "-x", SCRIPT, str(out), "pre_strain=1.0", "steps=100000", "every=500"],
                       env=env, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    with open(out / "crosscheck.json") as f:
        r = json.load(f)
    assert r["lammps_returncode"] == 0, r.get("lammps_error")
    return r


def readback_atoms(text):
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("Atoms"))
    atoms = {}
    for line in lines[k + 2:]:
        if not line.strip():
            break
        f = line.split()
        atoms[int(f[0])] = (float(f[2]), np.array([float(x) for x in f[4:7]]))
    box = {}
    for line in lines:
        f = line.split()
        if f[-2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box[f[-2]] = (float(f[0]), float(f[1]))
        if f[-3:] == ["xy", "xz", "yz"]:
            box["tilt"] = [float(x) for x in f[:3]]
    return atoms, box


def test_export_read_back_by_lammps(xc):
    atoms, box = readback_atoms(xc["readback"])
    ex = xc["export"]
    L, tilt = ex["L_m"], ex["tilt_yz_m"]
    assert len(atoms) == ex["N"]
    assert box["tilt"][2] == pytest.approx(tilt, rel=1e-12, abs=1e-15) and box["tilt"][:2] == [0.0, 0.0]
    assert box["xlo"][1] - box["xlo"][0] == pytest.approx(L, rel=1e-12)
    h = np.array([[L, 0, 0], [0, L, tilt], [0, 0, L]])
    hinv = np.linalg.inv(h)
    for k, x in enumerate(ex["positions"], 1):
        d = hinv @ (atoms[k][1] - np.array(x))
        d -= np.round(d)                                   # the same point up to a period
        assert np.abs(h @ d).max() < 1e-12 * L
        assert atoms[k][0] == pytest.approx(0.425e-3, rel=1e-12)
    # the same contacts in the first step
    assert xc["lammps"]["contacts_step0"] == ex["contacts"]


def test_same_physics_same_stress(xc):
    """FrictViscoPhys in YADE against hooke + linear_history (no tangential damping) in
    LAMMPS, from the same state: steady-state means within 3 combined SEs."""
    y, l = xc["yade"]["mean"], xc["lammps"]["mean"]
    for q in ("sigma_Pa", "tau_zy_Pa"):
        comb = np.hypot(y[q]["se"], l[q]["se"])
        assert abs(y[q]["mean"] - l[q]["mean"]) < 3 * comb, (q, y[q], l[q])
        assert y[q]["mean"] > 0
    assert abs(y["contacts"]["mean"] - l["contacts"]["mean"]) < 0.05 * y["contacts"]["mean"]
