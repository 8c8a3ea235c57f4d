"""The one place the repository's folders go on sys.path, for every entry point: a scene
run by `yade -x` (yade_scripts), a study script (studies), a test probe, a data script.

An entry point puts the repository's root on sys.path from its own location and imports
this module, which adds the root itself (granshear_analysis), yade_scripts and studies:

    sys.path.insert(0, <the repository root, from __file__ or, under yade -x, sys.argv[0]>)
    import granshear_path  # noqa: E402,F401

(Under `yade -x` a script's __file__ is yade's own, so scenes find the root from sys.argv[0].)
A pinned worktree (run_batch --pinned) imports its own copy: the folders are those of the
root this file is in.
"""
import os
import sys

ROOT = os.path.dirname(os.path.abspath(__file__))
FOLDERS = (ROOT, os.path.join(ROOT, "yade_scripts"), os.path.join(ROOT, "studies"))
sys.path[:] = list(FOLDERS) + [d for d in sys.path if d not in FOLDERS]     # first, once each
