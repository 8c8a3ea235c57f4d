"""A user's shear-cell data in: the tidy shear-point CSV (any column names, by a mapping),
the FT4-style raw step series, and a ring-shear-tester results table (RST-CONTROL style),
each checked in full before anything is analysed or written (data/ft4/SCHEMA.md).

* read_input(path, fmt='auto', columns=None, units=None)
      -> ShearData: kind 'points' (one row per shear point) or 'rst' (one row per test),
         the source lines the file states ('# source: ...'), and the warnings
* parse_columns('sigma=Normal Stress (kPa),tau_steady=Shear')   the --columns mapping

Every refusal is an InputError naming the file, the line and the column, and what is
allowed; stresses come back in kPa whatever the file used.
"""
import csv
import math
import os
import re
from dataclasses import dataclass, field

import pandas as pd

UNITS = {"kPa": 1.0, "Pa": 1e-3}
# field: (kind, required); kind 'text', 'int', 'stress', 'deg', 'number'
POINT_FIELDS = {"material": ("text", True), "level": ("text", False), "replicate": ("int", False),
                "point": ("int", False), "sigma_target": ("stress", False), "sigma": ("stress", True),
                "tau_incipient": ("stress", False), "tau_steady": ("stress", False), "tau": ("stress", False),
                "sigma_pre": ("stress", True), "tau_pre": ("stress", True)}
RST_FIELDS = {"material": ("text", False), "sigma_pre": ("stress", True), "sigma_1": ("stress", True),
              "sigma_c": ("stress", True), "ffc": ("number", True), "ffrho": ("number", False),
              "tau_c": ("stress", True), "rho_b": ("number", False), "phi_e": ("deg", True),
              "phi_lin": ("deg", True), "phi_sf": ("deg", True)}
SERIES_FIELDS = {"material": ("text", True), "replicate": ("int", True), "step": ("int", True),
                 "kind": ("text", True), "sigma_target": ("stress", True), "time_s": ("number", True),
                 "sigma": ("stress", True), "tau": ("stress", True)}
FORMATS = ("auto", "points", "timeseries", "rst")
MIN_POINTS = 3
STEADY_FRACTION = 0.10          # the steady value is the mean of the last 10 % of a step (sec. 2.2.2)


class InputError(ValueError):
    """A file refused: the message names the file, line and column."""


@dataclass
class ShearData:
    kind: str                       # 'points' or 'rst'
    table: pd.DataFrame
    path: str
    source: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


def parse_columns(text):
    """The --columns mapping.

    Parameters
    ----------
    text : str
        'field=Header,field=Header'.

    Returns
    -------
    dict
        {field: header}.

    Raises
    ------
    InputError
        An item that is not field=Header, or an unknown field.
    """
    out = {}
    for item in (text or "").split(","):
        if not item.strip():
            continue
        if "=" not in item:
            raise InputError("--columns: %r is not field=Header" % item)
        k, v = (s.strip() for s in item.split("=", 1))
        known = set(POINT_FIELDS) | set(RST_FIELDS) | set(SERIES_FIELDS)
        if k not in known:
            raise InputError("--columns: unknown field %r; fields: %s" % (k, ", ".join(sorted(known))))
        out[k] = v
    return out


_UNIT_RE = re.compile(r"^(.*?)\s*(?:\((k?Pa|deg|°|kg/m3|kg/m\^3|-)\)|\[(k?Pa|deg|°|kg/m3|-)\]|_(kPa|Pa|deg))$")


def split_unit(header):
    """The field and unit of a header cell: 'sigma_kPa', 'Normal Stress (kPa)', 'tau [Pa]',
    'phi_e (deg)'.

    Parameters
    ----------
    header : str

    Returns
    -------
    (str, str or None)
        The name in lower case with '_' for spaces (so 'Material' is the field material),
        and the unit if the header names one.
    """
    m = _UNIT_RE.match(header.strip())
    name, unit = (header.strip(), None) if not m else (m.group(1).strip(), next(u for u in m.groups()[1:] if u))
    return name.lower().replace(" ", "_"), {"°": "deg"}.get(unit, unit)


def _lines(path):
    if not os.path.exists(path):
        raise InputError("%s: no such file or folder" % path)
    if os.path.isdir(path):
        cand = os.path.join(path, "points.csv")
        if not os.path.exists(cand):
            raise InputError("%s: a folder without points.csv; give the data file itself" % path)
        path = cand
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            raw = list(enumerate(f, 1))
    except UnicodeDecodeError as exc:
        raise InputError("%s: not a text (UTF-8) CSV file (%s)" % (path, exc))
    except OSError as exc:
        raise InputError("%s: cannot be read (%s)" % (path, exc))
    source = [l.split(":", 1)[1].strip() for _, l in raw if l.lstrip().lower().startswith("# source:")]
    body = [(k, l) for k, l in raw if l.strip() and not l.lstrip().startswith("#")]
    if not body:
        raise InputError("%s: no header line" % path)
    return path, body, source


