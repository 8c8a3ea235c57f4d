"""The committed run table: one summary row per complete run, enough to redo any analysis
once the result files are gone.

* run_row(result)          the row of one complete result file (a dict)
* read(path)               the table as a tidy DataFrame, one row per run (empty if none)
* append(path, rows, ...)  add rows atomically; deduplicated by key; a row whose parameters
                           differ from its design line is refused
* collect(folder, path, design)   the complete result files of a folder into the table
* local_throughput(folder) this machine's shear throughput from the result files there
* committed_throughput(rows, cpu) a CPU model's throughput from the committed rows
* column(rows)             per series the yield locus tau = tau_0 + mu_i sigma over phi,
                           seeds at one phi averaged first (series_points), SE(mu_i)
                           propagated from the points (locus_fit), the point uncertainties
                           scaled by the seed scatter (scatter_factors)

The file is JSON lines (one run a line), sorted by key.  Each row holds the parameters
with the seed, per window (windows_for: the main one from window_start to the run's end, and
the two sub-windows 3-6 and 6 to the end) the means of tau, sigma, p, tau/sigma and tau_zy with
their block SE (stats.block_se) and autocorrelation SE (stats.iat_se), the covariance of
the means of tau and sigma (stats.mean_cov), the mean contact and kinetic stress tensors,
Z, the overlap, the inertial number, the cost with this machine's throughput and CPU, the
provenance (YADE version, git revision, dirty or not, measured_utc), and the block means
of every BLOCK_STRAIN of strain (all tensor components, Z, overlap).
"""
import json
import math
import os

import numpy as np
import pandas as pd

from . import results
from .files import write_atomic
from .stats import block_se, iat_se, mean_corr, mean_cov, ratio_se

FORMAT = "granshear-runrow/1"
SPLIT_STRAIN = 6.0        # where a run's two non-overlapping sub-windows meet


def windows_for(start, end, split=SPLIT_STRAIN):
    """The windows of a run averaged from `start` to `end`: the main one, then the two
    sub-windows that do not overlap, (start, split) and (split, end).

    Parameters
    ----------
    start, end : float
        gamma*t of the main window (window_start, window_end).
    split : float
        Where the sub-windows meet; the main window's middle where it is not inside it.

    Returns
    -------
    tuple of (float, float)
        ((3, 12), (3, 6), (6, 12)) for the campaign's runs to 12; ((3, 8), (3, 6), (6, 8)) for
        its rolling stages' runs to 8.
    """
    split = split if start < split < end else 0.5 * (start + end)
    return (start, end), (start, split), (split, end)


WINDOWS = windows_for(3.0, 12.0)
MAIN_WINDOW = "3-12"
SUB_WINDOWS = ("_early", "_late")   # flatten's suffixes: the sub-window from the main's start, the one to its end
BLOCK_STRAIN = 0.25
TENSOR = ("s_xx", "s_xy", "s_xz", "s_yx", "s_yy", "s_yz", "s_zx", "s_zy", "s_zz")
KINETIC = ("k_xx", "k_yy", "k_zz", "k_xy", "k_xz", "k_yz")
BLOCK_COLUMNS = TENSOR + KINETIC + ("Z", "overlap_mean_d")          # and q6 where the run sampled it
# the parameters a design line and a row must agree on (all but run control)
PARAM_KEYS = ("mu_s", "mu_r", "phi", "gamma", "N", "dt_frac", "strain_end", "sample_strain", "seed",
              "contact_law", "rolling_law", "pack_rate", "pack_v_rms", "stiffness_scale", "kr_scale", "polydispersity",
              "tangential_spring")
# parameters added since the first rows: the value they had
PARAM_DEFAULTS = {"kr_scale": 1.0, "polydispersity": 0.0, "tangential_spring": "truncate"}


SERIES = ["mu_s", "mu_r", "gamma", "contact_law"]      # contact_law: the series' model (series_law)
REFERENCE_ROLLING = ("own_spin", "own_spin_literal")    # readings of eq. 5 that make series of their own


def series_law(params, scene_law=None):
    """The model a run's series is of, the tidy table's contact_law: the contact law, or the
    LAMMPS scene's model (scene_law), joined by the rolling law where that is a reference
    reading of eq. 5 ("cohfrict+own_spin", "lammps_paper+own_spin": the same contact law,
    another torque), and by "keep" where the tangential spring keeps its stretch on sliding
    ("lammps_paper+keep").

    Parameters
    ----------
    params : dict
        The run's parameters (contact_law, rolling_law).
    scene_law : str or None
        The law the scene reports where it is not the parameter's (LAMMPS: "lammps_paper").

    Returns
    -------
    str
    """
    rolling = params.get("rolling_law")
    return ((scene_law or params["contact_law"]) + ("+" + rolling if rolling in REFERENCE_ROLLING else "")
            + ("+keep" if params.get("tangential_spring") == "keep" else ""))


def mu_r0_law(law):
    """The series law of the same model at mu_r 0: `law` (series_law's label) without its
    reference reading of eq. 5 ("lammps_paper+own_spin+keep" -> "lammps_paper+keep"; at
    mu_r 0 the torque is zero and the runs are the contact law's own).

    Returns
    -------
    str
    """
    return "+".join(part for part in law.split("+") if part not in REFERENCE_ROLLING)


def record_law(record):
    """series_law of a result file or a run table row (both have scene, params, contact).

    Returns
    -------
    str
    """
    return series_law(record["params"], record["contact"]["law"] if record.get("scene") == "lammps_shear" else None)


def cost_law(params, scene_law=None):
    """The key a run's speed is known by: its series_law, joined by "rolling" where mu_r > 0
    runs the default elastic-plastic rolling spring (a rolling law not in REFERENCE_ROLLING):
    in LAMMPS the rolling spring costs 1.2-1.5 x a step of the same cell without it (make
    bench-lammps), so the two cannot share a rate (the phi at which a mu_r > 0 cell jams is
    phi_slowdown's, by class).

    Parameters
    ----------
    params : dict
        The run's parameters (contact_law, rolling_law, mu_r).
    scene_law : str or None
        As series_law's.

    Returns
    -------
    str
    """
    spring = float(params.get("mu_r") or 0.0) > 0 and params.get("rolling_law") not in REFERENCE_ROLLING
    return series_law(params, scene_law) + ("+rolling" if spring else "")


def _cost_laws(rows):
    """cost_law of every row of a tidy table (its contact_law is already the series')."""
    mu_r = rows["mu_r"].fillna(0.0) if "mu_r" in rows else pd.Series(0.0, index=rows.index)
    rolling = rows["rolling_law"] if "rolling_law" in rows else pd.Series("none", index=rows.index)
    return rows.contact_law + np.where((mu_r > 0) & ~rolling.isin(REFERENCE_ROLLING), "+rolling", "")


