"""Command line of granshear_analysis.  Run with Debian's Python:

    /usr/bin/python3 -m granshear_analysis ft4 data/ft4 [--out report/ft4] [--prorating efce|none]
    /usr/bin/python3 -m granshear_analysis report results/quick [--ft4 data/ft4] [--sbc results/sbc_quick]
                                                  [--out report/quick]
"""
import argparse
import os
import sys

FT4_HELP = """\
Analyse FT4 shear-cell tests (rotational shear cell, pre-shear before every point).

For each material and replicate, from the shear points of data/ft4/points.csv (or any file
in that schema, stresses in kPa or Pa, see data/ft4/SCHEMA.md):
  * prorating (EFCE 1989, eq. 1 of Persson & Frenning 2013): each shear stress is scaled by
    mean(pre-shear stress) / its own pre-shear stress; --prorating none switches it off;
  * the yield locus, a straight line through the shear points by least squares (the
    pre-shear point is not used): cohesion tau_c (intercept), internal friction mu_i
    (slope), their standard errors and R^2;
  * the unconfined yield strength sigma_c (Mohr circle through the origin tangent to the
    locus) and the major principal stress sigma_1 (circle through the pre-shear point tangent
    to the locus); a pre-shear point above the locus is reported and the end-point circle used;
  * the effective yield locus through the origin tangent to the large circle: mu_e;
  * flow function ffc = sigma_1/sigma_c and its class (Jenike/Schulze);
  * with --locus warren-spring, also the curved Warren-Spring locus, its tangent circles found
    numerically (a linear fit overestimates sigma_c for a concave locus).
Both the incipient (maximum shear stress) and the steady-state (last 10 %) points are
analysed; the replicate means and SDs are written in the layout of the paper's Tables 2 and 3
(CSV and Markdown), with a yield-locus figure per material (Figs. 1 and 3 of the paper).
"""


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m granshear_analysis",
                                 description="Yield loci of FT4 shear tests and of simulated shear.")
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("ft4", help="analyse FT4 shear tests (Tables 2 and 3, yield-locus figures)",
                       description=FT4_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    f.add_argument("data", help="folder with points.csv and published_tables.csv (data/ft4)")
    f.add_argument("--out", default=os.path.join("report", "ft4"), help="output folder (default report/ft4)")
    f.add_argument("--prorating", default="efce", choices=("efce", "none"))
    f.add_argument("--locus", default="linear", choices=("linear", "warren-spring"),
                   help="also fit the curved Warren-Spring locus (tangencies solved numerically)")
    r = sub.add_parser("report", help="the comparison report from a study's result files")
    r.add_argument("study", help="folder of result files (results/<profile>)")
    r.add_argument("--ft4", default=None, help="FT4 data folder to compare with (data/ft4)")
    r.add_argument("--sbc", default=None, help="folder of baffled-box results, for Fig. 9 (results/sbc_<profile>)")
    r.add_argument("--out", default=None, help="output folder (default report/<profile>)")
    r.add_argument("--profile", default=None, help="profile name shown on every figure (default: folder name)")
    a = ap.parse_args(argv)

    from . import ft4_io, report
    try:
        if a.cmd == "ft4":
            os.makedirs(a.out, exist_ok=True)
            md, _ = report.ft4_section(a.data, a.out, a.prorating, a.locus)
            path = os.path.join(a.out, "index.md")
            with open(path, "w") as fh:
                fh.write(md + "\n")
        else:
            out = a.out or os.path.join("report", os.path.basename(os.path.normpath(a.study)))
            path = report.build(a.study, a.ft4, out, a.profile, a.sbc)
    except ft4_io.FT4FormatError as exc:
        print("granshear_analysis: bad FT4 input: %s" % exc, file=sys.stderr)
        return 2
    print("granshear_analysis: wrote %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
