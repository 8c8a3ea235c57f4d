"""Error against run time: pure functions over a table of settings (one row per setting).

Each row has a cost (wall time, particle-steps) and, against the reference (finest)
setting of its case, an error: the difference of a result (tau/sigma, tau d/kn) and its
combined statistical uncertainty sqrt(se^2 + se_ref^2).

* pareto_front(cost, error)    the settings no other setting beats on both cost and error
* errors(runs, reference)      differences against the reference, in absolute, relative
                               and combined-SE units
* select_cheapest(table, ...)  the cheapest setting whose error stays within a bound
* reference_value(values, ses) a reference measured in one run or in several realizations

The frontier study's analysis (make error-vs-runtime; studies/frontier.py is its CLI) is
here as functions of the measured table and of the study's design (Design: its cases, quick
candidates, reference order, pairs; studies/settings.py fills it in):

* compare(df, design)          every setting against its case's reference
* quick_table, recommend_quick the quick profile's candidates and the pick
* recommend                    the paper-equivalent and quick settings per case
* mu_i_table, rate_table, provisional_table   the two-point mu_i, the shear rate's effect,
                               the cases without a reference against their proxy
"""
import dataclasses
import math
import os

import numpy as np
import pandas as pd

from .stats import slope_two_series

# the committed per-case recommendations (make error-vs-runtime), read by the report and by
# `make study` for the expected error of a profile
RECOMMENDED_CSV = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                               "studies", "reference", "frontier_recommended.csv")


def pareto_front(cost, error):
    """Boolean mask of the Pareto-optimal points (minimise both cost and error): a point is
    on the front if no other point has cost <= and error <= with one of them strictly less.

    Parameters
    ----------
    cost, error : array_like
        One value per point.

    Returns
    -------
    ndarray of bool
        True on the front.
    """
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
    """(diff, relative diff, diff in combined SEs) of a result against its reference.

    Parameters
    ----------
    value, se : float
        A result and its SE.
    ref_value, ref_se : float
        The reference's.

    Returns
    -------
    (float, float, float)
        diff = value - ref_value, diff / ref_value (NaN at ref 0), |diff| / sqrt(se^2 + ref_se^2)
        (inf at a zero combined SE).
    """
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
    can draw a small sd by chance); se_mean = se_run / sqrt(n).

    Parameters
    ----------
    values, ses : array_like
        The realizations' values and block SEs.

    Returns
    -------
    (float, float, float)
        mean, se_mean, se_run.
    """
    v, s = np.asarray(values, dtype=float), np.asarray(ses, dtype=float)
    if v.size == 0:
        raise ValueError("reference_value: no realization")
    if v.size == 1:
        return float(v[0]), float(s[0]), float(s[0])
    se_run = max(float(v.std(ddof=1)), float(s.mean()))
    return float(v.mean()), se_run / math.sqrt(v.size), se_run


def select_cheapest(table, bound, cost_col="wall_s", error_col="abs_diff"):
    """The row of `table` with the least cost among those whose error_col <= bound; None if
    no row qualifies.

    Parameters
    ----------
    table : DataFrame
    bound : float
    cost_col, error_col : str

    Returns
    -------
    Series or None
        The row.
    """
    ok = table[table[error_col] <= bound]
    if ok.empty:
        return None
    return ok.loc[ok[cost_col].idxmin()]


def window_variant(series, start, end, value_fn):
    """A result recomputed from a stored time series over another averaging window:
    value_fn(selected series) -> (mean, se).  Sampling never changes the trajectory, so
    window and sampling-interval variants need no new run.

    Parameters
    ----------
    series : dict
        The stored series (a strain column among them).
    start, end : float
        The window in gamma*t.
    value_fn : callable

    Returns
    -------
    (float, float)
        value_fn's mean and SE.
    """
    strain = np.asarray(series["strain"])
    sel = (strain >= start - 1e-12) & (strain <= end + 1e-12)
    return value_fn({k: np.asarray(v, dtype=float)[sel] for k, v in series.items()})


def subsample(series, every):
    """Every `every`-th sample of a series (a coarser sampling interval).

    Parameters
    ----------
    series : dict
    every : int

    Returns
    -------
    dict
        The same keys, every `every`-th sample.
    """
    return {k: list(v)[::every] for k, v in series.items()}


def table_markdown(df, cols):
    """A Markdown table of some columns of a DataFrame.

    Parameters
    ----------
    df : DataFrame
    cols : list of str

    Returns
    -------
    str
        Floats to 4 significant digits; other values, NaN among them, as str.
    """
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            cells.append(("%.4g" % v) if isinstance(v, (float, np.floating)) and math.isfinite(v) else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def as_frame(rows):
    """A list of row dicts as a DataFrame (the empty list too).

    Parameters
    ----------
    rows : list of dict

    Returns
    -------
    DataFrame
    """
    return pd.DataFrame(rows)


def load_recommended(path=RECOMMENDED_CSV):
    """The recommendations table, or None if it was never written.

    Parameters
    ----------
    path : str

    Returns
    -------
    DataFrame or None
    """
    return pd.read_csv(path) if os.path.exists(path) else None


def expected_error_text(profile, recommended):
    """One sentence on the measured expected error of a study profile, from the frontier's
    per-case recommendations (a table like studies/reference/frontier_recommended.csv:
    case, reference, reference_se, quick_setting, quick_seeds, quick_error, quick_error_se,
    quick_rel_error, quick_rms_error, paper_equivalent, paper_equivalent_error).  Says so when
    nothing was measured.

    Parameters
    ----------
    profile : str
    recommended : DataFrame or None

    Returns
    -------
    str
    """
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


@dataclasses.dataclass(frozen=True)
class Design:
    """What the frontier's analysis needs of the study's design (studies/settings.py).

    Attributes
    ----------
    cases : dict
        {case: dict(mu_s, mu_r, phi, gamma)}.
    quick_candidates : tuple of str
        The quick profile's candidates ('q-t7.5', ...); a run named '<candidate>_seed<k>' is
        one of its seeds.
    quick_first : str
        The quick candidate used while none is recommended.
    reference_order : tuple of str
        The settings that may be a case's reference, the finest first.
    mu_i_pair, rate_pair : tuple of str
        The cases of the two-point yield locus (phi 0.58, 0.60) and of the rate effect (slow first).
    proxy : str or None
        The run variant of the paper_equivalent profile, set against the cases without a reference.
    csv_cols : tuple of str
        The columns of frontier.csv.
    table_cols : tuple of str
        The columns of the page's table of measured settings (the first of csv_cols).
    quick_seeds : tuple of int
        The seeds each quick candidate runs.
    """
    cases: dict
    quick_candidates: tuple
    quick_first: str
    reference_order: tuple
    mu_i_pair: tuple
    rate_pair: tuple
    proxy: object
    csv_cols: tuple
    table_cols: tuple = ()
    quick_seeds: tuple = ()

    def candidate(self, setting):
        """The quick candidate a setting is a seed of ('q-t6_seed3' -> 'q-t6'), or None."""
        base = setting.split("_seed")[0]
        return base if base in self.quick_candidates else None

    def setting_group(self, setting):
        """The setting a run is a realization of: a quick candidate of its seeds, 'fin' of the
        reference's seeds, else the setting itself."""
        return self.candidate(setting) or ("fin" if is_realization(setting, "fin") else setting)

    def finest(self, names):
        """The reference a case's runs allow: the first of reference_order among `names`, or None."""
        return next((n for n in self.reference_order if n in names), None)