class RunTableError(ValueError):
    """A row refused: its parameters differ from the design line its key names."""


def _g(x, digits=7):
    """A float cut to `digits` significant digits (the table stays small); NaN as None."""
    x = float(x)
    return None if not math.isfinite(x) else float("%.*g" % (digits, x))


def window_name(w):
    """The name of a window of strain, '3-12' for (3, 12).

    Parameters
    ----------
    w : (float, float)

    Returns
    -------
    str
    """
    return "%g-%g" % w


def window_bounds(name):
    """The window of strain a name says, (3.0, 12.0) for '3-12' (window_name's inverse).

    Parameters
    ----------
    name : str

    Returns
    -------
    (float, float)
    """
    start, end = name.split("-")
    return float(start), float(end)


def _stats(x):
    se, _ = block_se(x)
    se_iat, tau = iat_se(x)
    return {"mean": _g(np.mean(x)), "se": _g(se), "se_iat": _g(se_iat), "tau_int": _g(tau, 4)}


def window_stats(series, w):
    """The means and SEs of one window of a run's series (compression positive: tau = -s_yz,
    sigma = s_zz, p = tr(s)/3, mu_app = <tau>/<sigma>).

    Parameters
    ----------
    series : dict
        The result file's series.
    w : (float, float)
        The window [w0, w1] of gamma*t.

    Returns
    -------
    dict
        Per quantity its mean, block SE and autocorrelation SE, and cov(<tau>, <sigma>).
    """
    strain = np.asarray(series["strain"], dtype=float)
    sel = (strain >= w[0] - 1e-12) & (strain <= w[1] + 1e-12)
    col = {c: np.asarray(series[c], dtype=float)[sel] for c in TENSOR + KINETIC + ("Z", "overlap_mean_d")}
    tau, sig = -col["s_yz"], col["s_zz"]
    p = (col["s_xx"] + col["s_yy"] + col["s_zz"]) / 3.0
    mu = ratio_se(tau, sig)
    return {"n_samples": int(sel.sum()), "tau_Pa": _stats(tau), "sigma_Pa": _stats(sig), "p_Pa": _stats(p),
            "tau_zy_Pa": _stats(-col["s_zy"]),
            "mu_app": {"mean": _g(mu["mean"]), "se": _g(mu["se"]),
                       "se_iat": _g(iat_se((tau - mu["mean"] * sig) / np.mean(sig))[0])},
            "cov_tau_sigma_Pa2": _g(mean_cov(tau, sig)),
            "stress_Pa": {c: _g(np.mean(col[c])) for c in TENSOR},
            "kinetic_Pa": {c: _g(np.mean(col[c])) for c in KINETIC},
            "Z": _g(np.mean(col["Z"])), "overlap_mean_d": _g(np.mean(col["overlap_mean_d"])),
            "q6": _g(np.nanmean(np.asarray(series["q6"], dtype=float)[sel])) if "q6" in series and
            np.isfinite(np.asarray(series["q6"], dtype=float)[sel]).any() else None}


def block_means(series, every=BLOCK_STRAIN):
    """The means of BLOCK_COLUMNS over consecutive blocks of strain [k every, (k+1) every).

    Parameters
    ----------
    series : dict
    every : float
        The block length in gamma*t.

    Returns
    -------
    dict
        {column: [block means]}, with strain_from and n (samples) per block.
    """
    strain = np.asarray(series["strain"], dtype=float)
    k = np.floor(strain / every + 1e-9).astype(int)
    cols = BLOCK_COLUMNS + (("q6",) if "q6" in series else ())
    out = {"strain_from": [], "n": []}
    out.update({c: [] for c in cols})
    for b in range(int(k.max()) + 1 if k.size else 0):
        sel = k == b
        if not sel.any():
            continue
        out["strain_from"].append(_g(b * every))
        out["n"].append(int(sel.sum()))
        for c in cols:
            out[c].append(_g(np.mean(np.asarray(series[c], dtype=float)[sel]), 6))
    return out


def run_row(result, key, windows=None):
    """The run-table row of one complete result file: the trajectory parameters with the seed,
    each window's values (window_stats; the main window the first of `windows`), the mean
    contact and kinetic tensors, structure, cost and provenance, and the block means.

    Parameters
    ----------
    result : dict
        A loaded granshear-result/1 file.
    key : str
        The row's key (the run's name).
    windows : tuple of (float, float) or None
        None: the line's own, windows_for(window_start, window_end).

    Returns
    -------
    dict
    """
    if result.get("status") != "complete":
        raise RunTableError("%s: status %r, not complete" % (key, result.get("status")))
    p, d, prov, cost = result["params"], result["derived"], result["provenance"], result["cost"]
    series = result["series"]
    windows = windows or windows_for(float(p["window_start"]), float(p["window_end"]))
    win = {window_name(w): window_stats(series, w) for w in windows}
    main = win[window_name(windows[0])]
    sigma = main["sigma_Pa"]["mean"]
    rev = prov.get("git_revision", "unknown")
    last = (prov.get("resumed") or [{}])[-1]
    return {"format": FORMAT, "key": key, "scene": result["scene"],
            "params": {k: p.get(k, PARAM_DEFAULTS.get(k)) for k in PARAM_KEYS},
            "windows": win, "main_window": window_name(windows[0]),
            "inertial_number": _g(p["gamma"] * d["d_m"] / math.sqrt(sigma / d["density_kg_m3"])) if sigma > 0 else None,
            "sigma_dkn": _g(sigma * d["d_m"] / d["kn_target_N_m"]),
            "phi_end": _g(d.get("phi_end", math.nan)),
            "structure_end": _g(result.get("structure", {}).get("end", math.nan)),
            "contact": {"law": result["contact"]["law"], "rolling_law": results.rolling_law(result),
                        "pair_version": result["contact"].get("pair_version"),
                        "deviation_from_paper": result["contact"].get("deviation_from_paper")},
            "cost": {"wall_s": _g(cost.get("wall_s", math.nan)), "particle_steps": cost.get("particle_steps"),
                     "shear_particle_steps_per_s": _g(cost.get("shear_particle_steps_per_s", math.nan), 4),
                     "segments": 1 + len(prov.get("resumed") or []),
                     "host": last.get("host", prov.get("host")),
                     "cpu_model": last.get("cpu_model", prov.get("cpu_model", "unknown"))},
            "provenance": {"yade_version": prov.get("yade_version"), "git_revision": rev.replace("+dirty", ""),
                           "dirty": rev.endswith("+dirty"), "measured_utc": prov.get("written_utc")},
            "blocks": block_means(series)}


BLOCK_WINDOWS = ((3.0, 8.0), (8.0, 12.0), (3.0, 12.0))   # recomputed from the blocks: a shorter run's trade


