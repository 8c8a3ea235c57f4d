// lmp_granshear: Debian's LAMMPS (liblammps) with one more pair style, the paper's linear
// spring-dashpot contact written out, whose tangential spring can be kept or reset on sliding.
//
//     lmp_granshear -in in.shear          (every other LAMMPS option as lmp's)
//     pair_style granshear/lsd truncate|keep [own_spin mu_r limited|literal]
//     pair_coeff * * kn cn kt ct_ratio mu_s [k_roll mu_roll]
//
// The contact (Persson & Frenning 2013, eqs. 2-4), for spheres i, j at centre distance r,
// n = (x_i - x_j) / r, overlap delta = R_i + R_j - r, relative velocity v = v_i - v_j:
//
//     Fn  = max(0, kn delta - cn (v . n))                  normal spring and dashpot, no pull
//     vt  = v - (v . n) n - (R_i w_i + R_j w_j) x n         tangential velocity at the contact
//     u_t += vt dt                                          the tangential spring's stretch,
//                                                           turned into the tangent plane each step
//     Ft  = -kt u_t - ct vt,  ct = ct_ratio cn,  capped at |Ft| <= mu_s Fn
//
// On sliding (|Ft| above the cap) `truncate` resets the stretch to what the capped force
// needs, u_t = -(mu_s Fn Ft/|Ft| + ct vt) / kt: Cundall and Strack's spring, the one of
// LAMMPS's pair granular (hooke, linear_history, damping velocity, limit_damping), which this
// style reproduces (tests_lammps: the same forces, torques and virial to round-off).  `keep`
// caps the force only and keeps u_t as the integral of vt: the other reading of eq. 3-4, where
// u_t is the tangential displacement since the contact began.
//
// Torques: T_i = -(R_i - delta/2) n x Ft, T_j = -(R_j - delta/2) n x Ft.  Serial only; the
// stretch of each contact is held by the two atoms' tags (a contact keeps it when the atoms
// are sorted or re-neighboured, or cross the periodic boundary), as LAMMPS's neighbour history:
// each atom's tag has the short list of the contacts listed under it, their partners and
// stretches, rebuilt at every compute from the contacts found (one that ended is gone).
//
// `k_roll mu_roll` in pair_coeff: pair granular's rolling sds (no rolling dashpot), with
// Reff = R_i R_j / (R_i + R_j) and w = w_i - w_j:
//
//     vr  = Reff w x n,   xi += vr dt (turned into the tangent plane as u_t),
//     Fr  = -k_roll xi capped at mu_roll Fn (xi reset to the capped force, as truncate),
//     T_i += Reff n x Fr,   T_j -= Reff n x Fr.
//
// The same operations as Debian 12's pair granular (LAMMPS 29 Sep 2021), with one difference:
// xi is the same seen from either atom (w and n both change sign), and is kept so, where pair
// granular's neighbour history hands the other atom -xi, as it does u_t: every time a
// contact's two atoms swap their order in the neighbour list (an atom sort, every 1000 steps
// by default, or one of them crossing the periodic boundary) its rolling torque reverses
// (tests_lammps: the two spheres re-sorted).
//
// `own_spin mu_r`: eq. 5 on each particle's own spin, Tr = -mu_r R |Fn| w_hat per contact,
// summed over a particle's contacts with no reaction on the partner (lammps_own_spin.py, the
// Python reference this reproduces to round-off, and rolling_ref.py in YADE):
//
//     T_b = -mu_r R_b S_b w_b / |w_b|,   S_b = sum over b's contacts of r Fn / (2 R_b)
//
// S_b is the trace of b's share of the pair virial over R_b, the sum of Fn low by delta/(2R)
// as the references have it.  `limited` caps |T_b| at what stops the spin in one step,
// I_b |w_b| / dt with I_b = (2/5) m_b R_b^2; `literal` applies it as written.  The setup's
// forces get none (as the reference, a fix at post_force, which LAMMPS's setup does not call).
// The pair's extra values (compute pair granshear/lsd: c_ID[1..3]) are T_c, the sum of the
// contacts' torques before the own-spin torque is added, which the asymmetric contact stress
// needs (lammps_own_spin.py has the formula).

