"""Files written so that a reader sees the old one or the new one, never half of one: every
result, table, page and figure the package writes goes through `replacing`."""
import contextlib
import os
import tempfile


def _umask_mode():
    """0666 less the process's umask: the permissions open() would have given."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def replacing(path, mode=None):
    """A temporary path for a writer to fill, renamed over `path` when the writer is done.

    The temporary file is made in path's folder (made if missing) with path's extension; on a
    normal exit it is fsynced and renamed over `path` (a reader sees the old file or the new
    one), on an exception removed.

    Parameters
    ----------
    path : str
    mode : int or None
        The new file's permissions; default what open() would give (0666 less the umask).

    Yields
    ------
    str
        The temporary path.

    Examples
    --------
    >>> with replacing("fig.png") as tmp:      # doctest: +SKIP
    ...     fig.savefig(tmp)
    """
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.splitext(path)[1], dir=folder)
    os.close(fd)
    try:
        os.chmod(tmp, _umask_mode() if mode is None else mode)
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_atomic(path, text, mode=None):
    """Write `text` to `path` through `replacing`.

    Parameters
    ----------
    path : str
    text : str or bytes
    mode : int or None
        As in replacing.

    Returns
    -------
    None
    """
    with replacing(path, mode) as tmp:
        with open(tmp, "wb" if isinstance(text, bytes) else "w") as f:
            f.write(text)


def write_csv(frame, path, **kw):
    """A DataFrame as CSV through `replacing`.

    Parameters
    ----------
    frame : DataFrame
    path : str
    **kw
        DataFrame.to_csv's options (index=False unless given).

    Returns
    -------
    None
    """
    kw.setdefault("index", False)
    write_atomic(path, frame.to_csv(**kw))


def save_figure(fig, path, **kw):
    """A matplotlib figure saved through `replacing`.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str
        Its extension names the format unless format= is given.
    **kw
        Figure.savefig's options (dpi, ...).

    Returns
    -------
    None
    """
    fmt = kw.pop("format", os.path.splitext(path)[1].lstrip(".") or None)
    with replacing(path) as tmp:
        fig.savefig(tmp, format=fmt, **kw)
