"""The reference engine: the Lees-Edwards shear of section 2.3.2 with the paper's model, in LAMMPS.

    yade -n -j1 -x yade_scripts/lammps_shear.py [name=value ...]     # the lebc parameters
    yade-batch ... <table> yade_scripts/lammps_shear.py

Phases:
1. build, pack  in YADE, exactly as the Lees-Edwards scene (its LeesEdwardsShear hooks) with the run's
                contact_law, so both engines start from the same packed state;
2. export       the packed cell to a LAMMPS data file (lammps_export.wrapped_state);
3. shear        in LAMMPS (Debian's lmp): pair_style granular with the paper-like model
                (hooke + normal dashpot cn, linear_history kt with the tangential dashpot
                cs = cn, the normal force clipped at 0: lammps_export.pair_coeff('paper')), the
                same dt, fix deform yz erate gamma remap v, up to gamma*t = strain_end.  At
                mu_r > 0 the pair is build/lmp_granshear's granshear/lsd (yade_scripts/lammps_pair):
                the same contact with pair granular's rolling sds and the eq. 5 cap mu_r R abs(Fn),
                whose displacement it keeps the same from either atom (Debian's pair granular
                reverses it when a contact's atoms swap order in the neighbour list).  With
                tangential_spring keep it is granshear/lsd keep: the same contact with the
                tangential spring kept on sliding (the force capped only).  With
                rolling_law own_spin (or own_spin_literal) eq. 5 acts on each particle's own
                spin instead of rolling sds: granshear/lsd's own_spin (in C++; lammps_own_spin.py,
                LAMMPS's Python, is the reference it reproduces), packed in YADE with rolling_ref's
                same torque;
4. sample       every sample_strain: the pair stress tensor (the contact stress of eq. 6),
                the contact count, the mean and largest overlap; steady-state means over
                the window with the same code as the YADE scenes (sampling.steady_state).

The result file has the Lees-Edwards scene's format (docs/RESULT_FORMAT.md), scene
'lammps_shear', with engine 'lammps'.  Columns LAMMPS does not give here (the kinetic
stress, the sliding fraction) are NaN.  LAMMPS runs in one piece (about three times
YADE's speed); if it dies, the samples it logged are kept and the run is marked failed.
SIGTERM or Ctrl-C stops LAMMPS within STOP_POLL_S and marks the run interrupted (exit 5) with
the samples logged so far (LAMMPS flushes each to its log); with no checkpoint of the LAMMPS
part, started again it reruns from the packing.  If the scene is killed outright (SIGKILL),
the kernel ends LAMMPS too (harness.dies_with_this_process).
"""
import math
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))   # the repository (yade -x: __file__ is yade's)
import granshear_path  # noqa: E402,F401  (its folders on sys.path)

import harness
import lammps_export as lx
import parameters as P
import sampling
import species
from lebc_shear import LeesEdwardsShear

STOP_POLL_S = 0.5          # how often the shear phase looks for a stop signal (SIGTERM, SIGINT)
# The own-spin torque limited to stop the spin damps it at one step's rate (dt x rate = 1);
# the tangential dashpot damps spins too, at about 1.3 x (tc/15) / dt per step with 6 contacts,
# and an explicit step is stable while the sum stays below 2.  Measured (N 500, mu_s 0.5,
# mu_r 0.1, phi 0.60, gamma*t 1-2): the contacts' torque sum chatters from step to step with
# an SD of 0.067 s_zz at tc/15, 0.0004 at tc/30 and at tc/50.
OWN_SPIN_MAX_DT_FRAC = 1.0 / 30.0


