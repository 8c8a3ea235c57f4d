"""LAMMPS as the reference engine: the exporter and a tiny run of the same physics.
Run by `make crosscheck` (which installs Debian's lammps if it is missing)."""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (the repository's folders on sys.path)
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


def scene_args(tmp_path, *params):
    """subprocess arguments for the reference scene (lammps_shear.py) with `params`: one
    thread, results in tmp_path, no display, no stdin."""
    env = dict(os.environ, OMP_NUM_THREADS="1", GRANSHEAR_RESULTS=str(tmp_path))
    env.pop("DISPLAY", None)
    return dict(args=["yade", "-n", "-j1", "-x", os.path.join(ROOT, "yade_scripts", "lammps_shear.py")] + list(params),
                env=env, stdin=subprocess.DEVNULL)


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


def two_spheres(gap, style, coeff, dt, upper_first=False):
    """The head of a two-sphere LAMMPS input: the paper's granules at (0, 0, 0) and (0, 0, gap)
    (upper_first: atom 1 the upper) in a fixed box, newton off (the reference scene's), the
    pair, the step."""
    z1, z2 = (gap, 0.0) if upper_first else (0.0, gap)
    return """units si
atom_style sphere
atom_modify map array
boundary f f f
newton off
region box block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3
create_box 1 box
comm_modify vel yes
create_atoms 1 single 0 0 {z1:.17g}
create_atoms 1 single 0 0 {z2:.17g}
set atom * diameter 4.25e-4
set atom * density 1450
pair_style {style}
pair_coeff * * {coeff}
timestep {dt:.17g}
""".format(z1=z1, z2=z2, style=style, coeff=coeff, dt=dt)


def rolling_probe(tmp_path, coeff, steps, every, omega=100.0, gap=4.2e-4, dt=5e-8, extra="", style="granular",
                  exe="lmp"):
    """Two fixed spheres (no integrator) of the paper's granules, the first spinning at omega
    about x, `extra` input lines before the output: every `every` steps the step, the torque on
    the first about x, its force along z, the torque on the second about x (LAMMPS, or `exe`
    with `style`, reads its input here)."""
    import lammps_export as lx
    text = two_spheres(gap, style, coeff, dt) + """{extra}compute tq all property/atom tqx fz
variable t1x equal c_tq[1][1]
variable f1z equal c_tq[1][2]
variable t2x equal c_tq[2][1]
thermo_style custom step v_t1x v_f1z v_t2x
thermo_modify format float %.17g
thermo {every}
velocity all set 0 0 0
set atom 1 omega {omega} 0 0
run {steps}
""".format(every=every, steps=steps, omega=omega, extra=extra)
    (tmp_path / "in.roll").write_text(text)
    subprocess.run([exe, "-in", "in.roll", "-screen", "none", "-log", "log.roll"], cwd=tmp_path, check=True,
                   stdin=subprocess.DEVNULL, timeout=120)
    return lx.read_thermo_table(str(tmp_path / "log.roll"))[1]


def test_lammps_rolling_matches_the_cohfrict_law(tmp_path):
    """pair_coeff('paper') in LAMMPS on two spheres: the rolling torque grows as
    kr = 2 R^2 kt per radian of relative rolling (YADE's cohfrict kr) and stops at the eq. 5
    magnitude mu_r R abs(Fn).  Sliding friction is off (mu_s = 0), so only rolling acts."""
    import lammps_export as lx
    kn = kt = 5e4
    R, mu_r, omega, dt, gap = 0.2125e-3, 0.1, 100.0, 5e-8, 4.2e-4
    fn = kn * (2 * R - gap)
    coeff = lx.pair_coeff("paper", kn, kt, 0.0229, 0.0, mu_r, R)
    early = rolling_probe(tmp_path, coeff, 4, 1, omega, gap)
    # the torque on sphere 1 opposes its spin: -kr * omega * dt per step (after the first)
    slopes = [-(b[1] - a[1]) for a, b in zip(early[1:], early[2:])]
    kr = 2 * R * R * kt
    for s in slopes:
        assert s == pytest.approx(kr * omega * dt, rel=0.01)
    late = rolling_probe(tmp_path, coeff, 4000, 1000, omega, gap)
    assert late[-1][2] == pytest.approx(-fn, rel=1e-9)                 # fz on 1: pushed away from 2
    assert -late[-1][1] == pytest.approx(mu_r * R * fn, rel=1e-9)      # the eq. 5 cap


def resorted_rolling_probe(work, style, coeff, exe, resort, steps=(10, 5), omega=100.0, gap=4.2e-4, dt=5e-8):
    """Two fixed spheres, the first (at the larger z) spinning at omega about x: `steps[0]`
    steps, then (with `resort`) a re-sort of the atoms, which puts the second first in the
    neighbour list (it is the lower in z), then `steps[1]` more; every step the step and the
    torques on both about x."""
    import lammps_export as lx
    text = two_spheres(gap, style, coeff, dt, upper_first=True) + """atom_modify sort 0 1.0e-4
neigh_modify every 1 delay 0 check no
compute tq all property/atom tqx
variable t1x equal c_tq[1]
variable t2x equal c_tq[2]
thermo_style custom step v_t1x v_t2x
thermo_modify format float %.17g
thermo 1
velocity all set 0 0 0
set atom 1 omega {omega} 0 0
run {n0}
{resort}
run {n1}
""".format(omega=omega, n0=steps[0], n1=steps[1], resort="atom_modify sort 1 1.0e-4" if resort else "")
    work.mkdir(exist_ok=True)
    (work / "in.roll").write_text(text)
    subprocess.run([exe, "-in", "in.roll", "-screen", "none", "-log", "log.roll"], cwd=work, check=True,
                   stdin=subprocess.DEVNULL, timeout=120)
    return lx.read_thermo_table(str(work / "log.roll"))[1]


def test_rolling_spring_of_granshear_lsd_against_pair_granular_and_a_resort(tmp_path):
    """granshear/lsd's rolling spring (pair_coeff's k_roll mu_roll) on two fixed spheres gives
    pair granular's rolling sds torques to the last bit, the torque on the spinning sphere
    growing by -k_roll Reff^2 omega dt a step (k_roll Reff^2 = kr = 2 R^2 kt); when a re-sort
    swaps the two atoms' order in the neighbour list (between two runs: the setup computes
    the forces again without moving the springs), granshear/lsd's torque goes on as before,
    and Debian's pair granular's reverses (the rolling displacement is the same seen from either
    atom; its neighbour history hands the other atom its negative, as for the tangential
    stretch): the defect the reference scene avoids by granshear/lsd at mu_r > 0."""
    import lammps_export as lx
    kn = kt = 5e4
    R, mu_r, omega, dt = 0.2125e-3, 0.1, 100.0, 5e-8
    gran = lx.pair_coeff("paper", kn, kt, 0.0229, 0.0, mu_r, R)
    style = "granshear/lsd truncate"
    lsd = lx.pair_coeff("paper", kn, kt, 0.0229, 0.0, mu_r, R, style=style)
    assert lsd.split()[-2:] == gran.split()[gran.split().index("sds") + 1::2][:2]     # the same k_roll, mu_roll
    runs = {(name, resort): np.array(resorted_rolling_probe(tmp_path / ("%s_%d" % (name, resort)), st, c, exe, resort))
            for name, st, c, exe in (("granular", "granular", gran, "lmp"), ("lsd", style, lsd, lx.GRANSHEAR_LMP))
            for resort in (False, True)}
    steady = runs[("granular", False)]
    assert runs[("lsd", False)].tolist() == steady.tolist() == runs[("lsd", True)].tolist()     # bit for bit
    kr = 2 * R * R * kt
    t1 = {int(r[0]): r[1] for r in steady}                    # step: torque on the spinning sphere
    bug = {int(r[0]): r[1] for r in runs[("granular", True)]}
    assert t1[10] == pytest.approx(-kr * omega * dt * 10, rel=1e-6) and steady[-1, 2] == -steady[-1, 1]
    assert all(bug[k] == t1[k] for k in range(1, 11))         # the same until the re-sort
    # after it the displacement of step 10 counts as -xi and unwinds: one step on, -xi + omega dt
    assert bug[11] == pytest.approx(-t1[9], rel=1e-9) and bug[15] == pytest.approx(-t1[5], rel=1e-9)


def test_tangential_stretch_of_granshear_lsd_through_a_resort(tmp_path):
    """With sliding friction (mu_s 0.5: the tangential stretch sticks and grows with the spin,
    0.02 m/s at the contact, its force far below the cap), the torques on the two spheres go
    on bit for bit through a re-sort that swaps their order in the neighbour list, with and
    without the rolling spring: each contact's stretch is written once, under the atom it is
    listed with, and found from the other side after the swap, negated (u(a, b) = -u(b, a));
    at mu_r 0 they are pair granular's (whose history hands -u over the same way) to 1e-12."""
    import lammps_export as lx
    kn = kt = 5e4
    R, style = 0.2125e-3, "granshear/lsd truncate"
    runs = {}
    for mu_r in (0.0, 0.1):
        coeff = lx.pair_coeff("paper", kn, kt, 0.0229, 0.5, mu_r, R, style=style)
        for resort in (False, True):
            runs[(mu_r, resort)] = np.array(resorted_rolling_probe(
                tmp_path / ("lsd_%g_%d" % (mu_r, resort)), style, coeff, lx.GRANSHEAR_LMP, resort))
        assert runs[(mu_r, True)].tolist() == runs[(mu_r, False)].tolist()
        t1 = runs[(mu_r, False)][:, 1]
        assert abs(t1[-1]) > 2 * abs(t1[1]) > 0            # the stretch (its memory) grows the torque
    gran = np.array(resorted_rolling_probe(tmp_path / "granular", "granular",
                                           lx.pair_coeff("paper", kn, kt, 0.0229, 0.5, 0.0, R), "lmp", True))
    assert gran[:, 1:] == pytest.approx(runs[(0.0, True)][:, 1:], rel=1e-12, abs=0.0)
    assert runs[(0.1, False)][-1, 1] != runs[(0.0, False)][-1, 1]     # the rolling spring adds its own


@pytest.mark.parametrize("impl", ["granshear/lsd", "python"])
@pytest.mark.parametrize("omega,limited", [(100.0, True), (1000.0, True), (100.0, False)])
def test_own_spin_torque_on_two_spheres(tmp_path, omega, limited, impl):
    """Eq. 5 on the own spin in LAMMPS: T_1 = -mu_r R S w_hat with S = |Fn| (R - delta/2) / R (the
    per-atom virial's sum, the bias rolling_ref's has too), at most I w / dt when limited
    (I = 2/5 m R^2); the sphere at rest gets none.  At w = 100 the limit binds, at 1000 the cap.
    Both implementations: granshear/lsd's own_spin (the scene's) and its Python reference."""
    R, mu_r, dt, gap, kn = 0.2125e-3, 0.1, 5e-8, 4.2e-4, 5e4
    delta = 2 * R - gap
    cap = mu_r * (R - delta / 2) * kn * delta
    inertia = 0.4 * 1450 * 4 / 3 * np.pi * R ** 3 * R ** 2
    want = min(cap, inertia * omega / dt) if limited else cap
    assert (inertia * 100.0 / dt < cap < inertia * 1000.0 / dt)           # the cases test what they say
    import lammps_export as lx
    if impl == "python":
        style, exe, extra = "granular", "lmp", lx.own_spin_reference_lines(str(tmp_path), mu_r, dt, limited)
    else:
        exe, style = lx.pair_style("truncate", (mu_r, limited))
        extra = lx.OWN_SPIN_LINES
    no_friction = lx.pair_coeff("paper", kn, kn, 0.0229, 0.0, 0.0, R, style=style)    # no contact torque at all
    _, t1, _, t2 = rolling_probe(tmp_path, no_friction, 2, 1, omega, gap, dt, extra, style, exe)[-1]
    assert -t1 == pytest.approx(want, rel=1e-9) and t2 == 0.0


def sliding_probe(tmp_path, tangential_spring, v, n1, n2, dt=5e-8, gap=4.2e-4, mu_s=0.5, cn=0.0229, kn=5e4,
                  lsd=False):
    """Two fixed spheres (no integrator: the overlap stays, the velocities act) of the paper's
    granules in the paper's contact (pair_coeff 'paper', mu_r 0), the first moving along x at v
    for n1 steps, then at -v for n2: the force on the first along x at every step.  The pair is
    the scene's for the reading (lammps_export.pair_style), or with lsd build/lmp_granshear's
    granshear/lsd in that reading."""
    import lammps_export as lx
    exe, style = lx.pair_style(tangential_spring)
    if lsd:
        exe, style = lx.GRANSHEAR_LMP, "granshear/lsd " + tangential_spring
    coeff = lx.pair_coeff("paper", kn, kn, cn, mu_s, 0.0, 0.2125e-3, style=style)
    text = two_spheres(gap, style, coeff, dt) + """group one id 1
compute fx all property/atom fx
variable f1x equal c_fx[1]
thermo_style custom step v_f1x
thermo_modify format float %.17g
thermo 1
velocity all set 0 0 0
velocity one set {v} 0 0
run {n1}
velocity one set {mv} 0 0
run {n2}
""".format(v=v, mv=-v, n1=n1, n2=n2)
    (tmp_path / "in.slide").write_text(text)
    subprocess.run([exe, "-in", "in.slide", "-screen", "none", "-log", "log.slide"], cwd=tmp_path, check=True,
                   stdin=subprocess.DEVNULL, timeout=120)
    # the second run's setup repeats step n1 (at -v, not stepped): read_thermo_table keeps the first
    return [fx for _, fx in lx.read_thermo_table(str(tmp_path / "log.slide"))[1]]


def test_tangential_spring_on_two_spheres_truncated_and_kept(tmp_path):
    """The paper's tangential force, eqs. 3-4, on a contact moved at v along x for n1 steps and
    back for n2, against the closed forms (u the spring's stretch, Ft = -kt u - ct v capped at
    mu_s Fn, Fn = kn delta, ct = cn): step k of the first leg Ft = -kt v dt k - ct v, capped at
    -mu_s Fn; back, truncate (the stretch reset to the cap on sliding, Cundall-Strack, LAMMPS's
    pair granular) gives Ft = -mu_s Fn + 2 ct v + kt v dt k up to +mu_s Fn; keep (the stretch
    is the whole displacement) gives Ft = -kt v dt (n1 - k) + ct v, capped at -mu_s Fn, which
    stays at the cap until the displacement is undone.  granshear/lsd truncate and LAMMPS's pair
    granular give the same forces to round-off."""
    kn = kt = 5e4
    R, gap, mu_s, cn, dt, v, n1, n2 = 0.2125e-3, 4.2e-4, 0.5, 0.0229, 5e-8, 0.1, 800, 1200
    fn = kn * (2 * R - gap)
    cap = mu_s * fn
    slip = (cap - cn * v) / (kt * v * dt)               # steps to the cap on the first leg
    assert 50 < slip < n1 and 2 * slip < n2 < n1 + slip    # the legs test what they say
    want = {"truncate": [], "keep": []}
    for k in range(1, n1 + 1):
        f = max(-kt * v * dt * k - cn * v, -cap)
        want["truncate"].append(f)
        want["keep"].append(f)
    for k in range(1, n2 + 1):
        want["truncate"].append(min(-cap + 2 * cn * v + kt * v * dt * k, cap))
        want["keep"].append(min(max(-kt * v * dt * (n1 - k) + cn * v, -cap), cap))
    got = {t: sliding_probe(tmp_path / t, t, v, n1, n2, dt, gap, mu_s, cn, kn) for t in ("truncate", "keep")
           if (tmp_path / t).mkdir() is None}
    for t, w in want.items():
        g = np.array(got[t][1:])                       # step 0: no displacement yet, the dashpot alone
        assert g.shape == (n1 + n2,)
        assert g == pytest.approx(np.array(w), rel=1e-9, abs=1e-9 * cap), t
    assert got["keep"][n1 + 250] == pytest.approx(-cap) and got["truncate"][n1 + 250] > -cap / 2   # they part
    # the style's truncate against LAMMPS's own pair granular
    (tmp_path / "own").mkdir()
    mine = sliding_probe(tmp_path / "own", "truncate", v, n1, n2, dt, gap, mu_s, cn, kn, lsd=True)
    assert np.array(mine) == pytest.approx(np.array(got["truncate"]), rel=1e-12, abs=1e-12 * cap)


def test_lammps_own_spin_scene_and_its_asymmetric_stress(tmp_path):
    """rolling_law=own_spin in the reference scene: complete, named, no rolling sds; and the
    stress it logs is the hand sum s_ab = (1/V) sum F_a l_b over the contacts (pair/local's
    normal and tangential forces and branch vectors), asymmetric as the own-spin torque makes it:
    s_yz = P_yz + T_c,x / V and s_zy = P_yz (lammps_own_spin).  The hand sum needs pair granular's
    per-contact forces, so it runs the torque's Python reference; the scene's granshear/lsd
    own_spin (C++) then runs the same steps and gives the same pressure tensor and T_c to
    round-off.  A dt above tc/30 is refused."""
    import lammps_export as lx
    bad = subprocess.run(**scene_args(tmp_path / "bad", "N=200", "mu_r=0.1", "rolling_law=own_spin", "dt_frac=0.05"),
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and "dt_frac=0.05 with rolling_law=own_spin" in bad.stdout + bad.stderr
    p = subprocess.run(**scene_args(tmp_path, "N=200", "mu_r=0.1", "phi=0.62", "rolling_law=own_spin", "dt_frac=0.02",
                                    "strain_end=0.2", "window_start=0.1", "window_end=0.2", "sample_strain=0.01"),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    (res,) = [f for f in os.listdir(tmp_path) if f.endswith(".json")]
    with open(tmp_path / res) as f:
        r = json.load(f)
    assert r["status"] == "complete" and r["contact"]["rolling_law"] == "own_spin"
    assert "rolling" not in r["contact"]["pair_coeff"] and "own spin" in r["contact"]["deviation_from_paper"]
    s = r["series"]
    asym = np.array(s["s_yz"][1:]) - np.array(s["s_zy"][1:])
    assert np.all(np.abs(asym) > 0)                                         # the torque makes it so
    # the hand sum, on the scene's own exported state, 400 steps on
    work = tmp_path / (os.path.splitext(res)[0] + ".lammps")
    dt, steps = r["derived"]["dt_s"], 400
    extra = lx.own_spin_reference_lines(str(work), 0.1, dt, True) + (
        "compute hand all pair/local dist force p1 p2 p3 p10 p11 p12\n"
        "compute ids all property/local patom1 patom2\n"
        "dump d all local %d pairs.dump c_hand[1] c_hand[2] c_hand[3] c_hand[4] c_hand[5] c_hand[6] c_hand[7]"
        " c_hand[8] c_ids[1] c_ids[2]\ndump_modify d format float %%.17g\n" % steps)
    lx.write_input(str(work / "in.hand"), "state.data", "hand.log", dt, 100.0, steps, steps,
                   lx.pair_coeff("paper", 5e4, 5e4, r["contact"]["cn_N_s_m"], 0.5, 0.0, 0.2125e-3), 2.125e-5,
                   thermo="step vol c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]" + lx.THERMO_OWN_SPIN, extra=extra)
    subprocess.run(["lmp", "-in", "in.hand", "-screen", "none"], cwd=work, check=True, stdin=subprocess.DEVNULL,
                   timeout=300)
    names, table = lx.read_thermo_table(str(work / "hand.log"))
    last = dict(zip(names, table[-1]))
    block = (work / "pairs.dump").read_text().split("ITEM: TIMESTEP")[-1].splitlines()
    n = int(block[3])
    e = np.array([[float(x) for x in line.split()] for line in block[9:9 + n]])
    assert len({(min(a, b), max(a, b)) for a, b in e[:, 8:10]}) == n          # each contact once
    force = e[:, 1:2] * e[:, 5:8] / e[:, 0:1] + e[:, 2:5]                    # normal + tangential, on patom1
    hand = np.einsum("ka,kb->ab", force, e[:, 5:8]) / last["Volume"]          # s_ab = sum F_a l_b / V
    x, y, z = 0, 1, 2
    tol = 1e-4 * hand[z, z]
    assert hand[z, z] == pytest.approx(last["c_p[3]"], abs=tol)
    assert hand[z, y] == pytest.approx(last["c_p[6]"], abs=tol)              # s_zy = P_yz
    assert hand[y, z] == pytest.approx(last["c_p[6]"] + last["v_tc_x"], abs=tol)
    assert hand[x, z] == pytest.approx(last["c_p[5]"] - last["v_tc_y"], abs=tol)
    assert hand[x, y] == pytest.approx(last["c_p[4]"] + last["v_tc_z"], abs=tol)
    assert abs(hand[y, z] - hand[z, y]) > 10 * tol                            # asymmetric, and resolved so
    # the scene's own pair (granshear/lsd truncate own_spin) over the same steps, every 50
    assert lx.is_granshear(r["contact"]["pair_style"]) and "own_spin" in r["contact"]["pair_style"]
    thermo = "step vol c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]" + lx.THERMO_OWN_SPIN
    ref_in = dict(thermo=thermo, extra=lx.own_spin_reference_lines(str(work), 0.1, dt, True))
    cpp_in = dict(thermo=thermo, extra=lx.OWN_SPIN_LINES, style=r["contact"]["pair_style"])
    for name, exe, coeff, kw in [("ref", "lmp", lx.pair_coeff("paper", 5e4, 5e4, r["contact"]["cn_N_s_m"], 0.5, 0.0,
                                                              0.2125e-3), ref_in),
                                 ("cpp", lx.GRANSHEAR_LMP, r["contact"]["pair_coeff"], cpp_in)]:
        lx.write_input(str(work / ("in." + name)), "state.data", name + ".log", dt, 100.0, steps, 50, coeff, 2.125e-5,
                       **kw)
        subprocess.run([exe, "-in", "in." + name, "-screen", "none"], cwd=work, check=True, stdin=subprocess.DEVNULL,
                       timeout=300)
    (n_ref, t_ref), (n_cpp, t_cpp) = (lx.read_thermo_table(str(work / (k + ".log"))) for k in ("ref", "cpp"))
    assert n_ref == n_cpp and len(t_ref) == len(t_cpp) == steps // 50 + 1
    a, b = np.array(t_ref), np.array(t_cpp)
    scale = np.abs(a[:, 2:]).max(axis=0)                  # per column: the pressures, then T_c / V
    assert np.all(np.abs(b[:, 2:] - a[:, 2:]) <= 1e-9 * scale), np.abs(b[:, 2:] - a[:, 2:]).max(axis=0) / scale
    # the pairs' benchmark runs on the same state (its figures are printed, not asserted)
    sys.path.insert(0, os.path.join(ROOT, "studies"))
    import bench_lammps
    out = tmp_path / "bench" / "b.json"
    assert bench_lammps.main(["--state", str(work / "state.data"), "--cn", str(r["contact"]["cn_N_s_m"]),
                              "--steps", "20", "--rounds", "1", "--out", str(out)]) == 0
    bench = json.loads(out.read_text())
    assert [q["pair"] for q in bench["pairs"]][:3] == ["granular", "granular + rolling sds",
                                                       "granular + Python spin"] and bench["N"] == 200
    assert len(bench["pairs"]) == 9 and all(q["ms_per_step"] > 0 for q in bench["pairs"])
    assert bench_lammps.main(["--state", str(tmp_path / "none.data"), "--out", str(out)]) == 2


def test_bench_lammps_packs_its_own_cell_once(tmp_path, monkeypatch, capsys):
    """Without --state the benchmark makes its cell with the reference scene (here a small
    one), times every pair on it, and reuses it on the next call; a scene that fails is a
    message and exit 1, not a traceback."""
    sys.path.insert(0, os.path.join(ROOT, "studies"))
    import bench_lammps
    monkeypatch.setattr(bench_lammps, "SCENE_PARAMS", dict(bench_lammps.SCENE_PARAMS, N=200))
    out = tmp_path / "b.json"
    args = ["--steps", "20", "--rounds", "1", "--out", str(out)]
    assert bench_lammps.main(args) == 0
    first = capsys.readouterr().out
    bench = json.loads(out.read_text())
    assert "packing the benchmark's cell" in first and bench["N"] == 200 and len(bench["pairs"]) == 9
    assert bench["state"].startswith(str(tmp_path))
    assert bench_lammps.main(args) == 0
    assert "packing" not in capsys.readouterr().out                  # made once
    monkeypatch.setattr(bench_lammps, "SCENE_PARAMS", dict(bench_lammps.SCENE_PARAMS, seed=2))
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "yade").write_text("#!/bin/sh\necho no cell today\nexit 3\n")
    (fake / "yade").chmod(0o755)
    monkeypatch.setenv("PATH", "%s:%s" % (fake, os.environ["PATH"]))        # a yade that fails
    assert bench_lammps.main(args) == 1
    said = capsys.readouterr().out
    assert "could not be made in %s" % tmp_path in said and "(exit 3): no cell today" in said
    monkeypatch.setenv("PATH", str(fake))                                   # no make to build the pair
    assert bench_lammps.main(args) == 2
    assert "make could not be started" in capsys.readouterr().out


def test_lammps_shear_scene(tmp_path):
    """The reference scene end to end on a small cell: complete, every sample there, and its
    first sample (the exported state, before LAMMPS moves) has YADE's contacts and overlaps."""
    p = subprocess.run(**scene_args(tmp_path, "N=200", "mu_r=0.1", "phi=0.62", "strain_end=0.2", "window_start=0.1",
                                    "window_end=0.2", "sample_strain=0.01"),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    (res,) = [f for f in os.listdir(tmp_path) if f.endswith(".json")]
    with open(tmp_path / res) as f:
        r = json.load(f)
    assert r["status"] == "complete" and r["scene"] == "lammps_shear"
    # mu_r > 0: granshear/lsd's rolling spring (k_roll = 8 kt, mu_roll = 2 mu_r), not pair granular's
    assert r["contact"]["pair_style"] == "granshear/lsd truncate" and r["derived"]["lammps_version"].startswith("LAMMPS")
    assert [float(x) for x in r["contact"]["pair_coeff"].split()[-2:]] == pytest.approx([8 * 5e4, 2 * r["params"]["mu_r"]])
    assert r["contact"]["pair_version"] == 4 and "the same from either atom" in r["contact"]["deviation_from_paper"]
    assert r["contact"]["rolling_law"] == "rolling_sds"
    s, y = r["series"], r["derived"]["yade_at_export"]
    assert len(s["strain"]) == 21 and s["strain"][-1] == pytest.approx(0.2, abs=1e-5)     # whole steps
    assert s["n_contacts"][0] == y["n_contacts"] > 100
    # YADE's penetrationDepth is from the geometry at the start of its last step (positions one
    # step earlier than the exported ones): about 5e-5 relative here, so 1e-3
    assert s["overlap_mean_d"][0] == pytest.approx(y["overlap_mean_d"], rel=1e-3)
    assert s["overlap_max_d"][0] == pytest.approx(y["overlap_max_d"], rel=1e-3)
    st = r["steady"]
    assert st["sigma_Pa"]["mean"] > 0 and st["tau_Pa"]["mean"] > 0 and 0.05 < st["mu_app"]["mean"] < 1.5


def test_lammps_shear_scales_its_rolling_spring_by_kr_scale(tmp_path):
    """kr_scale (cause 3 of the attribution screen) reaches the reference scene's rolling
    spring: k_roll = 4 ALPHA_KR kr_scale kt (0.8 kt at kr_scale 0.1), named in the run and in
    its deviation from the paper (it was once left at 8 kt whatever kr_scale said)."""
    p = subprocess.run(**scene_args(tmp_path, "N=200", "mu_r=0.1", "kr_scale=0.1", "strain_end=0.02",
                                    "window_start=0.0", "window_end=0.02", "sample_strain=0.002"),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    (res,) = [f for f in os.listdir(tmp_path) if f.endswith(".json")]
    assert "_kr0.1" in res
    with open(tmp_path / res) as f:
        r = json.load(f)
    kt = float(r["contact"]["pair_coeff"].split()[2])
    assert float(r["contact"]["pair_coeff"].split()[-2]) == pytest.approx(0.8 * kt, rel=1e-12)
    assert "k_roll = 0.8 kt" in r["contact"]["deviation_from_paper"]


def test_lammps_shear_scene_with_the_tangential_spring_kept(tmp_path):
    """tangential_spring=keep in the reference scene: sheared by build/lmp_granshear's
    granshear/lsd keep, named and recorded so; with eq. 5 on the own spin, and with the rolling
    spring at mu_r > 0 (pair_coeff's k_roll mu_roll)."""
    roll = subprocess.run(**scene_args(tmp_path / "roll", "N=200", "mu_r=0.1", "tangential_spring=keep",
                                       "strain_end=0.05", "window_start=0.0", "window_end=0.05", "sample_strain=0.005"),
                          capture_output=True, text=True, timeout=600)
    assert roll.returncode == 0, roll.stdout[-2000:] + roll.stderr[-2000:]
    (rr,) = [f for f in os.listdir(tmp_path / "roll") if f.endswith(".json")]
    roll_in = (tmp_path / "roll" / (rr[:-5] + ".lammps") / "in.shear").read_text()
    coeff_line = roll_in.split("pair_coeff * * ")[1].splitlines()[0].split()
    assert "pair_style granshear/lsd keep\n" in roll_in and len(coeff_line) == 7 and float(coeff_line[-1]) == 2 * 0.1
    both = subprocess.run(**scene_args(tmp_path / "both", "N=200", "mu_r=0.1", "rolling_law=own_spin", "dt_frac=0.02",
                                       "tangential_spring=keep", "strain_end=0.05", "window_start=0.0",
                                       "window_end=0.05", "sample_strain=0.005"),
                          capture_output=True, text=True, timeout=600)
    assert both.returncode == 0, both.stdout[-2000:] + both.stderr[-2000:]      # keep with eq. 5 on the own spin
    (rb,) = [f for f in os.listdir(tmp_path / "both") if f.endswith(".json")]
    assert rb.endswith("_cohfrict_own_spin_keep_s1.json")
    shear_in = (tmp_path / "both" / (rb[:-5] + ".lammps") / "in.shear").read_text()
    assert "pair_style granshear/lsd keep own_spin 0.1 limited\n" in shear_in and "python" not in shear_in
    p = subprocess.run(**scene_args(tmp_path, "N=200", "mu_r=0", "phi=0.62", "tangential_spring=keep", "strain_end=0.2",
                                    "window_start=0.1", "window_end=0.2", "sample_strain=0.01"),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    (res,) = [f for f in os.listdir(tmp_path) if f.endswith(".json")]
    assert res.endswith("_keep_s1.json")
    with open(tmp_path / res) as f:
        r = json.load(f)
    assert r["status"] == "complete" and r["contact"]["tangential_spring"] == "keep"
    assert r["contact"]["pair_style"] == "granshear/lsd keep" and "kept on sliding" in r["contact"]["deviation_from_paper"]
    assert "granshear/lsd keep" in (tmp_path / (res[:-5] + ".lammps") / "in.shear").read_text()
    assert r["steady"]["sigma_Pa"]["mean"] > 0 and 0.05 < r["steady"]["mu_app"]["mean"] < 1.5


def test_lammps_shear_stops_on_sigterm(tmp_path):
    """SIGTERM to the scene while LAMMPS shears (a run of minutes): LAMMPS is stopped at once,
    the run is marked interrupted (exit 5) with the samples LAMMPS had logged, and the reason
    says the run starts again from the packing.  The samples reach the log as LAMMPS prints
    them (one at a time, not in 4 kB blocks of about 20: with those a SIGTERM in the first
    seconds kept none), and every one seen there before the signal is in the result."""
    import glob
    import signal
    import time
    import harness
    import lammps_export as lx
    proc = subprocess.Popen(**scene_args(tmp_path, "N=200", "phi=0.62", "strain_end=60", "window_start=1",
                                         "window_end=60", "sample_strain=0.01"),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out, first_seen, seen = [], None, 0
    try:
        for line in proc.stdout:
            out.append(line)
            if "phase shear" in line:
                deadline = time.time() + 120.0
                while seen < 3 and time.time() < deadline:
                    time.sleep(0.05)
                    logs = glob.glob(str(tmp_path / "*.lammps" / "lammps.log"))
                    seen = len(lx.read_thermo_table(logs[0])[1]) if logs else 0
                    if seen and first_seen is None:
                        first_seen = seen
                assert first_seen is not None and first_seen <= 2, \
                    "the log's first samples came %s at once (buffered, not flushed per line)" % first_seen
                t0 = time.time()
                proc.send_signal(signal.SIGTERM)
                break
        out += proc.stdout.readlines()
        assert proc.wait(timeout=60) == harness.EXIT_INTERRUPTED, "".join(out[-20:])
        assert time.time() - t0 < 10.0
    finally:                               # a failed assertion leaves no 60-strain run behind
        if proc.poll() is None:
            proc.kill()
    (res,) = [f for f in os.listdir(tmp_path) if f.endswith(".json")]
    with open(tmp_path / res) as f:
        r = json.load(f)
    assert r["status"] == "interrupted"
    assert "SIGTERM: LAMMPS stopped after" in r["reason"] and "starts again from the packing" in r["reason"]
    s = r["series"]["strain"]
    assert len(s) >= seen >= 3 and s[-1] < 60 and s == sorted(s)


def _state(pid):
    """(parent pid, state letter, program) of a process from /proc, or None if it is gone."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return int(fields[1]), fields[0], os.path.basename(os.readlink("/proc/%d/exe" % pid))
    except (OSError, ValueError, IndexError):          # gone, or a zombie (no exe link)
        return None


def _children(pid, programs):
    """Pids of the live processes running one of `programs` whose parent is pid."""
    states = {int(d): _state(int(d)) for d in os.listdir("/proc") if d.isdigit()}
    return [k for k, st in states.items() if st and st[0] == pid and st[2] in programs]


def test_lammps_ends_with_a_killed_scene(tmp_path):
    """SIGKILL to the scene while LAMMPS shears (no handler can run): LAMMPS, started under
    setpriv --pdeathsig, is ended by the kernel within seconds instead of shearing on alone."""
    import signal
    import time
    proc = subprocess.Popen(**scene_args(tmp_path, "N=200", "phi=0.62", "strain_end=60", "window_start=1",
                                         "window_end=60"),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lmp = []
    try:
        for line in proc.stdout:
            if "phase shear" in line:
                deadline = time.time() + 60.0
                while not lmp and time.time() < deadline:
                    time.sleep(0.1)
                    lmp = _children(proc.pid, ("lmp", "lmp_granshear"))
                break
        assert lmp, "no LAMMPS child of the scene"
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        deadline = time.time() + 10.0
        while _state(lmp[0]) and time.time() < deadline:
            time.sleep(0.1)
        assert _state(lmp[0]) is None, "LAMMPS still runs 10 s after its scene was killed"
    finally:
        if proc.poll() is None:
            proc.kill()
        for k in lmp:
            try:
                os.kill(k, signal.SIGKILL)
            except ProcessLookupError:
                pass
