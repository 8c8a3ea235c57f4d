"""Sampling of a sheared periodic cell, between chunks of steps (never inside the step loop).

Stresses are compressive-positive: s = -sigma with sigma the tension-positive tensor.

* Contact stress, eq. 6: s = -(1/V) sum_c F_c (x) l_c, F_c the total force on body 2 of
  contact c and l_c the branch vector from body 2 to body 1 (yade.utils.getStress gives
  exactly this sum of normalForce + shearForce).  For laws whose stored forces leave out a
  dashpot (ViscElPhys's tangential cs*vs) the sum is done in Python with the full force
  (species.contact_force_on_2).  Component [i][j] is F_i l_j (y force across z planes for
  [1][2]).  The reported normal stress is sigma = s_zz (compression positive) and the shear
  stress is tau = -s_yz = sigma_yz, signed so that it is positive along the imposed shear
  v_y = gamma z (the resistance the lid of a shear cell feels).
* Kinetic (streaming) stress, separately: k = (1/V) sum_b m v' (x) v', with v' the velocity
  minus the mean shear flow (utils.getTotalDynamicStress returns +sum m v'v'/V, notes 2.2).
* Coordination number Z = 2 n_contacts / N, mean and maximum overlap over d, the sliding
  fraction (|Fs| >= mu |Fn|), the translational fluctuation kinetic energy, and the global
  bond-orientational order Q6 of the contact normals (granshear_analysis.structure).
"""
import math

import numpy as np

import viscel_fix
from granshear_analysis.structure import q_global

COLUMNS = ("strain", "time_s", "iter",
           "s_xx", "s_xy", "s_xz", "s_yx", "s_yy", "s_yz", "s_zx", "s_zy", "s_zz",
           "k_xx", "k_yy", "k_zz", "k_xy", "k_xz", "k_yz",
           "Z", "n_contacts", "overlap_mean_d", "overlap_max_d", "sliding_frac", "ke_fluct_J", "q6")


class Sampler:
    """Samples of a fully periodic cell (the Lees-Edwards scene)."""
    columns = COLUMNS

    def __init__(self, O, law, stored_force_is_total, d, N):
        self.O, self.law, self.total, self.d, self.N = O, law, stored_force_is_total, d, N
        self.rows = []

    def contact_stress(self):
        """Compressive-positive contact stress tensor (3x3 numpy array), eq. 6."""
        from yade import utils
        if self.total:
            return -np.array(utils.getStress())
        return self._stress_sum(lambda i: True, self.O.cell.volume)

    def _stress_sum(self, use, volume):
        """-(1/volume) sum F (x) l over the real interactions for which use(i) is true,
        with the full contact force (species.contact_force_on_2)."""
        import species
        from yade._minieigenHP import Vector3
        O = self.O
        acc = np.zeros((3, 3))
        for i in O.interactions:
            if not i.isReal or not use(i):
                continue
            f = species.contact_force_on_2(O, i, self.law)
            l = O.bodies[i.id1].state.pos - O.bodies[i.id2].state.pos
            if O.periodic:
                l = l - O.cell.hSize * Vector3(*i.cellDist)
            acc += np.outer(tuple(f), tuple(l))
        return -acc / volume

    def kinetic_stress(self):
        """(1/V) sum m v' (x) v' (utils.getTotalDynamicStress returns +sum m v'v'/V)."""
        from yade import utils
        return np.array(utils.getTotalDynamicStress())

    def counted(self, i):
        """Whether an interaction counts for Z, overlaps and sliding (all, here)."""
        return True

    def contact_stats(self):
        """(overlaps / d, the number sliding, the contact normals)."""
        over, slide, normals = [], 0, []
        for i in self.O.interactions:
            if not i.isReal or not self.counted(i):
                continue
            ph = i.phys
            over.append(i.geom.penetrationDepth)
            normals.append(tuple(i.geom.normal))
            fn = ph.normalForce.norm()
            tan = viscel_fix.friction(ph)        # the true one, also on viscel_fixed's boundary contacts
            if fn > 0 and ph.shearForce.norm() >= fn * tan * (1 - 1e-9):
                slide += 1
        return np.asarray(over) / self.d, slide, normals

    def kinetic_volume(self):
        return self.O.cell.volume

    def extra(self):
        return {}

    def measure(self, strain):
        """One row of self.columns for the current state."""
        O = self.O
        s = self.contact_stress()
        k = self.kinetic_stress()
        ke = 0.5 * self.kinetic_volume() * float(np.trace(k))
        over, slide, normals = self.contact_stats()
        nc = over.size
        row = (strain, O.time, O.iter,
               s[0, 0], s[0, 1], s[0, 2], s[1, 0], s[1, 1], s[1, 2], s[2, 0], s[2, 1], s[2, 2],
               k[0, 0], k[1, 1], k[2, 2], k[0, 1], k[0, 2], k[1, 2],
               2.0 * nc / self.N, nc,
               float(over.mean()) if nc else 0.0, float(over.max()) if nc else 0.0,
               slide / nc if nc else 0.0, ke, q_global(normals) if nc else float("nan"))
        out = dict(zip(COLUMNS, row))
        out.update(self.extra())
        return out

    def sample(self, strain):
        row = self.measure(strain)
        self.rows.append(row)
        return row

    def series(self):
        """{column: [values]} of everything sampled; a column added since a checkpoint's rows
        were taken (q6) is NaN in them, so an older checkpoint resumes."""
        return {c: [r.get(c, math.nan) for r in self.rows] for c in self.columns}