def is_realization(setting, ref_name):
    """True for the reference run itself and its other seeds ('fin', 'fin_seed2' of 'fin').

    Parameters
    ----------
    setting, ref_name : str

    Returns
    -------
    bool
    """
    return setting == ref_name or (isinstance(ref_name, str) and setting.startswith(ref_name + "_seed"))


def compare(df, design):
    """Every row against its case's reference, the finest setting of design.reference_order among
    the case's runs: diff = x - x_ref, rel = diff / x_ref and |diff| / sqrt(se^2 + se_ref^2)
    (granshear_analysis.frontier.errors) for tau/sigma and tau d/kn, the combined SEs, and the
    error a user of the setting makes in one run, its bias and its noise: sqrt(diff^2 + se^2).
    The reference's value is the mean of its realizations (the run and its other seeds
    measured, fin_seed2, ...; ref_runs of them) with the SE of that mean (ref_mean_se_*); a
    realization itself is compared with the mean of the others (its diff_mu_app; ref_mu_app is
    the mean of all), and
    ref_se_mu_app, the bound's unit, is the uncertainty of one run of it
    (granshear_analysis.frontier.reference_value: its block SE while it has one realization).
    One setting at a time: a run is compared only if it differs from the reference in at most
    one of N and dt (a cut-short study may lack 'fin'), a quick candidate (compared as a
    whole) only with 'fin'.  Rows without tau_dkn (the oldest committed ones) keep their
    tau d/kn differences.  A case without a reference run keeps its rows, uncompared
    (reference NaN), until one is measured.  Pareto front per compared case.

    Parameters
    ----------
    df : DataFrame
        One row per measured (case, setting).
    design : Design

    Returns
    -------
    DataFrame
        df with the reference, the differences, the combined SEs, rms_error_mu_app and
        pareto, sorted by case.
    """
    out = df.copy()
    for c in design.csv_cols:
        if c not in out.columns:
            out[c] = math.nan
    out["reference"], out["pareto"] = out["reference"].astype(object), False
    for case, g in out.groupby("case"):
        ref_name = design.finest(set(g.setting[g.kind == "run"]))
        if ref_name is None:
            out.loc[g.index, "reference"] = math.nan
            continue
        ref = g[g.setting == ref_name].iloc[0]
        reals = g[(g.kind == "run") & [is_realization(st, ref_name) for st in g.setting]]
        mu_all, mu_all_se, mu_run_se = reference_value(reals.mu_app, reals.mu_app_se)
        t_reals = reals[np.isfinite(reals.tau_dkn.astype(float))]
        t_all, t_all_se, _ = reference_value(t_reals.tau_dkn, t_reals.tau_dkn_se) if len(t_reals) else \
            (math.nan,) * 3
        for i, r in g.iterrows():
            if r.kind == "quick":
                ok = ref_name == "fin"
            else:
                ok = (r.N != ref.N) + (r.dt_frac != ref.dt_frac) <= 1
            mu_ref, mu_ref_se = mu_all, mu_all_se
            others = reals[reals.setting != r.setting]
            if r.setting in set(reals.setting) and len(others):
                # a realization against the mean of the others, never against a mean holding itself
                mu_ref, mu_ref_se, _ = reference_value(others.mu_app, others.mu_app_se)
            dm, rel, nse = errors(r.mu_app, r.mu_app_se, mu_ref, mu_ref_se) if ok else (math.nan,) * 3
            new = {"reference": ref_name, "diff_mu_app": dm, "rel_diff_mu_app": rel, "diff_mu_app_in_se": nse,
                   "combined_se_mu_app": math.hypot(r.mu_app_se, mu_ref_se), "ref_se_mu_app": mu_run_se,
                   "ref_mu_app": mu_all, "ref_mean_se_mu_app": mu_all_se, "ref_runs": len(reals),
                   "rms_error_mu_app": math.hypot(dm, r.mu_app_se)}
            t_ref, t_ref_se = t_all, t_all_se
            t_others = t_reals[t_reals.setting != r.setting]
            if r.setting in set(t_reals.setting) and len(t_others):
                t_ref, t_ref_se, _ = reference_value(t_others.tau_dkn, t_others.tau_dkn_se)
            if math.isfinite(r.tau_dkn) and math.isfinite(t_ref):
                _, relt, nset = errors(r.tau_dkn, r.tau_dkn_se, t_ref, t_ref_se) if ok else (math.nan,) * 3
                new.update(rel_diff_tau_dkn=relt, diff_tau_dkn_in_se=nset,
                           combined_rel_se_tau_dkn=math.hypot(r.tau_dkn_se, t_ref_se) / t_ref,
                           rms_rel_error_tau_dkn=math.hypot(relt, r.tau_dkn_se / t_ref))
            for c, v in new.items():
                out.at[i, c] = v
        out.loc[g.index, "pareto"] = pareto(out.loc[g.index], design)
    return out


