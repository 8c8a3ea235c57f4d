"""granshear_analysis.files: a reader sees the old file or the new one, never half of one,
and a failed write leaves no temporary file behind."""
import os
import stat

import pandas as pd
import pytest

from granshear_analysis import files


def _listing(folder):
    return sorted(os.listdir(folder))


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "table.csv"
    files.write_atomic(str(path), "old\n")
    with pytest.raises(RuntimeError):
        with files.replacing(str(path)) as tmp:
            with open(tmp, "w") as f:
                f.write("half of the new")
            raise RuntimeError("the writer died")
    assert path.read_text() == "old\n"
    assert _listing(tmp_path) == ["table.csv"]


def test_permissions_are_what_open_would_give(tmp_path):
    old = os.umask(0o027)
    try:
        files.write_atomic(str(tmp_path / "a.md"), "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "a.md").st_mode) == 0o640
    files.write_atomic(str(tmp_path / "b.json"), b"{}", mode=0o600)
    assert stat.S_IMODE(os.stat(tmp_path / "b.json").st_mode) == 0o600
    assert (tmp_path / "b.json").read_bytes() == b"{}"


def test_csv_and_figure_through_the_same_path(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    df = pd.DataFrame({"phi": [0.58, 0.6], "tau_over_sigma": [0.45, 0.46]})
    files.write_csv(df, str(tmp_path / "sub" / "t.csv"))           # the folder is made
    assert (tmp_path / "sub" / "t.csv").read_text() == df.to_csv(index=False)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    files.save_figure(fig, str(tmp_path / "f.png"), dpi=50)
    plt.close(fig)
    assert (tmp_path / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert _listing(tmp_path) == ["f.png", "sub"]


def test_a_cli_whose_reader_has_gone_exits_quietly(tmp_path):
    """`campaign.py cost | head -1`: the entry point exits 141 (128 + SIGPIPE, as a shell
    tool) with nothing on stderr, not a BrokenPipeError traceback; its own code otherwise."""
    import subprocess
    import sys
    from granshear_analysis import cli
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    code = "from granshear_analysis import cli; cli.run(lambda: [print('line %d' % i) for i in range(10 ** 6)] and 3)"
    for main, want in ((code, cli.EXIT_BROKEN_PIPE), (code.replace("10 ** 6", "2"), 3)):
        p = subprocess.Popen([sys.executable, "-c", main], cwd=root, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        first = p.stdout.readline()
        if want == cli.EXIT_BROKEN_PIPE:
            p.stdout.close()                      # the reader goes, as head does after a line
        else:
            p.stdout.read()
        err = p.stderr.read()
        assert p.wait(timeout=60) == want and first == b"line 0\n"
        assert err == b"", err.decode()
