/* ----------------------------------------------------------------------
   pfsph - pairwise-force SPH for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
   Copyright (C) the pfsph contributors

   This file is part of pfsph.  You may use, change and share it under the
   terms of the GNU General Public License version 2 only (not any later
   version); it comes with no warranty of any kind.  The licence is declared
   in the project's pyproject.toml.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   pair_style pfsph: Kordilla, Tartakovsky & Geyer (2013), eqs. 13 and 15.

   Force on atom i from atom j (r = r_i - r_j, e = r/|r|):
     pressure   -m_i m_j (P_i/rho_i^2 + P_j/rho_j^2) dW/dr e
     viscosity  2 mu_ij m_i m_j (v_i - v_j) / (rho_i rho_j r) dW/dr
     cohesion   s_ij [A W1(r) + B W2(r)] e
     repulsion  F0_ij (1 - r/rc_ij)^2 e  for r < rc_ij (optional, per type
                pair: pair_coeff I J s mu repulsion F0 rc; off by default)
     noise      +-sqrt(2 kB T zeta_ij / dt) xi_ij  (optional: pair_style
                keywords temperature T seed S; off by default), the thermal
                noise that matches the viscosity's friction zeta_ij
   The cohesion energy U(r) = integral_r^h |F| dr' (F = -dU/dr e) and the
   repulsion energy F0_ij rc_ij/3 (1 - r/rc_ij)^3 are tallied as the pair
   energy.
------------------------------------------------------------------------- */

#include "pair_pfsph.h"

#include "fix_pfsph_density.h"
#include "pfsph_citation.h"
#include "pfsph_lammps_compat.h"
#include "pfsph_pair_loops.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

// defaults of eq. 15
static constexpr double DEFAULT_A = 2.0;
static constexpr double DEFAULT_B = -1.0;
static constexpr double DEFAULT_F1 = 0.8;
static constexpr double DEFAULT_F2 = 1.0;

/* ---------------------------------------------------------------------- */

PairPfsph::PairPfsph(LAMMPS *lmp) :
    Pair(lmp), cut_global(0.0), coh_A(DEFAULT_A), coh_B(DEFAULT_B), coh_f1(DEFAULT_F1),
    coh_f2(DEFAULT_F2), cohesion(SHARED), s(nullptr), mu(nullptr), coh1(nullptr), coh2(nullptr),
    rep_f0(nullptr), rep_rc(nullptr), rep_inv(nullptr), density(nullptr), temperature(0.0), seed(0),
    f_random(nullptr), nmax_random(0)
{
  PFSPH::cite(lmp);    // the papers of the model (pfsph_citation.h)
  single_enable = 1;
  restartinfo = 1;
  writedata = 1;
  reinitflag = 1;
  comm_reverse = 3;    // the random forces of ghost atoms (newton on, noise on)
}

/* ---------------------------------------------------------------------- */

PairPfsph::~PairPfsph()
{
  memory->destroy(f_random);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(s);
    memory->destroy(mu);
    memory->destroy(coh1);
    memory->destroy(coh2);
    memory->destroy(rep_f0);
    memory->destroy(rep_rc);
    memory->destroy(rep_inv);
  }
}

/* ---------------------------------------------------------------------- */

void PairPfsph::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  // atom->f is one contiguous nmax x 3 block (memory->create)
  SerialTally tally{this};
  const Noise noise = noise_of_this_step();
  eval(0, list->inum, eflag, atom->f ? atom->f[0] : nullptr, noise, tally);
  if (noise.amplitude > 0.0 && force->newton_pair) PFSPH::reverse_comm(comm, this);

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ----------------------------------------------------------------------
   the thermal noise: on with temperature > 0, except in a minimisation
   (minimize and its line search would see a different force at every
   evaluation of the same positions)
------------------------------------------------------------------------- */

bool PairPfsph::noise_active() const
{
  return temperature > 0.0 && update->whichflag != 2;
}

void PairPfsph::check_noise()
{
  // fix adapt sets the temperature during a run: check it where it is used
  if (!(temperature >= 0.0))
    error->all(FLERR, "Pair style pfsph temperature must be >= 0, not {}", temperature);
  if (temperature > 0.0 && seed <= 0)
    error->all(FLERR, "Pair style pfsph temperature {} needs a random seed: give 'seed S' (S > 0)",
               temperature);
  if (temperature > 0.0 && !(update->dt > 0.0))
    error->all(FLERR, "Pair style pfsph noise needs a time step > 0, not {}", update->dt);
}