def pareto(rows, design):
    """Per row of one case: on the Pareto front of error against wall time?  A run, window
    or sampling is a point of its own (rms_error_mu_app); a quick candidate is one point, its
    seeds' rms difference at their mean wall time (quick_table), and all its seeds share
    its answer.

    Parameters
    ----------
    rows : DataFrame
        One case's compared rows.
    design : Design

    Returns
    -------
    list of bool
    """
    plain, qt = rows[rows.kind != "quick"], quick_points(rows, design)
    on = pareto_front(np.r_[plain.wall_s, qt.wall_s], np.r_[plain.rms_error_mu_app, qt.rms_error])
    flag, by_candidate = dict(zip(plain.index, on[:len(plain)])), dict(zip(qt.candidate, on[len(plain):]))
    return [bool(flag[i] if k != "quick" else by_candidate.get(design.candidate(st), False))
            for i, k, st in zip(rows.index, rows.kind, rows.setting)]


def mu_i_table(df, selected, design):
    """The internal friction coefficient mu_i of each setting that both cases of design.mu_i_pair
    have (the slope of the two-point yield locus tau against sigma, phi 0.58 and 0.60 at
    the same mu_s, mu_r and gamma), against the reference's: a setting compared in both
    cases (finite diff_mu_app) with the same reference.  Cost: both runs.

    Parameters
    ----------
    df : DataFrame
        The compared rows.
    selected : dict
        {case: (reference name, {setting: series})} of the cases whose reference run is here.
    design : Design

    Returns
    -------
    DataFrame
        Per setting: mu_i, its SE, the reference's, the difference and cost; sorted by wall time.
    """
    a, b = design.mu_i_pair
    if a not in selected or b not in selected or selected[a][0] != selected[b][0]:
        return as_frame([])
    ref_name = selected[a][0]

    def mu_i(setting):
        sa, sb = selected[a][1][setting], selected[b][1][setting]
        return slope_two_series(-np.asarray(sa["s_yz"]), sa["s_zz"], -np.asarray(sb["s_yz"]), sb["s_zz"])

    ref = mu_i(ref_name)
    ga, gb = (df[df.case == c].set_index("setting") for c in (a, b))
    rows = []
    for setting in ga.index.intersection(gb.index):
        if setting != ref_name and not (math.isfinite(ga.at[setting, "diff_mu_app"]) and
                                        math.isfinite(gb.at[setting, "diff_mu_app"])):
            continue
        m = mu_i(setting)
        diff, rel, nse = errors(m["mean"], m["se"], ref["mean"], ref["se"])
        rows.append({"cases": "%s+%s" % (a, b), "setting": setting, "kind": ga.at[setting, "kind"],
                     "reference": ref_name, "mu_i": m["mean"], "mu_i_se": m["se"], "diff_mu_i": diff,
                     "rel_diff_mu_i": rel, "diff_mu_i_in_se": nse,
                     "wall_s": ga.at[setting, "wall_s"] + gb.at[setting, "wall_s"]})
    return as_frame(rows).sort_values("wall_s").reset_index(drop=True) if rows else as_frame([])


