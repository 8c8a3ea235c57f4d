"""Commit every complete run's summary row as soon as it is collected, so that a campaign's
rows outlive the machine that made them (a new machine starts with an empty results/).

    /usr/bin/python3 studies/commit_rows.py [--every 120] [--once] [--results results]

Every `--every` seconds it collects the complete runs of each results folder below into its
committed run table, and commits each table that gained rows on its own (`git commit --only`:
whatever else the tree holds stays uncommitted), the message naming the keys added:

* RESULTS/reproduce, RESULTS/confirm   the campaign (studies/reference/table5_runs.jsonl)
* RESULTS/reproduce_lammps             its LAMMPS column (table5_lammps_runs.jsonl)
* RESULTS/attribution                  the attribution screen (attribution_runs.jsonl)
* RESULTS/attribution_lammps           its readings in LAMMPS (attribution_lammps_runs.jsonl)

Start it beside the runs (setsid nohup ... &); a folder that does not exist is passed over.
Each collect runs as a fresh process of the repository's CLI (campaign.py collect,
attribution.py collect), so that a watcher started before a change of the campaign's design
collects the new lines too; the keys a commit names are the table's rows that HEAD's copy
lacks.
"""
import argparse
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

import screen  # noqa: E402  (the screen's tables' paths only: each collect is a fresh process)
import campaign  # noqa: E402
from granshear_analysis import cli, runtable  # noqa: E402

CAMPAIGN, ATTRIBUTION = os.path.join(HERE, "campaign.py"), os.path.join(HERE, "attribution.py")
# (results folder, the collect command (the folder appended), its table, the commit's label)
SOURCES = [("reproduce", [CAMPAIGN, "collect", "--engine", "yade"], campaign.RUN_TABLE, "Campaign"),
           ("confirm", [CAMPAIGN, "collect", "--engine", "yade"], campaign.RUN_TABLE, "Campaign"),
           ("reproduce_lammps", [CAMPAIGN, "collect", "--engine", "lammps"], campaign.ENGINES["lammps"]["table"],
            "Campaign LAMMPS"),
           ("attribution", [ATTRIBUTION, "collect"], screen.RUN_TABLE, "Attribution"),
           ("attribution_lammps", [ATTRIBUTION, "collect", "--engine", "lammps"], screen.LAMMPS_RUN_TABLE,
            "Attribution LAMMPS")]


def new_keys(table):
    """The keys of `table`'s rows that its copy at HEAD lacks (all of them for a new table)."""
    rel = os.path.relpath(table, ROOT)
    head = subprocess.run(["git", "show", "HEAD:" + rel], cwd=ROOT, capture_output=True, text=True)
    before = {r["key"] for r in runtable.rows_of_text(head.stdout)} if head.returncode == 0 else set()
    return sorted({r["key"] for r in runtable.read_rows(table)} - before)


def commit(table, label, keys):
    """git commit --only `table`, naming `keys`; returns git's exit status."""
    msg = "%s rows: %s" % (label, ", ".join(sorted(keys)))
    rel = os.path.relpath(table, ROOT)
    r = subprocess.run(["git", "add", rel], cwd=ROOT)
    if r.returncode == 0:
        r = subprocess.run(["git", "commit", "-q", "--only", rel, "-m", msg], cwd=ROOT)
    print("granshear: %s %s" % ("committed" if r.returncode == 0 else "could not commit (git %d)" % r.returncode, msg),
          flush=True)
    return r.returncode


def uncommitted(table):
    """True when `table` differs from HEAD (new, or rows a failed commit left behind)."""
    rel = os.path.relpath(table, ROOT)
    r = subprocess.run(["git", "status", "--porcelain", "--", rel], cwd=ROOT, capture_output=True, text=True)
    return bool(r.stdout.strip())


def sweep(results):
    """One pass over SOURCES: collect, then commit each table that differs from HEAD (rows
    added now, or left by an earlier commit that failed, say when git's index was locked).

    Returns
    -------
    int
        The rows committed.
    """
    n = 0
    for folder, command, table, label in SOURCES:
        path = os.path.join(results, folder)
        if not os.path.isdir(path):
            continue
        subprocess.run([sys.executable] + command + [path], cwd=ROOT)
        if os.path.exists(table) and uncommitted(table):
            keys = new_keys(table)
            if commit(table, label, keys or ["no new key (the table's text changed)"]) == 0:
                n += len(keys)
    return n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--every", type=float, default=120.0, help="seconds between sweeps (10 to 3600)")
    ap.add_argument("--once", action="store_true", help="one sweep, then exit")
    ap.add_argument("--results", default=os.path.join(ROOT, "results"))
    a = ap.parse_args(argv)
    if not 10 <= a.every <= 3600:
        print("granshear: commit_rows.py: --every %g: allowed 10 to 3600 seconds" % a.every, file=sys.stderr)
        return 2
    while True:
        sweep(a.results)
        if a.once:
            return 0
        time.sleep(a.every)


if __name__ == "__main__":
    cli.run(main)