/* ----------------------------------------------------------------------
   the noise of this force evaluation, with f_random (nall rows) zeroed;
   amplitude 0 when the noise is off
------------------------------------------------------------------------- */

PairPfsph::Noise PairPfsph::noise_of_this_step()
{
  Noise noise{(uint32_t) seed, (uint64_t) update->ntimestep, 0.0, nullptr};
  check_noise();
  if (!noise_active()) return noise;
  if (atom->nmax > nmax_random) {
    memory->destroy(f_random);
    nmax_random = atom->nmax;
    memory->create(f_random, 3 * nmax_random, "pair:f_random");
  }
  const int nall = atom->nlocal + atom->nghost;
  memset(f_random, 0, sizeof(double) * 3 * nall);
  noise.amplitude = sqrt(2.0 * force->boltz * temperature / update->dt);
  noise.f_random = f_random;
  return noise;
}

/* ----------------------------------------------------------------------
   the random forces of ghost atoms back to their owners
------------------------------------------------------------------------- */

int PairPfsph::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    buf[m++] = f_random[3 * i + 0];
    buf[m++] = f_random[3 * i + 1];
    buf[m++] = f_random[3 * i + 2];
  }
  return m;
}

void PairPfsph::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    f_random[3 * j + 0] += buf[m++];
    f_random[3 * j + 1] += buf[m++];
    f_random[3 * j + 2] += buf[m++];
  }
}

double PairPfsph::memory_usage()
{
  return Pair::memory_usage() + 3.0 * nmax_random * sizeof(double);
}

/* ----------------------------------------------------------------------
   pair pfsph or its /omp variant, by exact style name (as fix adapt does)
------------------------------------------------------------------------- */

PairPfsph *PairPfsph::find(Force *force)
{
  Pair *pair = force->pair_match("pfsph", 1);
  if (!pair) pair = force->pair_match("pfsph/omp", 1);
  return dynamic_cast<PairPfsph *>(pair);
}

/* ----------------------------------------------------------------------
   cohesion F(r) along e, and its potential U(r) = integral_r^h F dr'
------------------------------------------------------------------------- */

double PairPfsph::cohesion_force(int itype, int jtype, double r) const
{
  return coh1[itype][jtype] * PFSPH::kernel_shape(kernel1.q_per_r * r) +
      coh2[itype][jtype] * PFSPH::kernel_shape(kernel2.q_per_r * r);
}

double PairPfsph::cohesion_energy(int itype, int jtype, double r) const
{
  return coh1[itype][jtype] * PFSPH::kernel_shape_tail(kernel1.q_per_r * r) / kernel1.q_per_r +
      coh2[itype][jtype] * PFSPH::kernel_shape_tail(kernel2.q_per_r * r) / kernel2.q_per_r;
}

/* ----------------------------------------------------------------------
   short-range repulsion F(r) = F0 (1 - r/rc)^2 along e for r < rc, and its
   potential E(r) = integral_r^rc F dr' = F0 rc/3 (1 - r/rc)^3; both vanish
   at rc with the force, so the force is continuous there
------------------------------------------------------------------------- */

bool PairPfsph::repulsion_active() const
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j] && rep_f0[i][j] > 0.0) return true;
  return false;
}

double PairPfsph::repulsion_force(int itype, int jtype, double r) const
{
  const double t = PFSPH::clamp_zero(1.0 - r * rep_inv[itype][jtype]);
  return rep_f0[itype][jtype] * t * t;
}

double PairPfsph::repulsion_energy(int itype, int jtype, double r) const
{
  const double t = PFSPH::clamp_zero(1.0 - r * rep_inv[itype][jtype]);
  return rep_f0[itype][jtype] * rep_rc[itype][jtype] * t * t * t / 3.0;
}

/* ---------------------------------------------------------------------- */