WALL_COLUMNS = COLUMNS + ("lid_fx_N", "lid_fy_N", "lid_fz_N", "base_fx_N", "base_fy_N", "base_fz_N",
                          "tau_lid_Pa", "sigma_lid_Pa", "tau_base_Pa", "sigma_base_Pa", "escapes")


class WallSampler(Sampler):
    """Samples of the baffled box.  The contact stress tensor is that of the central region
    (the middle half of the gap: contacts whose contact point lies there, over its volume
    L^2 H/2); Z, overlaps and sliding count particle-particle contacts only; the kinetic
    stress is over the free volume.  The wall stresses, as an experimental shear cell
    measures them: tau_lid = -F_lid,y/L^2 (the particles drag the lid back), sigma_lid =
    F_lid,z/L^2; the base's, tau_base = F_base,y/L^2, sigma_base = -F_base,z/L^2, balance
    them in steady state."""
    columns = WALL_COLUMNS

    def __init__(self, O, law, stored_force_is_total, d, particles, box):
        Sampler.__init__(self, O, law, stored_force_is_total, d, len(particles))
        self.particles, self.box = list(particles), box

    def counted(self, i):
        return i.id1 not in self.box.walls and i.id2 not in self.box.walls

    def contact_stress(self):
        zb, zl = self.box.z_base, self.box.z_lid
        lo, hi = zb + 0.25 * (zl - zb), zl - 0.25 * (zl - zb)
        vol = self.box.L ** 2 * (hi - lo)
        return self._stress_sum(lambda i: self.counted(i) and lo <= i.geom.contactPoint[2] <= hi, vol)

    def kinetic_volume(self):
        return self.box.free_volume()

    def kinetic_stress(self):
        acc = np.zeros((3, 3))
        for b in self.particles:
            st = self.O.bodies[b].state
            v = np.array(tuple(st.vel))
            acc += st.mass * np.outer(v, v)
        return acc / self.box.free_volume()

    def extra(self):
        A = self.box.L ** 2
        fl, fb = self.box.forces(self.box.lid), self.box.forces(self.box.base)
        return {"lid_fx_N": fl[0], "lid_fy_N": fl[1], "lid_fz_N": fl[2],
                "base_fx_N": fb[0], "base_fy_N": fb[1], "base_fz_N": fb[2],
                "tau_lid_Pa": -fl[1] / A, "sigma_lid_Pa": fl[2] / A,
                "tau_base_Pa": fb[1] / A, "sigma_base_Pa": -fb[2] / A,
                "escapes": self.box.escapes(self.particles)}


def steady_state(series, window_start, window_end):
    """Means and block-averaged SEs over window_start <= strain <= window_end: tau = -s_yz,
    sigma = s_zz, p = tr(s)/3, mu_app = tau/sigma (ratio of means, delta-method SE), plus the
    kinetic yz and zz stresses, Z, overlaps, sliding fraction and kinetic energy (and the
    lid's and base's stresses for the baffled box).

    Parameters
    ----------
    series : dict
        {column: samples}, a strain column among them.
    window_start, window_end : float
        gamma*t.

    Returns
    -------
    dict
        {quantity: mean_se's or ratio_se's dict}, with window and n_samples.
    """
    from granshear_analysis.stats import mean_se, ratio_se
    strain = np.asarray(series["strain"])
    sel = (strain >= window_start - 1e-12) & (strain <= window_end + 1e-12)
    col = {c: np.asarray(v, dtype=float)[sel] for c, v in series.items()}
    p = (col["s_xx"] + col["s_yy"] + col["s_zz"]) / 3.0
    out = {"window": [window_start, window_end], "n_samples": int(sel.sum()),
           "tau_Pa": mean_se(-col["s_yz"]), "sigma_Pa": mean_se(col["s_zz"]),
           "tau_zy_Pa": mean_se(-col["s_zy"]), "p_Pa": mean_se(p),
           "mu_app": ratio_se(-col["s_yz"], col["s_zz"]),
           "kinetic_yz_Pa": mean_se(col["k_yz"]), "kinetic_zz_Pa": mean_se(col["k_zz"]),
           "Z": mean_se(col["Z"]), "overlap_mean_d": mean_se(col["overlap_mean_d"]),
           "overlap_max_d": {"max": float(col["overlap_max_d"].max()) if sel.any() else math.nan},
           **({"q6": mean_se(col["q6"])} if "q6" in col else {}),
           "sliding_frac": mean_se(col["sliding_frac"]), "ke_fluct_J": mean_se(col["ke_fluct_J"])}
    if "tau_lid_Pa" in col:
        for q in ("tau_lid_Pa", "sigma_lid_Pa", "tau_base_Pa", "sigma_base_Pa"):
            out[q] = mean_se(col[q])
        out["mu_lid"] = ratio_se(col["tau_lid_Pa"], col["sigma_lid_Pa"])
    return out
