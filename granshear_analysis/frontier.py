"""Error against run time: pure functions over a table of settings (one row per setting).

Each row has a cost (wall time, particle-steps) and, against the reference (finest)
setting of its case, an error: the difference of a result (tau/sigma, tau d/kn) and its
combined statistical uncertainty sqrt(se^2 + se_ref^2).

* pareto_front(cost, error)    the settings no other setting beats on both cost and error
* errors(runs, reference)      differences against the reference, in absolute, relative
                               and combined-SE units
* select_cheapest(table, ...)  the cheapest setting whose error stays within a bound
* reference_value(values, ses) a reference measured in one run or in several realizations
"""
import math
import os

import numpy as np
import pandas as pd

# the committed per-case recommendations (make error-vs-runtime), read by the report and by
# `make study` for the expected error of a profile
RECOMMENDED_CSV = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                               "studies", "reference", "frontier_recommended.csv")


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


def reference_value(values, ses):
    """(mean, se_mean, se_run) of a reference measured in n realizations of one setting (seeds,
    or runs resumed off their regular checkpoints: each an independent trajectory).
    n = 1: the run's own value and block SE, se_mean = se_run = se.  n >= 2: the mean; se_run,
    the uncertainty of one run of the setting, = max(sd, mean block SE), where sd is the
    realizations' standard deviation (ddof 1): the scatter a user of that setting meets, which
    a block SE can understate, never taken below what the block SEs already say (a small n
    can draw a small sd by chance); se_mean = se_run / sqrt(n)."""
    v, s = np.asarray(values, dtype=float), np.asarray(ses, dtype=float)
    if v.size == 0:
        raise ValueError("reference_value: no realization")
    if v.size == 1:
        return float(v[0]), float(s[0]), float(s[0])
    se_run = max(float(v.std(ddof=1)), float(s.mean()))
    return float(v.mean()), se_run / math.sqrt(v.size), se_run


def select_cheapest(table, bound, cost_col="wall_s", error_col="abs_diff"):
    """The row of `table` with the least cost among those whose error_col <= bound; None if
    no row qualifies."""
    ok = table[table[error_col] <= bound]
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


def load_recommended(path=RECOMMENDED_CSV):
    """The recommendations table, or None if it was never written."""
    return pd.read_csv(path) if os.path.exists(path) else None


def expected_error_text(profile, recommended):
    """One sentence on the measured expected error of a study profile, from the frontier's
    per-case recommendations (a table like studies/reference/frontier_recommended.csv:
    case, reference, reference_se, quick_setting, quick_seeds, quick_error, quick_error_se,
    quick_rel_error, quick_rms_error, paper_equivalent, paper_equivalent_error).  Says so when
    nothing was measured."""
    need = {"case", "reference_se", "quick_setting", "quick_seeds", "quick_error", "quick_error_se",
            "quick_rel_error", "quick_rms_error", "paper_equivalent", "paper_equivalent_error"}
    if recommended is None or len(recommended) == 0 or not need <= set(recommended.columns):
        return "Expected error of profile %s: not measured yet (make error-vs-runtime)." % profile
    cases = ", ".join(recommended["case"])
    if profile == "paper":
        return ("Profile paper is the paper's own setting; the statistical standard error of tau/sigma per run"
                " is %s (measured, %s)." % (_list(recommended["reference_se"]), ", ".join(
                    "%s with setting %s" % (c, r) for c, r in zip(recommended["case"], recommended["reference"]))))
    if profile == "quick":
        q = recommended[recommended["quick_error"].notna()]
        if q.empty:
            return "Expected error of profile quick: not measured yet (make error-vs-runtime)."
        return ("Expected error of profile quick (setting %s, measured against the paper's setting with %s seeds,"
                " case %s): tau/sigma off by %s on average (%s relative), a single run by %s rms." % (
                    q["quick_setting"].iloc[0], "/".join("%d" % n for n in q["quick_seeds"]), ", ".join(q["case"]),
                    ", ".join("%+.3f +- %.3f" % (e, s) for e, s in zip(q["quick_error"], q["quick_error_se"])),
                    ", ".join("%+.0f %%" % (100 * r) for r in q["quick_rel_error"]),
                    ", ".join("%.3f" % r for r in q["quick_rms_error"])))
    if profile == "paper_equivalent":
        if "profile_paper_equivalent" not in recommended.columns or \
                recommended["profile_paper_equivalent"].iloc[0] == "none measured":
            return "Expected error of profile paper_equivalent: no setting measured within the bound in every case yet."
        return ("Profile paper_equivalent: setting %s, the cheapest whose error (its bias and its own standard"
                " error together) stays within twice the paper setting's standard error in every measured case"
                " (%s: tau/sigma off by %s)." % (
                    recommended["profile_paper_equivalent"].iloc[0], cases,
                    ", ".join("%+.3f" % e for e in recommended["profile_paper_equivalent_error"])))
    return "Expected error of profile %s: not measured (only quick, paper and paper_equivalent are)." % profile


def _list(values):
    return ", ".join("%.3f" % v for v in values)