def mean_se_over_runs(values, ses):
    """(mean, SE) of one setting's runs: a single run's own block SE; over seeds, their
    standard deviation / sqrt(n), since a run's block SE understates the scatter from seed
    to seed (quick_table, seed_sd_over_se).

    Parameters
    ----------
    values, ses : array_like

    Returns
    -------
    (float, float)
    """
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return float(v[0]), float(np.asarray(ses, dtype=float)[0])
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size))


def rate_table(every, design):
    """The shear rate's effect, setting by setting, whether compared with a reference or not:
    for each setting that both cases of design.rate_pair (the slow case first) have, a quick
    candidate taken over its seeds, tau/sigma of the slow case minus the fast one's,
    diff = x_slow - x_fast with SE sqrt(se_slow^2 + se_fast^2) (each from
    _mean_se_over_runs), and tau d/kn's ratio r - 1 = t_slow/t_fast - 1 with SE
    r sqrt((se_slow/t_slow)^2 + (se_fast/t_fast)^2) (NaN where a case's rows lack tau d/kn).

    Parameters
    ----------
    every : DataFrame
        Every measured row.
    design : Design

    Returns
    -------
    DataFrame
        Per setting: tau/sigma of both cases, diff, its SE and in SEs, tau d/kn of both and
        rel_diff_tau_dkn with its SE.
    """
    slow, fast = design.rate_pair
    if every.empty:
        return as_frame([])
    pair = every[every.case.isin(design.rate_pair)]
    rows = []
    for setting, g in pair.groupby(pair.setting.map(design.setting_group), sort=False):
        gs, gf = g[g.case == slow], g[g.case == fast]
        if gs.empty or gf.empty:
            continue
        (ms, ss), (mf, sf) = (mean_se_over_runs(x["mu_app"], x["mu_app_se"]) for x in (gs, gf))
        (ts, tss), (tf, tsf) = (mean_se_over_runs(x["tau_dkn"], x["tau_dkn_se"]) if "tau_dkn" in x else
                                (math.nan, math.nan) for x in (gs, gf))
        diff, _, nse = errors(ms, ss, mf, sf)
        r = ts / tf if tf else math.nan
        rows.append({"setting": setting, "kind": gs.kind.iloc[0], "runs_slow": len(gs), "runs_fast": len(gf),
                     "mu_app_slow": ms, "mu_app_fast": mf, "diff_mu_app": diff, "diff_mu_app_se": math.hypot(ss, sf),
                     "diff_mu_app_in_se": nse, "tau_dkn_slow": ts, "tau_dkn_fast": tf, "rel_diff_tau_dkn": r - 1,
                     "rel_diff_tau_dkn_se": r * math.hypot(tss / ts, tsf / tf) if ts else math.nan})
    return as_frame(rows)


def rate_lines(rt, design):
    """The Markdown section of rate_table(rt).

    Parameters
    ----------
    rt : DataFrame
        rate_table's.
    design : Design

    Returns
    -------
    list of str
    """
    slow, fast = (design.cases[c] for c in design.rate_pair)
    head = ["## The shear rate (%s against %s)" % design.rate_pair, "",
            "%s (gamma %g 1/s) minus %s (gamma %g 1/s), both mu_s %g, mu_r %g, phi %.2f, per setting both have"
            " (rate_table: over the seeds of a quick candidate, their SE from the seed scatter)."
            % (design.rate_pair[0], slow["gamma"], design.rate_pair[1], fast["gamma"], slow["mu_s"], slow["mu_r"], slow["phi"]), ""]
    if rt.empty:
        return head + ["No setting measured in both yet."]
    out = int((rt.diff_mu_app_in_se > 2).sum())
    shown = [c for c in rt.columns if rt[c].notna().any()]
    return head + ["tau/sigma: %d of %d settings differ by more than 2 SE (settings share runs: the window and"
                   " sampling variants are the reference run's).%s" % (out, len(rt), "" if "rel_diff_tau_dkn" in shown else
                   "  tau d/kn: not comparable yet, the rows of one case lack it (committed 2026-12-13 and before).")
                   , "", table_markdown(rt, shown)]


