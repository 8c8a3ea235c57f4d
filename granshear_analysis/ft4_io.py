"""Readers of FT4 shear-test files (schema: data/ft4/SCHEMA.md), with errors that name the
file, the line and the problem.  Stresses come back in kPa whatever the file used.

* read_points(path)      one row per shear point (the tidy table the analysis uses)
* read_timeseries(path)  raw per-step series -> the same tidy table, by extract_points
"""
import csv
import math

import pandas as pd

POINT_COLUMNS = ("material", "replicate", "point", "sigma_target", "sigma", "tau_incipient",
                 "tau_steady", "sigma_pre", "tau_pre")
SERIES_COLUMNS = ("material", "replicate", "step", "kind", "sigma_target", "time_s", "sigma", "tau")
TEXT = {"material", "kind"}
INTEGER = {"replicate", "point", "step"}
STEADY_FRACTION = 0.10          # the steady value is the mean of the last 10 % (sec. 2.2.2)


class FT4FormatError(ValueError):
    pass


def _read_rows(path, wanted):
    """Rows of a CSV with '#' comments as {base name: value}, stresses in kPa.

    A stress column may be named <name>_kPa or <name>_Pa; the base names in `wanted` that
    are not text or integers are stresses (or time_s)."""
    with open(path, newline="") as f:
        lines = [(k, line) for k, line in enumerate(f, 1) if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise FT4FormatError("%s: no header line" % path)
    hdr_no, hdr = lines[0]
    header = next(csv.reader([hdr]))
    header = [h.strip() for h in header]
    index, scale = {}, {}
    for j, h in enumerate(header):
        for base in wanted:
            if h == base:
                index[base], scale[base] = j, 1.0
            elif h == base + "_kPa":
                index[base], scale[base] = j, 1.0
            elif h == base + "_Pa":
                index[base], scale[base] = j, 1e-3
    missing = [w for w in wanted if w not in index]
    if missing:
        raise FT4FormatError("%s:%d: missing column(s) %s (stresses as <name>_kPa or <name>_Pa)"
                             % (path, hdr_no, ", ".join(missing)))
    rows = []
    for lineno, line in lines[1:]:
        vals = next(csv.reader([line]))
        if len(vals) != len(header):
            raise FT4FormatError("%s:%d: %d values for %d columns" % (path, lineno, len(vals), len(header)))
        row = {"_line": lineno}
        for base in wanted:
            txt = vals[index[base]].strip()
            if base in TEXT:
                if not txt:
                    raise FT4FormatError("%s:%d: column %s is empty" % (path, lineno, base))
                row[base] = txt
                continue
            if txt == "":
                row[base] = math.nan
                continue
            try:
                v = float(txt)
            except ValueError:
                raise FT4FormatError("%s:%d: column %s: %r is not a number" % (path, lineno, header[index[base]], txt))
            if base in INTEGER:
                if v != int(v):
                    raise FT4FormatError("%s:%d: column %s: %r is not an integer" % (path, lineno, base, txt))
                v = int(v)
            elif base != "time_s":
                v *= scale[base]
                if v < 0:
                    raise FT4FormatError("%s:%d: column %s: negative stress %s" % (path, lineno, header[index[base]], txt))
            row[base] = v
        rows.append(row)
    return rows


def _check_groups(df, path, min_points=3):
    for (mat, rep), g in df.groupby(["material", "replicate"]):
        if len(g) < min_points:
            raise FT4FormatError("%s:%d: material %s replicate %d has %d shear point(s); a yield"
                                 " locus needs at least %d" % (path, int(g["_line"].iloc[0]), mat, rep,
                                                               len(g), min_points))
        for col in ("sigma", "tau_incipient", "tau_steady"):
            bad = g[g[col].isna()]
            if len(bad):
                raise FT4FormatError("%s:%d: column %s is empty" % (path, int(bad["_line"].iloc[0]), col))
        for col in ("sigma_pre", "tau_pre"):
            bad = g[g[col].isna()]
            if len(bad):
                raise FT4FormatError("%s:%d: missing pre-shear (%s) before point %d of %s replicate %d"
                                     % (path, int(bad["_line"].iloc[0]), col, int(bad["point"].iloc[0]),
                                        mat, rep))


def read_points(path):
    """The tidy shear-point table of an FT4 points file, stresses in kPa (columns without
    unit suffix), one row per point, sorted by material, replicate and point."""
    df = pd.DataFrame(_read_rows(path, POINT_COLUMNS))
    if df.empty:
        raise FT4FormatError("%s: no data rows" % path)
    _check_groups(df, path)
    return df.sort_values(["material", "replicate", "point"]).reset_index(drop=True)


def extract_points(series, steady_fraction=STEADY_FRACTION):
    """Points from raw per-step series (a DataFrame with SERIES_COLUMNS).

    For each shear step: the incipient shear stress is the maximum of tau, the steady value
    the mean of the last `steady_fraction` of the step's samples, sigma the mean normal
    stress of the step.  The pre-shear values are the means of the last `steady_fraction` of
    the pre-shear step just before it."""
    out = []
    for (mat, rep), g in series.groupby(["material", "replicate"], sort=True):
        pre = None
        point = 0
        for step, s in g.groupby("step", sort=True):
            s = s.sort_values("time_s")
            tail = s.iloc[-max(1, int(math.ceil(steady_fraction * len(s)))):]
            kind = s["kind"].iloc[0]
            if kind == "preshear":
                pre = (tail["sigma"].mean(), tail["tau"].mean())
            elif kind == "shear":
                point += 1
                out.append({"material": mat, "replicate": rep, "point": point,
                            "sigma_target": s["sigma_target"].iloc[0], "sigma": s["sigma"].mean(),
                            "tau_incipient": s["tau"].max(), "tau_steady": tail["tau"].mean(),
                            "sigma_pre": pre[0] if pre else math.nan,
                            "tau_pre": pre[1] if pre else math.nan,
                            "_line": int(s["_line"].iloc[0])})
            else:
                raise FT4FormatError("line %d: kind %r, expected preshear or shear" % (int(s["_line"].iloc[0]), kind))
    return pd.DataFrame(out)


def read_timeseries(path, steady_fraction=STEADY_FRACTION):
    """Raw FT4 step series -> the tidy shear-point table (see extract_points)."""
    series = pd.DataFrame(_read_rows(path, SERIES_COLUMNS))
    if series.empty:
        raise FT4FormatError("%s: no data rows" % path)
    df = extract_points(series, steady_fraction)
    _check_groups(df, path)
    return df.sort_values(["material", "replicate", "point"]).reset_index(drop=True)
