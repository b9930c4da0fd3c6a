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
   fix pfsph/check: the detectors run in post_force, every N steps.  At that
   point of step n the forces f(n) of the step are complete (pair and the
   fixes defined before this one) and have not yet entered the velocities
   (final_integrate) nor fix pfsph/dt's next time step (end_of_step), so a
   non-finite force is named where it first appears, whatever the order of
   the fixes.  Positions x(n) and densities rho(n) are those the forces were
   computed from.  One MPI_Allreduce of the counts per check; the offending
   atom is found with further reductions only when a detector fires, and
   every rank then calls error->all with the same message (no rank waits).
------------------------------------------------------------------------- */

#include "fix_pfsph_check.h"

#include "fix_pfsph_density.h"
#include "pair_pfsph.h"
#include "pfsph_citation.h"
#include "pfsph_lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double INF = std::numeric_limits<double>::infinity();
// lost atoms are named from a bit map of the group's IDs at setup (32 IDs a
// word, summed over ranks: each ID lives on one rank, so the sum is an OR);
// above this many IDs the map (16 MB) is not kept and only the count is given
static constexpr tagint MAX_TRACKED_TAG = 1 << 26;
static constexpr int TAG_BITS = 32;
// the height map of 'zwall local' has at most this many bins
static constexpr bigint MAX_BINS = 10000000;
// lost atom IDs listed in a message
static constexpr int LOST_SHOWN = 10;
// 'dt' alone: the run stops when dt falls below this fraction of the first
// step's dt (the calibrated demo's dt stays within 0.16 of its first value)
static constexpr double DEFAULT_DT_COLLAPSE = 1.0e-3;
// 'leak' without 'depth': the tolerated depth below the wall top, in units of
// the kernel support h.  Fluid particles in the hollows of a column wall's top
// layer sit up to 0.12 h below its centres; one layer spacing at density 39.2
// is 0.294 h, and fluid that entered the wall sits 0.45 h deep
// (docs/calibration.md, section 4.4)
static constexpr double DEFAULT_LEAK_DEPTH = 0.2;

static const char *const DETECTOR_NAME[] = {"finite", "density", "lost", "leak", "dt"};
static const char *const QUANTITY_NAME[] = {"position x", "velocity v", "force f"};

/* ---------------------------------------------------------------------- */