def _detect(names):
    if {"sigma_1", "phi_lin", "phi_sf"} <= set(names):
        return "rst"
    if {"kind", "time_s", "step"} <= set(names):
        return "timeseries"
    return "points"


def _header(path, body, fields, columns, units, require=()):
    """{field: (index, scale)} from the header line; refuses a missing, unknown-unit or
    duplicated column."""
    hdr_no, hdr = body[0]
    cells = [c.strip() for c in next(csv.reader([hdr]))]
    seen = {}
    for j, c in enumerate(cells):
        if c in seen:
            raise InputError("%s:%d: column %r appears twice (columns %d and %d)" % (path, hdr_no, c, seen[c] + 1, j + 1))
        seen[c] = j
    by_header = {v: k for k, v in (columns or {}).items()}
    found = {}
    for j, c in enumerate(cells):
        name, unit = (by_header[c], split_unit(c)[1]) if c in by_header else split_unit(c)
        if name not in fields:
            continue
        if name in found:
            raise InputError("%s:%d: field %s given twice (columns %r and %r)" % (path, hdr_no, name,
                                                                                 cells[found[name][0]], c))
        kind = fields[name][0]
        if kind == "stress":
            unit = unit or units
            if unit not in UNITS:
                raise InputError("%s:%d: column %r: no stress unit; name it in the header (%s_kPa, '%s (Pa)') or"
                                 " give --units kPa|Pa" % (path, hdr_no, c, name, name))
            found[name] = (j, UNITS[unit])
        else:
            found[name] = (j, 1.0)
    if fields is POINT_FIELDS and "tau" in found and "tau_steady" not in found:
        found["tau_steady"] = found.pop("tau")      # a points file's plain tau is its steady value
    missing = [f for f, (_, req) in fields.items() if (req or f in require) and f not in found]
    if fields is POINT_FIELDS and "tau_incipient" not in found and "tau_steady" not in found:
        missing.append("tau_incipient or tau_steady (or tau)")
    if missing:
        raise InputError("%s:%d: missing column(s) %s; the header has %s (map yours with --columns field=Header)"
                         % (path, hdr_no, ", ".join(missing), ", ".join(repr(c) for c in cells)))
    return found, cells


def _values(path, body, fields, found, cells):
    rows = []
    for lineno, line in body[1:]:
        vals = next(csv.reader([line]))
        if len(vals) != len(cells):
            raise InputError("%s:%d: %d values for %d columns" % (path, lineno, len(vals), len(cells)))
        row = {"_line": lineno}
        for name, (j, scale) in found.items():
            kind, req = fields[name]
            txt = vals[j].strip()
            col = cells[j]
            if kind == "text":
                if not txt and req:
                    raise InputError("%s:%d: column %r is empty" % (path, lineno, col))
                row[name] = txt or "1"
                continue
            if txt == "":
                if req:
                    raise InputError("%s:%d: column %r is empty" % (path, lineno, col))
                row[name] = math.nan
                continue
            try:
                v = float(txt)
            except ValueError:
                raise InputError("%s:%d: column %r: %r is not a number" % (path, lineno, col, txt))
            if not math.isfinite(v):
                raise InputError("%s:%d: column %r: %r is not a finite number" % (path, lineno, col, txt))
            if kind == "int":
                if v != int(v) or v < 0:
                    raise InputError("%s:%d: column %r: %r is not a whole number >= 0" % (path, lineno, col, txt))
                v = int(v)
            elif kind == "stress":
                v *= scale
                if v < 0:
                    raise InputError("%s:%d: column %r: %s is a negative stress" % (path, lineno, col, txt))
                if name in ("sigma_pre", "tau_pre", "sigma_1") and v == 0:
                    raise InputError("%s:%d: column %r: the pre-shear (consolidation) stress must be above 0"
                                     % (path, lineno, col))
            elif kind == "deg" and not 0 < v < 90:
                raise InputError("%s:%d: column %r: angle %s outside (0, 90) degrees" % (path, lineno, col, txt))
            row[name] = v
        rows.append(row)
    if not rows:
        raise InputError("%s: no data rows" % path)
    return pd.DataFrame(rows)


