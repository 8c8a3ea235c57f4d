"""From a powder's shear test to DEM parameters: which (mu_s, mu_r) make the simulated
steady-state internal friction (and, optionally, the critical filling fraction) match a
measured material, with the uncertainty of both sides and of the interpolation between the
simulated series.

* series_table(rows, setting_cols)   the simulated series (runtable.column) of one setting;
                                     refuses rows of mixed settings (CalibrationError)
* GP                                 a Gaussian-process surrogate over (mu_s, mu_r):
                                     squared-exponential kernel, constant mean, each series'
                                     own SE^2 as its noise, hyperparameters by maximum
                                     marginal likelihood (Rasmussen & Williams 2006, eqs. 2.25-2.30)
* loo(gp)                            leave-one-series-out cross-validation: rms error, rms z
* posterior(gps, targets, grid)      p(mu_s, mu_r | targets) on a grid, flat prior over the
                                     simulated box: the likelihood N(target | m(x), se_t^2 + v(x))
* credible_region(post, 0.95)        the highest-posterior cells holding 95 %
* propose(gp, post, grid, k)         the next k series: the largest posterior-weighted
                                     surrogate variance, greedily, each pick's variance
                                     reduced as if it were run
One target (mu_i) gives a curve of solutions, not a point: the region's extent along mu_s
and mu_r is reported, and how much a second target (the solid fraction) narrows it.
"""
import math

import numpy as np
from scipy.optimize import minimize

BOX = {"mu_s": (0.1, 0.9), "mu_r": (0.0, 0.2)}


class CalibrationError(ValueError):
    """Inputs refused: mixed settings, too few series, a target without an SE."""


def series_table(col, rows, setting_cols=("N", "dt_frac", "window_start", "gamma")):
    """The series of runtable.column(rows) with the one setting they share (the run's length
    is not part of it: a run to 8 and one to 12 average the same steady state from gamma*t 3,
    as the campaign's rolling stages and its mu_r 0 stage do).

    Parameters
    ----------
    col : DataFrame
        runtable.column's series.
    rows : DataFrame
        The run-table rows they come from.
    setting_cols : tuple of str
        The columns that must be one value over all rows.

    Returns
    -------
    DataFrame
        col itself, once checked.

    Raises
    ------
    CalibrationError
        Rows that mix settings (never averaged silently), or fewer than 3 series.
    """
    for c in setting_cols:
        if c in rows and rows[c].nunique() > 1:
            raise CalibrationError("the simulation rows mix settings: %s takes %s; calibrate on one profile"
                                   % (c, ", ".join("%g" % v for v in sorted(rows[c].unique()))))
    if len(col) < 3:
        raise CalibrationError("%d simulated series; a surrogate over (mu_s, mu_r) needs at least 3" % len(col))
    return col


def _scale(X):
    X = np.atleast_2d(np.asarray(X, dtype=float))
    lo = np.array([BOX["mu_s"][0], BOX["mu_r"][0]])
    span = np.array([BOX["mu_s"][1] - BOX["mu_s"][0], BOX["mu_r"][1] - BOX["mu_r"][0]])
    return (X - lo) / span