FixPfsphCheck::FixPfsphCheck(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), action(ERROR), density_range_given(false), rho_lo(0.0), rho_hi(INF),
    density(nullptr), natoms_setup(0), step_setup(0), maxtag_setup(0), wall_group(-1),
    wall_groupbit(0), zwall_mode(ZWALL_AUTO), zwall_given(0.0), leak_depth(-1.0), bin_size(0.0),
    ztop(-INF), nbinx(0), nbiny(0), binx(0.0), biny(0.0), dt_min(0.0), dt_factor(0.0),
    dt_first(0.0), dt_low(false), dt_fix(nullptr), last_depth(0.0)
{
  PFSPH::cite(lmp);    // the papers of the model (pfsph_citation.h)
  for (int d = 0; d < NDETECTORS; d++) {
    enabled[d] = false;
    last_count[d] = warned_count[d] = 0;
  }
  nevery = 1;

  int iarg = 3;
  auto need = [&](int n, const char *what) {
    if (iarg + n >= narg)
      error->all(FLERR, "Fix pfsph/check keyword '{}' needs {}", arg[iarg], what);
  };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "every") {
      need(1, "a number of steps N");
      nevery = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nevery <= 0) error->all(FLERR, "Fix pfsph/check every must be > 0, not {}", nevery);
      iarg += 2;
    } else if (key == "finite") {
      enabled[FINITE] = true;
      iarg += 1;
    } else if (key == "density") {
      enabled[DENSITY] = true;
      iarg += 1;
      // optional range: two numbers
      if (iarg + 1 < narg && utils::is_double(arg[iarg]) && utils::is_double(arg[iarg + 1])) {
        rho_lo = utils::numeric(FLERR, arg[iarg], false, lmp);
        rho_hi = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(rho_lo < rho_hi))
          error->all(FLERR, "Fix pfsph/check density range needs lo < hi, not {} {}", arg[iarg],
                     arg[iarg + 1]);
        density_range_given = true;
        iarg += 2;
      }
    } else if (key == "lost") {
      enabled[LOST] = true;
      iarg += 1;
    } else if (key == "leak") {
      need(1, "a wall group");
      enabled[LEAK] = true;
      wall_group = group->find(arg[iarg + 1]);
      if (wall_group < 0)
        error->all(FLERR, "Fix pfsph/check leak: group '{}' does not exist", arg[iarg + 1]);
      iarg += 2;
      // its options, zwall and depth, in any order
      while (iarg < narg) {
        if (strcmp(arg[iarg], "zwall") == 0) {
          need(1, "auto, local BIN or a height Z");
          if (strcmp(arg[iarg + 1], "auto") == 0) {
            zwall_mode = ZWALL_AUTO;
            iarg += 2;
          } else if (strcmp(arg[iarg + 1], "local") == 0) {
            iarg += 1;
            need(1, "a bin size after 'local'");
            zwall_mode = ZWALL_LOCAL;
            bin_size = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
            if (!(bin_size > 0.0))
              error->all(FLERR, "Fix pfsph/check leak zwall local bin size must be > 0, not {}",
                         arg[iarg + 1]);
            iarg += 2;
          } else {
            zwall_mode = ZWALL_GIVEN;
            zwall_given = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
            iarg += 2;
          }
        } else if (strcmp(arg[iarg], "depth") == 0) {
          need(1, "a depth D");
          leak_depth = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
          if (!(leak_depth >= 0.0))
            error->all(FLERR, "Fix pfsph/check leak depth must be >= 0, not {}", arg[iarg + 1]);
          iarg += 2;
        } else {
          break;
        }
      }
    } else if (key == "dt") {
      enabled[DT] = true;
      iarg += 1;
      // 'dt' alone: collapse by the default factor
      if (iarg < narg && (strcmp(arg[iarg], "min") == 0 || strcmp(arg[iarg], "collapse") == 0)) {
        if (iarg + 1 >= narg) error->all(FLERR, "Fix pfsph/check dt {} needs a value", arg[iarg]);
        const double value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (strcmp(arg[iarg], "min") == 0) {
          if (!(value > 0.0))
            error->all(FLERR, "Fix pfsph/check dt min must be > 0, not {}", arg[iarg + 1]);
          dt_min = value;
        } else {
          if (!(value > 0.0 && value < 1.0))
            error->all(FLERR, "Fix pfsph/check dt collapse factor must lie in (0, 1), not {}",
                       arg[iarg + 1]);
          dt_factor = value;
        }
        iarg += 2;
      }
    } else if (key == "action") {
      need(1, "error or warn");
      if (strcmp(arg[iarg + 1], "error") == 0)
        action = ERROR;
      else if (strcmp(arg[iarg + 1], "warn") == 0)
        action = WARN;
      else
        error->all(FLERR, "Fix pfsph/check action must be error or warn, not '{}'", arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Unknown fix pfsph/check keyword '{}' (expected every, finite, density, lost, "
                 "leak, dt or action)",
                 key);
    }
  }

  if (enabled[DT] && dt_min == 0.0 && dt_factor == 0.0) dt_factor = DEFAULT_DT_COLLAPSE;

  // no detector named: the three that need no argument
  bool any = false;
  for (bool on : enabled) any = any || on;
  if (!any) enabled[FINITE] = enabled[DENSITY] = enabled[LOST] = true;

  vector_flag = 1;
  size_vector = 5;
  global_freq = nevery;
  extvector = 0;
}

/* ---------------------------------------------------------------------- */

