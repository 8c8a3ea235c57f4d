"""Export a sheared periodic YADE cell to LAMMPS, the reference engine (issue 3).

LAMMPS's triclinic box is a = (Lx, 0, 0), b = (xy, Ly, 0), c = (xz, yz, Lz); YADE's
simple shear v_y = gamma z tilts the cell's third vector to (0, hSize[1,2], Lz), so the box
is [0, L]^3 with tilt yz = hSize[1,2] (after YADE's flips, |yz| <= L/2 as LAMMPS wants).
YADE never wraps positions; they are wrapped into the cell here, and the velocity of a
particle moved by k periods along z changes by -k gamma Lz along y (Lees-Edwards images
move with v = gamma Lz), so the velocity field stays the same physical one.

The LAMMPS input uses pair_style granular with the physics of a granshear contact law:
* frictvisco: hooke kn, eta_n = cn (damping velocity; not clipped, like FrictViscoPhys),
  tangential linear_history kt with x_gamma_t = 0 (no tangential dashpot), mu_s;
* paper-like (the paper's model): the same with x_gamma_t = 1 (tangential dashpot cs = cn),
  the total normal force clipped at 0 (limit_damping) and rolling sds with LAMMPS's
  rolling radius R/2, i.e. coefficient 2 mu_r (see pair_coeff);
  or, for the tangential spring kept on sliding or eq. 5 on each particle's own spin, the
  same contact in build/lmp_granshear's pair granshear/lsd (pair_style, GRANSHEAR_LMP);
and shears with fix deform yz erate gamma remap v, comm_modify vel yes.
"""
import math
import os

import numpy as np


def wrapped_state(O, gamma):
    """The YADE state for LAMMPS: positions wrapped into the sheared cell, velocities
    consistent with them (v_y shifted by gamma times the height a wrap moved it: the mean
flow there), spins.

    Parameters
    ----------
    O : yade.Omega
    gamma : float

    Returns
    -------
    tuple
        h (the cell matrix) and arrays of positions, velocities, spins, radii, masses.
    """
    h = np.array(O.cell.hSize)
    hinv = np.linalg.inv(h)
    pos, vel, spin, rad, mass = [], [], [], [], []
    for b in O.bodies:
        x = np.array(tuple(b.state.pos))
        v = np.array(tuple(b.state.vel))
        s = hinv @ x                                 # fractional coordinates
        k = np.floor(s)
        s -= k
        x_w = h @ s
        v_w = v.copy()
        v_w[1] -= gamma * (x[2] - x_w[2])            # the mean flow at the new height
        pos.append(x_w)
        vel.append(v_w)
        spin.append(tuple(b.state.angVel))
        rad.append(b.shape.radius)
        mass.append(b.state.mass)
    return h, np.array(pos), np.array(vel), np.array(spin), np.array(rad), np.array(mass)


def write_data(path, h, pos, vel, spin, rad, mass):
    """A LAMMPS data file for atom_style sphere (id type diameter density x y z).

    Parameters
    ----------
    path : str
    h : matrix
        The cell.
    pos, vel, spin, rad, mass : array_like

    Returns
    -------
    None
    """
    L = h[0, 0]
    with open(path, "w") as f:
        f.write("granshear export: %d spheres, sheared periodic cell\n\n" % len(pos))
        f.write("%d atoms\n1 atom types\n\n" % len(pos))
        f.write("0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n" % (L, h[1, 1], h[2, 2]))
        f.write("0 0 %.17g xy xz yz\n\nAtoms # sphere\n\n" % h[1, 2])
        for k, (x, r, m) in enumerate(zip(pos, rad, mass), 1):
            dens = m / (4.0 / 3.0 * math.pi * r ** 3)
            f.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n" % (k, 2 * r, dens, x[0], x[1], x[2]))
        f.write("\nVelocities\n\n")
        for k, (v, w) in enumerate(zip(vel, spin), 1):
            f.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % (k, v[0], v[1], v[2], w[0], w[1], w[2]))


