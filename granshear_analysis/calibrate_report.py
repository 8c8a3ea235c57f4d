"""The calibrate command's inputs and outputs: the targets from a shear-cell file, the
simulated series from a committed run table, the page, the map, the next runs.

* targets(path, material, which, granules)  mu_i (+- SE) of the material's steady locus and
                                            the bulk solid fractions rho_bulk/rho_eff and
                                            rho_tap/rho_eff (+- SE) where Table 1 gives them
* simulations(runs_path, law)               runtable.column with the critical phi, one law
* run(args)                                 the command (CalibrationError / InputError refuse)
"""
import datetime
import hashlib
import json
import math
import os
import platform

import numpy as np
import pandas as pd

from . import calibrate as cal, results, runtable, sheartest, shearcell_io as io
from .files import write_atomic, write_csv


def _sha(path):
    if not os.path.isfile(path):
        return None
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def targets(path, material, which="steady", granules=None):
    """The calibration's targets for one material: the steady mu_i of its shear-cell tests
    (sheartest.analyse; SE = SD over replicates / sqrt(n)) and its bulk and tapped solid
    fractions rho / rho_eff (the paper's Table 1).

    Parameters
    ----------
    path : str
        Shear points (shearcell_io.read_input).
    material : str
    which : {'steady', 'incipient'}
    granules : str or None
        The Table 1 name, if it differs from the material's.

    Returns
    -------
    dict
        mu_i: (value, se, how), phi: {'bulk': (v, se), 'tap': (v, se)}, source.

    Raises
    ------
    CalibrationError
        An RST results table, or a material the file lacks.
    """
    data = io.read_input(path)
    if data.kind != "points":
        raise cal.CalibrationError("%s: calibrate needs shear points (a yield locus), not an RST results table" % path)
    mats = sorted(data.table.material.unique())
    if material not in mats:
        raise cal.CalibrationError("--material %r: not in %s (it has %s)" % (material, path, ", ".join(mats)))
    res, _ = sheartest.analyse(data.table[data.table.material == material])
    r = res[res.which == which]
    if r.empty:
        raise cal.CalibrationError("%s: no %s shear stresses for %s" % (path, which, material))
    n = len(r)
    se = float(r.mu_i.std(ddof=1) / math.sqrt(n)) if n > 1 else float(r.se_mu_i.iloc[0])
    how = "the SD over %d replicates / sqrt(%d)" % (n, n) if n > 1 else "the fit's SE (one replicate)"
    out = {"mu_i": (float(r.mu_i.mean()), se, how), "phi": {}, "source": data.source or [path]}
    if granules and os.path.exists(granules):
        g = pd.read_csv(granules, comment="#")
        g = g[g.material == material]
        if len(g):
            g = g.iloc[0]
            for kind in ("bulk", "tap"):
                v = g["rho_%s_g_cm3" % kind] / g.rho_eff_g_cm3
                rel = math.hypot(g["rho_%s_sd" % kind] / g["rho_%s_g_cm3" % kind], g.rho_eff_sd / g.rho_eff_g_cm3)
                out["phi"][kind] = (float(v), float(max(v * rel, 1e-4)))
    return out


def local_rows(folder, held):
    """The run-table rows of the complete result files in `folder` that the table does not
    hold (a machine's own runs not yet committed).

    Parameters
    ----------
    folder : str
    held : set of str
        The keys the committed table has.

    Returns
    -------
    DataFrame
        Tidy rows (runtable.flatten).
    """
    rows = [runtable.flatten(runtable.run_row(r, key)) for key, r in results.complete(folder)
            if key not in held]
    return pd.DataFrame(rows)


def simulations(runs_path, law="cohfrict", local=None):
    """The simulated series of one law: runtable.column of the run table's rows (with the
    complete local results of `local` it lacks), and the critical phi of each series by the
    campaign report's points (phi_c_se: the bootstrap's robust SD).

    Parameters
    ----------
    runs_path : str
        A run table.
    law : str
    local : str or None
        A results folder of this machine.

    Returns
    -------
    (DataFrame, DataFrame)
        The series (mu_i, mu_i_se, phi_c, phi_c_se, ...) and the rows used.
    """
    from .campaign_report import as_points
    from .simulation import critical_phi
    rows = runtable.read(runs_path)
    if local:
        extra = local_rows(local, runtable.held_keys(rows))
        rows = pd.concat([rows, extra], ignore_index=True) if len(extra) else rows
    if not len(rows):
        raise cal.CalibrationError("%s holds no runs yet" % runs_path)
    rows = rows[rows.contact_law == law]
    col = runtable.column(rows)
    if not len(col):
        raise cal.CalibrationError("%s: no series of law %s with 3 or more phi yet (series need their phi before "
                                   "a surrogate can use them)" % (runs_path, law))
    crit = critical_phi(as_points(rows), n_boot=2000)
    crit = crit.drop(columns=["phi_c_se"]).rename(columns={"phi_c_boot_sd": "phi_c_se"})
    crit = crit[["mu_s", "mu_r", "phi_c", "phi_c_se"]]
    col = col.merge(crit, on=["mu_s", "mu_r"], how="left")
    return cal.series_table(col, rows), rows


