"""A user's shear-cell data (granshear_analysis.shearcell_io, sheartest, the ft4 command):
each input format round-trip, the ring-shear-tester path against closed forms, every bad
input refused with exit 2 and no output, a fuzz of mutated files, the flow-function classes."""
import math
import os
import random

import numpy as np
import pytest
from scipy.optimize import brentq

from granshear_analysis import __main__ as cli
from granshear_analysis import sheartest, shearcell_io as io

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
POINTS = os.path.join(ROOT, "data", "ft4", "points.csv")


def mps_by_geometry(c, mu, sp, tp):
    """The MPS circle found numerically, independent of the closed form: the centre s on
    the sigma axis whose distance to P equals its distance to the locus, smaller root."""
    f = lambda s: math.hypot(sp - s, tp) - (mu * s + c) / math.sqrt(1 + mu * mu)
    grid = np.linspace(0.0, 10 * sp, 20001)
    k = int(np.argmax(np.array([f(x) for x in grid]) < 0))          # the first sign change
    s = brentq(f, grid[k - 1], grid[k])
    return s, math.hypot(sp - s, tp)


def tidy_file(tmp_path, levels=(("A", 3.0, 0.4, 0.60), ("A", 9.0, 0.9, 0.55)), reps=2, unit="Pa", name="tidy.csv"):
    """A tidy CSV with the user's own headers: points exactly on tau = c + mu sigma at 40, 60,
    80 % of the pre-shear stress, the pre-shear point on the locus' MPS circle side (a
    steady-state point just below the locus at sigma_pre)."""
    k = 1000.0 if unit == "Pa" else 1.0
    lines = ["# source: synthetic test data", "Material,Level,Rep,Normal Stress (%s),Shear Stress (%s),"
             "Pre-shear Normal (%s),Pre-shear Shear (%s)" % (unit, unit, unit, unit)]
    for mat, sp, c, mu in levels:
        tp = 0.98 * (c + mu * sp)
        for r in range(1, reps + 1):
            for f in (0.4, 0.6, 0.8):
                s = f * sp
                lines.append("%s,%g,%d,%.9g,%.9g,%.9g,%.9g" % (mat, sp, r, s * k, (c + mu * s) * k, sp * k, tp * k))
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return str(p)


COLUMNS = "level=Level,replicate=Rep,sigma=Normal Stress (Pa),tau_steady=Shear Stress (Pa)," \
          "sigma_pre=Pre-shear Normal (Pa),tau_pre=Pre-shear Shear (Pa)"


def test_tidy_csv_round_trip_with_levels_and_a_column_mapping(tmp_path):
    d = io.read_input(tidy_file(tmp_path), columns=io.parse_columns(COLUMNS))
    assert d.kind == "points" and d.source == ["synthetic test data"]
    res, warn = sheartest.analyse(d.table, prorating="none")
    assert len(res) == 4 and not warn
    for (lev, c, mu) in (("3", 0.4, 0.60), ("9", 0.9, 0.55)):
        g = res[res.level == lev]
        assert g.tau_c.to_numpy() == pytest.approx(c, rel=1e-9) and g.mu_i.to_numpy() == pytest.approx(mu, rel=1e-9)
        s, R = mps_by_geometry(c, mu, float(lev), 0.98 * (c + mu * float(lev)))
        assert g.sigma1.to_numpy() == pytest.approx(s + R, rel=1e-7)
        assert g.sigma_c.to_numpy() == pytest.approx(2 * c * (math.sqrt(1 + mu * mu) + mu), rel=1e-9)
    summ = sheartest.summary(res)
    assert list(summ.level) == ["3", "9"] and (summ.replicates == 2).all() and (summ.fallbacks == 0).all()
    assert summ.ffc_sd_reps.to_numpy() == pytest.approx(0.0, abs=1e-9)


def test_units_from_the_flag_and_the_shipped_points(tmp_path):
    p = tmp_path / "bare.csv"
    p.write_text("material,sigma,tau,sigma_pre,tau_pre\n" + "".join("M,%g,%g,9,5\n" % (s, 0.3 + 0.5 * s)
                                                                      for s in (3, 5, 7)))
    with pytest.raises(io.InputError, match="no stress unit"):
        io.read_input(str(p))
    d = io.read_input(str(p), units="kPa")
    assert d.table.tau_steady.tolist() == pytest.approx([1.8, 2.8, 3.8])
    shipped = io.read_input(os.path.join(ROOT, "data", "ft4"))           # a folder: its points.csv
    assert len(shipped.table) == 45 and "DERIVED" in shipped.source[0]


