"""Run parameters of the granshear scenes: names, units, defaults, allowed ranges, validation.

This is the one source of truth for every parameter a run takes and for the particle
constants of Persson & Frenning (2013), section 2.3 (pinned in ../shared/SPEC.md).

Pure Python, no YADE import: the batch driver (studies/run_batch.py) checks a whole
yade-batch table with these same rules before the first job starts, and a scene checks
its own line before it creates any YADE object.

Units are SI unless a name says otherwise.  Strains are shear strains gamma*t (-).
"""
import math

import species

# ---------------------------------------------------------------------------------------
# Particle and contact constants (paper section 2.3; SPEC.md "Particles and contacts")
# ---------------------------------------------------------------------------------------
DIAMETER_M = 0.425e-3            # monodisperse particle diameter d
DENSITY_KG_M3 = 1450.0           # effective particle density
KN_N_PER_M = 5.0e4               # normal stiffness per contact (50 N/mm)
KT_N_PER_M = 5.0e4               # tangential stiffness per contact, kt = kn
DAMPING_RATIO = 0.3              # fraction of critical damping, normal and tangential
LATTICE_PHI = 0.25               # filling fraction of the initial lattice (section 2.3.2)
MIN_CELL_DIAMETERS = 5.0         # smallest allowed cell side, in particle diameters


def particle_mass(d=DIAMETER_M, rho=DENSITY_KG_M3):
    """The mass of one granule, m = rho pi d^3 / 6 (5.8282e-8 kg for the paper's: d 0.42 mm,
    1.5 g/cm^3).

    Parameters
    ----------
    d, rho : float
        Diameter (m) and density (kg/m^3).

    Returns
    -------
    float
        kg.
    """
    return rho * math.pi * d ** 3 / 6.0


def damping_coefficient(k, m_eff, zeta=DAMPING_RATIO):
    """The dashpot coefficient of the linear spring-dashpot (the paper's eqs. 2 and 3),

        c = 2 zeta sqrt(k m_eff)   (0.02290 N s/m particle-particle).

    Parameters
    ----------
    k : float
        Spring stiffness (N/m).
    m_eff : float
        Reduced mass (kg): m/2 for two equal spheres.
    zeta : float
        Damping ratio.

    Returns
    -------
    float
        N s/m.
    """
    return 2.0 * zeta * math.sqrt(k * m_eff)


def collision_time(k=KN_N_PER_M, m_eff=None, zeta=DAMPING_RATIO):
    """The binary collision time of the linear spring-dashpot without the attractive-force
    cut-off,

        tc = pi / (w0 sqrt(1 - zeta^2)),   w0 = sqrt(k / m_eff)   (2.514e-6 s for the paper);

    the paper's time step is tc/50 (Campbell 2002).

    Parameters
    ----------
    k : float
        N/m.
    m_eff : float or None
        kg; default m/2 of the paper's granules.
    zeta : float

    Returns
    -------
    float
        s.
    """
    if m_eff is None:
        m_eff = particle_mass() / 2.0
    w0 = math.sqrt(k / m_eff)
    return math.pi / (w0 * math.sqrt(1.0 - zeta ** 2))


def restitution_coefficient(zeta=DAMPING_RATIO):
    """The normal restitution of the linear spring-dashpot without cut-off,

        e = exp(-zeta pi / sqrt(1 - zeta^2))   (0.3723 for zeta = 0.3).

    Parameters
    ----------
    zeta : float

    Returns
    -------
    float
    """
    return math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta ** 2))


def contact_values(p):
    """The particle and contact values of a run (SI): kn and kt scaled by stiffness_scale, tc
    (collision_time) for m_eff = m/2, and dt = dt_frac tc.

    Parameters
    ----------
    p : dict
        A validated parameter set.

    Returns
    -------
    dict
        d_m, R_m, density_kg_m3, mass_kg, kn_target_N_m, kt_target_N_m, damping_ratio, tc_s,
        dt_s.
    """
    m = particle_mass()
    kn, kt = KN_N_PER_M * p["stiffness_scale"], KT_N_PER_M * p["stiffness_scale"]
    tc = collision_time(kn, m / 2.0, DAMPING_RATIO)
    return {"d_m": DIAMETER_M, "R_m": DIAMETER_M / 2.0, "density_kg_m3": DENSITY_KG_M3, "mass_kg": m,
            "kn_target_N_m": kn, "kt_target_N_m": kt, "damping_ratio": DAMPING_RATIO, "tc_s": tc,
            "dt_s": p["dt_frac"] * tc}


