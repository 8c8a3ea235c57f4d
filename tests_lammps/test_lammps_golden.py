"""The LAMMPS scene's golden run (tests/test_golden.py), where LAMMPS is installed: `make
test` skips it on a machine without lmp, `make crosscheck` installs lammps and runs it here."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests"))
import test_golden as golden  # noqa: E402


def test_lammps_scene_matches_its_golden_run(tmp_path):
    golden.test_scene_matches_its_golden_run(tmp_path, "lammps_paper")
