"""The paper's FT4 files (data/ft4/SCHEMA.md: points.csv, the raw step series), read by the
one shear-cell reader (shearcell_io) with the paper's layout required: both the incipient
and the steady shear stress of every point.  Errors name the file, the line and the column;
stresses come back in kPa (a stress column without a unit in its name is taken as kPa).

* read_points(path)      one row per shear point (the tidy table the analysis uses)
* read_timeseries(path)  raw per-step series -> the same tidy table (shearcell_io.extract_points)
"""
from . import shearcell_io as io
from .shearcell_io import STEADY_FRACTION, extract_points  # noqa: F401  (re-exported)

FT4FormatError = io.InputError
POINT_COLUMNS = ("material", "replicate", "point", "sigma_target", "sigma", "tau_incipient",
                 "tau_steady", "sigma_pre", "tau_pre")
BOTH = ("tau_incipient", "tau_steady")


def _paper_table(data):
    return data.table.sort_values(["material", "replicate", "point"]).reset_index(drop=True)


def read_points(path):
    """The tidy shear-point table of an FT4 points file (the paper's layout: both tau columns).

    Parameters
    ----------
    path : str

    Returns
    -------
    DataFrame
        Stresses in kPa (columns without unit suffix), one row per point, sorted by material,
        replicate and point.
    """
    return _paper_table(io.read_input(path, "points", units="kPa", require=BOTH))


def read_timeseries(path):
    """Raw FT4 step series as the tidy shear-point table (shearcell_io.extract_points: the
    incipient value the step's maximum, the steady and pre-shear values the means of the last
    STEADY_FRACTION of their steps).

    Parameters
    ----------
    path : str

    Returns
    -------
    DataFrame
    """
    return _paper_table(io.read_input(path, "timeseries", units="kPa"))