class LammpsShear(LeesEdwardsShear):
    """The Lees-Edwards scene's build and pack (its engines, with the run's contact_law but no
    own-spin torque: LAMMPS has its own rolling), then export and shear in LAMMPS (main)."""
    name = "lammps_shear"
    TANGENTIAL_SPRINGS = ("truncate", "keep")      # keep: granshear/lsd (build/lmp_granshear)

    def __init__(self):
        super().__init__()                    # the parameters: refused first (exit 2) if invalid
        p, dv = self.p, self.dv
        self.own_spin = p["rolling_law"] in ("own_spin", "own_spin_literal")
        self.lmp, style = lx.pair_style(p["tangential_spring"], (p["mu_r"], p["rolling_law"] == "own_spin")
                                        if self.own_spin else None, rolling_spring=p["mu_r"] > 0 and not self.own_spin)
        failed = lx.ensure_granshear_lmp() if lx.is_granshear(style) else None
        if failed or not shutil.which(self.lmp):
            harness.refuse(P.ParameterError("lammps_shear with pair_style %s needs %s: `make setup-lammps`"
                                            " installs Debian's lammps and builds build/lmp_granshear%s"
                                            % (style, self.lmp, ": " + failed if failed else "")))
        if self.own_spin and p["dt_frac"] > OWN_SPIN_MAX_DT_FRAC * (1 + 1e-9):
            harness.refuse(P.ParameterError(
                "dt_frac=%g with rolling_law=%s in lammps_shear: at most %.4g (tc/30): the torque that stops"
                " the spin and the tangential dashpot together make the spins chatter from step to step"
                " above it (OWN_SPIN_MAX_DT_FRAC)" % (p["dt_frac"], p["rolling_law"], OWN_SPIN_MAX_DT_FRAC)))
        self.cn = P.damping_coefficient(dv["kn_target_N_m"], dv["mass_kg"] / 2.0)
        # the own-spin torque replaces rolling sds: the pair has no rolling resistance then; the
        # rolling spring is cohfrict's, kr = ALPHA_KR kr_scale R^2 kt
        alpha_kr = species.ALPHA_KR * p["kr_scale"]
        self.coeff = lx.pair_coeff("paper", dv["kn_target_N_m"], dv["kt_target_N_m"], self.cn, p["mu_s"],
                                   0.0 if self.own_spin else p["mu_r"], dv["R_m"], alpha_kr, style)
        self.style = style
        springs = ("LAMMPS pair_style %s: the paper's springs and dashpots (tangential dashpot = normal, total"
                   " normal force clipped at 0, the tangential spring %s); " % (
                       style, "kept on sliding (the force capped only)" if p["tangential_spring"] == "keep"
                       else "reset to the capped force on sliding"))
        if self.own_spin:
            rolling = ("eq. 5 on each particle's own spin (granshear/lsd own_spin, in the pair's C++)%s; |Fn| summed"
                       " as the per-atom virial's trace, low by delta/2R" % (
                           ", limited to what stops the spin in one step" if p["rolling_law"] == "own_spin"
                           else " as written"))
        else:
            rolling = ("rolling sds is an elastic-plastic rolling spring k_roll = %g kt on the relative rolling"
                       " displacement (granshear/lsd's: pair granular's, its displacement kept the same from either"
                       " atom), capped at the eq. 5 magnitude mu_r R abs(Fn), not eq. 5's constant torque"
                       " along the spin" % (4 * alpha_kr))
        self.run.result["contact"] = {
            "engine": "lammps", "law": "lammps_paper", "packing_law": p["contact_law"], "pair_style": style,
            "pair_coeff": self.coeff, "tangential_spring": p["tangential_spring"],
            "rolling_law": p["rolling_law"] if self.own_spin else "rolling_sds" if p["mu_r"] > 0 else "none",
            "cn_N_s_m": self.cn,
            "deviation_from_paper": springs + rolling + "; no twisting resistance",
            "dashpots": "normal+tangential", "fails_boundary_pair_test": False,
            "pair_version": lx.GRANSHEAR_LSD_VERSION if lx.is_granshear(style) else None}
        self.rows = []
        self.run.series_fn = lambda: {c: [r[c] for r in self.rows] for c in sampling.COLUMNS} if self.rows else None
        self.work = os.path.splitext(self.run.path)[0] + ".lammps"

    def extra_engines(self):          # the packing's: the contact law's, and the own-spin torque
        return (species.extra_engines(self.p["contact_law"], self.O, self.p["mu_s"])
                + species.rolling_engines(self.p, self.O, self.dv))

    def pack(self):
        super().pack()
        del self.run.result["contact"]["yade_values"]     # the packing law's, not the shear's (pair_coeff)