def _blocks_in(strain_from, start, end):
    """Which blocks (their first gamma*t, each BLOCK_STRAIN long) lie within [start, end]."""
    return (strain_from >= start - 1e-9) & (strain_from + BLOCK_STRAIN <= end + 1e-9)


NORMAL_STRESS = ("s_zz", "p")     # the readings of sigma: the normal stress on the shear plane, tr(s)/3


_STAT_PREFIXES = ("tau_", "sigma_", "p_", "mu_app", "cov_tau")     # flatten's window statistics


def _check_normal(normal):
    """Refuse a reading of sigma that is not one of NORMAL_STRESS."""
    if normal not in NORMAL_STRESS:
        raise ValueError("normal: %r is not one of %s" % (normal, ", ".join(NORMAL_STRESS)))


def _normal_blocks(b, normal):
    """The blocks' normal stress under one reading: s_zz, or p = (s_xx + s_yy + s_zz)/3."""
    _check_normal(normal)
    if normal == "s_zz":
        return np.asarray(b["s_zz"], dtype=float)
    return sum(np.asarray(b[c], dtype=float) for c in ("s_xx", "s_yy", "s_zz")) / 3.0


def block_window(row, start, end, normal="s_zz"):
    """One run's tau = -s_yz and sigma over [start, end] of gamma*t from its committed block
    means (every 0.25 of strain, BLOCK_STRAIN), weighted by their sample counts; sigma is
    s_zz (the project's reading) or p = tr(s)/3 (`normal`, NORMAL_STRESS).  The SEs from the
    block means' integrated autocorrelation (iat_se); the covariance of the two means their
    correlation (mean_corr) times those SEs; tau/sigma's SE by the delta method over the
    blocks (ratio_se).  The grain is coarse, so these are floors like a run's own SE.

    Returns
    -------
    dict
        tau_Pa, sigma_Pa, tau_se_Pa, sigma_se_Pa, cov_tau_sigma_Pa2, mu_app, mu_app_se,
        n_blocks (NaN values and n_blocks 0 where the run has no block inside the window).
    """
    b = row.get("blocks") or {}
    inside = _blocks_in(np.asarray(b.get("strain_from", []), dtype=float), start, end)
    if inside.sum() < 2:
        return dict(tau_Pa=math.nan, sigma_Pa=math.nan, tau_se_Pa=math.nan, sigma_se_Pa=math.nan,
                    cov_tau_sigma_Pa2=math.nan, mu_app=math.nan, mu_app_se=math.nan, n_blocks=int(inside.sum()))
    tau = -np.asarray(b["s_yz"], dtype=float)[inside]
    sigma = _normal_blocks(b, normal)[inside]
    w = np.asarray(b["n"], dtype=float)[inside]
    t, s = float(tau @ w / w.sum()), float(sigma @ w / w.sum())
    se_t, se_s = iat_se(tau)[0], iat_se(sigma)[0]
    return dict(tau_Pa=t, sigma_Pa=s, tau_se_Pa=se_t, sigma_se_Pa=se_s,
                cov_tau_sigma_Pa2=mean_corr(tau, sigma) * se_t * se_s, mu_app=t / s,
                mu_app_se=ratio_se(tau, sigma)["se"], n_blocks=int(inside.sum()))


def _own_window(flat, tau, sigma, normal):
    """A row's own main-window statistics under a reading of sigma (reading_rows): s_zz as the
    row has them; p with the row's own SEs of p and, as the row has no covariance of tau and
    p, the blocks' correlation of the two means (mean_corr of the block series) times those
    SEs; tau/p's SE by the delta method.  The SEs are the larger of block and autocorrelation
    SE, as series_points takes them."""
    if normal == "s_zz":
        return {k: flat[k] for k in ("tau_Pa", "sigma_Pa", "tau_se_Pa", "tau_se_iat_Pa", "sigma_se_Pa",
                                     "sigma_se_iat_Pa", "cov_tau_sigma_Pa2", "mu_app", "mu_app_se", "mu_app_se_iat")}
    t, p = flat["tau_Pa"], flat["p_Pa"]
    st, sp = max(flat["tau_se_Pa"], flat["tau_se_iat_Pa"]), max(flat["p_se_Pa"], flat["p_se_iat_Pa"])
    cov = mean_corr(tau, sigma) * st * sp
    ratio_se_ = abs(t / p) * math.sqrt(max((st / t) ** 2 + (sp / p) ** 2 - 2 * cov / (t * p), 0.0))
    return dict(tau_Pa=t, sigma_Pa=p, tau_se_Pa=flat["tau_se_Pa"], tau_se_iat_Pa=flat["tau_se_iat_Pa"],
                sigma_se_Pa=flat["p_se_Pa"], sigma_se_iat_Pa=flat["p_se_iat_Pa"], cov_tau_sigma_Pa2=cov,
                mu_app=t / p, mu_app_se=ratio_se_, mu_app_se_iat=ratio_se_)


def reading_rows(rows, normal, window=None):
    """The run table read with sigma as one of NORMAL_STRESS, so that runtable.column fits the
    locus tau = tau_0 + mu_i sigma under that reading with the campaign's propagation (seed
    scatter, covariance) and no rerun.  Over a row's own main window (`window` None or that
    window) the row's own statistics: under s_zz exactly the campaign's; under p its own
    means and SEs of p, with the covariance of tau and p from the blocks' correlation
    (_own_window).  Over another window, every statistic from the committed blocks
    (block_window, a coarser grain).  The sub-windows are left out.

    Parameters
    ----------
    rows : list of dict
        Run table rows (read_rows).
    normal : str
        "s_zz" or "p".
    window : (float, float) or None
        gamma*t from, to; None: each row's main window.

    Returns
    -------
    DataFrame
        flatten's parameter, cost and provenance columns with tau_Pa, sigma_Pa, their SEs,
        cov_tau_sigma_Pa2, mu_app and its SEs under the reading, and normal_stress; rows
        without blocks in the window are dropped.
    """
    _check_normal(normal)
    out = []
    for row in rows:
        own = window_bounds(row.get("main_window", MAIN_WINDOW))
        bounds = window or own
        flat = flatten(row)
        rec = {k: v for k, v in flat.items() if not k.startswith(_STAT_PREFIXES)}
        if tuple(bounds) == tuple(own):
            b = row.get("blocks") or {}
            inside = _blocks_in(np.asarray(b.get("strain_from", []), dtype=float), *own)
            if inside.sum() < 2:
                continue
            rec.update(_own_window(flat, -np.asarray(b["s_yz"], dtype=float)[inside],
                                   _normal_blocks(b, normal)[inside], normal))
        else:
            bw = block_window(row, *bounds, normal=normal)
            if not math.isfinite(bw["sigma_Pa"]):          # no blocks in the window
                continue
            for q in ("tau", "sigma"):
                rec[q + "_Pa"] = bw[q + "_Pa"]
                rec[q + "_se_Pa"] = rec[q + "_se_iat_Pa"] = bw[q + "_se_Pa"]
            rec["cov_tau_sigma_Pa2"] = bw["cov_tau_sigma_Pa2"]
            rec["mu_app"], rec["mu_app_se"] = bw["mu_app"], bw["mu_app_se"]
            rec["mu_app_se_iat"] = bw["mu_app_se"]
        rec["normal_stress"] = normal
        out.append(rec)
    return pd.DataFrame(out)