def cell_side(N, phi, d=DIAMETER_M):
    """The side of a cubic cell holding N spheres of diameter d at filling fraction phi,

        L = (N pi d^3 / (6 phi))^(1/3).

    Parameters
    ----------
    N : int
    phi, d : float

    Returns
    -------
    float
        m.
    """
    return (N * math.pi * d ** 3 / 6.0 / phi) ** (1.0 / 3.0)


def shear_schedule(p, dt):
    """The step schedule of the shear phase: round(strain_end / (gamma dt)) steps, a sample every
    round(sample_strain / (gamma dt)) steps but at least 1.  Every scene and engine (YADE,
    LAMMPS) and the cost estimates count the steps this one way.

    Parameters
    ----------
    p : dict
        A validated parameter set.
    dt : float
        s.

    Returns
    -------
    (int, int)
        shear_steps, sample_every.
    """
    return (int(round(p["strain_end"] / (p["gamma"] * dt))),
            max(1, int(round(p["sample_strain"] / (p["gamma"] * dt)))))


def derived(p, scene="lebc"):
    """The values a run derives from its parameters, computed once for every consumer.

    Parameters
    ----------
    p : dict
        A validated parameter set.
    scene : {'lebc', 'sbc'}
        The Lees-Edwards cube, or the baffled box (sbc_geometry).

    Returns
    -------
    dict
        contact_values's, and L_m, H_m (the cell), v_shear_m_s = gamma H (the image velocity,
        or the lid's), shear_steps and sample_every_steps (shear_schedule), strain_per_step =
        gamma dt, ke_ref_J = 1/2 N m (v^2 + v_rms^2) (the kinetic-energy guard's reference) and
        stress_scale_Pa = kn/d.
    """
    cv = contact_values(p)
    if scene == "sbc":
        L, H = sbc_geometry(p["N"], p["phi"], p["aspect"])
    else:
        L = H = cell_side(p["N"], p["phi"])
    v = p["gamma"] * H
    steps, every = shear_schedule(p, cv["dt_s"])
    return dict(cv, L_m=L, H_m=H, v_shear_m_s=v, shear_steps=steps, sample_every_steps=every,
                strain_per_step=p["gamma"] * cv["dt_s"],
                ke_ref_J=0.5 * p["N"] * cv["mass_kg"] * (v ** 2 + p["pack_v_rms"] ** 2),
                stress_scale_Pa=cv["kn_target_N_m"] / cv["d_m"])


BAFFLE_HEIGHT_D = 2.0            # baffles of height h = 2 d on base and lid (sec. 2.3.2)
BAFFLE_THICKNESS_D = 1.0         # their thickness along the flow, one diameter (not given in the paper)


def sbc_geometry(N, phi, aspect, d=DIAMETER_M):
    """The baffled box's size: N spheres fill the free volume between the base and lid planes,
    baffles excluded, at filling fraction phi,

        N pi d^3 / (6 phi) = L^2 H - 2 L t h,   H = aspect L,

    t and h the baffle thickness and height (one baffle across the cell on base and lid);
    solved for L by bisection (the right side grows monotonically for L above the root).

    Parameters
    ----------
    N : int
    phi, aspect, d : float

    Returns
    -------
    (float, float)
        L and H (m).
    """
    v = N * math.pi * d ** 3 / 6.0 / phi
    t, h = BAFFLE_THICKNESS_D * d, BAFFLE_HEIGHT_D * d
    f = lambda L: aspect * L ** 3 - 2.0 * L * t * h - v
    lo, hi = (2.0 * t * h / aspect) ** 0.5, max(1.0, 10 * (v / aspect) ** (1 / 3.0))
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    L = 0.5 * (lo + hi)
    return L, aspect * L