def rst_table(tmp_path, rows, digits=4, spoil=None):
    """An RST-style results table made from closed forms, values rounded to `digits`
    significant digits; spoil=(row, column, factor) falsifies one instrument value."""
    hdr = "material,sigma_pre (Pa),sigma_1 (Pa),sigma_c (Pa),ffc,ffrho,tau_c (Pa),rho_b,phi_e,phi_lin,phi_sf"
    out = [hdr]
    for k, (sp, c, phi_lin, phi_sf, rho) in enumerate(rows):
        mu = math.tan(math.radians(phi_lin))
        tp = sp * math.tan(math.radians(phi_sf))
        s, R = mps_by_geometry(c, mu, sp, tp)
        sc = 2 * c * (math.sqrt(1 + mu * mu) + mu)
        vals = {"sigma_1": s + R, "sigma_c": sc, "ffc": (s + R) / sc, "phi_e": math.degrees(math.asin(R / s))}
        vals["ffrho"] = vals["ffc"] * rho / 1000.0
        if spoil and spoil[0] == k:
            vals[spoil[1]] *= spoil[2]
        g = lambda x: "%.*g" % (digits, x)
        out.append(",".join(["P", g(sp), g(vals["sigma_1"]), g(vals["sigma_c"]), g(vals["ffc"]), g(vals["ffrho"]),
                             g(c), g(rho), g(vals["phi_e"]), g(phi_lin), g(phi_sf)]))
    p = tmp_path / "rst.csv"
    p.write_text("\n".join(out) + "\n")
    return str(p)


RST_ROWS = [(2000.0, 300.0, 30.0, 33.0, 600.0), (5000.0, 550.0, 29.0, 31.5, 620.0), (10000.0, 900.0, 28.0, 30.5, 640.0)]


def test_ring_shear_table_recomputed_from_closed_forms(tmp_path):
    d = io.read_input(rst_table(tmp_path, RST_ROWS))
    assert d.kind == "rst"
    t = sheartest.rst_check(d.table)
    assert t.agrees.all() and (t.mps_method == "tangent").all()
    assert t.sigma_1_rel_diff.abs().max() < 1e-3 and t.ffrho_rel_diff.abs().max() < 1e-3
    bad = sheartest.rst_check(io.read_input(rst_table(tmp_path, RST_ROWS, spoil=(1, "sigma_1", 1.1))).table)
    assert list(bad.agrees) == [True, False, True]


def test_flow_function_classes_at_their_boundaries():
    cases = {0.99: "not flowing", 1.0: "very cohesive", 1.99: "very cohesive", 2.0: "cohesive", 4.0: "easy-flowing",
             9.99: "easy-flowing", 10.0: "free-flowing", math.inf: "free-flowing"}
    for ffc, name in cases.items():
        assert sheartest.flow_class(ffc) == name, ffc


def run_cli(args, capsys):
    rc = cli.main(["ft4"] + args)
    out = capsys.readouterr()
    return rc, out.out + out.err


GOOD = "material,replicate,sigma_kPa,tau_steady_kPa,sigma_pre_kPa,tau_pre_kPa,sigma_target_kPa\n" + \
    "".join("M,1,%g,%g,9,5,%g\n" % (s, 0.3 + 0.5 * s, s) for s in (3, 5, 7))