def block_drift(row, column, start, end):
    """The change of one block column over [start, end] of gamma*t: the sample-weighted mean
    of its blocks in the second half minus that of the first half (NaN without two blocks
    in each half or without the column).  For q6 it says whether order grows under shear.

    Parameters
    ----------
    row : dict
        A run table row (its blocks).
    column : str
        A BLOCK_COLUMNS name, e.g. "q6".
    start, end : float
        The window's gamma*t.

    Returns
    -------
    float
    """
    b = row.get("blocks") or {}
    if column not in b:
        return math.nan
    s = np.asarray(b.get("strain_from", []), dtype=float)
    v = np.asarray(b[column], dtype=float)
    w = np.asarray(b["n"], dtype=float)
    mid = 0.5 * (start + end)
    halves = [_blocks_in(s, a, z) & np.isfinite(v) for a, z in ((start, mid), (mid, end))]
    if min(h.sum() for h in halves) < 2:
        return math.nan
    first, second = (float(v[h] @ w[h] / w[h].sum()) for h in halves)
    return second - first


SLIP_DROP = 0.08     # a slip: a block's tau/sigma this far below its run's median (block_fluctuation)


def block_fluctuation(row, drop=SLIP_DROP):
    """How tau/sigma = -s_yz / s_zz fluctuates from block to block (each BLOCK_STRAIN of
    strain) over a run's main window: the robust SD of the block values,

        rsd = 1.4826 median |q_k - median q|,

    and the share of blocks that slip, q_k < median q - `drop`.  In the jammed runs at mu_r 0
    rsd is about 0.01, so a slip of 0.08 is 8 of those: the intermittent failures that make
    a series' seeds scatter beyond their runs' own SEs.

    Parameters
    ----------
    row : dict
        A run table row (its blocks and main_window).
    drop : float

    Returns
    -------
    (float, float)
        rsd and the slip share; NaN without 4 blocks in the window.
    """
    b = row.get("blocks") or {}
    inside = _blocks_in(np.asarray(b.get("strain_from", []), dtype=float),
                        *window_bounds(row.get("main_window", MAIN_WINDOW)))
    if inside.sum() < 4:
        return math.nan, math.nan
    q = -np.asarray(b["s_yz"], dtype=float)[inside] / np.asarray(b["s_zz"], dtype=float)[inside]
    med = float(np.median(q))
    return 1.4826 * float(np.median(np.abs(q - med))), float(np.mean(q < med - drop))


def read_rows(path):
    """The rows of a run table as dicts.

    Parameters
    ----------
    path : str
        A JSON-lines run table.

    Returns
    -------
    list of dict
        Empty if the file does not exist.
    """
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return rows_of_text(f.read())


def rows_of_text(text):
    """The rows of a run table's text (JSON lines) as dicts, as read_rows gives a file's.

    Parameters
    ----------
    text : str

    Returns
    -------
    list of dict
    """
    return [json.loads(line) for line in text.splitlines() if line.strip()]


def flatten(row):
    """The tidy columns of one row: the parameters, the main window's values and the two
    sub-windows' (SUB_WINDOWS: _early, the one from the main window's start, _late, the one to
    its end: 3-6 and 6-12 of a run to 12, 6-8 of one to 8), the block windows', cost and provenance.

    Parameters
    ----------
    row : dict

    Returns
    -------
    dict
    """
    out = {"key": row["key"], "scene": row["scene"]}
    out.update(row["params"])
    out["contact_law"] = record_law(row)
    main = row.get("main_window", MAIN_WINDOW)
    out["main_window"] = main
    main_from, main_to = window_bounds(main)
    for name, w in row["windows"].items():
        start, end = window_bounds(name)
        suffix = "" if name == main else SUB_WINDOWS[0] if start == main_from else SUB_WINDOWS[1] if end == main_to \
            else "_w" + name.replace("-", "_")
        for q in ("tau_Pa", "sigma_Pa", "p_Pa", "tau_zy_Pa", "mu_app"):
            unit = q[q.find("_Pa"):] if q.endswith("_Pa") else ""
            base = q[: len(q) - len(unit)]
            out[q + suffix] = w[q]["mean"]
            out[base + "_se" + unit + suffix] = w[q]["se"]
            out[base + "_se_iat" + unit + suffix] = w[q]["se_iat"]
        out["cov_tau_sigma_Pa2" + suffix] = w["cov_tau_sigma_Pa2"]
        if suffix == "":
            for c, v in w["stress_Pa"].items():
                out[c + "_Pa"] = v
            for c, v in w["kinetic_Pa"].items():
                out[c + "_Pa"] = v
            out["Z"], out["overlap_mean_d"], out["q6"] = w["Z"], w["overlap_mean_d"], w.get("q6")
            out["q6_drift"] = block_drift(row, "q6", *window_bounds(main))
            out["block_rsd"], out["slip_share"] = block_fluctuation(row)
    for ws, we in BLOCK_WINDOWS:
        suffix = "_b%g_%g" % (ws, we)
        bw = block_window(row, ws, we)
        for q in ("tau", "sigma"):
            out[q + "_Pa" + suffix] = bw[q + "_Pa"]
            out[q + "_se_Pa" + suffix] = out[q + "_se_iat_Pa" + suffix] = bw[q + "_se_Pa"]
        out["cov_tau_sigma_Pa2" + suffix] = bw["cov_tau_sigma_Pa2"]
    for k in ("inertial_number", "sigma_dkn", "phi_end", "structure_end"):
        out[k] = row.get(k)
    out.update({"wall_s": row["cost"]["wall_s"], "particle_steps": row["cost"]["particle_steps"],
                "particle_steps_per_s": row["cost"]["shear_particle_steps_per_s"],
                "cpu_model": row["cost"]["cpu_model"], "segments": row["cost"].get("segments", 1)})
    out.update(row["provenance"])
    out["law_deviation"] = row["contact"].get("deviation_from_paper")
    out["pair_version"] = row["contact"].get("pair_version")
    return out


def read(path):
    """The run table as a tidy table.

    Parameters
    ----------
    path : str

    Returns
    -------
    DataFrame
        One row per run (flatten), or an empty one.
    """
    rows = read_rows(path)
    return pd.DataFrame([flatten(r) for r in rows]) if rows else pd.DataFrame()