def provisional_table(every, design):
    """The cases without a reference run (every row uncompared), against their run of the
    paper_equivalent profile's setting instead (the proxy, profile_setting): per setting
    (a quick candidate over its seeds, _mean_se_over_runs), tau/sigma minus the proxy's with
    the combined SE, a single run's rms difference sqrt(mean (x_i - x_proxy)^2) and tau d/kn's
    ratio - 1.  Provisional: the proxy carries its own error from the reference (measured
    in the other cases: proxy_check) and one realization's noise.

    Parameters
    ----------
    every : DataFrame
    design : Design
        design.proxy names the proxy setting.

    Returns
    -------
    DataFrame
        Per (case, setting): mu_app, the proxy's, diff_mu_app with SE and in SEs,
        rms_error_mu_app, rel_diff_tau_dkn, wall_s.
    """
    proxy = design.proxy
    rows = []
    for case, g in (every.groupby("case") if proxy and not every.empty else ()):
        if g.reference.notna().any() or not (g.setting == proxy).any():
            continue
        p = g[g.setting == proxy].iloc[0]
        rest = g[g.setting != proxy]
        for setting, x in rest.groupby(rest.setting.map(design.setting_group), sort=False):
            m, se = mean_se_over_runs(x.mu_app, x.mu_app_se)
            diff, _, nse = errors(m, se, p.mu_app, p.mu_app_se)
            t = mean_se_over_runs(x.tau_dkn, x.tau_dkn_se)[0]
            rows.append({"case": case, "setting": setting, "kind": x.kind.iloc[0], "runs": len(x), "proxy": proxy,
                         "mu_app": m, "mu_app_proxy": p.mu_app, "diff_mu_app": diff,
                         "diff_mu_app_se": math.hypot(se, p.mu_app_se), "diff_mu_app_in_se": nse,
                         "rms_error_mu_app": math.sqrt(float(((x.mu_app - p.mu_app) ** 2).mean())),
                         "rel_diff_tau_dkn": t / p.tau_dkn - 1.0, "wall_s": float(x.wall_s.mean())})
    return as_frame(rows)


def proxy_check(df, design):
    """How far the proxy of provisional_table is from the reference where both are measured:
    (case, diff_mu_app, diff_mu_app_in_se) of its compared rows.

    Parameters
    ----------
    df : DataFrame
        The compared rows.
    design : Design

    Returns
    -------
    list of (str, float, float)
    """
    proxy = design.proxy
    r = df[(df.setting == proxy) & df.diff_mu_app.notna()] if not df.empty else df
    return list(zip(r.case, r.diff_mu_app, r.diff_mu_app_in_se)) if len(r) else []


def provisional_lines(pt, df, design):
    """The Markdown section of provisional_table(pt), with proxy_check(df, design).

    Parameters
    ----------
    pt : DataFrame
        provisional_table's.
    df : DataFrame
        The compared rows.
    design : Design

    Returns
    -------
    list of str
        Empty when pt is.
    """
    if pt.empty:
        return []
    check = ", ".join("%s %+.4f (%.1f SE)" % c for c in proxy_check(df, design))
    return ["## Cases without their reference run: against the paper-equivalent run (provisional)", "",
            "Case %s has no reference run yet; its settings are set here against its run of the paper_equivalent"
            " profile's setting (%s), which differs from the reference by %s where both are measured.  A quick"
            " candidate is taken over its seeds (SE from their scatter); rms_error_mu_app: a single run's rms"
            " difference from the proxy." % (", ".join(sorted(set(pt.case))), pt.proxy.iloc[0],
                                             check or "(not measured)"),
            "", table_markdown(pt, [c for c in pt.columns if c != "proxy"])]


def quick_points(rows, design):
    """quick_table(rows, design), with its candidate, wall_s, rms_error and rms_rel_diff_tau_dkn
    columns also when no candidate is compared: one point per candidate.

    Parameters
    ----------
    rows : DataFrame
    design : Design

    Returns
    -------
    DataFrame
    """
    qt = quick_table(rows, design)
    return qt if not qt.empty else as_frame(
        {"candidate": [], "wall_s": [], "rms_error": [], "rms_rel_diff_tau_dkn": []})