class GP:
    """A Gaussian process over (mu_s, mu_r) in the box scaled to [0, 1]^2.

    k(x, x') = s^2 exp(-sum_d (x_d - x'_d)^2 / (2 l_d^2)); mean = the weighted mean of y;
    noise = each point's se^2 (known, heteroscedastic).  Hyperparameters (s, l_1, l_2) by
    maximum marginal likelihood within bounds (s in [0.005, 0.5], l in [0.2, 3])."""

    def __init__(self, X, y, se, fit=True, theta=(0.05, 0.8, 0.8)):
        self.X, self.y, self.se = _scale(X), np.asarray(y, float), np.asarray(se, float)
        w = 1.0 / self.se ** 2
        self.mean = float(np.sum(w * self.y) / np.sum(w))
        self.theta = np.array(theta, float)
        if fit and len(self.y) >= 3:
            self.theta = self._fit()
        self._factor()

    def _k(self, A, B, theta=None):
        s, l1, l2 = self.theta if theta is None else theta
        d = (A[:, None, :] - B[None, :, :]) / np.array([l1, l2])
        return s * s * np.exp(-0.5 * np.sum(d * d, axis=2))

    def _nll(self, log_theta):
        theta = np.exp(log_theta)
        K = self._k(self.X, self.X, theta) + np.diag(self.se ** 2 + 1e-12)
        try:
            L = np.linalg.cholesky(K)
        except np.linalg.LinAlgError:
            return 1e10
        r = self.y - self.mean
        a = np.linalg.solve(L.T, np.linalg.solve(L, r))
        return 0.5 * r @ a + np.sum(np.log(np.diag(L)))

    def _fit(self):
        bounds = [(math.log(0.005), math.log(0.5)), (math.log(0.2), math.log(3.0)), (math.log(0.2), math.log(3.0))]
        best = None
        for start in ((0.05, 0.8, 0.8), (0.02, 0.4, 1.5), (0.1, 1.5, 0.4)):
            res = minimize(self._nll, np.log(start), bounds=bounds, method="L-BFGS-B")
            if best is None or res.fun < best.fun:
                best = res
        return np.exp(best.x)

    def _factor(self):
        K = self._k(self.X, self.X) + np.diag(self.se ** 2 + 1e-12)
        self.L = np.linalg.cholesky(K)
        self.alpha = np.linalg.solve(self.L.T, np.linalg.solve(self.L, self.y - self.mean))

    def predict(self, Xs):
        """(mean, variance) of the surrogate at the points Xs (n x 2, unscaled)."""
        S = _scale(Xs)
        ks = self._k(S, self.X)
        m = self.mean + ks @ self.alpha
        v = np.linalg.solve(self.L, ks.T)
        var = self.theta[0] ** 2 - np.sum(v * v, axis=0)
        return m, np.maximum(var, 0.0)

    def without(self, i):
        keep = np.arange(len(self.y)) != i
        X = self.X[keep] * np.array([BOX["mu_s"][1] - BOX["mu_s"][0], BOX["mu_r"][1] - BOX["mu_r"][0]]) + \
            np.array([BOX["mu_s"][0], BOX["mu_r"][0]])
        return GP(X, self.y[keep], self.se[keep], fit=False, theta=self.theta)


def loo(gp):
    """Leave-one-series-out cross-validation of a surrogate: each series predicted by the
    surrogate of the others (the same hyperparameters), error = m - y and
    z = error / sqrt(v + se^2).

    Parameters
    ----------
    gp : GP

    Returns
    -------
    (float, float)
        rms error and rms z (about 1 when the surrogate's variance is honest).
    """
    err, z = [], []
    unscale = lambda x: x * np.array([BOX["mu_s"][1] - BOX["mu_s"][0], BOX["mu_r"][1] - BOX["mu_r"][0]]) + \
        np.array([BOX["mu_s"][0], BOX["mu_r"][0]])
    for i in range(len(gp.y)):
        m, v = gp.without(i).predict(unscale(gp.X[i:i + 1]))
        e = float(m[0] - gp.y[i])
        err.append(e)
        z.append(e / math.sqrt(v[0] + gp.se[i] ** 2))
    return float(np.sqrt(np.mean(np.square(err)))), float(np.sqrt(np.mean(np.square(z))))


def grid(n_s=81, n_r=41):
    """The (mu_s, mu_r) grid over BOX.

    Parameters
    ----------
    n_s, n_r : int
        Points along mu_s and mu_r.

    Returns
    -------
    (ndarray, tuple)
        The points (n x 2) and the grid's shape (n_s, n_r).
    """
    s = np.linspace(*BOX["mu_s"], n_s)
    r = np.linspace(*BOX["mu_r"], n_r)
    S, R = np.meshgrid(s, r, indexing="ij")
    return np.column_stack([S.ravel(), R.ravel()]), (n_s, n_r)


def posterior(gps, targets, points):
    """The normalised posterior on the grid points: a flat prior over BOX times, for each
    (surrogate, (value, se)), the likelihood N(value | m(x), se^2 + v(x)).

    Parameters
    ----------
    gps : list of GP
    targets : list of (float, float)
        Each surrogate's target value and SE.
    points : ndarray (n x 2)

    Returns
    -------
    ndarray
        The posterior per point, summing to 1.
    """
    logp = np.zeros(len(points))
    for gp, (t, se) in zip(gps, targets):
        m, v = gp.predict(points)
        var = se * se + v
        logp += -0.5 * (t - m) ** 2 / var - 0.5 * np.log(var)
    p = np.exp(logp - logp.max())
    return p / p.sum()


def credible_region(post, level=0.95):
    """The highest-posterior grid cells whose total is `level`.

    Parameters
    ----------
    post : ndarray
    level : float

    Returns
    -------
    ndarray of bool
    """
    order = np.argsort(post)[::-1]
    cum = np.cumsum(post[order])
    keep = order[: int(np.searchsorted(cum, level)) + 1]
    mask = np.zeros(post.size, bool)
    mask[keep] = True
    return mask


