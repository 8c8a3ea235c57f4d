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
  fraction (|Fs| >= mu |Fn|), the translational fluctuation kinetic energy.
"""
import math

import numpy as np

COLUMNS = ("strain", "time_s", "iter",
           "s_xx", "s_xy", "s_xz", "s_yx", "s_yy", "s_yz", "s_zx", "s_zy", "s_zz",
           "k_xx", "k_yy", "k_zz", "k_xy", "k_xz", "k_yz",
           "Z", "n_contacts", "overlap_mean_d", "overlap_max_d", "sliding_frac", "ke_fluct_J")


class Sampler:
    def __init__(self, O, law, stored_force_is_total, d, N):
        self.O, self.law, self.total, self.d, self.N = O, law, stored_force_is_total, d, N
        self.rows = []

    def contact_stress(self):
        """Compressive-positive contact stress tensor (3x3 numpy array), eq. 6."""
        from yade import utils
        O = self.O
        if self.total:
            return -np.array(utils.getStress())
        import species
        from yade._minieigenHP import Vector3
        acc = np.zeros((3, 3))
        for i in O.interactions:
            if not i.isReal:
                continue
            f = species.contact_force_on_2(O, i, self.law)
            l = O.bodies[i.id1].state.pos - O.bodies[i.id2].state.pos
            if O.periodic:
                l = l - O.cell.hSize * Vector3(*i.cellDist)
            acc += np.outer(tuple(f), tuple(l))
        return -acc / O.cell.volume

    def measure(self, strain):
        """One row of COLUMNS for the current state."""
        from yade import utils
        O = self.O
        s = self.contact_stress()
        k = np.array(utils.getTotalDynamicStress())
        ke = 0.5 * O.cell.volume * float(np.trace(k))
        over, slide = [], 0
        for i in O.interactions:
            if not i.isReal:
                continue
            ph = i.phys
            over.append(i.geom.penetrationDepth)
            fn = ph.normalForce.norm()
            if fn > 0 and ph.shearForce.norm() >= fn * ph.tangensOfFrictionAngle * (1 - 1e-9):
                slide += 1
        nc = len(over)
        over = np.asarray(over) / self.d
        row = (strain, O.time, O.iter,
               s[0, 0], s[0, 1], s[0, 2], s[1, 0], s[1, 1], s[1, 2], s[2, 0], s[2, 1], s[2, 2],
               k[0, 0], k[1, 1], k[2, 2], k[0, 1], k[0, 2], k[1, 2],
               2.0 * nc / self.N, nc,
               float(over.mean()) if nc else 0.0, float(over.max()) if nc else 0.0,
               slide / nc if nc else 0.0, ke)
        return dict(zip(COLUMNS, row))

    def sample(self, strain):
        row = self.measure(strain)
        self.rows.append(row)
        return row

    def series(self):
        """{column: [values]} of everything sampled."""
        return {c: [r[c] for r in self.rows] for c in COLUMNS}


def steady_state(series, window_start, window_end):
    """Means and block-averaged SEs over window_start <= strain <= window_end.

    tau = -s_yz, sigma = s_zz, p = tr(s)/3, mu_app = tau/sigma (ratio of means, delta-method
    SE), plus the kinetic yz and zz stresses, Z, overlaps, sliding fraction and kinetic energy.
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
           "sliding_frac": mean_se(col["sliding_frac"]), "ke_fluct_J": mean_se(col["ke_fluct_J"])}
    return out
