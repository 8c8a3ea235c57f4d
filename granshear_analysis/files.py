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
    """A temporary path in path's folder (made if missing) with path's extension, for a
    writer to fill; on a normal exit it is fsynced and renamed over `path`, on an exception
    removed.  `mode`: the new file's permissions (default what open() would give).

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
    """Write `text` (str, or bytes) to `path` through `replacing`."""
    with replacing(path, mode) as tmp:
        with open(tmp, "wb" if isinstance(text, bytes) else "w") as f:
            f.write(text)


def write_csv(frame, path, **kw):
    """A pandas DataFrame as CSV (no index unless asked) through `replacing`."""
    kw.setdefault("index", False)
    write_atomic(path, frame.to_csv(**kw))


def save_figure(fig, path, **kw):
    """A matplotlib figure saved through `replacing` (its format from path's extension)."""
    fmt = kw.pop("format", os.path.splitext(path)[1].lstrip(".") or None)
    with replacing(path) as tmp:
        fig.savefig(tmp, format=fmt, **kw)