def quick_table(df, design):
    """Per (case, quick candidate): its seeds' tau/sigma against the finest reference: the
    mean difference (bias) with its SE (seed scatter / sqrt(n) and the reference's SE; with one
    seed, the run's own block SE and the reference's, which understate the scatter), the
    seed-to-seed standard deviation, and the rms error of a single run, sqrt(mean (x_i - ref)^2),
    which holds the bias, the scatter and the reference's own noise (rms_rel_diff_tau_dkn: the
    same of tau d/kn, relative); cost per run.  Whether a
    run's block SE tells its scatter: seed_sd_over_se (tau/sigma) and tau_dkn_sd_over_se
    (tau d/kn), the seeds' standard deviation over their mean block SE (NaN where the rows
    lack tau_dkn: the oldest committed ones).

    Parameters
    ----------
    df : DataFrame
        The compared rows.
    design : Design

    Returns
    -------
    DataFrame
        Per (case, candidate): seeds, mean, bias and its SE, seed SD, rms_error,
        rms_rel_diff_tau_dkn, seed_sd_over_se, tau_dkn_sd_over_se, wall_s.
    """
    q = df[(df.kind == "quick") & df["diff_mu_app"].notna()]
    rows = []
    for (case, cand), g in q.groupby([q.case, q.setting.map(design.candidate)]):
        n = len(g)
        sd = float(g["mu_app"].std(ddof=1)) if n > 1 else math.nan
        ref_se, ref = g["ref_mean_se_mu_app"].iloc[0], (g["mu_app"] - g["diff_mu_app"]).iloc[0]
        bias = float(g["diff_mu_app"].mean())
        bias_se = math.hypot(mean_se_over_runs(g["mu_app"], g["mu_app_se"])[1], ref_se)
        rows.append({"case": case, "candidate": cand, "seeds": n, "mu_app_mean": float(g["mu_app"].mean()),
                     "bias": bias, "bias_se": bias_se,
                     "rel_bias": bias / ref, "seed_sd": sd,
                     "seed_sd_over_se": sd / float(g["mu_app_se"].mean()) if n > 1 else math.nan,
                     "tau_dkn_sd_over_se": (float(g["tau_dkn"].std(ddof=1)) / float(g["tau_dkn_se"].mean())
                                            if n > 1 and "tau_dkn" in g else math.nan),
                     "rms_error": math.sqrt(float((g["diff_mu_app"] ** 2).mean())),
                     "rms_rel_diff_tau_dkn": (math.sqrt(float((g["rel_diff_tau_dkn"] ** 2).mean()))
                                              if "rel_diff_tau_dkn" in g else math.nan),
                     "wall_s": float(g["wall_s"].mean()), "particle_steps": float(g["particle_steps"].mean())})
    return as_frame(rows)


def recommend_quick(qt, design, min_seeds=2):
    """The quick profile's candidate: over the cases in which every candidate has at least
    `min_seeds` seeds, the one whose worst rms error of a single run is least.  None while no
    case has them all.

    Parameters
    ----------
    qt : DataFrame
        quick_table's.
    design : Design
    min_seeds : int

    Returns
    -------
    str or None
    """
    if qt.empty:
        return None
    ok = qt[qt.seeds >= min_seeds]
    full = [c for c, g in ok.groupby("case") if set(g.candidate) == set(design.quick_candidates)]
    if not full:
        return None
    worst = ok[ok.case.isin(full)].groupby("candidate")["rms_error"].max()
    return worst.idxmin()


def equivalence_candidates(df):
    """The rows that may be a paper-equivalent setting: runs, windows and samplings compared
    with their case's reference, the reference's realizations and the quick candidates left out.

    Parameters
    ----------
    df : DataFrame

    Returns
    -------
    DataFrame
    """
    other = [not is_realization(st, ref) for st, ref in zip(df.setting, df.reference)]
    return df[df.kind.isin(["run", "window", "sampling"]) & df["diff_mu_app"].notna() & other]


def paper_equivalent_all_cases(df):
    """The setting for the paper_equivalent profile: of the settings measured (and compared)
    in every case, the cheapest (summed wall time) whose error sqrt(diff^2 + se^2) is within
    2 se_ref in each case; None if none is.

    Parameters
    ----------
    df : DataFrame
        The compared rows.

    Returns
    -------
    str or None
        The setting's name.
    """
    cand = equivalence_candidates(df)
    ok = cand.assign(inside=cand["rms_error_mu_app"] <= 2 * cand["ref_se_mu_app"])
    ncases = df.case.nunique()
    g = ok.groupby("setting").agg(cases=("case", "nunique"), inside=("inside", "all"), wall_s=("wall_s", "sum"))
    g = g[(g.cases == ncases) & g.inside]
    return g["wall_s"].idxmin() if len(g) else None


