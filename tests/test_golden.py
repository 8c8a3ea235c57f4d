"""Golden runs: each scene and each law at N 200 gives the same series and steady values as
the baseline taken at a pinned revision (tests/golden/*.json), so that a refactor of the
scenes changes no number.

    /usr/bin/python3 tests/test_golden.py take       # (re)take the baseline: a clean tree only

Compared: the sampled series, the steady-state means, the derived values, the structure
indicators and the contact values YADE used; masked: provenance (revision, host, times),
cost (timings) and the parameters' provenance.  On the machine the baseline was taken on
(the same CPU model, SIMD extensions and YADE: machine()) the comparison is bitwise.  On
another CPU it is to a relative 1e-9: the sampled quantities are numpy and OpenBLAS
reductions whose kernels are chosen per CPU, so their last bits may differ there, while a
change of the physics or of the engines moves them far more (measured: the collider's
verletDist at 0.12 R instead of 0.10 R moves Z by 0.01-0.02 from the first sample on).
"""
import json
import math
import os
import subprocess
import sys

import pytest

sys.path[:0] = [os.path.dirname(os.path.abspath(__file__))]
from conftest import ROOT, SCRIPTS, run_yade  # noqa: E402

GOLDEN = os.path.join(ROOT, "tests", "golden")
COMMON = ["N=200", "phi=0.6", "mu_s=0.5", "strain_end=0.15", "window_start=0.05", "window_end=0.15",
          "sample_strain=0.01", "checkpoint_strain=0.05", "seed=3", "dt_frac=0.0666667"]
LEBC, SBC, LAMMPS = (os.path.join(SCRIPTS, s) for s in ("lebc_shear.py", "sbc_shear.py", "lammps_shear.py"))
CASES = {
    "lebc_frictvisco": (LEBC, ["contact_law=frictvisco", "mu_r=0"]),
    "lebc_cohfrict": (LEBC, ["contact_law=cohfrict", "mu_r=0.1"]),
    "lebc_cohfrict_kr10": (LEBC, ["contact_law=cohfrict", "mu_r=0.1", "kr_scale=10", "dt_frac=0.02", "strain_end=0.1", "window_end=0.1", "sample_strain=0.005"]),
    "lebc_own_spin": (LEBC, ["contact_law=cohfrict", "mu_r=0.1", "rolling_law=own_spin"]),
    "lebc_own_spin_literal": (LEBC, ["contact_law=cohfrict", "mu_r=0.1", "rolling_law=own_spin_literal"]),
    "lebc_viscel_fixed": (LEBC, ["contact_law=viscel_fixed", "mu_r=0"]),
    "lebc_polydisperse": (LEBC, ["contact_law=frictvisco", "mu_r=0", "polydispersity=0.05"]),
    "sbc_frictvisco": (SBC, ["contact_law=frictvisco", "mu_r=0", "pack_rate=1000"]),
    "sbc_cohfrict": (SBC, ["contact_law=cohfrict", "mu_r=0.1", "pack_rate=1000"]),
    "sbc_viscel": (SBC, ["contact_law=viscel", "mu_r=0", "pack_rate=1000"]),
    "lammps_paper": (LAMMPS, ["contact_law=cohfrict", "mu_r=0.1"]),
}
COMPARED = ("status", "series", "steady", "derived", "structure")
MASKED_DERIVED = ("lammps_version",)


def comparable(result):
    """The parts of a result file a refactor must not change (timings and provenance masked)."""
    out = {k: result.get(k) for k in COMPARED}
    out["derived"] = {k: v for k, v in (out["derived"] or {}).items() if k not in MASKED_DERIVED}
    out["yade_values"] = result.get("contact", {}).get("yade_values")
    out["params"] = result["params"]
    return out