# LAMMPS with the pair style granshear/lsd (yade_scripts/lammps_pair/lmp_granshear.cpp, built by
# `make setup-lammps`, or by ensure_granshear_lmp in a clean worktree): the paper's contact with
# the tangential spring kept or reset, eq. 5 on the own spin, the rolling spring
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GRANSHEAR_LMP = os.path.join(REPO, "build", "lmp_granshear")
# granshear/lsd's version, raised when its speed or its physics changes (a run's rows carry it,
# and the committed throughput takes the latest version's): 4, each contact's stretch written
# once, under the atom it is listed with (the same thermo output bit for bit as 3 over 20000
# steps of N 2000, every reading; 1.4-1.9 x faster a step); 3, pair granular's rolling spring
# with its displacement the same from either atom (the scene's mu_r > 0 default); 2, the
# stretches in per-tag lists and eq. 5 on the own spin in its C++ (1: a hash map of stretches,
# the own-spin torque in LAMMPS's Python)
GRANSHEAR_LSD_VERSION = 4


def ensure_granshear_lmp():
    """Build GRANSHEAR_LMP from this tree's source where it is missing or older (make, a few
    seconds; a pinned worktree of the campaign has no build folder).  Returns None, or make's
    output where it failed.

    Returns
    -------
    str or None
    """
    import subprocess
    try:
        r = subprocess.run(["make", "-s", "-C", REPO, "build/lmp_granshear"], capture_output=True, text=True,
                           stdin=subprocess.DEVNULL)
    except OSError as exc:                       # no make
        return "make could not be started: %s" % exc
    return None if r.returncode == 0 and os.path.exists(GRANSHEAR_LMP) else (r.stdout + r.stderr)[-1500:]


def pair_style(tangential_spring="truncate", own_spin=None, rolling_spring=False):
    """(LAMMPS executable, pair_style) of a tangential spring reading, an own-spin torque and
    a rolling spring: LAMMPS's pair granular for truncate without either, else
    build/lmp_granshear's granshear/lsd (the spring kept or reset, eq. 5 on each particle's own
    spin in the pair's C++, or pair granular's rolling sds with its displacement kept the same
    from either atom: Debian's pair granular reverses it whenever a contact's atoms swap order
    in the neighbour list, lmp_granshear.cpp).

    Parameters
    ----------
    tangential_spring : str
        truncate or keep.
    own_spin : (float, bool) or None
        (mu_r, limited): eq. 5 on the own spin, its torque limited to what stops the spin in one
        step (rolling_law own_spin) or as written (own_spin_literal); None: no such torque.
    rolling_spring : bool
        The elastic-plastic rolling spring (mu_r > 0, the default reading of eq. 5), whose
        coefficients pair_coeff gives; not with own_spin.

    Returns
    -------
    (str, str)
    """
    if tangential_spring not in ("truncate", "keep"):
        raise ValueError("tangential_spring %r: allowed truncate, keep" % tangential_spring)
    if rolling_spring and own_spin is not None:
        raise ValueError("a rolling spring and eq. 5 on the own spin are two readings of one torque: one at a time")
    if tangential_spring == "truncate" and own_spin is None and not rolling_spring:
        return "lmp", "granular"
    style = "granshear/lsd " + tangential_spring
    if own_spin is not None:
        style += " own_spin %r %s" % (float(own_spin[0]), "limited" if own_spin[1] else "literal")   # repr: exact
    return GRANSHEAR_LMP, style


def result_defect(result):
    """Why a reference-scene result may not stand as the paper's model, or None: a run at
    mu_r > 0 sheared by Debian's pair granular with its rolling sds, whose rolling displacement
    reverses whenever a contact's atoms swap order in the neighbour list (lmp_granshear.cpp;
    the scene has used granshear/lsd's rolling spring since GRANSHEAR_LSD_VERSION 3).

    Parameters
    ----------
    result : dict
        A result file's content.

    Returns
    -------
    str or None
    """
    c = result.get("contact") or {}
    if result.get("scene") == "lammps_shear" and c.get("rolling_law") == "rolling_sds" and c.get("pair_style") == "granular":
        return "pair granular's rolling sds, its displacement reversed on re-sorting"
    return None


def is_granshear(style):
    """Whether a pair_style is build/lmp_granshear's granshear/lsd (its pair_coeff format).

    Returns
    -------
    bool
    """
    return style.startswith("granshear/lsd")