def held_keys(rows):
    """The keys of the runs a table holds.

    Parameters
    ----------
    rows : DataFrame
        read()'s table (empty where the file is missing or empty).

    Returns
    -------
    set of str
    """
    return set(rows.key) if len(rows) else set()


LONGER_HOLDS = ("strain_end",)      # a row's value above its line's is not a mismatch (check_row)


def check_row(row, design):
    """Refuse a row whose parameters differ from the design line of its key; a run sheared
    further than its line (strain_end, LONGER_HOLDS) is not refused: it holds the line's window
    and more (the rolling stages' lines were shortened to gamma*t 8 after their first runs to 12).

    Parameters
    ----------
    row : dict
    design : dict
        {key: validated params}; a key not in it is refused too.

    Returns
    -------
    None

    Raises
    ------
    RunTableError
        Naming the key and the parameters that differ.
    """
    if row["key"] not in design:
        raise RunTableError("%s: not a line of the campaign's design" % row["key"])
    have = {k: row["params"].get(k, PARAM_DEFAULTS.get(k)) for k in PARAM_KEYS}
    want = {k: design[row["key"]].get(k, PARAM_DEFAULTS.get(k)) for k in PARAM_KEYS}
    diff = [(k, have[k], want[k]) for k in PARAM_KEYS
            if have[k] != want[k] and not (k in LONGER_HOLDS and have[k] > want[k])]
    if diff:
        raise RunTableError("%s: made with other parameters than its design line (%s)" % (
            row["key"], ", ".join("%s %r, the design %r" % d for d in diff)))


def append(path, new_rows, design=None):
    """Add rows to the table at `path` atomically (a temporary file renamed over it), sorted
    by key.  A key the table holds already is kept as it is (a committed row is never
    replaced).  Returns the keys added.  Raises RunTableError, writing nothing, if any row
    differs from its design line."""
    if design is not None:
        for r in new_rows:
            check_row(r, design)
    rows = {r["key"]: r for r in read_rows(path)}
    added = []
    for r in new_rows:
        if r["key"] not in rows:
            rows[r["key"]] = r
            added.append(r["key"])
    if not added:
        return []
    write_atomic(path, "".join(json.dumps(rows[k], sort_keys=True, separators=(",", ":")) + "\n"
                               for k in sorted(rows)), mode=0o644)
    return added


def collect(folder, path, design, windows=None, defect=None):
    """Append to the run table the rows of the complete runs of `folder` that it lacks and the
    design holds (written atomically; a held row is never replaced), but for those `defect`
    names a defect of (a law since found wrong: its runs stay in results/, out of the table).

    Parameters
    ----------
    folder : str
        Result files.
    path : str
        The run table.
    design : dict
        {key: validated params}; a run whose parameters differ from its line is refused.
    windows : tuple of (float, float) or None
        None: each run's own (run_row).
    defect : callable or None
        defect(result) -> str or None: why a result may not make a row.

    Returns
    -------
    list of str
        The keys added.

    Raises
    ------
    RunTableError
    """
    held = {r["key"] for r in read_rows(path)}
    new = [run_row(r, key, windows) for key, r in results.complete(folder)
           if key not in held and key in design and not (defect and defect(r))]
    return append(path, new, design)


def local_throughput(folder, slowdown=None):
    """This machine's throughput from the complete runs of a folder.

    Parameters
    ----------
    folder : str
    slowdown : dict or None
        phi_slowdown's factors: each run's rate is then taken times the factor at its phi
        (slowdown_at), the rate of a typical run of its law, whatever phi the runs here had.

    Returns
    -------
    dict
        {law: median shear particle-steps/s}.
    """
    seen = {}
    for _, r in results.complete(folder):
        rate = r.get("cost", {}).get("shear_particle_steps_per_s")
        if rate:
            law = cost_law(r["params"], r["contact"]["law"] if r.get("scene") == "lammps_shear" else None)
            f = slowdown_at(slowdown, r["params"]["phi"], r["params"].get("mu_r"), r["params"].get("mu_s")) \
                if slowdown else 1.0
            seen.setdefault(law, []).append(rate * f)
    return {law: float(np.median(v)) for law, v in seen.items()}


def wall_overhead(rows):
    """How much longer a whole run takes than its steps at its shear throughput, by cost law:
    the packing and the set-up, which the shear rate does not count,

        overhead(law) = median over the law's one-segment rows of wall_s x rate / particle_steps

    (rate the shear particle-steps/s).  The LAMMPS scene packs in YADE with the packing law and,
    for the own-spin reading, its torque stepped in Python: its tc/50 lines take 1.15-1.27 x
    their steps at the shear rate, its tc/15 lines about 1.05 x, YADE's about 1.0 x.  A resumed
    run (more than one segment) is left out: its wall_s is not one run's.

    Parameters
    ----------
    rows : DataFrame
        read()'s table (contact_law, mu_r, rolling_law, wall_s, particle_steps,
        particle_steps_per_s, segments).

    Returns
    -------
    dict
        {cost law: overhead >= 1}; empty without rows.
    """
    if rows is None or not len(rows) or "wall_s" not in rows:
        return {}
    r = rows.dropna(subset=["wall_s", "particle_steps", "particle_steps_per_s"])
    if "segments" in r:
        r = r[r.segments.fillna(1) == 1]
    r = r[(r.particle_steps > 0) & (r.particle_steps_per_s > 0)]
    if not len(r):
        return {}
    ratio = r.wall_s * r.particle_steps_per_s / r.particle_steps
    return {law: max(1.0, float(v)) for law, v in ratio.groupby(_cost_laws(r)).median().items()}