def run_name(p):
    """The name of a run, its result file's stem: every parameter a study varies between its
    lines, the seed and the resolved contact law among them, e.g.
    mus0.5_mur0_phi0.60_g100_N2000_frictvisco_s1 (A2_... for the baffled box at H/L = 2).  A
    rolling law other than the contact law's own at that mu_r (species.resolve's 'auto') and a
    scaled rolling stiffness are named too: ..._cohfrict_own_spin_s1, ..._cohfrict_kr10_s1, and
    a tangential spring kept on sliding: ..._frictvisco_keep_s1.

    Parameters
    ----------
    p : dict
        A validated parameter set (validate), so replicates and laws never collide.

    Returns
    -------
    str
    """
    own = species.resolve(p["contact_law"], "auto", p["mu_r"], scene="sbc")[1]   # the law's own: no scene check
    variant = ("_" + p["rolling_law"] if p["rolling_law"] != own else "") + \
        ("_kr%g" % p["kr_scale"] if p["kr_scale"] != 1.0 else "") + \
        ("_pd%g" % p["polydispersity"] if p["polydispersity"] else "") + \
        ("_%s" % p["tangential_spring"] if p.get("tangential_spring", "truncate") != "truncate" else "")
    return ("A%g_" % p["aspect"] if p["aspect"] != 1.0 else "") + \
        "mus%g_mur%g_phi%.2f_g%g_N%d_%s%s_s%d" % (p["mu_s"], p["mu_r"], p["phi"], p["gamma"], p["N"],
                                                  p["contact_law"], variant, p["seed"])


def min_particles(phi):
    """The smallest N whose cubic cell at phi is MIN_CELL_DIAMETERS diameters wide.

    Parameters
    ----------
    phi : float

    Returns
    -------
    int
    """
    return int(math.ceil(MIN_CELL_DIAMETERS ** 3 * 6.0 * phi / math.pi))


# ---------------------------------------------------------------------------------------
# The parameter table.  name: (type, default, unit, low, high, low_open, high_open, doc)
# low/high None means unbounded on that side.
# ---------------------------------------------------------------------------------------
INF = float("inf")
# The largest omega_r dt of the elastic-plastic rolling spring, omega_r = sqrt(kr / I), that
# a run with a scaled kr (kr_scale) may take (leapfrog is stable below 2): with YADE's own kr
# the quick profile's tc/10 has 0.52 and the paper-equivalent tc/15 0.35, so kr x 10 needs
# about tc/50 (0.33).
MAX_ROTATION_STEP = 0.6
SPEC = {
    "mu_s": (float, 0.5, "-", 0.0, 10.0, False, False,
             "sliding (Coulomb) friction coefficient, abs(Ft) <= mu_s abs(Fn) (eq. 4)"),
    "mu_r": (float, 0.1, "-", 0.0, 10.0, False, False,
             "rolling friction coefficient of eq. 5, Tr = -mu_r R abs(Fn) w_hat"),
    "phi": (float, 0.60, "-", 0.0, 0.74, True, True,
            "filling fraction held during shear"),
    "gamma": (float, 100.0, "1/s", 0.0, 1.0e5, True, False,
              "shear rate (the paper's 0.1 1/ms = 100 1/s, 0.01 1/ms = 10 1/s)"),
    "N": (int, 2000, "-", 1, 1000000, False, False,
          "number of particles (lower limit: a cell at least 5 d wide at phi)"),
    "dt_frac": (float, 1.0 / 50.0, "-", 0.0, 0.2, True, False,
                "time step as a fraction of the binary collision time tc"),
    "strain_end": (float, 12.0, "-", 0.0, 1.0e4, True, False,
                   "shear strain gamma*t at which the run ends"),
    "window_start": (float, 6.0, "-", 0.0, 1.0e4, False, False,
                     "start of the steady-state averaging window, gamma*t"),
    "window_end": (float, 12.0, "-", 0.0, 1.0e4, True, False,
                   "end of the steady-state averaging window, gamma*t"),
    "sample_strain": (float, 0.01, "-", 0.0, 1.0, True, False,
                      "strain increment between samples of the time series"),
    "seed": (int, 1, "-", 0, 2 ** 31 - 1, False, False,
             "random seed of the lattice vacancies and initial velocities"),
    "contact_law": (str, "auto", "", None, None, False, False,
                    "contact law: auto | " + " | ".join(species.LAWS)),
    "rolling_law": (str, "auto", "", None, None, False, False,
                    "rolling law: auto | " + " | ".join(species.ROLLING_LAWS)),
    "accept_lebc_defect": (int, 0, "-", 0, 1, False, False,
                           "1: run a law that fails the Lees-Edwards boundary-pair test anyway (stock"
                           " viscel), to measure the defect; its results are marked as defective"),
    "pack_rate": (float, 200.0, "1/s", 0.0, 1.0e5, True, False,
                  "nominal isotropic shrink rate of the packing phase"),
    "pack_v_rms": (float, 0.5, "m/s", 0.0, 100.0, True, False,
                   "rms of the random initial lattice velocities"),
    "aspect": (float, 1.0, "-", 0.25, 16.0, False, False,
               "H/L of the baffled box (sbc only; the Lees-Edwards cell is cubic)"),
    "stiffness_scale": (float, 1.0, "-", 0.0, 1.0e4, True, False,
                        "multiplies kn and kt (stiff cases); dt follows from the new tc"),
    "polydispersity": (float, 0.0, "-", 0.0, 0.3, False, True,
                       "diameters uniform in d (1 +- polydispersity); 0: monodisperse, the paper's (Lees-Edwards"
                       " cell only; a control for order in the monodisperse cell)"),
    "kr_scale": (float, 1.0, "-", 0.0, 1.0e3, True, False,
                 "multiplies cohfrict's rolling stiffness kr = 2 R^2 kt (rolling_law elastic_plastic);"
                 " the rotational spring must stay resolved: omega_r dt <= %g" % MAX_ROTATION_STEP),
    "tangential_spring": (str, "truncate", "", None, None, False, False,
                          "on sliding: truncate (the tangential spring reset to what the capped force needs,"
                          " Cundall and Strack's; the default, every engine) | keep (the force capped, the spring"
                          " keeps the whole tangential displacement: the other reading of eqs. 3-4; the LAMMPS"
                          " scene only, its pair style granshear/lsd in build/lmp_granshear)"),
    "checkpoint_strain": (float, 0.5, "-", 0.0, 1.0e4, False, False,
                          "strain between checkpoints of the shear phase (0: none)"),
    "keep_checkpoint": (int, 0, "-", 0, 1, False, False,
                        "1: keep the checkpoint after the run completes, 0: remove it"),
    "max_overlap": (float, 0.4, "d", 0.0, 1.0, True, True,
                    "guard: stop if any overlap exceeds this fraction of d"),
    "max_ke_factor": (float, 1.0e3, "-", 1.0, INF, False, False,
                      "guard: stop if the fluctuation kinetic energy exceeds this many times"
                      " 1/2 N m (gamma L)^2 plus the initial one"),
}
DEFAULTS = {name: spec[1] for name, spec in SPEC.items()}
TANGENTIAL_SPRINGS = ("truncate", "keep")
# Parameters that do not change the trajectory: a checkpoint may be resumed with others
RUN_CONTROL = ("keep_checkpoint",)