def pair_coeff(physics, kn, kt, cn, mu_s, mu_r=0.0, R=None, alpha_kr=2.0, style="granular"):
    """The pair_coeff line of `physics` for identical spheres of radius R, in the format of
    its pair_style (pair_style()).

    LAMMPS's rolling sds: a rolling displacement xi = int Reff (w_i - w_j) x n dt, force
    Fr = -k_roll xi capped at mu_roll Fn, torque Reff n x Fr, with Reff = R/2.  YADE's
    elastic-plastic rolling has kr = alpha_kr R^2 kt per radian and the cap mu_r R Fn, so
    k_roll = kr / Reff^2 = 4 alpha_kr kt and mu_roll = 2 mu_r (measured on two spheres:
    tests_lammps/test_lammps.py::test_lammps_rolling_matches_the_cohfrict_law).

    Parameters
    ----------
    physics : str
    kn, kt, cn : float
        The contact's stiffnesses (N/m) and normal dashpot (N s/m).
    mu_s, mu_r : float
    R : float or None
    alpha_kr : float
    style : str
        granular, or granshear/lsd's (kn cn kt, the tangential dashpot's ratio 1, mu_s, and at
        mu_r > 0 the same rolling spring's k_roll mu_roll; eq. 5 on the own spin is in its
        pair_style, and then mu_r here is 0).

    Returns
    -------
    str
    """
    k_roll, mu_roll = alpha_kr * R * R * kt / (R / 2.0) ** 2 if mu_r > 0 else 0.0, 2.0 * mu_r
    if is_granshear(style):
        if physics != "paper":
            raise ValueError("pair_style %s: the paper's physics only" % style)
        return "%.17g %.17g %.17g 1.0 %.17g%s" % (kn, cn, kt, mu_s, " %.17g %.17g" % (k_roll, mu_roll) if mu_r > 0 else "")
    if physics == "frictvisco":
        return "hooke %.17g %.17g tangential linear_history %.17g 0.0 %.17g damping velocity" % (kn, cn, kt, mu_s)
    if physics == "paper":
        roll = (" rolling sds %.17g 0.0 %.17g" % (k_roll, mu_roll)) if mu_r > 0 else ""
        return ("hooke %.17g %.17g tangential linear_history %.17g 1.0 %.17g%s damping velocity limit_damping"
                % (kn, cn, kt, mu_s, roll))
    raise ValueError("physics %r: allowed frictvisco, paper" % physics)


THERMO_CROSSCHECK = "step c_p[3] c_p[6] c_p[5] c_p[4] c_nc"
# the shear scene's samples: the pair pressure tensor (compression positive, xx yy zz xy xz
# yz), twice the contact count, the mean and the smallest centre distance of the contacts
THERMO_SHEAR = "step c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6] c_nc c_dmean c_dmin"
# with the own-spin torque: the contacts' torque sum over the volume (lammps_own_spin), which
# the asymmetric stress needs
THERMO_OWN_SPIN = " v_tc_x v_tc_y v_tc_z"
OWN_SPIN_FILE = "own_spin.py"
# granshear/lsd's own-spin torque is in its pair_style; its T_c comes as the pair's extra values
OWN_SPIN_LINES = "compute pair_tc all pair granshear/lsd\n" + "".join(
    "variable tc_%s equal c_pair_tc[%d]/vol\n" % (a, k + 1) for k, a in enumerate("xyz"))


def own_spin_reference_lines(work, mu_r, dt, limited):
    """The LAMMPS input lines of eq. 5 on each particle's own spin in LAMMPS's Python
    (lammps_own_spin.py, the reference granshear/lsd's own_spin reproduces: the tests'), and
    the file they run (written into `work`): the per-atom virial asked for
    at every step (a fix ave/atom every step; the torque reads it at post_force), the torque
    as a fix python/invoke at post_force, and the Python variables tc_x, tc_y, tc_z.

    Parameters
    ----------
    work : str
        The LAMMPS run's folder.
    mu_r, dt : float
    limited : bool
        own_spin (True) or own_spin_literal (False).

    Returns
    -------
    str
        The lines, for write_input's `extra`.
    """
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(work, OWN_SPIN_FILE), "w") as f:
        f.write("import sys\nsys.path.insert(0, %r)\nimport lammps_own_spin\n"
                "lammps_own_spin.configure(%r, %r, %r)\n"
                "granshear_own_spin = lammps_own_spin.torque\n" % (here, float(mu_r), float(dt), bool(limited)))
        for a in "xyz":
            f.write("def granshear_tc_%s(ptr):\n    return lammps_own_spin.contact_torque_density(ptr, %r)\n" % (a, a))
    lines = ["compute sa all stress/atom NULL pair",
             "fix sa_every_step all ave/atom 1 1 1 c_sa[1]",
             "python granshear_own_spin input 1 SELF format p file %s" % OWN_SPIN_FILE,
             "fix own_spin all python/invoke 1 post_force granshear_own_spin"]
    for a in "xyz":
        lines += ["python granshear_tc_%s input 1 SELF return v_tc_%s format pf exists" % (a, a),
                  "variable tc_%s python granshear_tc_%s" % (a, a)]
    return "\n".join(lines) + "\n"


