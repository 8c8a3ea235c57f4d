"""Command line of granshear_analysis.  Run with Debian's Python:

    /usr/bin/python3 -m granshear_analysis ft4 INPUT [--format auto|points|timeseries|rst]
                     [--columns field=Header,...] [--units kPa|Pa] [--compare TABLE.csv]
                     [--fallback end-point|raise] [--prorating efce|none] [--out report/ft4]
    /usr/bin/python3 -m granshear_analysis report results/quick [--ft4 data/ft4] [--sbc results/sbc_quick]
                                                  [--out report/quick]
"""
import argparse
import os
import sys

from granshear_analysis import cli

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
    """`python3 -m granshear_analysis`: report, ft4, calibrate.

    Parameters
    ----------
    argv : list of str or None

    Returns
    -------
    int
        The exit code: 0, or 2 on bad input (one message, no traceback).
    """
    ap = argparse.ArgumentParser(prog="python3 -m granshear_analysis",
                                 description="Yield loci of FT4 shear tests and of simulated shear.")
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("ft4", help="analyse FT4 shear tests (Tables 2 and 3, yield-locus figures)",
                       description=FT4_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    f.add_argument("data", help="the data: a shear-point CSV, a raw step series, a ring-shear-tester results"
                   " table, or a folder holding points.csv (data/ft4/SCHEMA.md)")
    f.add_argument("--format", default="auto", help="auto | points | timeseries | rst (auto: from the header)")
    f.add_argument("--columns", default=None, help="map your headers: field=Header,... e.g."
                   " sigma='Normal Stress (kPa)',tau_steady='Shear Stress (kPa)'")
    f.add_argument("--units", default=None, help="the stress unit of columns whose header names none: kPa or Pa")
    f.add_argument("--compare", default=None, help="a table to compare with, matched by material name"
                   " (data/ft4/published_tables.csv: the paper's Tables 2 and 3)")
    f.add_argument("--fallback", default="end-point", help="end-point (default: the circle tangent to the locus at"
                   " sigma_pre when the pre-shear point lies above it, named everywhere) or raise (refuse)")
    f.add_argument("--out", default=os.path.join("report", "ft4"), help="output folder (default report/ft4)")
    f.add_argument("--prorating", default="efce", help="efce (eq. 1, default) or none")
    f.add_argument("--dry-run", action="store_true", help="read, check and analyse; print the summary, write nothing")
    r = sub.add_parser("report", help="the comparison report from a study's result files")
    r.add_argument("study", help="folder of result files (results/<profile>)")
    r.add_argument("--ft4", default=None, help="FT4 data folder to compare with (data/ft4)")
    r.add_argument("--sbc", default=None, help="folder of baffled-box results, for Fig. 9 (results/sbc_<profile>)")
    r.add_argument("--out", default=None, help="output folder (default report/<profile>)")
    r.add_argument("--profile", default=None, help="profile name shown on every figure (default: folder name)")
    c = sub.add_parser("calibrate", help="which (mu_s, mu_r) match a measured material's mu_i (and solid fraction)")
    c.add_argument("data", help="the material's shear-cell data (as for ft4)")
    c.add_argument("--material", required=True)
    c.add_argument("--which", default="steady", help="steady (default: the simulations are steady flow) or incipient")
    c.add_argument("--runs", default=os.path.join("studies", "reference", "table5_runs.jsonl"),
                   help="the committed run table of one setting (default: the Table 5 campaign's)")
    c.add_argument("--local", default=None, help="also the complete result files of this folder that the run table"
                   " lacks (this machine's own runs, e.g. results/reproduce)")
    c.add_argument("--law", default="cohfrict", help="the contact law of the series (default cohfrict: one law at"
                   " every mu_r; frictvisco has mu_r 0 only)")
    c.add_argument("--granules", default=os.path.join("data", "ft4", "table1_granules.csv"),
                   help="bulk, tapped and particle densities (Table 1 layout) for the solid-fraction target")
    c.add_argument("--k", type=int, default=3, help="how many next series to propose")
    c.add_argument("--out", default=os.path.join("report", "calibrate"))
    a = ap.parse_args(argv)

    if a.cmd == "calibrate":
        from . import calibrate, calibrate_report, shearcell_io
        try:
            lines = calibrate_report.run(a)
        except (calibrate.CalibrationError, shearcell_io.InputError) as exc:
            print("granshear_analysis: calibrate refused: %s" % exc, file=sys.stderr)
            return 2
        for line in lines:
            print("granshear_analysis: " + line)
        return 0
    from . import ft4_io, report
    if a.cmd == "ft4":
        return ft4_command(a)
    try:
        out = a.out or os.path.join("report", os.path.basename(os.path.normpath(a.study)))
        path = report.build(a.study, a.ft4, out, a.profile, a.sbc)
    except ft4_io.FT4FormatError as exc:
        print("granshear_analysis: bad FT4 input: %s" % exc, file=sys.stderr)
        return 2
    print("granshear_analysis: wrote %s" % path)
    return 0


def ft4_command(a):
    """The shear-cell analysis of a user's file: everything read and checked before the output
    folder is made; exit 2 with one message, never a traceback, on bad input.

    Parameters
    ----------
    a : argparse.Namespace

    Returns
    -------
    int
        The exit code.
    """
    from . import shearcell_io, sheartest_report
    try:
        if a.fallback not in ("end-point", "raise"):
            raise shearcell_io.InputError("--fallback %r: allowed end-point or raise" % a.fallback)
        if a.prorating not in ("efce", "none"):
            raise shearcell_io.InputError("--prorating %r: allowed efce or none" % a.prorating)
        prep = sheartest_report.prepare(a.data, a.format, shearcell_io.parse_columns(a.columns), a.units,
                                        a.prorating, a.fallback, a.compare)
    except (shearcell_io.InputError, ValueError) as exc:
        print("granshear_analysis: refused, nothing written: %s" % exc, file=sys.stderr)
        return 2
    if a.dry_run:
        for line in sheartest_report.terminal_lines(prep):
            print("granshear_analysis: " + line)
        return 0
    for line in sheartest_report.write(prep, a.out):
        print("granshear_analysis: " + line)
    print("granshear_analysis: wrote %s" % os.path.join(a.out, "index.md"))
    return 0


if __name__ == "__main__":
    cli.run(main)
