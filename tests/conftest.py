"""Shared helpers: YADE is driven as a subprocess (`yade -n -x script`), one thread; the
scenes' modules (yade_scripts) and the study drivers (studies) import directly."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROBES = os.path.join(ROOT, "tests", "probes")
SCRIPTS = os.path.join(ROOT, "yade_scripts")
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (the repository's folders on sys.path)


def _die_with_pytest():
    """In the child before exec: SIGTERM it when the test process dies (Linux prctl
    PR_SET_PDEATHSIG), so that a killed test run leaves no YADE behind."""
    import ctypes
    import signal
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)     # 1: PR_SET_PDEATHSIG


def run_yade(script, args=(), env=None, timeout=300, check=True):
    """Run `yade -n -x script args...` headless at one thread; return the CompletedProcess."""
    e = dict(os.environ, OMP_NUM_THREADS="1")
    e.pop("DISPLAY", None)
    e.update(env or {})
    p = subprocess.run(["yade", "-n", "-j1", "-x", script] + list(args), env=e, stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=timeout, preexec_fn=_die_with_pytest)
    if check and p.returncode != 0:
        raise AssertionError("yade %s exited %d\n%s\n%s" % (script, p.returncode,
                                                             p.stdout[-3000:], p.stderr[-3000:]))
    return p


def spawn_yade(script, args, results, quiet=False):
    """Start `yade -n -x script args...` headless at one thread, writing its results to the
    folder `results`; its output (stdout and stderr) comes line by line from proc.stdout
    (quiet: discarded, for a caller that does not read it)."""
    e = dict(os.environ, GRANSHEAR_RESULTS=str(results), OMP_NUM_THREADS="1")
    e.pop("DISPLAY", None)
    out = subprocess.DEVNULL if quiet else subprocess.PIPE
    return subprocess.Popen(["yade", "-n", "-j1", "-x", script] + list(args), env=e, stdin=subprocess.DEVNULL,
                            stdout=out, stderr=subprocess.STDOUT, text=True, preexec_fn=_die_with_pytest)


def run_probe(tmp_path, name, **env):
    """Run tests/probes/<name>.py with the given environment; return its JSON output."""
    out = tmp_path / ("%s-%s.json" % (name, "-".join("%s" % v for v in env.values())))
    run_yade(os.path.join(PROBES, name + ".py"), env=dict(env, OUT=str(out)))
    with open(out) as f:
        return json.load(f)


@pytest.fixture(scope="session")
def session_tmp(tmp_path_factory):
    return tmp_path_factory.mktemp("granshear")