@pytest.mark.parametrize("name,text,args,expect", [
    ("inf", GOOD.replace("M,1,5,2.8", "M,1,inf,2.8"), [], ["bad.csv:3", "sigma_kPa", "finite"]),
    ("nan target", GOOD.replace(",9,5,5\n", ",9,5,nan\n"), [], ["bad.csv:3", "sigma_target_kPa", "finite"]),
    ("tau_pre zero", GOOD.replace(",9,5,3\n", ",9,0,3\n"), [], ["bad.csv:2", "tau_pre_kPa", "above 0"]),
    ("one sigma", "material,replicate,sigma_kPa,tau_steady_kPa,sigma_pre_kPa,tau_pre_kPa\n" +
     "M,1,5,2.8,9,5\n" * 3, [], ["bad.csv:2", "same normal stress"]),
    ("two points", "\n".join(GOOD.splitlines()[:3]) + "\n", [], ["bad.csv:2", "at least 3"]),
    ("missing column", GOOD.replace("tau_pre_kPa", "tau_prx_kPa"), [], ["bad.csv:1", "missing column(s) tau_pre"]),
    ("duplicated column", GOOD.replace("sigma_target_kPa", "sigma_kPa"), [], ["bad.csv:1", "appears twice"]),
    ("short row", GOOD.replace("M,1,5,2.8,9,5,5", "M,1,5,2.8,9"), [], ["bad.csv:3", "5 values for 7 columns"]),
    ("text", GOOD.replace("M,1,7,3.8", "M,1,seven,3.8"), [], ["bad.csv:4", "'seven' is not a number"]),
    ("negative", GOOD.replace("M,1,7,3.8", "M,1,7,-3.8"), [], ["bad.csv:4", "negative stress"]),
])
def test_bad_input_exit_2_named_and_nothing_written(tmp_path, capsys, name, text, args, expect):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    out = tmp_path / "out"
    rc, msg = run_cli([str(p), "--out", str(out)] + args, capsys)
    assert rc == 2 and "Traceback" not in msg and not out.exists(), (name, msg)
    for e in expect:
        assert e in msg, (name, e, msg)


def test_missing_file_folder_compare_and_fallback_raise(tmp_path, capsys):
    out = tmp_path / "out"
    for args, expect in (([str(tmp_path / "nope.csv")], "no such file or folder"),
                         ([str(tmp_path)], "a folder without points.csv"),
                         ([POINTS, "--compare", str(tmp_path / "none.csv")], "no such file"),
                         ([POINTS, "--units", "MPa"], "--units 'MPa'"),
                         ([POINTS, "--fallback", "raise"], "C350 level 1 replicate 1, incipient: pre-shear point")):
        rc, msg = run_cli(args + ["--out", str(out)], capsys)
        assert rc == 2 and expect in msg and not out.exists() and "Traceback" not in msg, (args, msg)
    pub = tmp_path / "pub.csv"
    pub.write_text("table,material,tau_c,mu_i\n3,C999,0.1,0.5\n")
    rc, msg = run_cli([POINTS, "--compare", str(pub), "--out", str(out)], capsys)
    assert rc == 2 and "C999 not in the data" in msg and not out.exists()


def test_warnings_and_the_page(tmp_path, capsys):
    text = GOOD.replace("M,1,7,3.8,9,5,7", "M,1,10,1.0,9,5,10")          # above the pre-shear, a poor line
    p = tmp_path / "warn.csv"
    p.write_text("# source: a lab notebook, 2026\n" + text)
    out = tmp_path / "out"
    rc, msg = run_cli([str(p), "--out", str(out)], capsys)
    assert rc == 0 and "above its pre-shear stress" in msg and "R^2" in msg and "M level 1 steady" in msg
    page = (out / "index.md").read_text()
    assert "a lab notebook, 2026" in page and "phi_lin_deg" in page and "ffc_se_fit" in page
    for line in page.splitlines():
        if line.startswith("!["):
            assert (out / line.split("(")[1].rstrip(")")).exists()
    # the same page in HTML for a browser: every figure it names is there (make render-check opens it)
    from granshear_analysis import html
    figs = html.figures(str(out / "index.html"))
    assert len(figs) >= 2 and html.missing_figures(str(out / "index.html")) == []


MUTATIONS = ("empty a cell", "text in a number", "drop a column", "duplicate a column", "cut a row", "change a unit",
             "flip a sign", "inf", "nan", "delete a row")


