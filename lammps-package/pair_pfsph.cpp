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
   The cohesion energy U(r) = integral_r^h |F| dr' (F = -dU/dr e) is tallied
   as the pair energy.
------------------------------------------------------------------------- */

#include "pair_pfsph.h"

#include "fix_pfsph_density.h"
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
    density(nullptr)
{
  single_enable = 1;
  restartinfo = 1;
  writedata = 1;
  reinitflag = 1;
}

/* ---------------------------------------------------------------------- */

PairPfsph::~PairPfsph()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(s);
    memory->destroy(mu);
    memory->destroy(coh1);
    memory->destroy(coh2);
  }
}

/* ---------------------------------------------------------------------- */

void PairPfsph::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  // atom->f is one contiguous nmax x 3 block (memory->create)
  SerialTally tally{this};
  eval(0, list->inum, eflag, atom->f ? atom->f[0] : nullptr, tally);

  if (vflag_fdotr) virial_fdotr_compute();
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
}

/* ----------------------------------------------------------------------
   pair_style pfsph CUTOFF [A a] [B b] [h1 f1] [h2 f2] [cohesion each|shared]
------------------------------------------------------------------------- */

void PairPfsph::settings(int narg, char **arg)
{
  if (narg < 1) PFSPH::missing_args(FLERR, "pair_style pfsph", error);
  cut_global = utils::numeric(FLERR, arg[0], false, lmp);
  if (cut_global <= 0.0) error->all(FLERR, "Pair style pfsph cutoff must be > 0, not {}", cut_global);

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
    } else {
      error->all(FLERR, "Unknown pair style pfsph keyword '{}'", key);
    }
    iarg += 2;
  }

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
   pair_coeff I J s mu
------------------------------------------------------------------------- */

void PairPfsph::coeff(int narg, char **arg)
{
  if (narg != 4)
    error->all(FLERR, "Pair coeff for pfsph needs exactly 'I J s mu' ({} arguments given)", narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const double s_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double mu_one = utils::numeric(FLERR, arg[3], false, lmp);
  if (s_one < 0.0) error->all(FLERR, "Pair pfsph interaction strength s must be >= 0, not {}", s_one);
  if (mu_one < 0.0) error->all(FLERR, "Pair pfsph viscosity mu must be >= 0, not {}", mu_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      s[i][j] = s_one;
      mu[i][j] = mu_one;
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

  s[j][i] = s[i][j];
  mu[j][i] = mu[i][j];
  coh1[i][j] = coh1[j][i] = s[i][j] * coh_A * kernel1.alpha;
  coh2[i][j] = coh2[j][i] = s[i][j] * coh_B * kernel2.alpha;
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
   central part of the pair force (pressure + cohesion); the viscous force
   depends on velocities and is not along r, so it is not included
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
  fforce = (cohesion_force(itype, jtype, r) - mi * mj * kernel.derivative(r) * p_rho2_sum) / r;
  return cohesion_energy(itype, jtype, r);
}

/* ---------------------------------------------------------------------- */

void PairPfsph::write_restart_settings(FILE *fp)
{
  fwrite(&cut_global, sizeof(double), 1, fp);
  fwrite(&coh_A, sizeof(double), 1, fp);
  fwrite(&coh_B, sizeof(double), 1, fp);
  fwrite(&coh_f1, sizeof(double), 1, fp);
  fwrite(&coh_f2, sizeof(double), 1, fp);
  fwrite(&cohesion, sizeof(int), 1, fp);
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
  }
  MPI_Bcast(&cut_global, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_A, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_B, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_f1, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&coh_f2, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&cohesion, 1, MPI_INT, 0, world);
  setup_kernels();
}

/* ---------------------------------------------------------------------- */

void PairPfsph::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&s[i][j], sizeof(double), 1, fp);
        fwrite(&mu[i][j], sizeof(double), 1, fp);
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
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &s[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &mu[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&s[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&mu[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

/* ---------------------------------------------------------------------- */

void PairPfsph::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) fprintf(fp, "%d %.17g %.17g\n", i, s[i][i], mu[i][i]);
}

void PairPfsph::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      fprintf(fp, "%d %d %.17g %.17g\n", i, j, s[i][j], mu[i][j]);
}

/* ----------------------------------------------------------------------
   s and mu for fix adapt (it calls reinit(), which re-derives coh1/coh2)
------------------------------------------------------------------------- */

void *PairPfsph::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "s") == 0) return (void *) s;
  if (strcmp(str, "mu") == 0) return (void *) mu;
  dim = 0;
  if (strcmp(str, "cut_global") == 0) return (void *) &cut_global;
  return nullptr;
}
