"""The page of a user's shear-cell test: tables (Markdown and CSV), the yield-locus figures
per material and level, the flow function, and one terminal line per material and level.

* prepare(path, ...)   read and analyse everything in memory (InputError or ValueError if
                       refused): nothing is written before this has passed
* write(prep, out)     the folder: index.md, CSVs, figures; returns the terminal lines
"""
import math
import os

import pandas as pd

from . import html, plots, sheartest, shearcell_io as io
from .files import write_atomic, write_csv


def _md(df, floatfmt=4):
    from .report import _md as md
    return md(df, floatfmt)


def read_compare(path, materials):
    """The published (or any) tables to compare with, matched by material name.

    Parameters
    ----------
    path : str
    materials : iterable of str
        The materials the data have.

    Returns
    -------
    DataFrame

    Raises
    ------
    InputError
        Naming a material of the file that the data do not have, or a missing file.
    """
    if not os.path.isfile(path):
        raise io.InputError("--compare %s: no such file" % path)
    try:
        t = pd.read_csv(path, comment="#")
    except Exception as exc:                 # pandas' parser errors have no common base
        raise io.InputError("--compare %s: not a CSV table (%s)" % (path, exc))
    for c in ("material", "table", "mu_i"):
        if c not in t.columns:
            raise io.InputError("--compare %s: missing column %s (has %s)" % (path, c, ", ".join(t.columns)))
    unknown = sorted(set(t.material.astype(str)) - set(materials))
    if unknown:
        raise io.InputError("--compare %s: material(s) %s not in the data (the data have %s)"
                            % (path, ", ".join(unknown), ", ".join(sorted(materials))))
    return t


def prepare(path, fmt="auto", columns=None, units=None, prorating="efce", fallback="end-point", compare=None):
    """Everything the page needs, computed before anything is written: the input read and
    checked, the loci, the summary and the RST check.

    Parameters
    ----------
    path : str
    fmt : {'auto', 'points', 'timeseries', 'rst'}
    columns, units : str or None
        --columns and --units.
    prorating : str
    fallback : {'end-point', 'raise'}
    compare : str or None
        A table to compare with (read_compare).

    Returns
    -------
    dict
        data, prorating, source, warnings, compare, and rst (an RST table) or results and
        summary (shear points).

    Raises
    ------
    InputError
    """
    data = io.read_input(path, fmt, columns, units)
    prep = {"data": data, "compare": None, "warnings": list(data.warnings), "prorating": prorating}
    source = "; ".join(data.source) if data.source else "user data from %s (the file states no source)" % data.path
    prep["source"] = source
    if data.kind == "rst":
        prep["rst"] = sheartest.rst_check(data.table)
        bad = prep["rst"][~prep["rst"].agrees]
        prep["warnings"] += ["%s:%d: %s: the instrument's values differ from their recomputation by more than 2 %%"
                             % (data.path, r.line, r.material) for r in bad.itertuples()]
        materials = set(data.table.material)
    else:
        res, warn = sheartest.analyse(data.table, prorating, fallback)
        prep.update(results=res, summary=sheartest.summary(res))
        prep["warnings"] += warn
        materials = set(data.table.material)
    if compare:
        prep["compare"] = read_compare(compare, materials)
    return prep


def terminal_lines(prep):
    """What the command prints: one line per material and level (and per RST row), then the
    warnings.

    Parameters
    ----------
    prep : dict
        prepare's.

    Returns
    -------
    list of str
    """
    out = []
    if prep["data"].kind == "rst":
        for r in prep["rst"].itertuples():
            out.append("%s line %d: sigma_pre %.3g kPa: sigma_1 %.3g, sigma_c %.3g kPa, ffc %.3g (%s); instrument %s"
                       % (r.material, r.line, r.sigma_pre, r.sigma_1, r.sigma_c, r.ffc, r.flow_class,
                          "agrees" if r.agrees else "DIFFERS"))
    else:
        for r in prep["summary"].itertuples():
            out.append("%s level %s %s (%d rep.): mu_i %.3f (phi_lin %.1f deg), tau_c %.3g kPa, sigma_1 %.3g kPa, "
                       "sigma_c %.3g kPa, ffc %s (%s)%s" % (
                           r.material, r.level, r.which, r.replicates, r.mu_i, r.phi_lin_deg, r.tau_c, r.sigma1,
                           r.sigma_c, "%.3g" % r.ffc if math.isfinite(r.ffc) else "inf", r.flow_class,
                           "; %d end-point fallback(s)" % r.fallbacks if r.fallbacks else ""))
    return out + ["warning: " + w for w in prep["warnings"]]