def recommend(df, design, quick=None):
    """Per case: the paper-equivalent setting of the case, the cheapest setting (a run, a shorter window
    of the reference or a sparser sampling) whose error in tau/sigma stays within the
    statistical uncertainty of the paper's setting at 95 %: its measured difference from the
    reference and its own standard error together, sqrt(diff^2 + se^2), at most twice the
    reference's standard error (so a noisy setting cannot pass by a lucky mean); the
    paper_equivalent profile's setting (within the bound in every case) and its error; and the
    measured error of the quick profile's candidate `quick` (default: the recommended one, else
    the first quick profile's), over its seeds.

    Parameters
    ----------
    df : DataFrame
        The compared rows.
    design : Design
    quick : str or None

    Returns
    -------
    DataFrame
        One row per case: reference, reference_se, paper_equivalent and its error,
        profile_paper_equivalent, the quick setting's seeds and errors.
    """
    qt = quick_table(df, design)
    quick = quick or recommend_quick(qt, design) or design.quick_first
    pe_all = paper_equivalent_all_cases(df)
    out = []
    for case, g in df.groupby("case"):
        ref_se = g["ref_se_mu_app"].iloc[0]
        pe = select_cheapest(equivalence_candidates(g), 2 * ref_se, error_col="rms_error_mu_app")
        q = qt[(qt.case == case) & (qt.candidate == quick)] if not qt.empty else qt
        q = q.iloc[0] if len(q) else None
        ref_row = g[g.setting == g["reference"].iloc[0]]
        out.append({"case": case, "reference": g["reference"].iloc[0], "reference_runs": int(g["ref_runs"].iloc[0]),
                    "reference_mu_app": g["ref_mu_app"].iloc[0], "reference_se": ref_se,
                    "reference_wall_s": ref_row["wall_s"].iloc[0] if len(ref_row) else math.nan,
                    "paper_equivalent": pe["setting"] if pe is not None else "none measured",
                    "paper_equivalent_error": pe["diff_mu_app"] if pe is not None else math.nan,
                    "paper_equivalent_wall_s": pe["wall_s"] if pe is not None else math.nan,
                    "profile_paper_equivalent": pe_all or "none measured",
                    "profile_paper_equivalent_error": (g[g.setting == pe_all]["diff_mu_app"].iloc[0]
                                                       if pe_all else math.nan),
                    "quick_setting": quick,
                    "quick_seeds": q["seeds"] if q is not None else 0,
                    "quick_error": q["bias"] if q is not None else math.nan,
                    "quick_error_se": q["bias_se"] if q is not None else math.nan,
                    "quick_rel_error": q["rel_bias"] if q is not None else math.nan,
                    "quick_rms_error": q["rms_error"] if q is not None else math.nan,
                    "quick_wall_s": q["wall_s"] if q is not None else math.nan})
    return as_frame(out)


@dataclasses.dataclass
class Tables:
    """The frontier study's tables (tables()): what frontier.md shows and the CSVs keep.

    Attributes
    ----------
    every : DataFrame
        Every measured setting, compared with its case's reference or not (frontier.csv).
    measured, pending : DataFrame
        The rows compared with their case's reference; those awaiting it.
    recommended, quick, mu_i, rate, provisional : DataFrame
        recommend(), quick_table() (with the columns recommended and profile),
        mu_i_table() or its committed version, rate_table(), provisional_table().
    best, current : str or None
        The recommended quick candidate (None while too few seeds); the quick profile's own.
    """
    every: pd.DataFrame
    measured: pd.DataFrame
    pending: pd.DataFrame
    recommended: pd.DataFrame
    quick: pd.DataFrame
    mu_i: pd.DataFrame
    rate: pd.DataFrame
    provisional: pd.DataFrame
    best: object
    current: object


def tables(every, current, design, mu_i=None):
    """The study's tables from the compared table `every` (compare()).

    Parameters
    ----------
    every : DataFrame
        Every measured setting; a row without a reference (column reference NaN) is pending.
    current : str or None
        The quick profile's candidate (marked in the quick table, and in recommend()).
    design : Design
    mu_i : callable or None
        mu_i(measured) -> the internal-friction table; default mu_i_table(measured, {}).

    Returns
    -------
    Tables
    """
    measured, pending = every[every.reference.notna()], every[every.reference.isna()]
    qt = quick_table(measured, design)
    best = recommend_quick(qt, design)
    if not qt.empty:
        qt = qt.assign(recommended=qt.candidate == best, profile=qt.candidate == current)
    return Tables(every=every, measured=measured, pending=pending,
                  recommended=recommend(measured, design, quick=current), quick=qt,
                  mu_i=mu_i(measured) if mu_i else mu_i_table(measured, {}, design),
                  rate=rate_table(every, design), provisional=provisional_table(every, design),
                  best=best, current=current)