void PairPfsph::allocate()
{
  allocated = 1;
  const int np1 = atom->ntypes + 1;
  memory->create(setflag, np1, np1, "pair:setflag");
  for (int i = 1; i < np1; i++)
    for (int j = i; j < np1; j++) setflag[i][j] = 0;
  memory->create(cutsq, np1, np1, "pair:cutsq");
  memory->create(s, np1, np1, "pair:s");
  memory->create(mu, np1, np1, "pair:mu");
  memory->create(coh1, np1, np1, "pair:coh1");
  memory->create(coh2, np1, np1, "pair:coh2");
  memory->create(rep_f0, np1, np1, "pair:rep_f0");
  memory->create(rep_rc, np1, np1, "pair:rep_rc");
  memory->create(rep_inv, np1, np1, "pair:rep_inv");
  // the repulsion is optional: off (F0 = 0, no cutoff) until pair_coeff sets it
  for (int i = 0; i < np1; i++)
    for (int j = 0; j < np1; j++) rep_f0[i][j] = rep_rc[i][j] = rep_inv[i][j] = 0.0;
}

/* ----------------------------------------------------------------------
   pair_style pfsph CUTOFF [A a] [B b] [h1 f1] [h2 f2] [cohesion each|shared]
                           [temperature T] [seed S]
------------------------------------------------------------------------- */