def committed_throughput(rows, cpu_model, slowdown=None):
    """The throughput of a typical run of each law from the committed rows made on one CPU
    model: what a new machine (an empty results/) knows of its own speed before it has run.

        rate(law) = median over the law's rows on cpu_model of rate x f(phi),

    f the phi_slowdown factor at each row's phi, mu_r and mu_s (slowdown_at), as in local_throughput.  Where
    a law's rows name the version of their engine's code (pair_version: build/lmp_granshear's
    pair, made faster at version 2), only the rows of its latest version count.  A law with no
    row on cpu_model takes its rate on each other model m that shares a law with this one,
    scaled by this model's speed against m:

        rate(law) = median over m of rate_m(law) x s_m,
        s_m = median over the (law, phi) both have of rate(law, phi) / rate_m(law, phi)

    (the rates' medians at one phi as they are: f's shape, fitted over every law and machine,
    need not hold for a few rows; where they share no phi, the typical runs' ratio), so that a
    machine whose first rows are of one law does not cost the others at the defaults.

    Parameters
    ----------
    rows : DataFrame
        read()'s table (columns contact_law, phi, cpu_model, particle_steps_per_s).
    cpu_model : str
        As the rows name it (harness.cpu_model).
    slowdown : dict or None
        phi_slowdown's factors; None takes each rate as it is.

    Returns
    -------
    dict
        {law: particle-steps/s}; empty where no row was made on cpu_model.  Rows that name
        the model only ("AMD EPYC", before the family and model numbers were recorded) stand
        in while no row names it in full.
    """
    if rows is None or not len(rows):
        return {}
    rows = rows.dropna(subset=["particle_steps_per_s"])
    model = cpu_model if (rows.cpu_model == cpu_model).any() else cpu_model.split(" (family")[0]

    def rates(r):
        """({law: a typical run's rate}, {(law, phi): the median rate at phi as it is})"""
        key = _cost_laws(r)
        if "pair_version" in r:
            latest = r.groupby(key).pair_version.transform("max")
            keep = latest.isna() | (r.pair_version == latest)
            r, key = r[keep], key[keep]
        mu_r = r["mu_r"] if "mu_r" in r else pd.Series(0.0, index=r.index)
        mu_s = r["mu_s"] if "mu_s" in r else pd.Series(None, index=r.index, dtype=float)
        f = pd.Series([slowdown_at(slowdown, phi, m, ms) for phi, m, ms in zip(r.phi, mu_r, mu_s)], index=r.index,
                      dtype=float) if slowdown else 1.0
        typical = (r.particle_steps_per_s * f).groupby(key).median()
        at_phi = r.particle_steps_per_s.groupby([key, r.phi.round(4)]).median()
        return {law: float(v) for law, v in typical.items()}, {k: float(v) for k, v in at_phi.items()}

    here, here_at = rates(rows[rows.cpu_model == model])
    scaled = {}
    for _, r in rows[rows.cpu_model != model].groupby("cpu_model"):
        theirs, theirs_at = rates(r)
        pairs = [(here_at[k], theirs_at[k]) for k in here_at if k in theirs_at] or \
                [(here[law], theirs[law]) for law in theirs if law in here]
        if pairs:
            speed = float(np.median([a / b for a, b in pairs]))
            for law in set(theirs) - set(here):
                scaled.setdefault(law, []).append(theirs[law] * speed)
    return dict(here, **{law: float(np.median(v)) for law, v in scaled.items()})


SLOWDOWN_CLASSES = ("mu_r 0", "mu_r > 0")


def slowdown_class(mu_r):
    """The class of runs that share a shape of slowdown over phi (phi_slowdown): with rolling
    resistance the cell jams at a lower phi, so that its runs have about as many contacts at
    phi 0.57 as at 0.60 (LAMMPS, mu_s 0.5: coordination 4.5 and 5.0 at mu_r 0.1, 1.1 and 5.2
    at mu_r 0) and cost about the same.

    Returns
    -------
    str
        One of SLOWDOWN_CLASSES.
    """
    mu_r = float(mu_r or 0.0)
    return SLOWDOWN_CLASSES[1] if mu_r > 0 else SLOWDOWN_CLASSES[0]


def phi_slowdown(rows, iterations=20):
    """How much longer a run at each phi takes than a typical run, from the committed rows.

    The rate of a row is modelled as base(law, CPU model) / f(class, phi), law its cost_law,
    class its slowdown_class: one shape f over phi for every law of a class (the slowdown is
    the contacts': a jammed cell has about twice the contacts of a flowing one and runs
    several times slower, and mu_r > 0 jams the cell below the phi where mu_r 0 does), one
    base rate per law and machine (so that machines of different speed, and laws measured at
    different phi, do not mix).  Fitted by alternating medians,

        base = median over the (law, CPU, class) rows of rate f(class, phi),
        f(class, phi) = median over the class's rows at phi of base / rate,

    each class's f normalised to a median of 1 over its phi measured.  An estimate is then
    work f(class, phi) / base, base from local_throughput(folder, slowdown) or a benchmark.
    Where a class has rows at more than one mu_s, each mu_s has its own factors too, at the phi
    it has rows at (the same base, the same normalisation):

        f(class, mu_s, phi) = median over the class's rows at (mu_s, phi) of base / rate,

    since the cell jams at a phi that falls with the friction: at mu_s 0.1 and mu_r 0.1 the
    runs at phi 0.56-0.58 flow and took a third of the class's time there (LAMMPS, stage 7).

    Parameters
    ----------
    rows : DataFrame
        read()'s table (columns contact_law, phi, cpu_model, particle_steps_per_s; mu_r, 0
        where missing).
    iterations : int

    Returns
    -------
    dict
        {class: {phi: f}} for the classes with rows, and {mu_s_shape_key(class, mu_s): {phi:
        f}} where a class has rows at several mu_s; slowdown_at() looks a run up.
    """
    if rows is None or not len(rows):
        return {}
    r = rows.dropna(subset=["contact_law", "phi", "cpu_model", "particle_steps_per_s"])
    if r.empty:
        return {}
    mu_r = r["mu_r"] if "mu_r" in r else pd.Series(0.0, index=r.index)
    r = r.assign(phi=r.phi.round(4), klass=[slowdown_class(m) for m in mu_r.fillna(0.0)])
    rate, keys, at = r.particle_steps_per_s, [_cost_laws(r), r.cpu_model, r.klass], [r.klass, r.phi]
    f = pd.Series(1.0, index=r.index)
    for _ in range(iterations):
        base = (rate * f).groupby(keys).transform("median")
        f = (base / rate).groupby(at).transform("median")
    f_at = f.groupby(at).first()
    out = {}
    for (klass, phi), v in f_at.items():
        out.setdefault(klass, {})[float(phi)] = float(v)
    norm = {k: float(np.median(list(shape.values()))) for k, shape in out.items()}
    out = {k: {phi: v / norm[k] for phi, v in shape.items()} for k, shape in out.items()}
    if "mu_s" in r and r.mu_s.notna().all():
        base = (rate * f).groupby(keys).transform("median")
        r = r.assign(mu_s=r.mu_s.round(4))
        several = r.groupby("klass").mu_s.nunique()
        for (klass, mu_s, phi), v in (base / rate).groupby([r.klass, r.mu_s, r.phi]).median().items():
            if several[klass] > 1:
                out.setdefault(mu_s_shape_key(klass, mu_s), {})[float(phi)] = float(v) / norm[klass]
    return out


def mu_s_shape_key(klass, mu_s):
    """phi_slowdown's key of one mu_s's factors in a class: "mu_r > 0 at mu_s 0.1"."""
    return "%s at mu_s %g" % (klass, float(mu_s))


