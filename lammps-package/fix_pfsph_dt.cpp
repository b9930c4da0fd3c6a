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
   fix pfsph/dt: dt = min of
     cv  * min_i h / (3 |v_i|)                    (eq. 20)
     ca  * min_i sqrt(h / (3 |a_i|))              (eq. 21)
     cmu * min_i rho_i h^2 / (9 mu)               (eq. 22, mu: largest pair viscosity)
     cs  * (h/3) / (c_max + |v|_max)              (acoustic, c^2 = dP/drho)
     dtmax
------------------------------------------------------------------------- */

#include "fix_pfsph_dt.h"

#include "fix_pfsph_density.h"
#include "pair_pfsph.h"
#include "pfsph_citation.h"
#include "pfsph_lammps_compat.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double UNBOUNDED = std::numeric_limits<double>::infinity();

/* ---------------------------------------------------------------------- */

FixPfsphDt::FixPfsphDt(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), c_velocity(0.25), c_acceleration(0.25), c_viscous(1.0), c_acoustic(0.25),
    dtmax(0.0), h(0.0), mu_max(0.0), bound_by(0), density(nullptr), pfsph_pair(nullptr)
{
  PFSPH::cite(lmp);    // the papers of the model (pfsph_citation.h)
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/dt keyword '{}' needs a value", arg[iarg]);
    const std::string key = arg[iarg];
    const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(value > 0.0) || !std::isfinite(value))
      error->all(FLERR, "Fix pfsph/dt {} must be a finite number > 0, not {}", key, arg[iarg + 1]);
    if (key == "cv") c_velocity = value;
    else if (key == "ca") c_acceleration = value;
    else if (key == "cmu") c_viscous = value;
    else if (key == "cs") c_acoustic = value;
    else if (key == "dtmax") dtmax = value;
    else error->all(FLERR, "Unknown fix pfsph/dt keyword '{}'", key);
    iarg += 2;
  }

  time_depend = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 2 + NCRITERIA;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  for (double &limit : limits) limit = UNBOUNDED;
}

/* ---------------------------------------------------------------------- */

int FixPfsphDt::setmask()
{
  int mask = 0;
  mask |= END_OF_STEP;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixPfsphDt::init()
{
  auto pair = PairPfsph::find(force);
  if (!pair) error->all(FLERR, "Fix pfsph/dt requires pair_style pfsph");
  h = pair->support();
  pfsph_pair = pair;

  auto fixes = FixPfsphDensity::find(modify);
  if (fixes.empty()) error->all(FLERR, "Fix pfsph/dt requires fix pfsph/density");
  density = fixes.front();

  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix pfsph/dt does not support run_style respa");
}

/* ---------------------------------------------------------------------- */

void FixPfsphDt::setup(int)
{
  choose_timestep();
}

void FixPfsphDt::end_of_step()
{
  choose_timestep();
}

/* ---------------------------------------------------------------------- */

void FixPfsphDt::choose_timestep()
{
  double **v = atom->v;
  double **f = atom->f;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  double **fields = density->fields;
  // with 'neigh_modify include' (fix pfsph/wall/active) only the first
  // atom->nfirst owned atoms have neighbours, densities and pair forces
  const int nlocal = neighbor->includegroup ? atom->nfirst : atom->nlocal;

  // maxima of |v|^2, |a|^2, c^2 and -rho (for the smallest density)
  // read every step: fix adapt may change mu during a run
  mu_max = pfsph_pair->max_viscosity();
  // the thermal noise's random force is not an acceleration eq. 21 bounds
  // (it grows as 1/sqrt(dt), so it would shrink dt without end): the limit
  // takes the force without it.  The thermal velocities are in |v|max, so
  // eq. 20 and the acoustic limit bound dt by them (docs/model.md §12)
  const double *f_random = pfsph_pair->random_force();

  double local[4] = {0.0, 0.0, 0.0, -UNBOUNDED};
  for (int i = 0; i < nlocal; i++) {
    // density 0: a wall atom without lists (fix pfsph/wall/active), not computed
    if (!(mask[i] & groupbit) || !(fields[i][0] > 0.0)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    const double vsq = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
    double fx = f[i][0], fy = f[i][1], fz = f[i][2];
    if (f_random) {
      fx -= f_random[3 * i + 0];
      fy -= f_random[3 * i + 1];
      fz -= f_random[3 * i + 2];
    }
    const double fsq = fx * fx + fy * fy + fz * fz;
    local[0] = MAX(local[0], vsq);
    local[1] = MAX(local[1], fsq / (m * m));
    local[2] = MAX(local[2], density->sound_speed_sq(fields[i][0]));
    local[3] = MAX(local[3], -fields[i][0]);
  }
  double global[4];
  MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_MAX, world);
  const double vmax = sqrt(global[0]);
  const double amax = sqrt(global[1]);
  const double cmax = sqrt(global[2]);
  const double rho_min = -global[3];

  limits[VELOCITY - 1] = vmax > 0.0 ? c_velocity * h / (3.0 * vmax) : UNBOUNDED;
  limits[ACCELERATION - 1] = amax > 0.0 ? c_acceleration * sqrt(h / (3.0 * amax)) : UNBOUNDED;
  limits[VISCOUS - 1] =
      (mu_max > 0.0 && std::isfinite(rho_min)) ? c_viscous * rho_min * h * h / (9.0 * mu_max) : UNBOUNDED;
  limits[ACOUSTIC - 1] = (cmax + vmax > 0.0) ? c_acoustic * (h / 3.0) / (cmax + vmax) : UNBOUNDED;
  limits[DTMAX - 1] = dtmax > 0.0 ? dtmax : UNBOUNDED;

  double dt = UNBOUNDED;
  for (int k = 0; k < NCRITERIA; k++)
    if (limits[k] < dt) {
      dt = limits[k];
      bound_by = k + 1;
    }

  if (!std::isfinite(dt))
    error->all(FLERR,
               "Fix pfsph/dt: no criterion bounds the time step at step {} (atoms at rest, no "
               "viscosity, no sound speed); give 'dtmax'",
               update->ntimestep);
  if (!(dt > 0.0))
    error->all(FLERR, "Fix pfsph/dt: time step {} at step {} is not positive (|v|max = {}, |a|max = {})",
               dt, update->ntimestep, vmax, amax);

  if (dt == update->dt) return;
  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (int i = 0; i < modify->nfix; i++) modify->fix[i]->reset_dt();
#if !PFSPH_LEGACY_LAMMPS_API
  // time-based output (dump/thermo every/time) exists from these versions on
  output->reset_dt();
#endif
}

/* ---------------------------------------------------------------------- */

double FixPfsphDt::compute_scalar()
{
  return update->dt;
}

/* ----------------------------------------------------------------------
   1: dt, 2: which criterion bound it (1 velocity, 2 acceleration,
   3 viscous, 4 acoustic, 5 dtmax), 3-7: the five limits
------------------------------------------------------------------------- */

double FixPfsphDt::compute_vector(int n)
{
  if (n == 0) return update->dt;
  if (n == 1) return bound_by;
  return limits[n - 2];
}
