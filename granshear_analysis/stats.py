"""Means and standard errors of correlated time series (steady-state averages).

Pure numpy.  The scenes import this module too, so a run's steady-state averages and any
later re-analysis of its time series use the same estimator.
"""
import math

import numpy as np

MIN_BLOCKS = 8


def block_se(x, min_blocks=MIN_BLOCKS):
    """Standard error of the mean of a correlated series by block averaging.

    Flyvbjerg & Petersen (1989): the series is coarse-grained by averaging neighbouring
    pairs repeatedly; at each level the naive SE, std(blocks, ddof=1)/sqrt(n_blocks), grows
    until the blocks are longer than the correlation time and then plateaus.  The estimate
    returned is the largest SE over the levels that keep at least `min_blocks` blocks,
    which is conservative.  Returns (se, n_eff) with n_eff = var(x)/se^2 the effective
    number of independent samples.  Fewer than 2 samples gives (nan, 0).
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    if n < 2:
        return float("nan"), 0.0
    var = float(np.var(x, ddof=1))
    best = math.sqrt(var / n)
    blocks = x
    while blocks.size // 2 >= min_blocks:
        m = blocks.size // 2
        blocks = 0.5 * (blocks[: 2 * m : 2] + blocks[1 : 2 * m : 2])
        best = max(best, float(np.std(blocks, ddof=1)) / math.sqrt(blocks.size))
    n_eff = var / best ** 2 if best > 0 else float(n)
    return best, n_eff


def mean_se(x):
    """{'mean', 'se', 'n', 'n_eff'} of a series, the SE from block_se."""
    x = np.asarray(x, dtype=float)
    se, n_eff = block_se(x)
    return {"mean": float(np.mean(x)) if x.size else float("nan"), "se": se,
            "n": int(x.size), "n_eff": n_eff}


def ratio_se(a, b):
    """Ratio of means R = <a>/<b> with its SE by the delta method, correlations included:
    the SE of R is the block SE of the mean of u_t = (a_t - R b_t) / <b>, whose mean is 0."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    mb = float(np.mean(b))
    R = float(np.mean(a)) / mb
    se, n_eff = block_se((a - R * b) / mb)
    return {"mean": R, "se": se, "n": int(a.size), "n_eff": n_eff}
