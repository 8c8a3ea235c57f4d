"""Open a report's index.html in headless Chromium (Debian's package) and check that every
figure shows: the page counts its images that loaded with a size (its #figures-loaded line,
read from the DOM after the page's scripts ran), and the screenshot of the page must not be
blank where the first figure is (its pixels vary).

    /usr/bin/python3 studies/render_check.py report/ft4/index.html [--screenshot shot.png]

Exit 0 when every figure loaded, 1 when some did not, 2 when Chromium is missing or fails.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--virtual-time-budget=10000"]


def chromium(args, user_dir, timeout=120):
    """Headless Chromium with the check's flags.

    Returns
    -------
    subprocess.CompletedProcess
    """
    exe = next((p for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser") if os.path.exists(p)), None)
    if exe is None:
        raise FileNotFoundError("chromium is not installed (make render-check installs Debian's chromium)")
    return subprocess.run([exe] + FLAGS + ["--user-data-dir=" + user_dir] + args, capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL)


def main(argv=None):
    """Open a report's index.html in headless Chromium: every figure loaded, and the screenshot not blank.

    Returns
    -------
    int
        The exit code (1: a figure missing or a blank screenshot, 2: no page or no Chromium).
    """
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("page")
    ap.add_argument("--screenshot", default=None)
    a = ap.parse_args(argv)
    page = os.path.abspath(a.page)
    if not os.path.isfile(page):
        print("render-check: %s: no such page" % a.page)
        return 2
    url = "file://" + page
    with tempfile.TemporaryDirectory() as tmp:
        try:
            dom = chromium(["--dump-dom", url], os.path.join(tmp, "u1"))
            shot = a.screenshot or os.path.join(tmp, "shot.png")
            chromium(["--window-size=1200,3000", "--screenshot=" + shot, url], os.path.join(tmp, "u2"))
        except (FileNotFoundError, subprocess.TimeoutExpired) as exc:
            print("render-check: %s" % exc)
            return 2
        m = re.search(r"figures loaded: (\d+) of (\d+)", dom.stdout)
        if not m:
            print("render-check: %s: the page's figure count did not run (Chromium said: %s)"
                  % (a.page, dom.stderr.strip()[-300:]))
            return 2
        ok, total = int(m.group(1)), int(m.group(2))
        import matplotlib.image as mpimg
        import numpy as np
        img = mpimg.imread(shot) if os.path.exists(shot) else None
        varied = img is not None and float(np.std(img[..., :3])) > 0.02
        print("render-check: %s: %d of %d figures loaded in Chromium; screenshot %s" % (
            a.page, ok, total, "shows content" if varied else "BLANK or missing"))
        return 0 if ok == total and total > 0 and varied else 1


if __name__ == "__main__":
    sys.exit(main())