def to_rows(names, table, p, dt):
    """Result rows (sampling.COLUMNS) from the LAMMPS thermo table.

    Parameters
    ----------
    names : list of str
        The thermo columns.
    table : list of list of float
    p : dict
    dt : float

    Returns
    -------
    list of dict
        One row per sample.
    """
    col = {n: k for k, n in enumerate(names)}
    nan = float("nan")
    out = []
    for t in table:
        g = lambda n: t[col[n]]                                        # noqa: E731
        done = int(g("Step"))
        nc = g("c_nc") / 2.0
        # LAMMPS's P_ab = (1/V) sum l_a F_b is the project's s_ba; the two differ only by the
        # contacts' torques (lammps_own_spin), logged where an own-spin torque makes them matter
        tc = [g("v_tc_" + a) if "v_tc_" + a in col else 0.0 for a in "xyz"]
        s = {"s_xx": g("c_p[1]"), "s_yy": g("c_p[2]"), "s_zz": g("c_p[3]"),
             "s_yx": g("c_p[4]"), "s_zx": g("c_p[5]"), "s_zy": g("c_p[6]")}
        s.update(s_xy=s["s_yx"] + tc[2], s_xz=s["s_zx"] - tc[1], s_yz=s["s_zy"] + tc[0])
        row = dict(strain=p["gamma"] * dt * done, time_s=dt * done, iter=done, Z=2.0 * nc / p["N"],
                   n_contacts=nc, overlap_mean_d=(P.DIAMETER_M - g("c_dmean")) / P.DIAMETER_M if nc else 0.0,
                   overlap_max_d=(P.DIAMETER_M - g("c_dmin")) / P.DIAMETER_M if nc else 0.0,
                   sliding_frac=nan, ke_fluct_J=nan, q6=nan, k_xx=nan, k_yy=nan, k_zz=nan, k_xy=nan, k_xz=nan, k_yz=nan,
                   **s)
        out.append(row)
    return out


def read_samples(work, p, dt):
    """The samples LAMMPS has logged so far (to_rows of its thermo table; none before its first).

    Parameters
    ----------
    work : str
        The run's LAMMPS folder (lammps.log).
    p : dict
    dt : float

    Returns
    -------
    list of dict
    """
    log = os.path.join(work, "lammps.log")
    names, table = lx.read_thermo_table(log) if os.path.exists(log) else (None, [])
    return to_rows(names, table, p, dt) if table else []