def param_diff(old, new):
    """The parameters that make two runs different runs (all but RUN_CONTROL); a parameter
    missing from `old` (added since it was written) counts as its default, which is the
    behaviour the old run had.

    Parameters
    ----------
    old, new : dict

    Returns
    -------
    list of (str, object, object)
        (name, old value, new value); empty for the same run.
    """
    a, b = dict(DEFAULTS, **old), dict(DEFAULTS, **new)
    return [(k, a.get(k), b.get(k)) for k in sorted(set(a) | set(b))
            if k not in RUN_CONTROL and a.get(k) != b.get(k)]


from errors import ParameterError  # noqa: E402,F401  (re-exported: parameters.ParameterError)


def _fmt_range(name):
    typ, _, unit, lo, hi, lo_open, hi_open, _ = SPEC[name]
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None or hi == INF else "]"
    lo_s = "-inf" if lo is None else repr(lo)
    hi_s = "inf" if hi is None or hi == INF else repr(hi)
    u = "" if unit in ("", "-") else " " + unit
    return "%s%s, %s%s%s" % (left, lo_s, hi_s, right, u)


def _check_one(name, value):
    typ, _, _, lo, hi, lo_open, hi_open, _ = SPEC[name]
    if typ is str:
        if not isinstance(value, str):
            raise ParameterError("%s=%r: must be a string (quote it in a table: %s='...')"
                                 % (name, value, name))
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError("%s=%r: must be a number in %s" % (name, value, _fmt_range(name)))
    if typ is int:
        if float(value) != int(value):
            raise ParameterError("%s=%r: must be an integer in %s" % (name, value, _fmt_range(name)))
        value = int(value)
    else:
        value = float(value)
        if not math.isfinite(value):
            raise ParameterError("%s=%r: must be finite, in %s" % (name, value, _fmt_range(name)))
    bad = ((lo is not None and (value < lo or (lo_open and value == lo))) or
           (hi is not None and (value > hi or (hi_open and value == hi))))
    if bad:
        raise ParameterError("%s=%r: outside the allowed range %s" % (name, value, _fmt_range(name)))
    return value