def run(a):
    """The calibrate command: targets, simulations, surrogates, posterior, the answer and the
    next runs, written to a.out (calibration.json, calibration_map.png, next_runs.csv).

    Parameters
    ----------
    a : argparse.Namespace

    Returns
    -------
    list of str
        The lines to print.

    Raises
    ------
    CalibrationError
    """
    t = targets(a.data, a.material, a.which, a.granules)
    col, rows = simulations(a.runs, a.law, a.local)
    results = {}
    answers = [("mu_i alone", None)] + [("mu_i and the %s solid fraction" % k, v) for k, v in sorted(t["phi"].items())]
    for name, phi in answers:
        results[name] = cal.calibrate(col, t["mu_i"][:2], phi, k=a.k)
    os.makedirs(a.out, exist_ok=True)
    first = results["mu_i alone"]
    z, near, m = first["reach_mu_i"]
    lines = ["target mu_i %.3f +- %.3f (%s; %s, %s locus)" % (t["mu_i"][0], t["mu_i"][1], t["mu_i"][2], a.material,
                                                              a.which),
             "simulated series: %d (law %s, %s), N %s, dt tc/%s, window %s, gamma*t to %s" % (
                 len(col), a.law, ", ".join("(%g, %g)" % xy for xy in zip(col.mu_s, col.mu_r)),
                 "/".join("%d" % v for v in sorted(rows.N.unique())),
                 "/".join("%g" % (1 / v) for v in sorted(rows.dt_frac.unique())),
                 "/".join(sorted(rows.main_window.unique())), "/".join("%g" % v for v in sorted(rows.strain_end.unique()))),
             "surrogate leave-one-series-out: rms error %.4f, rms z %.2f" % first["loo_mu_i"],
             "regime of the series: inertial number %.2g-%.2g, sigma d/kn %.2g-%.2g (the shear cell is quasi-static at"
             " a few kPa; only %s 1/s simulated, so a rate dependence of the answer cannot be checked here)" % (
                 rows.inertial_number.min(), rows.inertial_number.max(), rows.sigma_dkn.min(), rows.sigma_dkn.max(),
                 "/".join("%g" % g for g in sorted(rows.gamma.unique())))]
    if z > 2:
        lines.append("OUT OF REACH: no (mu_s, mu_r) in the simulated box reaches mu_i %.3f; the nearest, (%.2f, %.2f),"
                     " gives %.3f, %.1f combined SE away. The paper proposes non-spherical particles (more shape"
                     " parameters) for such materials." % (t["mu_i"][0], near[0], near[1], m, z))
    for name, r in results.items():
        e = r.get("extent", r["extent_mu_i"])
        lines.append("%s: best (mu_s, mu_r) = (%.2f, %.3f); 95 %% region mu_s %.2f-%.2f, mu_r %.3f-%.3f (%.0f %% of the"
                     " box)%s" % (name, r["best"][0], r["best"][1], e["mu_s"][0], e["mu_s"][1], e["mu_r"][0],
                                  e["mu_r"][1], 100 * e["area_share"],
                                  "; %.0f %% of the mu_i-alone region" % (100 * r["narrowing"]) if "narrowing" in r
                                  else " (one target: a curve of solutions, not a point)"))
        if "phi_note" in r:
            lines.append("  " + r["phi_note"])
    nxt = pd.DataFrame(first["next"], columns=["mu_s", "mu_r"]).round({"mu_s": 2, "mu_r": 3})
    write_csv(nxt, os.path.join(a.out, "next_runs.csv"))
    lines.append("next runs (largest posterior-weighted surrogate variance): " +
                 ", ".join("(%.2f, %.3f)" % xy for xy in zip(nxt.mu_s, nxt.mu_r)) +
                 "; `make calibrate-runs` writes them as a study table at the same setting, with their cost")
    _figure(first, col, t, os.path.join(a.out, "calibration_map.png"), a)
    record = {"inputs": {"data": {"path": a.data, "sha256_16": _sha(a.data if os.path.isfile(a.data) else
                                                                   os.path.join(a.data, "points.csv")),
                                  "source": t["source"]},
                         "runs": {"path": a.runs, "sha256_16": _sha(a.runs), "rows": len(rows),
                                  "local_results": a.local},
                         "granules": a.granules, "material": a.material, "which": a.which, "law": a.law},
              "derived_data": any("DERIVED" in s for s in t["source"]),
              "targets": {"mu_i": t["mu_i"], "phi": t["phi"]},
              "series": col.to_dict(orient="records"),
              "answers": {n: {"best": r["best"], "extent": r.get("extent", r["extent_mu_i"]),
                              "narrowing": r.get("narrowing")} for n, r in results.items()},
              "loo_mu_i": first["loo_mu_i"], "reach_mu_i": first["reach_mu_i"], "next_runs": first["next"],
              "versions": {"python": platform.python_version(), "numpy": np.__version__, "pandas": pd.__version__},
              "written_utc": datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%M:%SZ"), "lines": lines}
    write_atomic(os.path.join(a.out, "calibration.json"), json.dumps(record, indent=1, default=float))
    if record["derived_data"]:
        lines.insert(0, "NOTE: the target data are DERIVED from published fits, not measured (%s)" % t["source"][0])
    return lines


def _figure(r, col, t, path, a):
    from . import plots
    plots.calibration_map(r["points"], r["shape"], r["post"], r["region"], r["gp_mu_i"], col, t["mu_i"], path,
                          "Calibration of %s (%s locus) against %s, law %s." % (a.material, a.which,
                                                                               os.path.basename(a.runs), a.law))