def write_input(path, data, out, dt, gamma, steps, every, coeff, skin, thermo=THERMO_CROSSCHECK, extra="",
                style="granular"):
    """The LAMMPS input: read the state, shear it, print `thermo` every `every` steps (the
    compression-positive pressure tensor of the pair virial, the contact count, the contact
    distances).  Each thermo line is flushed to the log as it is printed (`flush yes`): a
    LAMMPS stopped by a signal cannot flush, and its log would lose the last 4 kB block of
    samples (a SIGTERM in the first seconds of the shear left none).

    Parameters
    ----------
    path, data, out : str
        The input, the data file, the output prefix.
    dt, gamma : float
    steps, every : int
    coeff : str
        pair_coeff's line.
    skin : float
    thermo : str
    extra : str
        More input lines before the thermo output (own_spin_lines).
    style : str
        The pair_style (pair_style()).

    Returns
    -------
    None
    """
    with open(path, "w") as f:
        f.write("""units si
atom_style sphere
boundary p p p
box tilt large
comm_modify vel yes
newton off
read_data {data}
pair_style {style}
pair_coeff * * {coeff}
neighbor {skin:.17g} bin
neigh_modify delay 0 every 1 check yes
timestep {dt:.17g}
fix integrate all nve/sphere
fix shear all deform 1 yz erate {gamma:.17g} remap v
compute p all pressure NULL pair
compute c all contact/atom
compute nc all reduce sum c_c
compute pl all pair/local dist cutoff radius
compute dmean all reduce ave c_pl
compute dmin all reduce min c_pl
{extra}thermo_style custom {thermo}
thermo_modify format float %.17g norm no flush yes
thermo {every}
log {out}
run {steps}
""".format(data=data, style=style, coeff=coeff, skin=skin, dt=dt, gamma=gamma, every=every, out=out, steps=steps,
           thermo=thermo, extra=extra))


def read_thermo_table(log):
    """The thermo output in a LAMMPS log (every run block; a repeated first row of a block is
    kept once; a last line without its newline, cut off by a LAMMPS that was stopped or died,
    is left out).

    Parameters
    ----------
    log : str

    Returns
    -------
    (list of str, list of list of float)
        Column names, rows.
    """
    names, rows, on = None, [], False
    with open(log) as f:
        for line in f:
            if not line.endswith("\n"):
                break
            parts = line.split()
            if parts[:1] == ["Step"]:
                names, on = parts, True
                continue
            if on:
                if parts[:1] == ["Loop"]:
                    on = False
                    continue
                try:
                    row = tuple(float(x) for x in parts)
                except ValueError:                 # a warning inside the run: skip it
                    continue
                if len(row) != len(names):
                    continue
                if not rows or row[0] != rows[-1][0]:
                    rows.append(row)
    return names, rows


def read_thermo(log):
    """The stress samples of a LAMMPS log written by write_input.

    Parameters
    ----------
    log : str

    Returns
    -------
    list of tuple
        (step, pzz, pyz, pxz, pxy, contacts).
    """
    return read_thermo_table(log)[1]


def lammps_version(log):
    """The version line LAMMPS writes first in its log.

    Parameters
    ----------
    log : str

    Returns
    -------
    str
        E.g. 'LAMMPS (7 Jan 2022)'.
    """
    with open(log) as f:
        return f.readline().strip()