// Debian 12's LAMMPS headers were written against fmt 7/8 and Debian ships fmt 9, which
// dropped make_args_checked: declared here for their templates, never called (every message
// below is a std::string, which takes LAMMPS's non-template overloads)
#include <fmt/format.h>
namespace fmt {
template <typename... Args, typename S> auto make_args_checked(const S &, const Args &...args)
{
  return make_format_args(args...);
}
}    // namespace fmt

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <mpi.h>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

struct Stretch {
  tagint partner;
  double u[3];       // the tangential stretch, u(a, b) = -u(b, a)
  double xi[3];      // the rolling displacement, xi(a, b) = xi(b, a)
};

// a contact's history vector h (the tangential stretch, the rolling displacement) turned into the
// tangent plane of n with its length kept, where its normal part matters against the cap
// (|h . n| k > 1e-10 cap, pair granular's test), in pair granular's order of operations
inline __attribute__((always_inline)) void into_tangent_plane(double *h, double nx, double ny, double nz, double k,
                                                              double cap)
{
  const double hn = h[0] * nx + h[1] * ny + h[2] * nz;
  if (!(fabs(hn) * k > 1e-10 * cap)) return;
  const double mag = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  h[0] -= hn * nx;
  h[1] -= hn * ny;
  h[2] -= hn * nz;
  const double prj = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  const double s = prj > 0 ? mag / prj : 0.0;
  h[0] *= s;
  h[1] *= s;
  h[2] *= s;
}

class PairGranshearLSD : public Pair {
 public:
  explicit PairGranshearLSD(LAMMPS *lmp) : Pair(lmp)
  {
    single_enable = 0;
    no_virial_fdotr_compute = 1;
    finitecutflag = 0;
    nextra = 3;
    pvector = new double[nextra]();
  }

  ~PairGranshearLSD() override
  {
    delete[] pvector;
    if (allocated) {
      memory->destroy(setflag);
      memory->destroy(cutsq);
    }
  }

  void settings(int narg, char **arg) override
  {
    const std::string usage("pair_style granshear/lsd: expected truncate or keep, then optionally own_spin mu_r"
                            " limited|literal");
    if ((narg != 1 && narg != 4) || (strcmp(arg[0], "truncate") != 0 && strcmp(arg[0], "keep") != 0))
      error->all(FLERR, usage);
    keep = strcmp(arg[0], "keep") == 0;
    own_spin = narg == 4;
    if (own_spin) {
      if (strcmp(arg[1], "own_spin") != 0 || (strcmp(arg[3], "limited") != 0 && strcmp(arg[3], "literal") != 0))
        error->all(FLERR, usage);
      mu_r = utils::numeric(FLERR, arg[2], false, lmp);
      if (!(mu_r >= 0)) error->all(FLERR, std::string("pair_style granshear/lsd: own_spin mu_r >= 0"));
      limited = strcmp(arg[3], "limited") == 0;
    }
  }

  void coeff(int narg, char **arg) override
  {
    if (narg != 7 && narg != 9)
      error->all(FLERR, std::string("pair_coeff granshear/lsd: expected * * kn cn kt ct_ratio mu_s [k_roll mu_roll]"));
    if (!allocated) allocate();
    int ilo, ihi, jlo, jhi;
    utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
    utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
    kn = utils::numeric(FLERR, arg[2], false, lmp);
    cn = utils::numeric(FLERR, arg[3], false, lmp);
    kt = utils::numeric(FLERR, arg[4], false, lmp);
    ct_ratio = utils::numeric(FLERR, arg[5], false, lmp);
    mu_s = utils::numeric(FLERR, arg[6], false, lmp);
    if (!(kn > 0) || !(kt > 0) || cn < 0 || ct_ratio < 0 || mu_s < 0)
      error->all(FLERR, std::string("pair_coeff granshear/lsd: kn, kt > 0 and cn, ct_ratio, mu_s >= 0"));
    rolling = narg == 9;
    if (rolling) {
      k_roll = utils::numeric(FLERR, arg[7], false, lmp);
      mu_roll = utils::numeric(FLERR, arg[8], false, lmp);
      if (!(k_roll > 0) || !(mu_roll >= 0))
        error->all(FLERR, std::string("pair_coeff granshear/lsd: k_roll > 0 and mu_roll >= 0"));
    }
    for (int i = ilo; i <= ihi; i++)
      for (int j = (jlo > i ? jlo : i); j <= jhi; j++) setflag[i][j] = 1;
  }