int FixPfsphCheck::setmask()
{
  int mask = 0;
  // PRE_EXCHANGE for setup_pre_exchange() only: pre_exchange() is empty
  mask |= PRE_EXCHANGE;
  mask |= POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixPfsphCheck::init()
{
  if (!atom->tag_enable) error->all(FLERR, "Fix pfsph/check requires atom IDs");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix pfsph/check does not support run_style respa");

  if (enabled[DENSITY]) {
    auto fixes = FixPfsphDensity::find(modify);
    if (fixes.empty()) error->all(FLERR, "Fix pfsph/check density requires fix pfsph/density");
    density = fixes.front();
    if (density_range_given) {
      density_range_origin = "the range given to fix pfsph/check";
    } else if (density->eos.kind == PfsphEquationOfState::VDW && density->eos.b > 0.0) {
      rho_lo = 0.0;
      rho_hi = density->eos.scale / density->eos.b;
      density_range_origin = "the usable range of the van der Waals EOS (0 < rho < scale/b)";
    } else {
      rho_lo = 0.0;
      rho_hi = INF;
      density_range_origin = "the usable range of the EOS (rho > 0)";
    }
  }

  if (enabled[DT]) {
    auto fixes = PFSPH::fixes_of_style(modify, "pfsph/dt");
    if (fixes.empty())
      error->all(FLERR,
                 "Fix pfsph/check dt requires fix pfsph/dt (without it the time step is "
                 "constant)");
    dt_fix = fixes.front();
  }

  if (enabled[LEAK]) {
    // the group may have been redefined since the fix was
    wall_groupbit = group->bitmask[wall_group];
    if (leak_depth < 0.0) {
      auto pair = PairPfsph::find(force);
      if (!pair)
        error->all(FLERR,
                   "Fix pfsph/check leak without 'depth' needs pair_style pfsph (the "
                   "default depth is {} h)",
                   DEFAULT_LEAK_DEPTH);
      leak_depth = DEFAULT_LEAK_DEPTH * pair->support();
    }
    if (zwall_mode == ZWALL_LOCAL && domain->triclinic)
      error->all(FLERR, "Fix pfsph/check leak zwall local requires an orthogonal box");
  }
}

/* ---------------------------------------------------------------------- */

void FixPfsphCheck::setup_pre_exchange()
{
  // before LAMMPS's own test of the positions (Domain::pbc(), which names no
  // atom) and before the setup of fix pfsph/dt, whatever the order of the fixes
  if (enabled[FINITE]) check(XV);
}

void FixPfsphCheck::setup(int)
{
  if (enabled[LOST]) setup_lost();
  if (enabled[LEAK]) setup_leak();
  dt_low = false;
  check(SETUP);
}

/* ---------------------------------------------------------------------- */

void FixPfsphCheck::post_force(int)
{
  // the reference of 'dt collapse': the step of the first step this fix sees,
  // chosen by fix pfsph/dt at the setup of the run
  if (dt_first == 0.0) dt_first = update->dt;
  if (update->ntimestep % nevery) return;
  check(STEP);
}

/* ----------------------------------------------------------------------
   lost: the atoms of the group now, and a bit map of their IDs
------------------------------------------------------------------------- */

void FixPfsphCheck::setup_lost()
{
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  bigint n = 0;
  tagint maxtag = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      n++;
      maxtag = MAX(maxtag, tag[i]);
    }
  MPI_Allreduce(&n, &natoms_setup, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  MPI_Allreduce(&maxtag, &maxtag_setup, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  step_setup = update->ntimestep;
  warned_count[LOST] = 0;

  tags_setup.clear();
  if (maxtag_setup > MAX_TRACKED_TAG) return;
  const int nwords = static_cast<int>(maxtag_setup / TAG_BITS) + 1;
  std::vector<bigint> mine(nwords, 0);
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) mine[tag[i] / TAG_BITS] |= bigint(1) << (tag[i] % TAG_BITS);
  tags_setup.assign(nwords, 0);
  MPI_Allreduce(mine.data(), tags_setup.data(), nwords, MPI_LMP_BIGINT, MPI_SUM, world);
}

/* ----------------------------------------------------------------------
   the IDs of the group at setup that are gone now: the first nshow of them
------------------------------------------------------------------------- */

void FixPfsphCheck::count_lost_ids(std::vector<tagint> &ids, bigint &nlost, int nshow)
{
  ids.clear();
  nlost = 0;
  if (tags_setup.empty()) return;
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nwords = static_cast<int>(tags_setup.size());
  std::vector<bigint> mine(nwords, 0), now(nwords, 0);
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && tag[i] <= maxtag_setup)
      mine[tag[i] / TAG_BITS] |= bigint(1) << (tag[i] % TAG_BITS);
  MPI_Allreduce(mine.data(), now.data(), nwords, MPI_LMP_BIGINT, MPI_SUM, world);
  for (int w = 0; w < nwords; w++) {
    const bigint gone = tags_setup[w] & ~now[w];
    if (!gone) continue;
    for (int b = 0; b < TAG_BITS; b++)
      if (gone & (bigint(1) << b)) {
        nlost++;
        if (static_cast<int>(ids.size()) < nshow)
          ids.push_back(static_cast<tagint>(w) * TAG_BITS + b);
      }
  }
}

