"""Error against run time: pure functions over a table of settings (one row per setting).

Each row has a cost (wall time, particle-steps) and, against the reference (finest)
setting of its case, an error: the difference of a result (tau/sigma, tau d/kn) and its
combined statistical uncertainty sqrt(se^2 + se_ref^2).

* pareto_front(cost, error)    the settings no other setting beats on both cost and error
* errors(runs, reference)      differences against the reference, in absolute, relative
                               and combined-SE units
* select_cheapest(table, ...)  the cheapest setting whose error stays within a bound
"""
import math

import numpy as np
import pandas as pd


def pareto_front(cost, error):
    """Boolean mask of the Pareto-optimal points (minimise both cost and error): a point is
    on the front if no other point has cost <= and error <= with one of them strictly less."""
    cost = np.asarray(cost, dtype=float)
    error = np.asarray(error, dtype=float)
    n = cost.size
    on = np.ones(n, dtype=bool)
    for i in range(n):
        if not (math.isfinite(cost[i]) and math.isfinite(error[i])):
            on[i] = False
            continue
        dominated = (cost <= cost[i]) & (error <= error[i]) & ((cost < cost[i]) | (error < error[i]))
        on[i] = not dominated.any()
    return on


def errors(value, se, ref_value, ref_se):
    """(diff, relative diff, diff in combined SEs) of a result against its reference."""
    diff = value - ref_value
    comb = math.hypot(se, ref_se)
    return diff, diff / ref_value if ref_value else math.nan, abs(diff) / comb if comb > 0 else math.inf


def select_cheapest(table, bound_col, bound, cost_col="wall_s", error_col="abs_diff"):
    """The row of `table` with the least cost among those whose error_col <= bound (a number)
    or <= table[bound_col] (a column name, per row); None if no row qualifies."""
    lim = table[bound_col] if isinstance(bound_col, str) and bound is None else bound
    ok = table[table[error_col] <= lim]
    if ok.empty:
        return None
    return ok.loc[ok[cost_col].idxmin()]


def window_variant(series, start, end, value_fn):
    """A result recomputed from a stored time series over another averaging window:
    value_fn(selected series) -> (mean, se).  Sampling never changes the trajectory, so
    window and sampling-interval variants need no new run."""
    strain = np.asarray(series["strain"])
    sel = (strain >= start - 1e-12) & (strain <= end + 1e-12)
    return value_fn({k: np.asarray(v, dtype=float)[sel] for k, v in series.items()})


def subsample(series, every):
    """Every `every`-th sample of a series (a coarser sampling interval)."""
    return {k: list(v)[::every] for k, v in series.items()}


def table_markdown(df, cols):
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            cells.append(("%.4g" % v) if isinstance(v, (float, np.floating)) and math.isfinite(v) else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def as_frame(rows):
    return pd.DataFrame(rows)
