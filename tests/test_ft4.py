"""FT4 importers and the round trip of the shipped derived data set to Tables 2 and 3."""
import os

import numpy as np
import pytest

from conftest import ROOT
from granshear_analysis import ft4, ft4_io

DATA = os.path.join(ROOT, "data", "ft4")
POINTS = os.path.join(DATA, "points.csv")
HEADER = "material,replicate,point,sigma_target_kPa,sigma_kPa,tau_incipient_kPa,tau_steady_kPa,sigma_pre_kPa,tau_pre_kPa\n"
ROWS = ["M,1,%d,%g,%g,%g,%g,9,5.5\n" % (k, s, s, 0.2 + 0.6 * s, 0.15 + 0.58 * s)
        for k, s in enumerate((7, 6, 5, 4, 3), 1)]


def write(tmp_path, text, name="p.csv"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


@pytest.fixture(scope="module")
def published():
    return ft4.read_published(os.path.join(DATA, "published_tables.csv"))


@pytest.mark.parametrize("which,table", [("incipient", 2), ("steady", 3)])
def test_round_trip_to_published_tables(published, which, table):
    """tau_c and mu_i of both tables and mu_e of Table 2 come back to the printed precision.
    The steady mu_e of C200 cannot (data/ft4/SCHEMA.md explains why): it is checked to be
    within 0.01, and the test fails if it ever does round-trip, so the docs get updated."""
    res = ft4.analyse_replicates(ft4_io.read_points(POINTS), which)
    stats = ft4.replicate_stats(res)
    pub = published[published.table == table].set_index("material")
    for _, row in stats.iterrows():
        p = pub.loc[row.material]
        for q, col in (("tau_c", "tau_c_kPa"), ("mu_i", "mu_i"), ("mu_e", "mu_e")):
            sd_col = col.replace("_kPa", "") + "_sd" + ("_kPa" if col.endswith("_kPa") else "")
            mean_ok = round(row[q + "_mean"], 2) == pytest.approx(p[col], abs=1e-9)
            sd_ok = round(row[q + "_std"], 2) == pytest.approx(p[sd_col], abs=1e-9)
            if (table, row.material, q) == (3, "C200", "mu_e"):
                assert not (mean_ok and sd_ok)
                assert abs(row[q + "_mean"] - p[col]) < 0.01 and abs(row[q + "_std"] - p[sd_col]) < 0.015
                continue
            assert mean_ok, (table, row.material, q, row[q + "_mean"], p[col])
            assert sd_ok, (table, row.material, q, row[q + "_std"], p[sd_col])
    assert (res["prorating"] == "efce").all() and (res["r2"] < 1).all()


def test_prorating_changes_nothing_with_equal_preshears(tmp_path):
    path = write(tmp_path, HEADER + "".join(ROWS))
    pts = ft4_io.read_points(path)
    a = ft4.analyse_replicates(pts, "incipient", "efce")
    b = ft4.analyse_replicates(pts, "incipient", "none")
    assert a["mu_i"].iloc[0] == b["mu_i"].iloc[0] and a["tau_c"].iloc[0] == b["tau_c"].iloc[0]


def test_pa_and_kpa_agree(tmp_path):
    kpa = ft4_io.read_points(write(tmp_path, HEADER + "".join(ROWS)))
    hdr = HEADER.replace("_kPa", "_Pa")
    rows = ["M,1,%d,%g,%g,%g,%g,9000,5500\n" % (k, 1e3 * s, 1e3 * s, 1e3 * (0.2 + 0.6 * s), 1e3 * (0.15 + 0.58 * s))
            for k, s in enumerate((7, 6, 5, 4, 3), 1)]
    pa = ft4_io.read_points(write(tmp_path, hdr + "".join(rows), "pa.csv"))
    for c in ("sigma", "tau_incipient", "tau_steady", "sigma_pre", "tau_pre"):
        assert np.allclose(pa[c], kpa[c], rtol=1e-12)


@pytest.mark.parametrize("mutate,msg", [
    (lambda h, r: (h.replace(",tau_steady_kPa", ""), [x.rsplit(",", 3)[0] + "," + ",".join(x.rsplit(",", 3)[2:]) for x in r]),
     "missing column(s) tau_steady"),
    (lambda h, r: (h, r[:2] + [r[2].replace("M,1,3,5,5,", "M,1,3,5,five,")] + r[3:]), "p.csv:4: column 'sigma_kPa': 'five' is not a number"),
    (lambda h, r: (h, r[:1] + [r[1].replace(",9,5.5", ",9,-5.5")] + r[2:]), "p.csv:3: column 'tau_pre_kPa': -5.5 is a negative stress"),
    (lambda h, r: (h, r[:2]), "has 2 shear point(s); a yield locus needs at least 3"),
    (lambda h, r: (h, r[:3] + [r[3].replace(",9,5.5", ",9,")] + r[4:]), "p.csv:5: column 'tau_pre_kPa' is empty"),
])
def test_malformed_input_refused_with_file_and_line(tmp_path, mutate, msg):
    h, r = mutate(HEADER, list(ROWS))
    with pytest.raises(ft4_io.FT4FormatError) as exc:
        ft4_io.read_points(write(tmp_path, h + "".join(r)))
    assert msg in str(exc.value), str(exc.value)


def test_timeseries_extraction_gives_the_points():
    """The synthetic raw series of C350 replicate 1 extracts back to its points: incipient =
    maximum, steady = mean of the last 10 %, pre-shear = mean of the last 10 % before it."""
    a = ft4_io.read_timeseries(os.path.join(DATA, "timeseries_example.csv"))
    b = ft4_io.read_points(POINTS)
    b = b[(b.material == "C350") & (b.replicate == 1)].reset_index(drop=True)
    for c in ("sigma", "tau_incipient", "tau_steady", "sigma_pre", "tau_pre"):
        assert np.allclose(a[c], b[c], rtol=0, atol=1e-9), c


def test_warren_spring_option_on_the_shipped_data():
    """The curved locus through the same (slightly concave) points: sigma_c is lower than
    the linear locus's, as expected for a concave locus (notes, sec. 1.6 and 5)."""
    pts = ft4_io.read_points(POINTS)
    lin = ft4.analyse_replicates(pts, "incipient")
    ws = ft4.analyse_replicates(pts, "incipient", locus="warren-spring")
    assert (ws["locus"] == "warren-spring").all() and set(ws["mps_method"]) <= {"tangent", "end-point"}
    c100 = (ws.material == "C100")
    assert (ws.loc[c100, "sigma_c"].to_numpy() < lin.loc[c100, "sigma_c"].to_numpy()).all()
    assert np.allclose(ws["mu_e"], lin["mu_e"], atol=0.02)
    with pytest.raises(ValueError, match="locus"):
        ft4.analyse_replicates(pts, "incipient", locus="cubic")