def extract_points(series, steady_fraction=STEADY_FRACTION):
    """Shear points from raw per-step series: for each shear step the incipient shear stress is
    the maximum of tau, the steady value the mean of the last `steady_fraction` of the step's
    samples, sigma the mean normal stress of the step; the pre-shear values are the means of
    the last `steady_fraction` of the pre-shear step just before it.

    Parameters
    ----------
    series : DataFrame
        SERIES_COLUMNS, one row per sample.
    steady_fraction : float

    Returns
    -------
    DataFrame
        The tidy shear-point table, one row per shear step.
    """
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
                raise InputError("line %d: kind %r, expected preshear or shear" % (int(s["_line"].iloc[0]), kind))
    return pd.DataFrame(out)


def _check_points(df, path, warnings):
    df = df.copy()
    for c, default in (("level", "1"), ("replicate", 1)):
        if c not in df:
            df[c] = default
    df["level"] = df["level"].astype(str)
    df["replicate"] = df["replicate"].fillna(1).astype(int)
    if "point" not in df:
        df["point"] = df.groupby(["material", "level", "replicate"]).cumcount() + 1
    for key, g in df.groupby(["material", "level", "replicate"]):
        line = int(g["_line"].iloc[0])
        name = "material %s level %s replicate %d" % key
        if len(g) < MIN_POINTS:
            raise InputError("%s:%d: %s has %d shear point(s); a yield locus needs at least %d"
                             % (path, line, name, len(g), MIN_POINTS))
        if g["sigma"].nunique() < 2:
            raise InputError("%s:%d: %s: every shear point has the same normal stress %g kPa; a locus needs"
                             " two or more" % (path, line, name, g["sigma"].iloc[0]))
        for col in ("tau_incipient", "tau_steady"):
            if col in g and g[col].notna().any() and g[col].isna().any():
                bad = g[g[col].isna()]
                raise InputError("%s:%d: %s: column %s is empty here but not on the other points"
                                 % (path, int(bad["_line"].iloc[0]), name, col))
        over = g[g["sigma"] > g["sigma_pre"] * (1 + 1e-9)]
        for _, r in over.iterrows():
            warnings.append("%s:%d: %s: shear point at sigma %.3g kPa above its pre-shear stress %.3g kPa"
                            " (the constructions assume shear points below the pre-shear)"
                            % (path, int(r["_line"]), name, r["sigma"], r["sigma_pre"]))
    return df.sort_values(["material", "level", "replicate", "point"]).reset_index(drop=True)


def read_input(path, fmt="auto", columns=None, units=None, require=()):
    """The user's file as ShearData (see the module docstring); InputError if refused.

    Parameters
    ----------
    path : str
        The file (or a folder holding points.csv).
    fmt : {'auto', 'points', 'timeseries', 'rst'}
    columns : dict, optional
        {field: header} for headers that are not the field names (parse_columns).
    units : {'kPa', 'Pa'}, optional
        The unit of stress columns whose header names none.
    require : tuple of str
        Fields required beyond the format's own (the paper's FT4 tables need both
        tau_incipient and tau_steady).

    Returns
    -------
    ShearData
    """
    if fmt not in FORMATS:
        raise InputError("--format %r: allowed %s" % (fmt, ", ".join(FORMATS)))
    if units is not None and units not in UNITS:
        raise InputError("--units %r: allowed %s" % (units, ", ".join(UNITS)))
    path, body, source = _lines(path)
    cells = [c.strip() for c in next(csv.reader([body[0][1]]))]
    by_header = {v: k for k, v in (columns or {}).items()}
    names = [by_header.get(c, split_unit(c)[0]) for c in cells]
    kind = _detect(names) if fmt == "auto" else fmt
    fields = {"rst": RST_FIELDS, "timeseries": SERIES_FIELDS, "points": POINT_FIELDS}[kind]
    found, cells = _header(path, body, fields, columns, units, require)
    df = _values(path, body, fields, found, cells)
    warnings = []
    if kind == "rst":
        if "material" not in df:
            df["material"] = os.path.splitext(os.path.basename(path))[0]
        return ShearData("rst", df, path, source, warnings)
    if kind == "timeseries":
        df = extract_points(df)
        if df.empty:
            raise InputError("%s: no shear steps" % path)
        if df[["sigma_pre", "tau_pre"]].isna().any().any():
            bad = df[df.sigma_pre.isna()].iloc[0]
            raise InputError("%s:%d: a shear step without a pre-shear step before it" % (path, int(bad["_line"])))
    return ShearData("points", _check_points(df, path, warnings), path, source, warnings)