def extent(points, mask):
    """The extent of a region of the grid.

    Parameters
    ----------
    points : ndarray (n x 2)
    mask : ndarray of bool

    Returns
    -------
    dict
        mu_s: (lo, hi), mu_r: (lo, hi), area_share (the region's share of the grid).
    """
    sel = points[mask]
    return {"mu_s": (float(sel[:, 0].min()), float(sel[:, 0].max())),
            "mu_r": (float(sel[:, 1].min()), float(sel[:, 1].max())), "area_share": float(mask.mean())}


def reach(gp, target, points):
    """How close the surrogate comes to the target over the grid.

    Parameters
    ----------
    gp : GP
    target : (float, float)
        Value and SE.
    points : ndarray (n x 2)

    Returns
    -------
    (float, tuple, float)
        The nearest |m - t| in units of the combined SE sqrt(se^2 + v), the point, its m.
    """
    t, se = target
    m, v = gp.predict(points)
    z = np.abs(m - t) / np.sqrt(se * se + v)
    i = int(np.argmin(z))
    return float(z[i]), tuple(points[i]), float(m[i])


def propose(gp, post, points, k=3, noise=None):
    """The next k series: greedily the grid point of the largest post(x)^(1/2) v(x), each
    pick added to the surrogate as a pseudo-run with the median SE (its variance falls
    there, the mean is untouched).  Returns [(mu_s, mu_r)]."""
    noise = float(np.median(gp.se)) if noise is None else noise
    X = gp.X * np.array([BOX["mu_s"][1] - BOX["mu_s"][0], BOX["mu_r"][1] - BOX["mu_r"][0]]) + \
        np.array([BOX["mu_s"][0], BOX["mu_r"][0]])
    y, se = list(gp.y), list(gp.se)
    Xl = [tuple(x) for x in X]
    out = []
    scaled = _scale(points)
    for _ in range(k):
        g = GP(np.array(Xl), np.array(y), np.array(se), fit=False, theta=gp.theta)
        _, v = g.predict(points)
        score = np.sqrt(post) * v
        for x in out:                        # never the same series twice: 0.05 of the box apart
            score[np.hypot(*(scaled - _scale([x])[0]).T) < 0.05] = -1.0
        i = int(np.argmax(score))
        out.append((float(points[i, 0]), float(points[i, 1])))
        Xl.append(tuple(points[i]))
        m, _ = g.predict(points[i:i + 1])
        y.append(float(m[0]))
        se.append(noise)
    return out


def calibrate(col, target_mu_i, target_phi=None, k=3, n_grid=(81, 41)):
    """The calibration of one material against one setting's series `col` (runtable.column
    output with mu_s, mu_r, mu_i, mu_i_se and, for the second target, phi_c, phi_c_se).
    Returns a dict: the posterior, the credible regions with one and two targets, the best
    point, the cross-validation, the reach, and the next runs."""
    if not (len(target_mu_i) == 2 and target_mu_i[1] > 0):
        raise CalibrationError("the mu_i target needs a value and a positive SE, got %r" % (target_mu_i,))
    X = col[["mu_s", "mu_r"]].to_numpy(float)
    gp = GP(X, col.mu_i, col.mu_i_se)
    points, shape = grid(*n_grid)
    post1 = posterior([gp], [target_mu_i], points)
    region1 = credible_region(post1)
    out = {"points": points, "shape": shape, "gp_mu_i": gp, "post_mu_i": post1, "region_mu_i": region1,
           "extent_mu_i": extent(points, region1), "loo_mu_i": loo(gp), "reach_mu_i": reach(gp, target_mu_i, points),
           "best": tuple(points[int(np.argmax(post1))]), "post": post1, "region": region1}
    if target_phi is not None:
        ok = col.phi_c.notna() & col.phi_c_se.notna() if "phi_c" in col else None
        if ok is None or ok.sum() < 3:
            out["phi_note"] = "fewer than 3 series with a critical phi: the second target is not used"
        else:
            gp2 = GP(X[ok.to_numpy()], col.phi_c[ok], col.phi_c_se[ok])
            post = posterior([gp, gp2], [target_mu_i, target_phi], points)
            region = credible_region(post)
            out.update(gp_phi=gp2, post=post, region=region, extent=extent(points, region), loo_phi=loo(gp2),
                       best=tuple(points[int(np.argmax(post))]),
                       narrowing=float(region.mean() / region1.mean()))
    out["next"] = propose(gp, out["post"], points, k)
    return out