void PairPfsph::settings(int narg, char **arg)
{
  if (narg < 1) PFSPH::missing_args(FLERR, "pair_style pfsph", error);
  cut_global = utils::numeric(FLERR, arg[0], false, lmp);
  if (cut_global <= 0.0) error->all(FLERR, "Pair style pfsph cutoff must be > 0, not {}", cut_global);

  // the noise is off unless this command switches it on (also after a
  // restart file that had it on)
  temperature = 0.0;
  seed = 0;

  int iarg = 1;
  while (iarg < narg) {
    if (iarg + 2 > narg)
      error->all(FLERR, "Pair style pfsph keyword '{}' needs a value", arg[iarg]);
    const std::string key = arg[iarg];
    if (key == "A") {
      coh_A = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (key == "B") {
      coh_B = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (key == "h1") {
      coh_f1 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (key == "h2") {
      coh_f2 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (key == "cohesion") {
      const std::string mode = arg[iarg + 1];
      if (mode == "each") cohesion = EACH;
      else if (mode == "shared") cohesion = SHARED;
      else error->all(FLERR, "Pair style pfsph cohesion must be 'each' or 'shared', not '{}'", mode);
    } else if (key == "temperature") {
      temperature = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(temperature >= 0.0))
        error->all(FLERR, "Pair style pfsph temperature must be >= 0, not {}", arg[iarg + 1]);
    } else if (key == "seed") {
      seed = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (seed <= 0) error->all(FLERR, "Pair style pfsph seed must be a positive integer, not {}", arg[iarg + 1]);
    } else {
      error->all(FLERR, "Unknown pair style pfsph keyword '{}'", key);
    }
    iarg += 2;
  }

  if (temperature > 0.0 && seed <= 0)
    error->all(FLERR, "Pair style pfsph temperature {} needs a random seed: give 'seed S' (S > 0)",
               temperature);
  if (coh_f1 <= 0.0 || coh_f1 > 1.0)
    error->all(FLERR, "Pair style pfsph h1 must be in (0,1] (a fraction of the cutoff), not {}",
               coh_f1);
  if (coh_f2 <= 0.0 || coh_f2 > 1.0)
    error->all(FLERR, "Pair style pfsph h2 must be in (0,1] (a fraction of the cutoff), not {}",
               coh_f2);
  if (coh_f1 > coh_f2)
    error->all(FLERR,
               "Pair style pfsph h1 = {} exceeds h2 = {}: the repulsive kernel W1 must be the "
               "narrower one",
               coh_f1, coh_f2);
  setup_kernels();

  // a new setting invalidates the derived per-pair amplitudes
  if (allocated) {
    for (int i = 1; i <= atom->ntypes; i++)
      for (int j = i; j <= atom->ntypes; j++)
        if (setflag[i][j]) init_one(i, j);
  }
}

/* ---------------------------------------------------------------------- */

void PairPfsph::setup_kernels()
{
  const double h1 = coh_f1 * cut_global, h2 = coh_f2 * cut_global;
  kernel = PFSPH::Kernel(cut_global, PFSPH::kernel_alpha(cut_global));
  const double alpha1 = (cohesion == EACH) ? PFSPH::kernel_alpha(h1) : kernel.alpha;
  const double alpha2 = (cohesion == EACH) ? PFSPH::kernel_alpha(h2) : kernel.alpha;
  kernel1 = PFSPH::Kernel(h1, alpha1);
  kernel2 = PFSPH::Kernel(h2, alpha2);
}

/* ----------------------------------------------------------------------
   pair_coeff I J s mu [repulsion F0 rc]
   (without the keyword the pair has no repulsion, also when an earlier
   pair_coeff gave it one)
------------------------------------------------------------------------- */

void PairPfsph::coeff(int narg, char **arg)
{
  if (narg < 4)
    error->all(FLERR, "Pair coeff for pfsph needs 'I J s mu [repulsion F0 rc]' ({} arguments given)",
               narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const double s_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double mu_one = utils::numeric(FLERR, arg[3], false, lmp);
  if (s_one < 0.0) error->all(FLERR, "Pair pfsph interaction strength s must be >= 0, not {}", s_one);
  if (mu_one < 0.0) error->all(FLERR, "Pair pfsph viscosity mu must be >= 0, not {}", mu_one);

  double rep_f0_one = 0.0, rep_rc_one = 0.0;
  bool rep_given = false;
  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "repulsion") {
      if (rep_given) error->all(FLERR, "Pair coeff pfsph keyword 'repulsion' is given twice");
      if (iarg + 3 > narg)
        error->all(FLERR,
                   "Pair coeff pfsph keyword 'repulsion' needs two values, F0 and rc ({} given)",
                   narg - iarg - 1);
      rep_f0_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      rep_rc_one = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (!(rep_f0_one >= 0.0))
        error->all(FLERR, "Pair pfsph repulsion amplitude F0 must be >= 0, not {}", rep_f0_one);
      if (!(rep_rc_one > 0.0 && rep_rc_one <= cut_global))
        error->all(FLERR,
                   "Pair pfsph repulsion cutoff rc must be in (0, h] = (0, {}] (a distance), not {}",
                   cut_global, rep_rc_one);
      rep_given = true;
      iarg += 3;
    } else {
      error->all(FLERR, "Unknown pair_coeff pfsph keyword '{}' (expected 'repulsion F0 rc')", key);
    }
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      s[i][j] = s_one;
      mu[i][j] = mu_one;
      rep_f0[i][j] = rep_f0_one;
      rep_rc[i][j] = rep_rc_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients: no type pair in {} {}", arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairPfsph::init_style()
{
  if (!atom->tag_enable) error->all(FLERR, "Pair style pfsph requires atom IDs");
  if (!comm->ghost_velocity)
    error->all(FLERR, "Pair style pfsph needs ghost velocities for viscosity: use 'comm_modify vel yes'");

  auto fixes = FixPfsphDensity::find(modify);
  if (fixes.empty())
    error->all(FLERR,
               "Pair style pfsph requires fix pfsph/density (it supplies density and pressure)");
  density = fixes.front();

#if PFSPH_LEGACY_LAMMPS_API
  neighbor->request(this, instance_me);
#else
  neighbor->add_request(this);
#endif
}

/* ----------------------------------------------------------------------
   no mixing: every type pair needs its own s and mu (s_sf sets the wetting)
------------------------------------------------------------------------- */

double PairPfsph::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair pfsph coefficients for types {} {} are not set (pfsph does not mix: "
               "give 'pair_coeff {} {} s mu')", i, j, i, j);

  // fix adapt may have changed the repulsion amplitude, pair_style the cutoff h
  if (!(rep_f0[i][j] >= 0.0))
    error->all(FLERR, "Pair pfsph repulsion amplitude F0 for types {} {} must be >= 0, not {}", i, j,
               rep_f0[i][j]);
  if (rep_f0[i][j] > 0.0 && rep_rc[i][j] <= 0.0)
    error->all(FLERR,
               "Pair pfsph repulsion amplitude {} for types {} {} has no cutoff: give "
               "'pair_coeff {} {} s mu repulsion F0 rc'",
               rep_f0[i][j], i, j, i, j);
  if (rep_rc[i][j] > cut_global)
    error->all(FLERR, "Pair pfsph repulsion cutoff rc = {} for types {} {} exceeds h = {}",
               rep_rc[i][j], i, j, cut_global);

  s[j][i] = s[i][j];
  mu[j][i] = mu[i][j];
  coh1[i][j] = coh1[j][i] = s[i][j] * coh_A * kernel1.alpha;
  coh2[i][j] = coh2[j][i] = s[i][j] * coh_B * kernel2.alpha;
  rep_f0[j][i] = rep_f0[i][j];
  rep_rc[j][i] = rep_rc[i][j];
  rep_inv[i][j] = rep_inv[j][i] = rep_rc[i][j] > 0.0 ? 1.0 / rep_rc[i][j] : 0.0;
  return cut_global;
}

/* ---------------------------------------------------------------------- */

double PairPfsph::max_viscosity() const
{
  double mu_max = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j]) mu_max = MAX(mu_max, mu[i][j]);
  return mu_max;
}

/* ----------------------------------------------------------------------
   central part of the pair force (pressure + cohesion + repulsion); the
   viscous force depends on velocities and is not along r, so it is not
   included
------------------------------------------------------------------------- */

double PairPfsph::single(int i, int j, int itype, int jtype, double rsq, double, double,
                         double &fforce)
{
  fforce = 0.0;
  if (rsq >= cut_global * cut_global || rsq == 0.0) return 0.0;
  // the pressure part needs the summed densities of two real (local or ghost)
  // atoms at distance sqrt(rsq); commands that call single() with made-up
  // distances (pair_write) would get the densities of unrelated atoms
  double **fields = density ? density->fields : nullptr;
  double **x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  bool real_pair = fields && i >= 0 && j >= 0 && i < nall && j < nall;
  if (real_pair) {
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double dsq = dx * dx + dy * dy + dz * dz;
    real_pair = fields[i][0] > 0.0 && fields[j][0] > 0.0 && fabs(dsq - rsq) <= 1.0e-10 * rsq;
  }
  if (!real_pair)
    error->one(FLERR,
               "Pair pfsph single() needs two atoms at the given distance with densities from "
               "fix pfsph/density; the pair force depends on the neighbours' densities, so "
               "pair_write is not supported");
  const double r = sqrt(rsq);
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const double mi = rmass ? rmass[i] : mass[itype];
  const double mj = rmass ? rmass[j] : mass[jtype];
  const double p_rho2_sum =
      fields[i][1] / (fields[i][0] * fields[i][0]) + fields[j][1] / (fields[j][0] * fields[j][0]);
  fforce = (cohesion_force(itype, jtype, r) + repulsion_force(itype, jtype, r) -
            mi * mj * kernel.derivative(r) * p_rho2_sum) / r;
  return cohesion_energy(itype, jtype, r) + repulsion_energy(itype, jtype, r);
}

/* ----------------------------------------------------------------------
   settings: h, A, B, f1, f2, the cohesion mode and, where the noise was
   set, RESTART_NOISE_FOLLOWS in the mode and then T and the seed
------------------------------------------------------------------------- */

static constexpr int RESTART_NOISE_FOLLOWS = 0x100;

void PairPfsph::write_restart_settings(FILE *fp)
{
  fwrite(&cut_global, sizeof(double), 1, fp);
  fwrite(&coh_A, sizeof(double), 1, fp);
  fwrite(&coh_B, sizeof(double), 1, fp);
  fwrite(&coh_f1, sizeof(double), 1, fp);
  fwrite(&coh_f2, sizeof(double), 1, fp);
  // a file without noise settings is laid out as before they existed
  const bool with_noise = temperature > 0.0 || seed > 0;
  const int mode = cohesion | (with_noise ? RESTART_NOISE_FOLLOWS : 0);
  fwrite(&mode, sizeof(int), 1, fp);
  if (with_noise) {
    fwrite(&temperature, sizeof(double), 1, fp);
    fwrite(&seed, sizeof(int), 1, fp);
  }
}

void PairPfsph::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &cut_global, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &coh_A, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &coh_B, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &coh_f1, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &coh_f2, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &cohesion, sizeof(int), 1, fp, nullptr, error);
    if (cohesion & RESTART_NOISE_FOLLOWS) {
      cohesion &= ~RESTART_NOISE_FOLLOWS;
      utils::sfread(FLERR, &temperature, sizeof(double), 1, fp, nullptr, error);
      utils::sfread(FLERR, &seed, sizeof(int), 1, fp, nullptr, error);
    } else {
      temperature = 0.0;
      seed = 0;
    }
  }
  MPI_Bcast(&cut_global, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_A, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_B, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_f1, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_f2, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&cohesion, 1, MPI_INT, 0, world);
  MPI_Bcast(&temperature, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&seed, 1, MPI_INT, 0, world);
  if (cohesion != EACH && cohesion != SHARED)
    error->all(FLERR, "Pair pfsph restart file is corrupt: cohesion mode {}", cohesion);
  setup_kernels();
}