def slowdown_at(slowdown, phi, mu_r=0.0, mu_s=None, reach=0.015):
    """The factor of phi_slowdown at `phi` for a run of `mu_r` and `mu_s`: its mu_s's own
    factor at that phi where the rows have one, else its slowdown_class's shape (the same for
    every law of the class): that phi's, else the nearest phi's within `reach`, else 1 (1 too
    where the class has no rows).

    Parameters
    ----------
    slowdown : dict
        phi_slowdown's factors.
    phi, mu_r : float
    mu_s : float or None
        None: the class's shape only.
    reach : float

    Returns
    -------
    float
    """
    slowdown, klass, phi = slowdown or {}, slowdown_class(mu_r), round(float(phi), 4)
    own = slowdown.get(mu_s_shape_key(klass, mu_s), {}) if mu_s is not None and math.isfinite(float(mu_s)) else {}
    if phi in own:
        return own[phi]
    shape = slowdown.get(klass, {})
    near = min(shape, key=lambda f: abs(f - phi), default=None)
    return shape[near] if near is not None and abs(near - phi) <= reach + 1e-9 else 1.0


def locus_gradient(x, y):
    """The OLS slope b = Sxy/Sxx of y = a + b x and its gradient: db/dy_i = (x_i - <x>)/Sxx,
    db/dx_i = ((y_i - <y>) - 2 b (x_i - <x>))/Sxx.  Returns (b, a, db/dx, db/dy)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    dx, dy = x - x.mean(), y - y.mean()
    sxx = float(dx @ dx)
    b = float(dx @ dy) / sxx
    return b, float(y.mean() - b * x.mean()), (dy - 2.0 * b * dx) / sxx, dx / sxx


def locus_fit(sigma, tau, var_sigma, var_tau, cov):
    """The yield locus tau = tau_0 + mu_i sigma through the points (sigma_i, tau_i), an OLS
    line with an intercept (the paper's Table 5), with SE(mu_i) propagated from each point's
    2x2 covariance (var_sigma_i, var_tau_i, cov_i) through the slope's gradient (locus_gradient):
        var(mu_i) = sum_i g_i^T C_i g_i,  g_i = (d mu_i/d sigma_i, d mu_i/d tau_i).
    Also the residual SE of the slope (what the scatter about the line says) and the chi^2
    of the residuals against the propagated point variances (about n - 2 for a straight locus).
    Returns {'mu_i', 'mu_i_se', 'tau0_Pa', 'mu_i_se_resid', 'r2', 'chi2', 'n'}."""
    from .stats import ols
    sigma, tau = np.asarray(sigma, float), np.asarray(tau, float)
    b, a, gx, gy = locus_gradient(sigma, tau)
    var = float(np.sum(gx ** 2 * np.asarray(var_sigma) + gy ** 2 * np.asarray(var_tau) + 2 * gx * gy * np.asarray(cov)))
    resid = tau - a - b * sigma
    var_r = np.asarray(var_tau) + b ** 2 * np.asarray(var_sigma) - 2 * b * np.asarray(cov)
    f = ols(sigma, tau)
    return {"mu_i": b, "mu_i_se": math.sqrt(var), "tau0_Pa": a, "mu_i_se_resid": f["se_b"], "r2": f["r2"],
            "chi2": float(np.sum(resid ** 2 / var_r)), "n": int(sigma.size)}


def runs_to_target(points, target, max_new=200):
    """The runs a locus needs, and where, for SE(mu_i) <= target at its measured scatter: one
    run at a time to the phi whose point, with one more seed, lowers the propagated SE the
    most (locus_fit; a point of n seeds has n / (n + 1) of its variances and covariance with
    one more).  Greedy, so near the fewest runs: the ends of the sigma range carry the slope.

    Parameters
    ----------
    points : DataFrame
        series_points' (phi, n_seeds, sigma_Pa, tau_Pa, var_sigma, var_tau, cov_Pa2).
    target : float
    max_new : int
        Stop there even if the target is not met.

    Returns
    -------
    (dict, float)
        {phi: new runs} (phi with none left out) and the SE they are predicted to give.
    """
    pt = points.reset_index(drop=True).copy()
    n = pt.n_seeds.astype(float).to_numpy()

    def se(q):
        return locus_fit(q.sigma_Pa, q.tau_Pa, q.var_sigma, q.var_tau, q.cov_Pa2)["mu_i_se"]
    cur, added = se(pt), {}
    while cur > target and sum(added.values()) < max_new:
        trials = []
        for j in range(len(pt)):
            q = pt.copy()
            q.loc[j, ["var_sigma", "var_tau", "cov_Pa2"]] *= n[j] / (n[j] + 1)
            trials.append((se(q), j, q))
        cur, j, pt = min(trials, key=lambda t: t[0])
        n[j] += 1
        added[float(pt.phi[j])] = added.get(float(pt.phi[j]), 0) + 1
    return dict(sorted(added.items())), cur


def series_rows(rows, key):
    """The rows of one series: those whose SERIES columns equal `key` (in SERIES' order).

    Returns
    -------
    DataFrame
    """
    return rows[np.all([rows[c] == v for c, v in zip(SERIES, key)], axis=0)]


def more_runs(g, k2_tau, k2_sigma, target, max_new=200):
    """runs_to_target of one series: its rows `g` as points (series_points, its scatter
    factors from column or scatter_factors).

    Parameters
    ----------
    g : DataFrame
        One series' rows.
    k2_tau, k2_sigma : float
    target : float
    max_new : int

    Returns
    -------
    (dict, float)
        {phi: new runs} and the SE they are predicted to give.
    """
    return runs_to_target(series_points(g, k2_tau, k2_sigma), target, max_new)


def scatter_factor(g, series=None):
    """The seed scatter over the runs' own SEs, pooled over the phi of `g` that have two or more
    seeds:

        k^2 = sum (n - 1) s^2 / sum (n - 1) <se^2>,

    s the sample SD over seeds and se a run's own SE (the larger of block and autocorrelation
    SE); the runs of one point are those of one series and phi.  The same of tau/sigma,
    k_ratio^2, is a floor under both: tau and sigma fluctuate together within a run (their
    covariance is propagated), but from seed to seed they may not, and the ratio then scatters
    more than tau's and sigma's own factors say (scaling both variances and their covariance
    by at least k_ratio^2 scales the ratio's variance by at least that).

    Parameters
    ----------
    g : DataFrame
        Run-table rows (read).
    series : list of str or None
        The columns that name a series within g.

    Returns
    -------
    (float, float, int)
        k_tau^2, k_sigma^2 and the degrees of freedom; NaN with dof 0 where no point has a
        replicate.
    """
    num_t = num_s = den_t = den_s = num_r = den_r = 0.0
    dof = 0
    for _, h in g.groupby((series or SERIES) + ["phi"]):
        n = len(h)
        if n < 2:
            continue
        num_t += (n - 1) * float(np.var(h.tau_Pa, ddof=1))
        num_s += (n - 1) * float(np.var(h.sigma_Pa, ddof=1))
        den_t += (n - 1) * float(np.mean(run_se(h, "tau") ** 2))
        den_s += (n - 1) * float(np.mean(run_se(h, "sigma") ** 2))
        num_r += (n - 1) * float(np.var(h.mu_app, ddof=1))
        den_r += (n - 1) * float(np.mean(np.maximum(h.mu_app_se, h.mu_app_se_iat).to_numpy(float) ** 2))
        dof += n - 1
    if not dof:
        return math.nan, math.nan, 0
    k_ratio = num_r / den_r
    return max(num_t / den_t, k_ratio), max(num_s / den_s, k_ratio), dof


def run_se(h, q):
    """A run's own SE of tau or sigma: the larger of its block and autocorrelation SE.

    Parameters
    ----------
    h : DataFrame or Series
        Run-table rows.
    q : str
        'tau' or 'sigma' (with a window suffix).

    Returns
    -------
    ndarray or float
    """
    return np.maximum(h[q + "_se_Pa"].to_numpy(float), h[q + "_se_iat_Pa"].to_numpy(float))


POOL_BY = ["mu_r", "contact_law"]


def scatter_factors(rows, series=SERIES, pool_by=POOL_BY):
    """The scatter factor of each series: its own scatter_factor where it has replicates
    ('series'), else that of all series of the same `pool_by` values ('pooled'; by default the
    same mu_r and law), else 1 ('none'); never below 1, since a run's own SE is a floor.

    Parameters
    ----------
    rows : DataFrame
    series, pool_by : list of str

    Returns
    -------
    dict
        {series key: (k2_tau, k2_sigma, dof, source)}.
    """
    pooled = {key if isinstance(key, tuple) else (key,): scatter_factor(g, series)
              for key, g in rows.groupby(pool_by if len(pool_by) > 1 else pool_by[0])}
    out = {}
    for key, g in rows.groupby(series if len(series) > 1 else series[0], sort=True):
        key = key if isinstance(key, tuple) else (key,)
        kt, ks, dof = scatter_factor(g, series)
        source = "series"
        if not dof:
            kt, ks, dof = pooled[tuple(g[c].iloc[0] for c in pool_by)]
            source = "pooled" if dof else "none"
        out[key] = ((1.0, 1.0) if not dof else (max(1.0, kt), max(1.0, ks))) + (dof, source)
    return out


def series_points(g, k2_tau, k2_sigma, suffix=""):
    """The points of one series' locus: per phi the mean of its seeds' tau and sigma, with the
    covariance of those means, each run's own SEs scaled by the scatter factors and divided by
    the number of seeds; the covariance held to a correlation of at most 1 (the SEs are the
    larger of two estimators, the covariance the autocorrelation one's).

    Parameters
    ----------
    g : DataFrame
        The series' rows.
    k2_tau, k2_sigma : float
        scatter_factors's factors.
    suffix : str
        A sub-window's column suffix ('' for the main window).

    Returns
    -------
    DataFrame
        phi, n_seeds, sigma_Pa, tau_Pa, var_sigma, var_tau, cov_Pa2 (Pa^2).
    """
    pts = []
    for phi, h in g.groupby("phi"):
        n = len(h)
        st = np.maximum(h["tau_se_Pa" + suffix], h["tau_se_iat_Pa" + suffix]).to_numpy(float)
        ss = np.maximum(h["sigma_se_Pa" + suffix], h["sigma_se_iat_Pa" + suffix]).to_numpy(float)
        vs, vt = k2_sigma * float(np.mean(ss ** 2)) / n, k2_tau * float(np.mean(st ** 2)) / n
        cov = math.sqrt(k2_tau * k2_sigma) * float(np.nanmean(h["cov_tau_sigma_Pa2" + suffix].astype(float))) / n
        lim = math.sqrt(vs * vt)             # the SEs and the covariance come from different windows
        pts.append({"phi": phi, "n_seeds": n, "sigma_Pa": h["sigma_Pa" + suffix].mean(),
                    "tau_Pa": h["tau_Pa" + suffix].mean(), "var_sigma": vs, "var_tau": vt,
                    "cov_Pa2": min(max(cov, -lim), lim) if math.isfinite(cov) else 0.0})
    return pd.DataFrame(pts)


def column(rows, paper_rel_sd=None, series=SERIES, pool_by=POOL_BY):
    """Per series (mu_s, mu_r, gamma, contact_law) with 3 or more phi: the yield locus over
    the phi (locus_fit over series_points: seeds at one phi averaged first, each point's
    uncertainty its runs' own SE scaled by the seed scatter, scatter_factors).
    paper_rel_sd: {mu_r: r}, the relative SD r of one run's tau/sigma at the paper's setting
    (a float for every mu_r); gives mu_i_se_paper, the paper's own likely noise on its
    mu_i, one run per phi, each tau_i off by r tau_i at its sigma_i:
        SE_paper^2 = sum_i (d mu_i / d tau_i)^2 (r tau_i)^2.
    Returns one row per series: mu_i, mu_i_se, tau0_Pa, mu_i_se_resid, chi2, n, n_phi,
    n_runs, k2_tau, k2_sigma, scatter_dof, scatter_from, and the sub-windows' mu_i (SUB_WINDOWS:
    3-6, and 6 to each run's end) with their SEs."""
    if rows is None or not len(rows):
        return pd.DataFrame()
    factors = scatter_factors(rows, series, pool_by)
    out = []
    for key, g in rows.groupby(series if len(series) > 1 else series[0], sort=True):
        key = key if isinstance(key, tuple) else (key,)
        if g.phi.nunique() < 3:
            continue
        kt, ks, dof, source = factors[key]
        rec = dict(zip(series, key), n_phi=int(g.phi.nunique()), n_runs=len(g), k2_tau=kt, k2_sigma=ks,
                   scatter_dof=dof, scatter_from=source, phi_min=float(g.phi.min()), phi_max=float(g.phi.max()))
        for suffix in [""] + [w for w in SUB_WINDOWS if "tau_Pa" + w in g]:
            pt = series_points(g, kt, ks, suffix)
            f = locus_fit(pt.sigma_Pa, pt.tau_Pa, pt.var_sigma, pt.var_tau, pt.cov_Pa2)
            if suffix == "":
                rec.update(f)
                r = paper_rel_sd.get(g.mu_r.iloc[0]) if isinstance(paper_rel_sd, dict) else paper_rel_sd
                if r is not None:
                    _, _, _, gy = locus_gradient(pt.sigma_Pa, pt.tau_Pa)
                    rec["mu_i_se_paper"] = float(math.sqrt(np.sum((gy * r * pt.tau_Pa.to_numpy()) ** 2)))
            else:
                rec["mu_i" + suffix], rec["mu_i_se" + suffix] = f["mu_i"], f["mu_i_se"]
        out.append(rec)
    return pd.DataFrame(out)