def mutate(lines, rng):
    head, rows = lines[0].split(","), [l.split(",") for l in lines[1:]]
    kind = rng.choice(MUTATIONS)
    r, c = rng.randrange(len(rows)) if rows else 0, rng.randrange(len(head))
    if rows and c >= len(rows[r]):
        c = len(rows[r]) - 1
    if kind == "empty a cell" and rows:
        rows[r][c] = ""
    elif kind == "text in a number" and rows:
        rows[r][c] = "abc"
    elif kind == "drop a column":
        head.pop(c)
        for row in rows:
            row.pop(c) if c < len(row) else None
    elif kind == "duplicate a column":
        head.append(head[c])
        for row in rows:
            row.append(row[c] if c < len(row) else "")
    elif kind == "cut a row" and rows:
        rows[r] = rows[r][:max(1, len(rows[r]) // 2)]
    elif kind == "change a unit":
        head[c] = head[c].replace("_kPa", "_Pa") if "_kPa" in head[c] else head[c] + "_kPa"
    elif kind == "flip a sign" and rows:
        rows[r][c] = "-" + rows[r][c]
    elif kind in ("inf", "nan") and rows:
        rows[r][c] = kind
    elif kind == "delete a row" and rows:
        rows.pop(r)
    return kind, [",".join(head)] + [",".join(x) for x in rows]


def test_fuzz_mutated_files_end_in_exit_0_or_2(tmp_path, capsys):
    """1,000 random mutations (fixed seed) of valid files (the shipped points, a tidy file, an
    RST table): every run ends with exit 0 or 2 and prints no traceback; the counts are
    printed."""
    rng = random.Random(2026)
    bases = [open(POINTS).read(), GOOD, open(rst_table(tmp_path, RST_ROWS)).read()]
    bases = [[l for l in b.splitlines() if l and not l.startswith("#")] for b in bases]
    counts = {}
    for k in range(1000):
        kind, lines = mutate(list(rng.choice(bases)), rng)
        for _ in range(rng.randrange(2)):
            kind2, lines = mutate(lines, rng)
            kind += "+" + kind2
        p = tmp_path / "fuzz.csv"
        p.write_text("\n".join(lines) + "\n")
        try:
            rc, msg = run_cli([str(p), "--dry-run"], capsys)
        except Exception as exc:                       # the failure this test exists to find
            pytest.fail("mutation %d (%s) raised %r" % (k, kind, exc))
        assert rc in (0, 2) and "Traceback" not in msg, (k, kind, msg)
        counts[rc] = counts.get(rc, 0) + 1
    print("fuzz: %d runs, exit 0: %d, exit 2: %d" % (1000, counts.get(0, 0), counts.get(2, 0)))
    assert counts.get(2, 0) > 100 and counts.get(0, 0) > 10


def test_the_documented_examples_run(tmp_path, capsys):
    """data/ft4/examples: each runs as data/ft4/SCHEMA.md says, and the RST example agrees
    with its recomputation."""
    ex = os.path.join(ROOT, "data", "ft4", "examples")
    rc, msg = run_cli([os.path.join(ex, "rst_results.csv"), "--out", str(tmp_path / "rst")], capsys)
    assert rc == 0 and msg.count("instrument agrees") == 3
    cols = "level=Level,replicate=Rep,sigma=Normal Stress (kPa),tau_steady=Shear Stress (kPa)," \
           "sigma_pre=Pre-shear Normal (kPa),tau_pre=Pre-shear Shear (kPa)"
    rc, msg = run_cli([os.path.join(ex, "tidy_points.csv"), "--columns", cols, "--out", str(tmp_path / "tidy")], capsys)
    assert rc == 0 and "Example level 3 steady (2 rep.)" in msg and "Example level 9 steady (2 rep.)" in msg
    assert (tmp_path / "tidy" / "flow_function.png").exists()
    # the raw step series (a plain tau column, which is no alias of tau_steady there)
    rc, msg = run_cli([os.path.join(ROOT, "data", "ft4", "timeseries_example.csv"), "--out", str(tmp_path / "ts")], capsys)
    assert rc == 0 and "C350 level 1 steady (1 rep.): mu_i 0.510" in msg


def test_html_of_markdown_and_missing_figures(tmp_path):
    from granshear_analysis import html
    md = tmp_path / "index.md"
    md.write_text("# Title\n\nA *b* **c** `d`.\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n- x\n- y\n\n![fig](a.png)\n![gone](b.png)\n")
    (tmp_path / "a.png").write_bytes(b"x")
    page = html.write_beside(str(md))
    text = open(page).read()
    assert "<h1>Title</h1>" in text and "<td>1</td>" in text and "<li>x</li>" in text and "<strong>c</strong>" in text
    assert html.figures(page) == ["a.png", "b.png"] and html.missing_figures(page) == ["b.png"]