/* ----------------------------------------------------------------------
   leak: the top of the wall, once per run (the wall must not move in a run)
------------------------------------------------------------------------- */

void FixPfsphCheck::setup_leak()
{
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  double **x = atom->x;

  bigint nwall = 0, nwall_all = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & wall_groupbit) nwall++;
  MPI_Allreduce(&nwall, &nwall_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (zwall_mode != ZWALL_GIVEN && nwall_all == 0)
    error->all(FLERR, "Fix pfsph/check leak: wall group {} has no atoms", group->names[wall_group]);

  if (zwall_mode == ZWALL_GIVEN) {
    ztop = zwall_given;
  } else if (zwall_mode == ZWALL_AUTO) {
    double top = -INF;
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & wall_groupbit) top = MAX(top, x[i][2]);
    MPI_Allreduce(&top, &ztop, 1, MPI_DOUBLE, MPI_MAX, world);
  } else {
    // height map: the highest wall atom of each bin, then of each bin's 3 x 3
    // neighbourhood (so that a bin without a wall column still has a top)
    nbinx = MAX(1, static_cast<int>(domain->xprd / bin_size));
    nbiny = MAX(1, static_cast<int>(domain->yprd / bin_size));
    if (bigint(nbinx) * nbiny > MAX_BINS)
      error->all(FLERR, "Fix pfsph/check leak zwall local: {} x {} bins of size {} are too many",
                 nbinx, nbiny, bin_size);
    binx = domain->xprd / nbinx;
    biny = domain->yprd / nbiny;
    const int nbins = nbinx * nbiny;
    std::vector<double> mine(nbins, -INF), top(nbins, -INF);
    local_top.assign(nbins, -INF);
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & wall_groupbit) {
        // wall_top_at() with the raw bins: local_top is still -inf
        int ix = static_cast<int>(std::floor((x[i][0] - domain->boxlo[0]) / binx));
        int iy = static_cast<int>(std::floor((x[i][1] - domain->boxlo[1]) / biny));
        ix = MIN(MAX(ix, 0), nbinx - 1);
        iy = MIN(MAX(iy, 0), nbiny - 1);
        mine[ix * nbiny + iy] = MAX(mine[ix * nbiny + iy], x[i][2]);
      }
    MPI_Allreduce(mine.data(), top.data(), nbins, MPI_DOUBLE, MPI_MAX, world);
    const bool px = domain->xperiodic, py = domain->yperiodic;
    for (int ix = 0; ix < nbinx; ix++)
      for (int iy = 0; iy < nbiny; iy++) {
        double z = -INF;
        for (int dx = -1; dx <= 1; dx++)
          for (int dy = -1; dy <= 1; dy++) {
            int jx = ix + dx, jy = iy + dy;
            if (px) jx = (jx + nbinx) % nbinx;
            if (py) jy = (jy + nbiny) % nbiny;
            if (jx < 0 || jx >= nbinx || jy < 0 || jy >= nbiny) continue;
            z = MAX(z, top[jx * nbiny + jy]);
          }
        local_top[ix * nbiny + iy] = z;
      }
    double highest = -INF;
    for (double z : top) highest = MAX(highest, z);
    ztop = highest;
  }
}