def validate(given, scene="lebc"):
    """Check a parameter set and complete it, with 'auto' laws resolved.

    Parameters
    ----------
    given : dict
        Names to values (from a table line or the command line); missing names take their
        defaults.
    scene : {'lebc', 'sbc'}
        The Lees-Edwards cell or the baffled box.

    Returns
    -------
    dict
        Every parameter.

    Raises
    ------
    ParameterError
        Naming the parameter, the value and the allowed range.
    """
    unknown = sorted(set(given) - set(SPEC))
    if unknown:
        raise ParameterError("unknown parameter(s) %s; known: %s"
                             % (", ".join(unknown), ", ".join(SPEC)))
    p = dict(DEFAULTS)
    p.update(given)
    for name in SPEC:
        p[name] = _check_one(name, p[name])

    if scene == "lebc" and p["aspect"] != 1.0:
        raise ParameterError("aspect=%g: the Lees-Edwards cell is cubic; aspect applies to the"
                             " baffled box (sbc) only" % p["aspect"])
    if scene == "sbc":
        L, H = sbc_geometry(p["N"], p["phi"], p["aspect"])
        if L < MIN_CELL_DIAMETERS * DIAMETER_M:
            raise ParameterError("N=%d: too small for phi=%g and aspect=%g; the box would be %.2f d"
                                 " wide, the minimum is %g d" % (p["N"], p["phi"], p["aspect"],
                                                                 L / DIAMETER_M, MIN_CELL_DIAMETERS))
    nmin = min_particles(p["phi"])
    if scene == "lebc" and p["N"] < nmin:
        raise ParameterError("N=%d: too small for phi=%g; the cell would be %.2f d wide, the"
                             " minimum is %g d, i.e. N >= %d"
                             % (p["N"], p["phi"], cell_side(p["N"], p["phi"]) / DIAMETER_M,
                                MIN_CELL_DIAMETERS, nmin))
    if not p["window_start"] < p["window_end"] <= p["strain_end"]:
        raise ParameterError("window_start=%g, window_end=%g, strain_end=%g: the averaging window"
                             " must satisfy 0 <= window_start < window_end <= strain_end"
                             % (p["window_start"], p["window_end"], p["strain_end"]))
    span = p["window_end"] - p["window_start"]
    if p["sample_strain"] > span / 10.0 * (1.0 + 1e-9):          # tolerate decimal round-off
        raise ParameterError("sample_strain=%g: at least 10 samples must fall in the window of"
                             " %g, so sample_strain must be in (0, %g]"
                             % (p["sample_strain"], span, span / 10.0))
    law, rolling = species.resolve(p["contact_law"], p["rolling_law"], p["mu_r"], scene,
                                   accept_lebc_defect=bool(p["accept_lebc_defect"]))
    p["contact_law"], p["rolling_law"] = law, rolling
    if p["kr_scale"] != 1.0 and rolling != "elastic_plastic":
        raise ParameterError("kr_scale=%g: scales the elastic-plastic rolling spring only; here rolling_law"
                             " is %r" % (p["kr_scale"], rolling))
    if rolling == "elastic_plastic" and p["kr_scale"] != 1.0:       # YADE's own kr: as before
        step = rotation_step(p)
        if step > MAX_ROTATION_STEP:
            raise ParameterError("kr_scale=%g with dt_frac=%g: the rolling spring turns %.2f rad per step"
                                 " (omega_r dt), above the %g allowed; use dt_frac <= %.3g"
                                 % (p["kr_scale"], p["dt_frac"], step, MAX_ROTATION_STEP,
                                    p["dt_frac"] * MAX_ROTATION_STEP / step))
    if p["polydispersity"] and scene != "lebc":
        raise ParameterError("polydispersity=%g: the Lees-Edwards cell only (the baffled box packs monodisperse"
                             " spheres)" % p["polydispersity"])
    if p["tangential_spring"] not in TANGENTIAL_SPRINGS:
        raise ParameterError("tangential_spring=%r: allowed %s" % (p["tangential_spring"], ", ".join(TANGENTIAL_SPRINGS)))
    if p["tangential_spring"] != "truncate" and scene != "lebc":
        raise ParameterError("tangential_spring=%r: the LAMMPS scene's Lees-Edwards cell only" % p["tangential_spring"])
    if rolling.startswith("own_spin") and scene != "lebc":
        raise ParameterError("rolling_law=%r: the own-spin reference torque is for the Lees-Edwards cell"
                             " only (its wall contacts would need the 60 %% rule)" % rolling)
    return p