  void init_style() override
  {
    if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
      error->all(FLERR, std::string("pair granshear/lsd needs atom_style sphere"));
    if (comm->nprocs != 1) error->all(FLERR, std::string("pair granshear/lsd runs on one process only"));
    if (force->newton_pair) error->all(FLERR, std::string("pair granshear/lsd needs newton off"));
    if (!comm->ghost_velocity) error->all(FLERR, std::string("pair granshear/lsd needs comm_modify vel yes"));
    Pair::init_style();   // a half neighbour list
  }

  double init_one(int, int) override
  {
    double rmax = 0.0;
    for (int i = 0; i < atom->nlocal; i++) rmax = atom->radius[i] > rmax ? atom->radius[i] : rmax;
    return 2.0 * rmax;    // contacts only: the neighbour skin does the rest
  }

  void compute(int eflag, int vflag) override
  {
    ev_init(eflag, vflag);
    const bool advance = !update->setupflag;     // the setup's forces do not move the springs
    const double dt = update->dt;
    const double ct = ct_ratio * cn;
    double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
    double *radius = atom->radius;
    tagint *tag = atom->tag;
    const int nlocal = atom->nlocal;
    start_lists(nlocal, tag);
    if (own_spin) sum_fn.assign(nlocal, 0.0);

    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      const int *jlist = list->firstneigh[i];
      for (int jj = 0; jj < list->numneigh[i]; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
        const double rsq = dx * dx + dy * dy + dz * dz, radsum = radius[i] + radius[j];
        if (rsq >= radsum * radsum) continue;    // no contact: its stretch is dropped below
        const double r = sqrt(rsq), nx = dx / r, ny = dy / r, nz = dz / r, delta = radsum - r;

        const double vr1 = v[i][0] - v[j][0], vr2 = v[i][1] - v[j][1], vr3 = v[i][2] - v[j][2];
        const double vnn = vr1 * nx + vr2 * ny + vr3 * nz;
        double fn = kn * delta - cn * vnn;
        if (fn < 0.0) fn = 0.0;
        const double fscrit = mu_s * fn;

        const double wr1 = radius[i] * omega[i][0] + radius[j] * omega[j][0];
        const double wr2 = radius[i] * omega[i][1] + radius[j] * omega[j][1];
        const double wr3 = radius[i] * omega[i][2] + radius[j] * omega[j][2];
        const double vt1 = vr1 - nx * vnn - (nz * wr2 - ny * wr3);
        const double vt2 = vr2 - ny * vnn - (nx * wr3 - nz * wr1);
        const double vt3 = vr3 - nz * vnn - (ny * wr1 - nx * wr2);

        double *u = stretch_of(tag[i], tag[j]), *xi = u + 3;
        if (advance) {
          into_tangent_plane(u, nx, ny, nz, kt, fscrit);
          u[0] += vt1 * dt;
          u[1] += vt2 * dt;
          u[2] += vt3 * dt;
        }
        double fs1 = -kt * u[0] - ct * vt1, fs2 = -kt * u[1] - ct * vt2, fs3 = -kt * u[2] - ct * vt3;
        const double fs = sqrt(fs1 * fs1 + fs2 * fs2 + fs3 * fs3);
        if (fs > fscrit) {
          if (u[0] != 0.0 || u[1] != 0.0 || u[2] != 0.0) {
            if (!keep) {
              u[0] = -(fscrit * fs1 / fs + ct * vt1) / kt;
              u[1] = -(fscrit * fs2 / fs + ct * vt2) / kt;
              u[2] = -(fscrit * fs3 / fs + ct * vt3) / kt;
            }
            fs1 *= fscrit / fs;
            fs2 *= fscrit / fs;
            fs3 *= fscrit / fs;
          } else fs1 = fs2 = fs3 = 0.0;
        }
        double fr1 = 0.0, fr2 = 0.0, fr3 = 0.0, reff = 0.0;
        if (rolling) {       // pair granular's rolling sds, in its order of operations
          reff = radius[i] * radius[j] / radsum;
          const double rr1 = omega[i][0] - omega[j][0], rr2 = omega[i][1] - omega[j][1];
          const double rr3 = omega[i][2] - omega[j][2];
          const double vrl1 = reff * (rr2 * nz - rr3 * ny), vrl2 = reff * (rr3 * nx - rr1 * nz);
          const double vrl3 = reff * (rr1 * ny - rr2 * nx);
          const double frcrit = mu_roll * fn;
          if (advance) {
            into_tangent_plane(xi, nx, ny, nz, k_roll, frcrit);
            xi[0] += vrl1 * dt;
            xi[1] += vrl2 * dt;
            xi[2] += vrl3 * dt;
          }
          fr1 = -k_roll * xi[0];
          fr2 = -k_roll * xi[1];
          fr3 = -k_roll * xi[2];
          const double fr = sqrt(fr1 * fr1 + fr2 * fr2 + fr3 * fr3);
          if (fr > frcrit) {
            if (xi[0] != 0.0 || xi[1] != 0.0 || xi[2] != 0.0) {
              xi[0] = -1.0 / k_roll * (frcrit * fr1 / fr);
              xi[1] = -1.0 / k_roll * (frcrit * fr2 / fr);
              xi[2] = -1.0 / k_roll * (frcrit * fr3 / fr);
              fr1 *= frcrit / fr;
              fr2 *= frcrit / fr;
              fr3 *= frcrit / fr;
            } else fr1 = fr2 = fr3 = 0.0;
          }
        }
        store(tag[i], tag[j], u);
        const double tr1 = reff * (ny * fr3 - nz * fr2), tr2 = reff * (nz * fr1 - nx * fr3);
        const double tr3 = reff * (nx * fr2 - ny * fr1);

        const double fx = nx * fn + fs1, fy = ny * fn + fs2, fz = nz * fn + fs3;
        const double t1 = ny * fs3 - nz * fs2, t2 = nz * fs1 - nx * fs3, t3 = nx * fs2 - ny * fs1;
        f[i][0] += fx;
        f[i][1] += fy;
        f[i][2] += fz;
        const double ai = radius[i] - 0.5 * delta;
        torque[i][0] -= ai * t1;
        torque[i][1] -= ai * t2;
        torque[i][2] -= ai * t3;
        if (rolling) {
          torque[i][0] += tr1;
          torque[i][1] += tr2;
          torque[i][2] += tr3;
        }
        if (j < nlocal) {
          f[j][0] -= fx;
          f[j][1] -= fy;
          f[j][2] -= fz;
          const double aj = radius[j] - 0.5 * delta;
          torque[j][0] -= aj * t1;
          torque[j][1] -= aj * t2;
          torque[j][2] -= aj * t3;
          if (rolling) {
            torque[j][0] -= tr1;
            torque[j][1] -= tr2;
            torque[j][2] -= tr3;
          }
        }
        if (evflag) ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fx, fy, fz, dx, dy, dz);
        if (own_spin) {    // the trace of each atom's half of r n (x) F, over its radius
          sum_fn[i] += 0.5 * (r * fn) / radius[i];
          if (j < nlocal) sum_fn[j] += 0.5 * (r * fn) / radius[j];
        }
      }
    }
    pvector[0] = pvector[1] = pvector[2] = 0.0;       // T_c: the contacts' torques alone
    for (int i = 0; i < nlocal; i++)
      for (int k = 0; k < 3; k++) pvector[k] += torque[i][k];
    if (own_spin && advance) add_own_spin_torque(nlocal, dt);
    last.swap(now);       // this compute's contacts are the next one's history
  }

 private:
  int keep = 0, own_spin = 0, limited = 0, rolling = 0;
  double kn = 0, cn = 0, kt = 0, ct_ratio = 0, mu_s = 0, mu_r = 0, k_roll = 0, mu_roll = 0;
  std::vector<double> sum_fn;     // S_b of each owned atom, this compute's

  // T_b = -|T_b| w_b / |w_b| (particles at rest or without a contact get none), in the
  // reference's order of operations (lammps_own_spin.add_torque)
  void add_own_spin_torque(int nlocal, double dt)
  {
    double **omega = atom->omega, **torque = atom->torque;
    double *radius = atom->radius, *rmass = atom->rmass;
    for (int i = 0; i < nlocal; i++) {
      const double spin = sqrt(omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] + omega[i][2] * omega[i][2]);
      if (!(spin > 0) || !(sum_fn[i] > 0)) continue;
      double mag = mu_r * radius[i] * sum_fn[i];
      if (limited) {
        const double stop = 0.4 * rmass[i] * (radius[i] * radius[i]) * spin / dt;
        if (stop < mag) mag = stop;
      }
      const double factor = mag / spin;
      for (int k = 0; k < 3; k++) torque[i][k] -= factor * omega[i][k];
    }
  }
  // the stretch of each contact as seen from the atom it is listed under, u(a, b) = -u(b, a)
  // and xi(a, b) = xi(b, a), in the list of a's tag, written once: a contact listed the other
  // way round at the next compute (an atom sort, a re-neighbouring) is found in its partner's
  // list (stretch_of); one across the periodic boundary is computed, and written, from each
  // side's owned atom.  `last` is the previous compute's, `now` this one's.  (Written both ways,
  // as up to version 3, the same stretches cost 1.5 x the time: the second write goes to a
  // random tag's list.)
  std::vector<std::vector<Stretch>> last, now;
  double scratch[6];

  void start_lists(int nlocal, const tagint *tag)
  {
    tagint top = 0;
    for (int i = 0; i < nlocal; i++) top = tag[i] > top ? tag[i] : top;
    if (static_cast<size_t>(top) + 1 > now.size()) {
      now.resize(top + 1);
      last.resize(top + 1);
    }
    for (auto &l : now) l.clear();       // their capacity stays: no allocation after the first steps
  }

  // the contact's u then xi (6 values, zero for a new contact): from a's list, else from b's
  // (the contact listed the other way round last time: u(a, b) = -u(b, a), xi the same)
  inline __attribute__((always_inline)) double *stretch_of(tagint a, tagint b)
  {
    for (const Stretch &s : last[a])
      if (s.partner == b) {
        for (int k = 0; k < 3; k++) {
          scratch[k] = s.u[k];
          scratch[3 + k] = s.xi[k];
        }
        return scratch;
      }
    for (const Stretch &s : last[b])
      if (s.partner == a) {
        for (int k = 0; k < 3; k++) {
          scratch[k] = -s.u[k];
          scratch[3 + k] = s.xi[k];
        }
        return scratch;
      }
    for (double &v : scratch) v = 0.0;
    return scratch;
  }

  inline __attribute__((always_inline)) void store(tagint a, tagint b, const double *ux)
  {
    now[a].push_back(Stretch{b, {ux[0], ux[1], ux[2]}, {ux[3], ux[4], ux[5]}});
  }

  void allocate()
  {
    allocated = 1;
    const int n = atom->ntypes;
    memory->create(setflag, n + 1, n + 1, "pair:setflag");
    memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
    for (int i = 1; i <= n; i++)
      for (int j = i; j <= n; j++) setflag[i][j] = 0;
  }
};

Pair *make_pair(LAMMPS *lmp)
{
  return new PairGranshearLSD(lmp);
}

}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  auto *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  (*lmp->force->pair_map)["granshear/lsd"] = &make_pair;
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
