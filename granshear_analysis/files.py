"""Files written so that a reader sees the old one or the new one, never half of one."""
import os
import tempfile


def write_atomic(path, text, mode=None):
    """Write `text` to a temporary file in path's folder (made if missing), fsync it, and
    rename it over `path`; the temporary file is removed if anything fails.  `mode`: the
    new file's permissions (None keeps mkstemp's 0600)."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.splitext(path)[1], dir=folder)
    try:
        if mode is not None:
            os.chmod(tmp, mode)
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
