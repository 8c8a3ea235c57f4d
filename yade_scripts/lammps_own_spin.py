"""Eq. 5 on each particle's own spin in LAMMPS: the torque of rolling_ref.py (YADE), added by
a `fix python/invoke` at post_force every step, for the LAMMPS reference scene (lammps_shear.py
with rolling_law own_spin or own_spin_literal).  It runs inside LAMMPS's embedded Python
(Debian's python3-lammps), not in YADE.

    Tr = -mu_r R |Fn| w_hat   (Persson & Frenning 2013, eq. 5)

per contact, w_hat the unit vector of the particle's own angular velocity; summed over a
particle's contacts, with no reaction on the partner,

    T_b = -mu_r R S_b w_b / |w_b|,   S_b = -tr(W_b) / R,

W_b the particle's share of the pair virial (compute stress/atom NULL pair: -1/2 sum over its
contacts of l (x) F, l the centre distance d - delta), so S_b is the sum of |Fn| low by
delta/(2R): the same sum, and the same bias, as rolling_ref's from YADE's per-body stress.
Fn is the total normal force (spring and dashpot), as in eq. 2.  `own_spin` limits the torque
to what stops the spin in one step, |T_b| <= I_b |w_b| / dt with I_b = (2/5) m_b R_b^2;
`own_spin_literal` applies it as written.

The torque makes the contact stress asymmetric: before it is added, the torque array holds the
contacts' torques alone, whose sum T_c is minus the sum of l x F over the contacts, so with
LAMMPS's pressure tensor P_ab = (1/V) sum l_a F_b (force on the particle the branch points to)
and the project's s_ab = (1/V) sum F_a l_b (docs/RESULT_FORMAT.md)

    s_yz = P_yz + T_c,x / V,   s_xz = P_xz - T_c,y / V,   s_xy = P_xy + T_c,z / V,

and s_zy = P_yz, s_zx = P_xz, s_yx = P_xy.  The thermo line reads T_c / V through the Python
variables tc_x, tc_y, tc_z (contact_torque_density): recorded at post_force before the torque
is added, or, for LAMMPS's first sample (its setup, before any post_force), read then from the
torque array, which holds the contacts' torques alone at that point.
"""
import numpy as np

STATE = {}
AXES = {"x": 0, "y": 1, "z": 2}


def configure(mu_r, dt, limited):
    """The torque's constants, once before the run.

    Parameters
    ----------
    mu_r : float
    dt : float
        The time step (s): the limit I |w| / dt.
    limited : bool
        own_spin (True) or own_spin_literal (False).

    Returns
    -------
    None
    """
    STATE.update(mu_r=float(mu_r), dt=float(dt), limited=bool(limited), lmp=None, step=None, tc=None)


def _lammps(ptr):
    """The LAMMPS instance of `ptr`, made once."""
    if STATE["lmp"] is None:
        from lammps import lammps
        STATE["lmp"] = lammps(ptr=ptr)
    return STATE["lmp"]


def _local_torque(L):
    """The local particles' torque array (a view LAMMPS integrates)."""
    return L.numpy.extract_atom("torque")[:L.extract_global("nlocal")]


def _record_contact_torque(L, t):
    """T_c at this step: the sum of the torque array `t` while it holds the contacts' torques
    alone (before this step's own-spin torque is added)."""
    STATE["tc"] = np.einsum("ij->j", t)          # (t.sum(axis=0) is 4x slower on (n, 3))
    STATE["step"] = L.extract_global("ntimestep")


def magnitudes(S, R, inertia, spin, mu_r, dt, limited):
    """|T_b| of each particle: mu_r R S, at most I |w| / dt when limited (rolling_ref's
    OwnSpinTorque.magnitude, per body in YADE's loop, vectorised).

    Parameters
    ----------
    S, R, inertia, spin : ndarray
        Per particle: the sum of |Fn| (N), the radius (m), the moment of inertia (kg m^2), |w| (rad/s).
    mu_r, dt : float
    limited : bool

    Returns
    -------
    ndarray
        N m.
    """
    mag = mu_r * R * S
    return np.minimum(mag, inertia * spin / dt) if limited else mag


def add_torque(omega, torque, S, radius, mass, mu_r, dt, limited):
    """Add T_b = -|T_b| w_b / |w_b| to `torque` in place (particles at rest get none).

    Every particle is computed and those at rest (or without a contact) get a factor 0:
    boolean indexing copied the arrays and cost half of LAMMPS's step at N 2000.

    Parameters
    ----------
    omega, torque : ndarray (n, 3)
    S, radius, mass : ndarray (n,)
    mu_r, dt : float
    limited : bool

    Returns
    -------
    None
    """
    spin = np.sqrt(np.einsum("ij,ij->i", omega, omega))
    mag = magnitudes(S, radius, 0.4 * mass * radius ** 2, spin, mu_r, dt, limited)
    factor = np.divide(mag, spin, out=np.zeros_like(spin), where=(spin > 0) & (S > 0))
    torque -= factor[:, None] * omega


def torque(ptr, vflag=0):
    """fix python/invoke's post_force callback: record the contacts' torque sum, then add the
    own-spin torques.  The per-atom virial (compute sa) is tallied every step because a fix
    ave/atom asks for it every step (lammps_export.own_spin_lines).

    Parameters
    ----------
    ptr : the LAMMPS instance's pointer (LAMMPS passes it)
    vflag : int
        LAMMPS's virial flag (passed at post_force; unused).

    Returns
    -------
    None
    """
    from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY
    L = _lammps(ptr)
    t = _local_torque(L)
    _record_contact_torque(L, t)
    n = len(t)
    sa = L.numpy.extract_compute("sa", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)[:n]
    r = L.numpy.extract_atom("radius")[:n]
    S = -(sa[:, 0] + sa[:, 1] + sa[:, 2]) / r
    add_torque(L.numpy.extract_atom("omega")[:n], t, S, r, L.numpy.extract_atom("rmass")[:n],
               STATE["mu_r"], STATE["dt"], STATE["limited"])


def contact_torque_density(ptr, axis):
    """T_c / V along `axis` at this step (N m / m^3 = Pa): see the module's formula.

    Parameters
    ----------
    ptr : the LAMMPS instance's pointer
    axis : str
        x, y or z.

    Returns
    -------
    float
    """
    L = _lammps(ptr)
    if STATE["step"] != L.extract_global("ntimestep"):        # the setup's sample: no post_force yet
        _record_contact_torque(L, _local_torque(L))
    return float(STATE["tc"][AXES[axis]] / L.get_thermo("vol"))