/* ---------------------------------------------------------------------- */

double FixPfsphCheck::wall_top_at(const double *x) const
{
  if (zwall_mode != ZWALL_LOCAL) return ztop;
  int ix = static_cast<int>(std::floor((x[0] - domain->boxlo[0]) / binx));
  int iy = static_cast<int>(std::floor((x[1] - domain->boxlo[1]) / biny));
  // atoms may be slightly outside the box between neighbour list builds
  if (domain->xperiodic)
    ix = ((ix % nbinx) + nbinx) % nbinx;
  else
    ix = MIN(MAX(ix, 0), nbinx - 1);
  if (domain->yperiodic)
    iy = ((iy % nbiny) + nbiny) % nbiny;
  else
    iy = MIN(MAX(iy, 0), nbiny - 1);
  return local_top[ix * nbiny + iy];
}

/* ---------------------------------------------------------------------- */

double FixPfsphCheck::dt_threshold() const
{
  return MAX(dt_min, dt_factor * dt_first);
}

/* ----------------------------------------------------------------------
   the worst offender over all ranks (collective): the largest score, of
   those the lowest atom ID, and its values
------------------------------------------------------------------------- */

FixPfsphCheck::Offender FixPfsphCheck::reduce(const Offender &mine)
{
  Offender all;
  double score = mine.tag ? mine.score : -INF;
  MPI_Allreduce(&score, &all.score, 1, MPI_DOUBLE, MPI_MAX, world);
  tagint tag = (mine.tag && mine.score == all.score) ? mine.tag : MAXTAGINT;
  MPI_Allreduce(&tag, &all.tag, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  double values[4] = {0.0, 0.0, 0.0, 0.0};
  if (mine.tag == all.tag)
    for (int k = 0; k < 4; k++) values[k] = mine.values[k];
  MPI_Allreduce(values, all.values, 4, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

/* ----------------------------------------------------------------------
   the detectors; collective: every rank takes the same branches
------------------------------------------------------------------------- */

void FixPfsphCheck::check(int stage)
{
  const bool at_setup = stage != STEP;
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **fields = density ? density->fields : nullptr;
  const bigint step = update->ntimestep;

  // counts: group atoms, non-finite, density, leak
  bigint counts[4] = {0, 0, 0, 0};
  Offender worst[NDETECTORS];
  auto offend = [&](int d, double score, tagint id) {
    Offender &o = worst[d];
    if (o.tag == 0 || score > o.score || (score == o.score && id < o.tag)) {
      o.tag = id;
      o.score = score;
      return true;
    }
    return false;
  };

  // before the setup's neighbour lists: positions and velocities only (the
  // forces are the last run's and the densities not yet computed)
  const bool do_finite = enabled[FINITE];
  const bool do_density = enabled[DENSITY] && stage != XV;
  const bool do_leak = enabled[LEAK] && stage != XV;
  const int nquantities = stage == XV ? 2 : 3;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    counts[0]++;
    if (do_finite) {
      // 0 * (sum) is 0 for finite values and NaN otherwise: one branch per atom
      double sum = x[i][0] + x[i][1] + x[i][2] + v[i][0] + v[i][1] + v[i][2];
      if (nquantities == 3) sum += f[i][0] + f[i][1] + f[i][2];
      if (0.0 * sum != 0.0) {
        // a sum that overflowed is not a failure: look at each value
        double *const q[3] = {x[i], v[i], f[i]};
        int which = -1;
        for (int k = 0; k < nquantities && which < 0; k++)
          if (!std::isfinite(q[k][0]) || !std::isfinite(q[k][1]) || !std::isfinite(q[k][2]))
            which = k;
        if (which >= 0) {
          counts[1]++;
          if (offend(FINITE, 0.0, tag[i])) {
            worst[FINITE].values[0] = which;
            for (int k = 0; k < 3; k++) worst[FINITE].values[k + 1] = q[which][k];
          }
        }
      }
    }
    if (do_density) {
      const double rho = fields[i][0];
      if (!(rho > rho_lo && rho < rho_hi)) {
        counts[2]++;
        const double excess = std::isnan(rho) ? INF : (rho <= rho_lo ? rho_lo - rho : rho - rho_hi);
        if (offend(DENSITY, excess, tag[i])) worst[DENSITY].values[0] = rho;
      }
    }
    if (do_leak && !(mask[i] & wall_groupbit)) {
      const double top = wall_top_at(x[i]);
      const double depth = top - x[i][2];
      if (depth > leak_depth) {
        counts[3]++;
        if (offend(LEAK, depth, tag[i])) {
          worst[LEAK].values[0] = depth;
          worst[LEAK].values[1] = x[i][2];
          worst[LEAK].values[2] = top;
        }
      }
    }
  }

  bigint all[4];
  MPI_Allreduce(counts, all, 4, MPI_LMP_BIGINT, MPI_SUM, world);
  const bigint ngroup = all[0];
  bigint count[NDETECTORS] = {all[1], all[2], 0, all[3], 0};
  if (enabled[LOST] && !at_setup && ngroup < natoms_setup) count[LOST] = natoms_setup - ngroup;
  double threshold = 0.0;
  if (enabled[DT] && !at_setup) {
    threshold = dt_threshold();
    if (update->dt < threshold) count[DT] = 1;
  }
  for (int d = 0; d < NDETECTORS; d++) last_count[d] = count[d];
  last_depth = 0.0;

  bool fired = false;
  for (int d = 0; d < NDETECTORS; d++) fired = fired || count[d] > 0;
  if (!fired) {
    dt_low = false;
    return;
  }

  // the messages, in the same order on every rank (the reductions are collective)
  const char *gname = group->names[igroup];
  std::string message[NDETECTORS];
  if (count[FINITE]) {
    const Offender o = reduce(worst[FINITE]);
    const int which = static_cast<int>(o.values[0]);
    message[FINITE] = fmt::format(
        "Fix pfsph/check: non-finite {} of atom {} at step {}: ({}, {}, {}); {} atom(s) of group "
        "{} have a non-finite position, velocity or force",
        QUANTITY_NAME[which], o.tag, step, o.values[1], o.values[2], o.values[3], count[FINITE],
        gname);
  }
  if (count[DENSITY]) {
    const Offender o = reduce(worst[DENSITY]);
    message[DENSITY] = fmt::format(
        "Fix pfsph/check: density of atom {} at step {} is {:.8g}, outside ({:.8g}, {:.8g}), {}; "
        "{} atom(s) of group {} outside",
        o.tag, step, o.values[0], rho_lo, rho_hi, density_range_origin, count[DENSITY], gname);
  }
  if (count[LOST]) {
    std::vector<tagint> ids;
    bigint nlost = 0;
    count_lost_ids(ids, nlost, LOST_SHOWN);
    std::string named;
    if (ids.empty()) {
      named = "their IDs are not tracked";
    } else {
      named = (nlost > static_cast<bigint>(ids.size()))
          ? fmt::format("first {} lost atom IDs:", ids.size())
          : std::string("lost atom ID(s):");
      for (tagint id : ids) named += fmt::format(" {}", id);
    }
    message[LOST] = fmt::format(
        "Fix pfsph/check: {} atom(s) of group {} lost at step {}: {} of the {} at the setup of the "
        "run (step {}) are left; {}",
        count[LOST], gname, step, ngroup, natoms_setup, step_setup, named);
  }
  if (count[LEAK]) {
    const Offender o = reduce(worst[LEAK]);
    last_depth = o.values[0];
    message[LEAK] = fmt::format(
        "Fix pfsph/check: atom {} of group {} is {:.6g} below the top of wall group {} at step {} "
        "(z = {:.8g}, wall top z = {:.8g}{}); {} atom(s) of group {} more than depth {} below it",
        o.tag, gname, o.values[0], group->names[wall_group], step, o.values[1], o.values[2],
        zwall_mode == ZWALL_LOCAL ? ", local" : "", count[LEAK], gname, leak_depth);
  }
  if (count[DT]) message[DT] = dt_message(threshold);

  if (action == ERROR) {
    int first = -1;
    std::string also;
    for (int d = 0; d < NDETECTORS; d++)
      if (count[d]) {
        if (first < 0)
          first = d;
        else
          also += std::string(also.empty() ? "" : ", ") + DETECTOR_NAME[d];
      }
    report(message[first], also);
    return;
  }

  for (int d = 0; d < NDETECTORS; d++) {
    if (!count[d]) continue;
    if (d == DT) {
      if (!dt_low) report(message[d], "");
    } else if (count[d] > warned_count[d]) {
      report(message[d], "");
      warned_count[d] = count[d];
    }
  }
  dt_low = count[DT] > 0;
}

/* ----------------------------------------------------------------------
   the time step fell below its threshold: which limit of fix pfsph/dt bound
   it and the atom with the most extreme quantity of that limit (collective)
------------------------------------------------------------------------- */

std::string FixPfsphCheck::dt_message(double threshold)
{
  static const char *const LIMIT_NAME[] = {
      "none yet",         "velocity (eq. 20)", "acceleration (eq. 21)",
      "viscous (eq. 22)", "acoustic",          "dtmax"};
  static const char *const QUANTITY[] = {
      "", "largest |v|", "largest |a|", "smallest density", "largest c + |v|", ""};
  const int limit = static_cast<int>(dt_fix->compute_vector(1));
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  double **v = atom->v;
  double **f = atom->f;
  auto densities = FixPfsphDensity::find(modify);
  FixPfsphDensity *dens = densities.empty() ? nullptr : densities.front();

  std::string extreme;
  if (limit >= 1 && limit <= 4 && (limit < 3 || dens)) {
    Offender mine;
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      double value;
      if (limit == 1) {
        value = sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
      } else if (limit == 2) {
        const double m = rmass ? rmass[i] : mass[type[i]];
        value = sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]) / m;
      } else if (limit == 3) {
        value = dens->fields[i][0];
      } else {
        // the acoustic limit uses c_max + |v|_max: the atom with the largest c + |v|
        value = sqrt(MAX(0.0, dens->sound_speed_sq(dens->fields[i][0]))) +
            sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
      }
      const double score = limit == 3 ? -value : value;
      if (mine.tag == 0 || score > mine.score || (score == mine.score && tag[i] < mine.tag)) {
        mine.tag = tag[i];
        mine.score = score;
        mine.values[0] = value;
      }
    }
    const Offender o = reduce(mine);
    if (o.tag != MAXTAGINT)
      extreme = fmt::format(": atom {} has the {} of group {}, {:.6g}", o.tag, QUANTITY[limit],
                            group->names[igroup], o.values[0]);
  }

  std::string why;
  if (dt_factor * dt_first >= dt_min)
    why = fmt::format("dt collapse {} x the first step's dt {:.6g}", dt_factor, dt_first);
  else
    why = fmt::format("dt min {}", dt_min);
  return fmt::format(
      "Fix pfsph/check: time step collapsed at step {}: dt = {:.6g} is below {:.6g} ({}); fix "
      "pfsph/dt's {} limit binds{}",
      update->ntimestep, update->dt, threshold, why, LIMIT_NAME[MAX(0, MIN(limit, 5))], extreme);
}

/* ---------------------------------------------------------------------- */

void FixPfsphCheck::report(const std::string &message, const std::string &also)
{
  if (action == ERROR) {
    if (also.empty()) error->all(FLERR, message);
    error->all(FLERR, message + " (also firing: " + also + ")");
  }
  if (comm->me == 0) error->warning(FLERR, message);
}

/* ----------------------------------------------------------------------
   of the last check: 1 non-finite atoms, 2 atoms outside the density range,
   3 atoms lost since the setup, 4 leaked atoms, 5 depth of the deepest
------------------------------------------------------------------------- */

double FixPfsphCheck::compute_vector(int n)
{
  if (n < 4) return static_cast<double>(last_count[n]);
  return last_depth;
}