def rotation_step(p):
    """omega_r dt of the elastic-plastic rolling spring: kr = ALPHA_KR kr_scale R^2 kt on
    I = (2/5) m R^2, so

        omega_r = sqrt(5 ALPHA_KR kr_scale kt / (2 m)),

    against dt = dt_frac tc (leapfrog is stable below 2; validate allows MAX_ROTATION_STEP).

    Parameters
    ----------
    p : dict
        A validated parameter set.

    Returns
    -------
    float
    """
    cv = contact_values(p)
    omega = math.sqrt(species.ALPHA_KR * p["kr_scale"] * cv["kt_target_N_m"] / (0.4 * cv["mass_kg"]))
    return omega * cv["dt_s"]


# ---------------------------------------------------------------------------------------
# yade-batch tables (the same format and evaluation rules as yade.utils.readParamsFromTable)
# ---------------------------------------------------------------------------------------
def read_table(path):
    """Read a yade-batch parameter table.  The first non-comment line holds the column names;
    values are evaluated with the math module's namespace, '*' means the default, and '!NAME'
    columns (environment variables of yade-batch) are skipped.

    Parameters
    ----------
    path : str

    Returns
    -------
    list of (int, str, dict)
        (line number, description, {name: value}); line numbers are those a text editor
        shows, as YADE_BATCH uses.
    """
    rows, header = [], None
    with open(path) as f:
        for lineno, raw in enumerate(f, 1):
            text = raw.split("#", 1)[0].strip()
            if not text:
                continue
            cols = text.split()
            if header is None:
                header = cols
                continue
            if len(cols) != len(header):
                raise ParameterError("%s:%d: %d values for %d columns"
                                     % (path, lineno, len(cols), len(header)))
            values, desc = {}, None
            for name, txt in zip(header, cols):
                if name == "description":
                    desc = txt
                    continue
                if name.startswith("!") or txt == "*":
                    continue
                try:
                    values[name] = eval(txt, vars(math).copy())
                except Exception as exc:
                    raise ParameterError("%s:%d: column %s: cannot evaluate %r (%s)"
                                         % (path, lineno, name, txt, exc))
            rows.append((lineno, desc or "line%d" % lineno, values))
    if header is None:
        raise ParameterError("%s: empty table (no header line)" % path)
    return rows


def check_table(path, scene="lebc"):
    """Validate every line of a table, so a batch is refused before its first job.

    Parameters
    ----------
    path : str
    scene : {'lebc', 'sbc'}

    Returns
    -------
    list of (int, str, dict)
        (line, description, validated params).

    Raises
    ------
    ParameterError
        One, listing every bad line.
    """
    good, errors, seen = [], [], {}
    for lineno, desc, values in read_table(path):
        if desc in seen:
            errors.append("%s:%d: description %r repeats line %d" % (path, lineno, desc, seen[desc]))
        seen[desc] = lineno
        try:
            good.append((lineno, desc, validate(values, scene)))
        except ParameterError as exc:
            errors.append("%s:%d (%s): %s" % (path, lineno, desc, exc))
    if errors:
        raise ParameterError("\n".join(errors))
    return good


def describe():
    """The parameter table as Markdown (for the docs and --help).

    Returns
    -------
    str
    """
    out = ["| name | default | unit | allowed | meaning |", "|---|---|---|---|---|"]
    for name, spec in SPEC.items():
        typ, default, unit, *_rest, doc = spec
        allowed = "see meaning" if typ is str else _fmt_range(name)
        out.append("| %s | %r | %s | %s | %s |" % (name, default, unit, allowed, doc))
    return "\n".join(out)
