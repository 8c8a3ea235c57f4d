"""Probe: the Lees-Edwards scene with every harness.Scene hook logged, in the order
harness.run calls it, into the result file (result["hooks"]).  Run it twice with the same
parameters and keep_checkpoint=1: the second run resumes from the checkpoint the first
left, and its log shows that resume skips build and pack."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import harness  # noqa: E402
from lebc_shear import LeesEdwardsShear  # noqa: E402


class Logged(LeesEdwardsShear):
    def __init__(self):
        super().__init__()
        self.run.result["hooks"] = []

    def _log(self, name):
        hooks = self.run.result["hooks"]
        if not (name == "sample" and hooks and hooks[-1] == "sample"):    # one entry for a run of samples
            hooks.append(name)


for hook in ("build", "pack", "restore", "shear", "sample", "finish"):
    def logged(self, *args, _hook=hook):
        self._log(_hook)
        return getattr(LeesEdwardsShear, _hook)(self, *args)
    setattr(Logged, hook, logged)

harness.run(Logged())
