"""The paper's packing protocol (section 2.3.2) for a fully periodic cell.

Particles with random velocities sit on a regular simple-cubic lattice at filling fraction
0.25; the cell then shrinks affinely in all three directions until the target filling
fraction is reached exactly; the shear velocity gradient is switched on after that, which
makes YADE add the mean shear flow to every velocity (homoDeform).

Randomness comes from one numpy Generator seeded by the run's seed.  utils.sphere is
always given a colour, because without one it reseeds Python's global random (notes P1).
"""
import math

import numpy as np


def radii(N, R, polydispersity, rng):
    """N radii: all R (monodisperse, the paper's), or uniform in R (1 +- polydispersity), drawn
    after the lattice's own draws so that a monodisperse run draws exactly as before.

    Parameters
    ----------
    N : int
    R, polydispersity : float
    rng : numpy.random.Generator

    Returns
    -------
    ndarray
        m.
    """
    if polydispersity == 0:
        return np.full(N, R)
    return R * (1.0 + polydispersity * rng.uniform(-1.0, 1.0, size=N))


def lattice(O, N, phi0, R, material, rng, v_rms, polydispersity=0.0):
    """Put N spheres on a simple-cubic lattice in a periodic cube at filling fraction phi0.

    The lattice has n = ceil(N^(1/3)) sites a side; the n^3 - N vacancies are drawn at
    random.  Velocities are Gaussian with rms speed v_rms and zero mean; spins are zero.
    With polydispersity w the radii are uniform in R (1 +- w) (radii()) and the cell holds
    their total volume at phi0, so that the shrink still ends at phi exactly.
    Returns the cell side L.
    """
    from yade import utils
    from yade._minieigenHP import Vector3
    n = int(math.ceil(N ** (1.0 / 3.0) - 1e-9))
    sites = np.sort(rng.choice(n ** 3, size=N, replace=False))
    vel = rng.normal(0.0, v_rms / math.sqrt(3.0), size=(N, 3))
    vel -= vel.mean(axis=0)
    r = radii(N, R, polydispersity, rng)
    volume = N * 4.0 / 3.0 * math.pi * R ** 3 if polydispersity == 0 else float(np.sum(4.0 / 3.0 * math.pi * r ** 3))
    L = (volume / phi0) ** (1.0 / 3.0)
    a = L / n
    if a < 2 * r.max():
        raise ValueError("lattice spacing %.3g smaller than the largest diameter; phi0=%g too high" % (a, phi0))
    O.periodic = True
    O.cell.setBox(L, L, L)
    mat_id = O.materials.append(material)
    for s, v, rad in zip(sites, vel, r):
        i, j, k = s // (n * n), (s // n) % n, s % n
        b = utils.sphere(((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), float(rad), material=mat_id,
                         color=(0.6, 0.6, 0.6))
        b.state.vel = Vector3(*v)
        O.bodies.append(b)
    return L


def shrink_steps(phi0, phi, rate, dt):
    """The steps K and exact rate r of the isotropic shrink from phi0 to phi at about `rate`.
    YADE updates the cell as h <- (1 - r dt) h per step (measured), so after K steps the
    volume ratio is (1 - r dt)^(3K); r is chosen so that this equals phi0/phi exactly.

    Parameters
    ----------
    phi0, phi : float
        The lattice's and the target filling fraction.
    rate : float
        The nominal strain rate (1/s).
    dt : float

    Returns
    -------
    (int, float)
        K and r.
    """
    ratio = (phi0 / phi) ** (1.0 / 3.0)           # linear size ratio L_end / L_0
    K = max(1, int(math.ceil(-math.log(ratio) / (rate * dt))))
    r = (1.0 - ratio ** (1.0 / K)) / dt
    return K, r


def shrink(O, phi0, phi, rate, dt, on_chunk=None, chunk=2000):
    """Shrink the periodic cell isotropically from phi0 to phi.

    The velocity-gradient assignment takes effect one step late (notes 1.1), so the cell is
    updated with the shrink rate during exactly K steps: K steps run with the rate assigned
    make K - 1 updates, and the step after the caller's next velGrad assignment makes the K-th.

    Parameters
    ----------
    O : yade.Omega
    phi0, phi : float
        The lattice's and the target filling fraction (no shrink when phi <= phi0).
    rate, dt : float
        The nominal shrink rate (1/s) and the time step (shrink_steps).
    on_chunk : callable or None
        Called with the steps done between chunks (guards, progress).
    chunk : int

    Returns
    -------
    int
        The steps taken.
    """
    from yade._minieigenHP import Matrix3
    if phi <= phi0:
        return 0
    K, r = shrink_steps(phi0, phi, rate, dt)
    O.cell.velGrad = Matrix3(-r, 0, 0, 0, -r, 0, 0, 0, -r)
    done = 0
    while done < K:
        k = min(chunk, K - done)
        O.run(k, True)
        done += k
        if on_chunk:
            on_chunk(done)
    return K


def start_shear(O, gamma):
    """Assign the simple-shear velocity gradient v_y = gamma z as a whole matrix (assigning one
    component does nothing, notes P2).  Flips keep the cell skew bounded (notes P5).

    Parameters
    ----------
    O : yade.Omega
    gamma : float
        1/s.

    Returns
    -------
    None
    """
    from yade._minieigenHP import Matrix3
    O.cell.velGrad = Matrix3(0, 0, 0, 0, 0, gamma, 0, 0, 0)
    O.cell.flipFlippable = True


def sphere_volume(O, ids=None):
    """The total volume of some spheres.

    Parameters
    ----------
    O : yade.Omega
    ids : iterable of int or None
        All bodies if None.

    Returns
    -------
    float
        m^3.
    """
    bodies = O.bodies if ids is None else (O.bodies[i] for i in ids)
    return sum(4.0 / 3.0 * math.pi * b.shape.radius ** 3 for b in bodies)


def solid_fraction(O):
    """The sphere volume over the cell volume.

    Parameters
    ----------
    O : yade.Omega

    Returns
    -------
    float
    """
    return sphere_volume(O) / O.cell.volume


def structure_indicator(O, select=None):
    """<max_i |n_i|> over contact normals: 1 for a simple-cubic crystal, about 0.83 for an
    isotropic packing (0.831 measured, notes 1.2).

    Parameters
    ----------
    O : yade.Omega
    select : callable or None
        The interactions counted (all real ones if None).

    Returns
    -------
    float
        NaN without contacts.
    """
    vals = [max(abs(x) for x in i.geom.normal) for i in O.interactions
            if i.isReal and (select is None or select(i))]
    return float(np.mean(vals)) if vals else float("nan")