/* ----------------------------------------------------------------------
   per type pair: a flag, then s and mu if set, then F0 and rc if the pair's
   repulsion was given.  The flag is 0 (unset), RESTART_SET or, for a pair
   with repulsion coefficients, RESTART_SET_REPULSION, so that a file
   without repulsion is laid out as before the term existed and files
   written then are still read.
------------------------------------------------------------------------- */

static constexpr int RESTART_SET = 1;
static constexpr int RESTART_SET_REPULSION = 2;

void PairPfsph::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      const bool with_repulsion = setflag[i][j] && rep_rc[i][j] > 0.0;
      const int flag = !setflag[i][j] ? 0 : with_repulsion ? RESTART_SET_REPULSION : RESTART_SET;
      fwrite(&flag, sizeof(int), 1, fp);
      if (flag) {
        fwrite(&s[i][j], sizeof(double), 1, fp);
        fwrite(&mu[i][j], sizeof(double), 1, fp);
      }
      if (with_repulsion) {
        fwrite(&rep_f0[i][j], sizeof(double), 1, fp);
        fwrite(&rep_rc[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairPfsph::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      int flag = 0;
      if (me == 0) utils::sfread(FLERR, &flag, sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&flag, 1, MPI_INT, 0, world);
      if (flag != 0 && flag != RESTART_SET && flag != RESTART_SET_REPULSION)
        error->all(FLERR, "Pair pfsph restart file is corrupt: flag {} for types {} {}", flag, i, j);
      setflag[i][j] = flag ? 1 : 0;
      if (flag) {
        if (me == 0) {
          utils::sfread(FLERR, &s[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &mu[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&s[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&mu[i][j], 1, MPI_DOUBLE, 0, world);
      }
      if (flag == RESTART_SET_REPULSION) {
        if (me == 0) {
          utils::sfread(FLERR, &rep_f0[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &rep_rc[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&rep_f0[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&rep_rc[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

/* ---------------------------------------------------------------------- */

// the pair's coefficients as pair_coeff (and a data file) reads them after I J
static void write_coeffs(FILE *fp, double s, double mu, double rep_f0, double rep_rc)
{
  fprintf(fp, " %.17g %.17g", s, mu);
  if (rep_rc > 0.0) fprintf(fp, " repulsion %.17g %.17g", rep_f0, rep_rc);
  fprintf(fp, "\n");
}

void PairPfsph::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    fprintf(fp, "%d", i);
    write_coeffs(fp, s[i][i], mu[i][i], rep_f0[i][i], rep_rc[i][i]);
  }
}

void PairPfsph::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fprintf(fp, "%d %d", i, j);
      write_coeffs(fp, s[i][j], mu[i][j], rep_f0[i][j], rep_rc[i][j]);
    }
}

/* ----------------------------------------------------------------------
   s, mu and the repulsion amplitude for fix adapt (it calls reinit(),
   which re-derives coh1/coh2 and checks the repulsion coefficients), and
   the noise's temperature (a scalar, checked at each force evaluation)
------------------------------------------------------------------------- */

void *PairPfsph::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "s") == 0) return (void *) s;
  if (strcmp(str, "mu") == 0) return (void *) mu;
  if (strcmp(str, "repulsion") == 0) return (void *) rep_f0;
  dim = 0;
  if (strcmp(str, "cut_global") == 0) return (void *) &cut_global;
  if (strcmp(str, "temperature") == 0) return (void *) &temperature;
  return nullptr;
}