def provenance_text(stamp, results, n_fresh, reference_seeds, committed=None):
    """The page's provenance sentence.

    Parameters
    ----------
    stamp : str
        When the analysis ran (UTC).
    results : str
        The folder of this machine's runs; n_fresh of them are complete.
    n_fresh : int
    reference_seeds : sequence of int
        The reference's other seeds (named fin_seed<k>).
    committed : dict or None
        Rows taken from the committed tables: n, cases, where (a path), when (their dates).

    Returns
    -------
    str
        One paragraph; its first words "Measured by studies/frontier.py" mark it as the
        stamp line (the byte-for-byte test of the committed page skips it).
    """
    return ("Measured by studies/frontier.py on this machine (2 vCPU, YADE 2023.02a, two runs at a time), %s,"
            " from %d complete runs in %s%s.  Reference per case: the finest setting that exists (column"
            " reference), the mean of its realizations (ref_runs: the run and its other seeds measured, %s);"
            " ref_se_mu_app, the bound's unit, is the uncertainty of one run of it, the larger of the"
            " realizations' sd and their mean block SE (the block SE while there is one).  estimated_wall_s:"
            " what studies/profiles.py estimates from its default throughput; frontier.csv also gives each"
            " row's source, measured_utc and git_revision." %
            (stamp, n_fresh, results,
             "; %d runs of cases %s from the committed tables (%s, measured %s), not rerun" % (
                 committed["n"], ", ".join(committed["cases"]), committed["where"], committed["when"])
             if committed else "", ", ".join("fin_seed%d" % k for k in reference_seeds)))


def page(t, design, provenance, progress, costs):
    """frontier.md: provenance, progress, the measured and recommended settings, the quick
    candidates, the two-point mu_i, the shear rate, the provisional cases and the profiles'
    cost, each section with the sentence that says how to read it.

    Parameters
    ----------
    t : Tables
    design : Design
    provenance : str
        provenance_text()'s paragraph.
    progress, costs : list of str
        The study's progress lines; one line per profile on its cost.

    Returns
    -------
    str
        The page's Markdown.
    """
    md = ["# Error against run time", "", provenance, "",
          "## Progress of the study", ""] + list(progress)
    if not t.pending.empty:
        md += ["", "Measured, awaiting their case's reference run (not compared yet; frontier.csv keeps them):", "",
               table_markdown(t.pending, ["case", "setting", "kind", "N", "dt_frac", "mu_app", "mu_app_se",
                                          "tau_dkn", "tau_dkn_se", "wall_s", "measured_utc"])]
    md += ["", "A case enters the tables below once one of its reference runs (%s, the finest first) is"
           " complete." % ", ".join(design.reference_order), "",
           "## Measured settings", "", table_markdown(t.measured, list(design.table_cols)), "",
           "## Recommended settings", "", table_markdown(t.recommended, list(t.recommended.columns)), "",
           "Criterion: paper-equivalent = the cheapest setting with sqrt(diff^2 + se^2) <= 2 se_ref in tau/sigma;"
           " the profile's (profile_paper_equivalent) is the cheapest within that bound in every case."
           "  The quick_* columns are the quick profile's own setting (%s), run and compared as a whole." % t.current,
           "", "## Quick-profile candidates", "",
           "Settings of at most the first quick profile's work per run, %d seeds each, against the finest"
           " reference; rms_error = the rms difference of a single run from the reference.  Recommended (least"
           " worst-case rms_error over the cases where every candidate has 2 seeds or more): **%s**; the quick"
           " profile is %s." % (len(design.quick_seeds), t.best or "not yet (too few seeds measured)", t.current), "",
           table_markdown(t.quick, list(t.quick.columns)) if not t.quick.empty else "No candidate measured yet.", "",
           "## Internal friction mu_i (%s)" % "+".join(design.mu_i_pair), ""]
    pair = design.mu_i_pair
    md += ([("Slope of the two-point yield locus tau against sigma through cases %s (phi %s), per setting both"
             " cases have; SE by the delta method within each run (granshear_analysis.stats.slope_two_series)."
             % (" and ".join(pair), " and ".join("%.2f" % design.cases[c]["phi"] for c in pair))), "",
            table_markdown(t.mu_i, list(t.mu_i.columns))] if not t.mu_i.empty else
           ["Not measured yet: needs the same reference setting in both cases %s." % " and ".join(pair)])
    md += [""] + rate_lines(t.rate, design)
    md += ([""] + provisional_lines(t.provisional, t.measured, design)) if not t.provisional.empty else []
    md += ["", "## What the profiles cost on this machine (make cost)", ""] + list(costs) + [""]
    return "\n".join(md)
