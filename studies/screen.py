"""The attribution screen's design (issue 20): its setting, its variants (one thing changed
at a time from the base), their lines and run names, and the committed tables their rows go
in.  studies/attribution.py runs and analyses the screen; the campaign reads its rows for the
cost of a reading (campaign.screen_cost_ratio).

The screen: mu_s 0.5, mu_r 0.1, 100 1/s, N = 500, dt = tc/15, gamma*t to 8, window 3-8,
a three-point locus over phi 0.58, 0.60, 0.62 with the same seeds for every variant; one thing
changed at a time from the base (cohfrict's elastic-plastic rolling, the default law):
* own_spin          eq. 5 on each particle's own spin, limited to what stops it (cause 1, 2)
* own_spin_literal  the same torque as written, reversing spins within a step (cause 2)
* kr0.1, kr10       the rolling spring's stiffness x0.1 and x10 (cause 3; x10 needs tc/50)
* R/2               the effective radius R/2 in eq. 5, i.e. mu_r 0.05 with R (cause 4)
* mu_r0             no rolling friction (the scale of the rolling effect at this setting)
* poly5             diameters uniform within +-5 % (cause 7: order in the monodisperse cell)
and the readings run in LAMMPS (LAMMPS_VARIANTS), each beside its YADE counterpart.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import parameters as P  # noqa: E402
import settings  # noqa: E402
from granshear_analysis import runtable  # noqa: E402

SETTING, PHI, BASE = settings.SCREEN_SETTING, settings.SCREEN_PHI, settings.SCREEN_BASE
WINDOWS = ((3.0, 8.0), (3.0, 5.5), (5.5, 8.0))
# name: (cause, reading, the change from BASE), in the order they are screened
VARIANTS = {
    "base": ("-", "cohfrict: elastic-plastic moment on the relative rotation, kr = 2 R^2 kt", {}),
    "own_spin": ("1, 2", "eq. 5 on the particle's own spin, torque limited to stop the spin", {"rolling_law": "own_spin"}),
    "R/2": ("4", "effective radius R/2 in eq. 5 (mu_r 0.05 with R)", {"mu_r": 0.05}),
    "mu_r0": ("scale", "no rolling friction (cohfrict, mu_r 0)", {"mu_r": 0.0}),
    "kr0.1": ("3", "rolling spring kr x 0.1", {"kr_scale": 0.1}),
    "own_spin_literal": ("2", "eq. 5 on the particle's own spin as written (reverses spins)",
                         {"rolling_law": "own_spin_literal"}),
    "kr10": ("3", "rolling spring kr x 10 (dt tc/50 to resolve it)", {"kr_scale": 10.0, "dt_frac": 0.02}),
    "poly5": ("7", "diameters uniform in d (1 +- 5 %): a control for order in the monodisperse cell",
              {"polydispersity": 0.05}),
}
# Readings run in LAMMPS (lammps_shear.py), each beside its YADE counterpart: the paper's
# dashpots, which YADE's cohfrict lacks; their rows go in a table of their own (the same run
# names as the YADE variants' at another dt)
LAMMPS_VARIANTS = {
    "own_spin_lammps": ("1, 2, 6", "eq. 5 on the particle's own spin, limited, with the paper's dashpots"
                        " (LAMMPS, tc/50)", settings.SCREEN_LAMMPS_OWN_SPIN),
    "mu_r0_lammps": ("scale", "no rolling friction, the paper's dashpots (LAMMPS, tc/50)",
                     dict(mu_r=0.0, dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC)),
    "own_spin_literal_lammps": ("2, 6", "eq. 5 on the particle's own spin as written (reverses spins within a step),"
                                " with the paper's dashpots (LAMMPS, tc/50)",
                                dict(settings.SCREEN_LAMMPS_OWN_SPIN, rolling_law="own_spin_literal")),
    "keep_lammps": ("8", "eqs. 3-4 with the tangential spring kept on sliding (the force capped only), the paper's"
                    " dashpots, mu_r 0 (LAMMPS granshear/lsd, tc/50)",
                    dict(mu_r=0.0, dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC, tangential_spring="keep")),
    "keep_own_spin_lammps": ("1, 2, 8", "eq. 5 on the particle's own spin, limited, with the tangential spring kept on"
                             " sliding and the paper's dashpots (LAMMPS granshear/lsd, tc/50)",
                             dict(settings.SCREEN_LAMMPS_OWN_SPIN, tangential_spring="keep")),
    "rolling_lammps": ("1, 6", "the default reading: an elastic-plastic rolling spring on the relative rotation"
                       " (kr = 2 R^2 kt, capped at mu_r R |Fn|), the paper's dashpots (LAMMPS granshear/lsd, tc/50)",
                       dict(dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC)),
    "keep_rolling_lammps": ("1, 8", "the rolling spring on the relative rotation with the tangential spring kept on"
                            " sliding and the paper's dashpots (LAMMPS granshear/lsd, tc/50)",
                            dict(dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC, tangential_spring="keep")),
    # causes 3 and 4 on the default reading in the paper's model, beside YADE's kr0.1, kr10 and R/2
    "kr0.1_lammps": ("3, 6", "the rolling spring kr x 0.1, the paper's dashpots (LAMMPS granshear/lsd, tc/50)",
                     dict(dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC, kr_scale=0.1)),
    "kr10_lammps": ("3, 6", "the rolling spring kr x 10, the paper's dashpots (LAMMPS granshear/lsd, tc/50)",
                    dict(dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC, kr_scale=10.0)),
    "R/2_lammps": ("4, 6", "the rolling spring capped with the effective radius R/2 in eq. 5 (mu_r 0.05 with R), the"
                   " paper's dashpots (LAMMPS granshear/lsd, tc/50)",
                   dict(dt_frac=settings.LAMMPS_OWN_SPIN_DT_FRAC, mu_r=0.05)),
}
RUN_TABLE = os.path.join(HERE, "reference", "attribution_runs.jsonl")
LAMMPS_RUN_TABLE = os.path.join(HERE, "reference", "attribution_lammps_runs.jsonl")


def line(variant, phi, seed):
    """One validated run of the screen: the base setting, the variant's change, phi and seed.

    Returns
    -------
    dict
        Validated parameters.
    """
    return P.validate(dict(dict(SETTING, **BASE), **dict(VARIANTS, **LAMMPS_VARIANTS)[variant][2], phi=phi, seed=seed))


def design(seeds=(1, 2), variants=tuple(VARIANTS)):
    """[(variant, params)]: every variant at every phi, seed by seed (every variant's first
    seed before any second one).

    Returns
    -------
    list of (str, dict)
    """
    return [(v, line(v, phi, s)) for s in seeds for v in variants for phi in PHI]


def design_index(seeds=range(1, 21)):
    """{run name: (variant, params)} of the screen's possible lines.

    Returns
    -------
    dict
    """
    return {P.run_name(p): (v, p) for v, p in design(seeds)}


def lammps_design_index(seeds=range(1, 21)):
    """{run name: (variant, params)} of the LAMMPS readings' possible lines.

    Returns
    -------
    dict
    """
    return {P.run_name(p): (v, p) for v, p in design(seeds, tuple(LAMMPS_VARIANTS))}


def rows_with_variant(path=RUN_TABLE, index=None):
    """A committed run table of the screen (studies/reference/attribution_runs.jsonl, or the
    LAMMPS readings' with lammps_design_index) with each row's variant.

    Returns
    -------
    DataFrame
        runtable.read's rows and a variant column.
    """
    rows = runtable.read(path)
    if len(rows):
        idx = index if index is not None else design_index()
        rows["variant"] = [idx[k][0] for k in rows.key]
    return rows