def write(prep, out):
    """The page (index.md, index.html), tables and figures of a shear-cell analysis.

    Parameters
    ----------
    prep : dict
        prepare's.
    out : str
        Made here (after everything was read and checked).

    Returns
    -------
    list of str
        The terminal lines.
    """
    os.makedirs(out, exist_ok=True)
    data, source = prep["data"], prep["source"]
    md = ["# Shear-cell test: %s" % os.path.basename(data.path), "", "Data: %s." % source, ""]
    figs = []
    if data.kind == "rst":
        t = prep["rst"]
        write_csv(t, os.path.join(out, "rst_check.csv"))
        md += ["## Ring-shear-tester results, recomputed (ASTM D6773)", "",
               "Each row recomputed from the instrument's own tau_c, phi_lin, sigma_pre and phi_sf (tau_pre = "
               "sigma_pre tan phi_sf): sigma_c (UYS circle), sigma_1 (MPS circle), phi_e, ffc, ffrho = ffc rho_b / "
               "1000 kg/m^3; `agrees`: every value within 2 % of the instrument's.", "", _md(t), ""]
        f = plots.flow_function(None, os.path.join(out, "flow_function.png"), source, rst=t)
        figs.append(("flow function", f))
    else:
        res, summ = prep["results"], prep["summary"]
        write_csv(res, os.path.join(out, "replicates.csv"))
        write_csv(summ, os.path.join(out, "summary.csv"))
        show = summ[["material", "level", "which", "replicates", "sigma_pre", "tau_c", "tau_c_sd", "tau_c_se_fit",
                     "mu_i", "mu_i_sd", "mu_i_se_fit", "phi_lin_deg", "phi_e_deg", "phi_sf_deg", "sigma_c",
                     "sigma_c_sd", "sigma_c_se_fit", "sigma1", "sigma1_sd", "sigma1_se_fit", "ffc", "ffc_sd_reps",
                     "ffc_se_fit", "flow_class", "fallbacks"]]
        md += ["## Yield loci per material and consolidation level (ASTM D7891 constructions)", "",
               "Stresses in kPa, angles in degrees. `_sd`: the SD over replicates; `_se_fit`: the fit's propagated "
               "SE of one test (the mean over replicates). `fallbacks`: replicates whose pre-shear point lies above "
               "the locus, where the MPS circle is tangent to the locus at sigma_pre and does not pass through the "
               "measured pre-shear point (the instrument convention; `--fallback raise` refuses them). Prorating: "
               "%s." % prep["prorating"], "", _md(show), ""]
        flagged = res[(res.mps_method != "tangent") | (res.cohesion_flag != "")]
        if len(flagged):
            md += ["Flagged replicates:", ""] + ["- %s level %s replicate %d (%s): %s" % (
                r.material, r.level, r.replicate, r.which, "; ".join(x for x in (
                    "end-point fallback" if r.mps_method != "tangent" else "", r.cohesion_flag) if x))
                for r in flagged.itertuples()] + [""]
        for (mat, lev, which), _ in res.groupby(["material", "level", "which"]):
            f = plots.shear_test_locus(res, data.table, mat, lev, which,
                                       os.path.join(out, "locus_%s_%s_%s.png" % (_safe(mat), _safe(lev), which)), source)
            figs.append(("%s level %s %s" % (mat, lev, which), f))
        f = plots.flow_function(summ, os.path.join(out, "flow_function.png"), source)
        figs.append(("flow function", f))
        if prep["compare"] is not None:
            c = prep["compare"]
            rows = []
            for r in summ.itertuples():
                tab = 2 if r.which == "incipient" else 3
                p = c[(c.material.astype(str) == r.material) & (c.table == tab)]
                if len(p):
                    rows.append({"material": r.material, "level": r.level, "which": r.which, "mu_i": r.mu_i,
                                 "mu_i_compare": p.mu_i.iloc[0], "tau_c": r.tau_c,
                                 "tau_c_compare": p.get("tau_c", pd.Series([math.nan])).iloc[0]})
            md += ["## Beside the comparison tables", "", _md(pd.DataFrame(rows)), ""]
    if prep["warnings"]:
        md += ["## Warnings", ""] + ["- " + w for w in prep["warnings"]] + [""]
    md += ["## Figures", ""] + ["![%s](%s)" % (n, os.path.basename(f)) for n, f in figs if f]
    write_atomic(os.path.join(out, "index.md"), "\n".join(md) + "\n")
    html.write_beside(os.path.join(out, "index.md"))
    return terminal_lines(prep)


def _safe(s):
    return "".join(ch if ch.isalnum() or ch in "-." else "_" for ch in str(s))