def run_case(name, folder):
    script, args = CASES[name]
    run_yade(script, COMMON + args, env={"GRANSHEAR_RESULTS": str(folder)}, timeout=900)
    (f,) = [x for x in os.listdir(folder) if x.endswith(".json") and ".ckpt" not in x]
    with open(os.path.join(folder, f)) as fh:
        return json.load(fh)


SIMD_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512bw", "avx512vl")


def machine():
    """What decides whether a float comes out bitwise the same: the CPU (its model name, which
    a VM may reduce to 'AMD EPYC', and the SIMD extensions numpy and OpenBLAS dispatch on) and YADE."""
    import harness
    out = subprocess.run(["yade", "--version"], capture_output=True, text=True)
    flags = set()
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
                break
    return {"cpu_model": harness.cpu_model(), "yade": (out.stdout.strip().splitlines() or ["?"])[-1],
            "simd": [x for x in SIMD_FLAGS if x in flags]}


def differences(a, b, rtol, path=""):
    """Where the JSON values a and b differ (floats to rtol; rtol 0: bitwise), as paths."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = ["%s/%s: only on one side" % (path, k) for k in set(a) ^ set(b)]
        for k in sorted(set(a) & set(b)):
            out += differences(a[k], b[k], rtol, "%s/%s" % (path, k))
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return ["%s: length %d against %d" % (path, len(a), len(b))]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, rtol, "%s[%d]" % (path, i))
        return out
    if isinstance(a, float) and isinstance(b, (int, float)) and rtol > 0:
        if math.isnan(a) and math.isnan(b):
            return []
        return [] if math.isclose(a, b, rel_tol=rtol, abs_tol=0.0) else ["%s: %r against %r" % (path, a, b)]
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return []
    return [] if a == b else ["%s: %r against %r" % (path, a, b)]


@pytest.mark.parametrize("name", sorted(CASES))
def test_scene_matches_its_golden_run(tmp_path, name):
    path = os.path.join(GOLDEN, name + ".json")
    if not os.path.exists(path):
        pytest.fail("no golden file %s: take the baseline (tests/test_golden.py take)" % path)
    if CASES[name][0] == LAMMPS:
        import shutil
        if not shutil.which("lmp"):
            pytest.skip("LAMMPS (lmp) not installed: make setup-lammps")
    with open(path) as f:
        golden = json.load(f)
    rtol = 0.0 if machine() == golden["machine"] else 1e-9
    import parameters as P
    # a parameter added since the baseline counts there as its default (parameters.param_diff's rule)
    golden["result"]["params"] = dict({k: v for k, v in P.DEFAULTS.items() if k not in golden["result"]["params"]},
                                      **golden["result"]["params"])
    diff = differences(comparable(run_case(name, tmp_path)), golden["result"], rtol)
    assert not diff, "%d differences from %s (taken at %s on %s; rtol %g), first: %s" % (
        len(diff), path, golden["revision"], golden["machine"]["cpu_model"], rtol, diff[:5])


def take(names):
    """Run the cases at this (clean) revision and write their golden files."""
    import tempfile
    import harness
    rev = harness.git_revision()
    if rev.endswith("+dirty") or rev == "unknown":
        sys.exit("golden: the baseline is taken at a committed revision; the tree is %s" % rev)
    os.makedirs(GOLDEN, exist_ok=True)
    for name in names:
        with tempfile.TemporaryDirectory() as tmp:
            result = run_case(name, tmp)
        body = {"case": name, "args": COMMON + CASES[name][1], "scene": os.path.basename(CASES[name][0]),
                "revision": rev, "machine": machine(), "result": comparable(result)}
        with open(os.path.join(GOLDEN, name + ".json"), "w") as f:
            json.dump(body, f, allow_nan=True, separators=(",", ":"))
            f.write("\n")
        print("golden: %s (%d samples)" % (name, len(result["series"]["strain"])), flush=True)


if __name__ == "__main__":
    if sys.argv[1:2] != ["take"]:
        sys.exit(__doc__)
    take(sys.argv[2:] or sorted(CASES))