def main(scene):
    """Build and pack in YADE (the Lees-Edwards scene's hooks), export, shear in LAMMPS, read
    its samples back; the result file and exit status as harness.Run gives them.

    Parameters
    ----------
    scene : LammpsShear

    Returns
    -------
    None
        Exits with harness.Run's status.
    """
    O, p, dv, run, rows, work = scene.O, scene.p, scene.dv, scene.run, scene.rows, scene.work
    dt, shear_steps, sample_every = dv["dt_s"], dv["shear_steps"], dv["sample_every_steps"]
    lmp = shutil.which(scene.lmp)
    assert lmp, "checked in LammpsShear()"
    with run:
        harness.build_and_pack(scene)

        run.phase("export")
        at_export = scene.sampler.measure(0.0)
        run.result["derived"]["yade_at_export"] = {k: at_export[k] for k in ("Z", "n_contacts", "overlap_mean_d",
                                                                             "overlap_max_d", "s_zz")}
        os.makedirs(work, exist_ok=True)
        h, pos, vel, spin, rad, mass = lx.wrapped_state(O, p["gamma"])
        lx.write_data(os.path.join(work, "state.data"), h, pos, vel, spin, rad, mass)
        own = lx.OWN_SPIN_LINES if scene.own_spin else ""
        lx.write_input(os.path.join(work, "in.shear"), "state.data", "lammps.log", dt, p["gamma"], shear_steps,
                       sample_every, scene.coeff, skin=0.1 * dv["R_m"],
                       thermo=lx.THERMO_SHEAR + (lx.THERMO_OWN_SPIN if scene.own_spin else ""), extra=own,
                       style=scene.style)
        run.end_phase("export", 0)

        run.phase("shear")
        run.where = "LAMMPS shear (%s)" % work
        with open(os.path.join(work, "lammps.screen"), "w") as screen:
            cmd = harness.dies_with_this_process([lmp, "-in", "in.shear", "-screen", "none"])
            proc = subprocess.Popen(cmd, cwd=work, stdout=screen,
                                    stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                    env=dict(os.environ, OMP_NUM_THREADS="1"))
            last = time.time()
            try:
                while proc.poll() is None and run.stop_signal is None:
                    time.sleep(STOP_POLL_S)
                    if time.time() - last >= run.PROGRESS_EVERY_S:      # progress, ETA, a partial result
                        last = time.time()
                        rows[:] = read_samples(work, p, dt)
                        if rows:
                            run.tick(rows[-1]["strain"], p["strain_end"], rows[-1]["iter"], shear_steps, p["N"])
            finally:                                  # stopped (or a second signal): LAMMPS goes too
                if proc.poll() is None:
                    proc.terminate()
                    proc.wait()
        run.end_phase("shear", shear_steps)
        rows[:] = read_samples(work, p, dt)
        if run.stop_signal is not None:                # its samples so far are kept
            raise harness.Interrupted("%s: LAMMPS stopped after %d samples (it has no checkpoint here:"
                                      " the run starts again from the packing)" % (run.stop_signal, len(rows)))
        if proc.returncode != 0:
            with open(os.path.join(work, "lammps.screen")) as f:
                tail = f.read()[-1500:]
            raise RuntimeError("LAMMPS exited with status %d after %d samples: %s" % (proc.returncode, len(rows), tail))
        bad = [r["strain"] for r in rows if not all(math.isfinite(r[c]) for c in ("s_zz", "s_yz", "overlap_max_d"))]
        if bad:
            raise harness.GuardTripped("NaN in the LAMMPS samples from gamma*t = %g" % bad[0])
        over = [r for r in rows if r["overlap_max_d"] > p["max_overlap"]]
        if over:                # LAMMPS's samples are checked once its shear has ended: say where it went
            raise harness.GuardTripped("maximum overlap %.3g d exceeds max_overlap=%g d from gamma*t = %g (peak %.3g d;"
                                       " checked on LAMMPS's samples after its shear, which ran to gamma*t %g)" % (
                                           over[0]["overlap_max_d"], p["max_overlap"], over[0]["strain"],
                                           max(r["overlap_max_d"] for r in over), rows[-1]["strain"]))
        expected = -(-shear_steps // sample_every) + 1          # every sample_every steps, and the last
        if len(rows) != expected:
            raise RuntimeError("LAMMPS logged %d samples, expected %d" % (len(rows), expected))
        d = run.result["derived"]
        d.update(strain_from_steps=p["gamma"] * dt * shear_steps, lammps_version=lx.lammps_version(os.path.join(work, "log.lammps")))
        run.result["steady"] = sampling.steady_state(run.series_fn(), p["window_start"], p["window_end"])
        run.result["cost"].update({"steps": d["pack_steps"] + 1 + shear_steps,
                                   "particle_steps": p["N"] * (d["pack_steps"] + 1 + shear_steps),
                                   "shear_particle_steps_per_s": p["N"] * shear_steps / run.result["cost"]["phases_s"]["shear"]})


if __name__ == "__main__":
    main(LammpsShear())
