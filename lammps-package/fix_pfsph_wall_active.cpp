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
   fix pfsph/wall/active: only the part of a frozen wall within reach of
   the fluid takes part in binning, neighbour lists and communication.

   How LAMMPS restricts work to a group (atom_modify first, neigh_modify
   include, comm_modify group):
     * comm->exchange() ends with atom->first_reorder(): owned atoms of the
       first group move to the front, atom->nfirst counts them;
     * comm->borders() sends, on its first swaps, only atoms i < nfirst;
     * the neighbour build bins owned atoms i < nfirst (and all ghosts) and
       makes lists for i < nfirst; the distance check of the rebuild
       trigger runs over i < nfirst;
     * Verlet::force_clear() clears forces of i < nfirst and the ghosts.
   This fix decides, on every reneighbouring step, which wall atoms belong
   to the first ("active") group: pre_exchange() runs before
   comm->exchange(), so the new membership takes effect at the same
   rebuild.

   Which wall atoms: every wall atom within `reach` of a fluid atom, where
   reach = neighbour cutoff (pair cutoff + skin) + margin, plus one more
   pair cutoff when the wall density is summed (eq. 16: a wall atom next
   to the fluid needs its own wall neighbours).  Fluid atoms are found on
   a global grid of cells of side >= reach, one bit per cell: every rank
   marks the cells of its own fluid atoms, the bits are OR-ed over all
   ranks, and a wall atom is active when a cell within SUBCELLS cells of
   its own (periodic images included) holds fluid; cells are at least
   reach / SUBCELLS wide.  That is a superset of the
   wall atoms within reach, found from owned atoms only, so it needs no
   ghost atoms (there are none before the first borders()) and no larger
   communication cutoff.

   Why the superset is enough for forces identical to a run without the
   economy: the wall is frozen, and until the next rebuild every fluid
   atom moves less than skin/2 (the rebuild trigger), so a fluid-wall pair
   that comes within the pair cutoff h before the next rebuild is closer
   than h + skin/2 at this one; both atoms are then active, the wall atom
   is sent as a ghost where the fluid atom lives, and the pair is in the
   list.  Pairs of an inactive wall atom are all beyond h of every fluid
   atom until the next rebuild: their kernel terms are exactly zero.
------------------------------------------------------------------------- */

#include "fix_pfsph_wall_active.h"

#include "fix_pfsph_density.h"
#include "pair_pfsph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

// largest grid, in cells (1 bit each): beyond it the cells grow
static constexpr double MAX_CELLS = 67108864.0;    // 2^26, 8 MB of bits
// cells per reach: cells of side >= reach / SUBCELLS, dilated by SUBCELLS cells; the active
// set reaches (1 + 1/SUBCELLS) reach at most from the fluid, diagonals aside (2: 1.5 reach)
static constexpr int SUBCELLS = 2;

namespace {
// Comm::bordergroup (the group of comm_modify group) and Atom::setup_sort_bins()
// are protected and have no public counterpart; pointers to them, taken inside
// derived classes, reach them
struct BorderGroup : Comm {
  static int of(Comm *comm) { return comm->*(&BorderGroup::bordergroup); }
};
struct SortBins : Atom {
  static void setup(Atom *atom) { (atom->*(&SortBins::setup_sort_bins))(); }
};
}    // namespace

/* ---------------------------------------------------------------------- */

FixPfsphWallActive::FixPfsphWallActive(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), fluid_group(-1), fluid_groupbit(0), active_group(-1), active_groupbit(0),
    margin(0.0), sortfreq(1000), next_sort(0), summed_wall(false), reach(0.0), nactive_local(0), nupdates(0), grid_natoms(-1),
    wall_cell(nullptr), nmax(0)
{
  for (int d = 0; d < 3; d++) {
    ncell[d] = 1;
    cell_lo[d] = cell_inv[d] = grid_prd[d] = 0.0;
  }
  nswitch_local[0] = nswitch_local[1] = 0;
  if (narg < 4)
    error->all(FLERR, "Illegal fix pfsph/wall/active command: expected 'fix ID WALLGROUP "
               "pfsph/wall/active FLUIDGROUP [margin D] [sort N]'");
  fluid_group = group->find(arg[3]);
  if (fluid_group < 0)
    error->all(FLERR, "Fix pfsph/wall/active: fluid group '{}' does not exist", arg[3]);
  if (fluid_group == igroup)
    error->all(FLERR, "Fix pfsph/wall/active: the fluid group '{}' is the wall group", arg[3]);
  if (igroup == 0)
    error->all(FLERR, "Fix pfsph/wall/active: the wall group cannot be 'all'");
  fluid_groupbit = group->bitmask[fluid_group];

  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "margin") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/wall/active keyword margin needs a value");
      margin = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(margin >= 0.0) || !std::isfinite(margin))
        error->all(FLERR, "Fix pfsph/wall/active margin must be a finite number >= 0, not {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "sort") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/wall/active keyword sort needs a value");
      sortfreq = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (sortfreq < 0)
        error->all(FLERR, "Fix pfsph/wall/active sort must be >= 0 steps (0: no sorting), not {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown fix pfsph/wall/active keyword '{}' (expected margin or sort)",
                 arg[iarg]);
    }
  }

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  maxexchange = 1;

  // the cached cells of the wall atoms travel with them
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
}

/* ---------------------------------------------------------------------- */

FixPfsphWallActive::~FixPfsphWallActive()
{
  // fixes deleted when LAMMPS is: unregister while the fix is still known
  if (modify->nfix) atom->delete_callback(id, Atom::GROW);
  memory->destroy(wall_cell);
}

/* ---------------------------------------------------------------------- */

int FixPfsphWallActive::setmask()
{
  int mask = 0;
  mask |= PRE_EXCHANGE;
  mask |= MIN_PRE_EXCHANGE;
  return mask;
}

/* ----------------------------------------------------------------------
   the commands the economy needs, named in the errors
------------------------------------------------------------------------- */

void FixPfsphWallActive::init()
{
  if (!PairPfsph::find(force)) error->all(FLERR, "Fix pfsph/wall/active requires pair_style pfsph");
  if (FixPfsphDensity::find(modify).empty())
    error->all(FLERR, "Fix pfsph/wall/active requires fix pfsph/density");
  int count = 0;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "pfsph/wall/active") == 0) count++;
  if (count > 1) error->all(FLERR, "Only one fix pfsph/wall/active may be defined");
  if (domain->triclinic)
    error->all(FLERR, "Fix pfsph/wall/active requires an orthogonal simulation box");

  const char *wall = group->names[igroup];
  const char *fluid = group->names[fluid_group];
  if (!atom->firstgroupname)
    error->all(FLERR,
               "Fix pfsph/wall/active needs 'atom_modify first GROUP' with a group of its own "
               "(e.g. 'group active type ...' holding the fluid group {}); none is set",
               fluid);
  active_group = group->find(atom->firstgroupname);
  if (active_group < 0)
    error->all(FLERR, "Fix pfsph/wall/active: atom_modify first group '{}' does not exist",
               atom->firstgroupname);
  if (active_group == igroup || active_group == fluid_group)
    error->all(FLERR,
               "Fix pfsph/wall/active: the atom_modify first group '{}' must be a group of its "
               "own, not the wall group {} or the fluid group {} (the fix rewrites which wall "
               "atoms belong to it)",
               atom->firstgroupname, wall, fluid);
  active_groupbit = group->bitmask[active_group];
  if (neighbor->includegroup != active_group)
    error->all(FLERR,
               "Fix pfsph/wall/active needs 'neigh_modify include {}' (the atom_modify first "
               "group); neighbour lists are now built for group '{}'",
               atom->firstgroupname, group->names[neighbor->includegroup]);
  const int bordergroup = BorderGroup::of(comm);
  if (bordergroup != active_group)
    error->all(FLERR,
               "Fix pfsph/wall/active needs 'comm_modify group {}' (the atom_modify first "
               "group); ghost atoms are now sent for group '{}'",
               atom->firstgroupname, group->names[bordergroup]);
}

/* ---------------------------------------------------------------------- */

void FixPfsphWallActive::setup_pre_exchange()
{
  check_setup();
  grid_natoms = -1;    // a new grid at every run: the box or the atoms may have changed
  update_active(true);
  const double nactive = compute_scalar();    // collective, as group->count()
  const bigint nwall = group->count(igroup);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix pfsph/wall/active: wall density {}, reach {:.6g}: {:.0f} of {} wall atoms "
                   "active\n",
                   summed_wall ? "summed" : "constant", reach, nactive, nwall);
}

void FixPfsphWallActive::pre_exchange()
{
  update_active(false);
}

void FixPfsphWallActive::min_pre_exchange()
{
  update_active(false);
}

/* ----------------------------------------------------------------------
   checks that need the atoms, at the setup of every run
------------------------------------------------------------------------- */

void FixPfsphWallActive::check_setup()
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  auto density = FixPfsphDensity::find(modify).front();
  const int constant_bit = density->constant_bit();

  // fixes that move atoms (time_integrate): none may move a wall atom
  std::vector<Fix *> movers;
  for (int k = 0; k < modify->nfix; k++)
    if (modify->fix[k]->time_integrate) movers.push_back(modify->fix[k]);

  // 0: wall atoms also in the fluid group, 1: non-wall atoms outside the active group,
  // 2: wall atoms without the constant density, 3..: wall atoms integrated by movers[k]
  std::vector<bigint> local(3 + movers.size(), 0), all(local.size(), 0);
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & groupbit) {
      if (mask[i] & fluid_groupbit) local[0]++;
      if (!(mask[i] & constant_bit)) local[2]++;
      for (size_t k = 0; k < movers.size(); k++)
        if (mask[i] & movers[k]->groupbit) local[3 + k]++;
    } else if (!(mask[i] & active_groupbit)) {
      local[1]++;
    }
  }
  MPI_Allreduce(local.data(), all.data(), (int) local.size(), MPI_LMP_BIGINT, MPI_SUM, world);

  const char *wall = group->names[igroup];
  if (all[0])
    error->all(FLERR, "Fix pfsph/wall/active: {} atoms are in both the wall group {} and the "
               "fluid group {}", all[0], wall, group->names[fluid_group]);
  if (all[1])
    error->all(FLERR,
               "Fix pfsph/wall/active: {} atoms outside the wall group {} are not in the "
               "atom_modify first group {}; only wall atoms may leave the neighbour lists (put "
               "every fluid atom in group {})",
               all[1], wall, group->names[active_group], group->names[active_group]);
  for (size_t k = 0; k < movers.size(); k++)
    if (all[3 + k])
      error->all(FLERR,
                 "Fix pfsph/wall/active: fix {} ({}) moves {} atoms of the wall group {}; the "
                 "wall must be frozen (inactive wall atoms are not watched by the rebuild "
                 "trigger)",
                 movers[k]->id, movers[k]->style, all[3 + k], wall);
  summed_wall = all[2] > 0;
}

/* ----------------------------------------------------------------------
   the grid for the current box: cells of side >= reach / SUBCELLS in every
   direction; every cached wall cell is forgotten
------------------------------------------------------------------------- */

void FixPfsphWallActive::setup_grid()
{
  const double h = PairPfsph::find(force)->support();
  reach = neighbor->cutneighmax + margin + (summed_wall ? h : 0.0);
  double total = 1.0;
  for (int d = 0; d < 3; d++) {
    ncell[d] = MAX(1, static_cast<int>(domain->prd[d] * SUBCELLS / reach));
    total *= ncell[d];
  }
  if (total > MAX_CELLS) {
    const double shrink = cbrt(MAX_CELLS / total);
    for (int d = 0; d < 3; d++) ncell[d] = MAX(1, static_cast<int>(ncell[d] * shrink));
  }
  for (int d = 0; d < 3; d++) {
    cell_lo[d] = domain->boxlo[d];
    grid_prd[d] = domain->prd[d];
    cell_inv[d] = ncell[d] / domain->prd[d];
  }
  const size_t nwords = ((size_t) ncell[0] * ncell[1] * ncell[2] + 63) / 64;
  core.assign(nwords, 0);
  near.assign(nwords, 0);
  for (int i = 0; i < nmax; i++) wall_cell[i] = -1;
  grid_natoms = atom->natoms;
}

/* ----------------------------------------------------------------------
   a periodic box length or origin changed (fix deform, change_box), or
   atoms were added or removed: the cached cells do not hold
------------------------------------------------------------------------- */

bool FixPfsphWallActive::grid_is_stale() const
{
  if (grid_natoms != atom->natoms) return true;
  for (int d = 0; d < 3; d++)
    if (domain->periodicity[d] && (domain->boxlo[d] != cell_lo[d] || domain->prd[d] != grid_prd[d]))
      return true;
  return false;
}

/* ----------------------------------------------------------------------
   cell of a position: periodic dimensions wrap, others clamp (in a
   shrink-wrapped dimension the grid keeps the box of the setup; clamping
   keeps atoms closer than SUBCELLS cells within SUBCELLS cells).  Atoms
   lie less than a box length outside the periodic box (they moved less
   than the skin since they were last wrapped), so the cast of a positive
   number is floor() and one wrap suffices.
------------------------------------------------------------------------- */

int FixPfsphWallActive::cell_of(const double *x) const
{
  int c[3];
  for (int d = 0; d < 3; d++) {
    const int n = ncell[d];
    int k = static_cast<int>((x[d] - cell_lo[d]) * cell_inv[d] + n) - n;
    if (domain->periodicity[d]) {
      if (k < 0) k += n;
      else if (k >= n) k -= n;
      if (k < 0 || k >= n) {    // far outside: not after a normal step
        k %= n;
        if (k < 0) k += n;
      }
    } else {
      k = MAX(0, MIN(n - 1, k));
    }
    c[d] = k;
  }
  return (c[2] * ncell[1] + c[1]) * ncell[0] + c[0];
}

/* ----------------------------------------------------------------------
   set the active bit of every owned wall atom near fluid, clear the others
------------------------------------------------------------------------- */

void FixPfsphWallActive::update_active(bool setup)
{
  // one grid per run; the fluid is binned anew each time, the frozen wall once
  int stale = grid_is_stale() ? 1 : 0, stale_any = 0;
  MPI_Allreduce(&stale, &stale_any, 1, MPI_INT, MPI_MAX, world);
  if (stale_any) setup_grid();
  else {
    std::fill(core.begin(), core.end(), 0);
    std::fill(near.begin(), near.end(), 0);
  }
  double **x = atom->x;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  for (int i = 0; i < nlocal; i++)
    if (mask[i] & fluid_groupbit) {
      const int c = cell_of(x[i]);
      core[c >> 6] |= uint64_t(1) << (c & 63);
    }
  MPI_Allreduce(MPI_IN_PLACE, core.data(), (int) core.size(), MPI_UINT64_T, MPI_BOR, world);

  // near = core dilated by SUBCELLS cells in every direction (periodic images wrap)
  const int nx = ncell[0], ny = ncell[1], nz = ncell[2];
  const int *periodic = domain->periodicity;
  auto wrap = [](int k, int n, int periodic_dim) {
    if (k >= 0 && k < n) return k;
    if (!periodic_dim) return -1;
    k %= n;
    return k < 0 ? k + n : k;
  };
  for (size_t w = 0; w < core.size(); w++) {
    uint64_t bits = core[w];
    while (bits) {
      const int b = __builtin_ctzll(bits);
      bits &= bits - 1;
      const int c = static_cast<int>(w * 64 + b);
      const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      for (int dz = -SUBCELLS; dz <= SUBCELLS; dz++) {
        const int kz = wrap(cz + dz, nz, periodic[2]);
        if (kz < 0) continue;
        for (int dy = -SUBCELLS; dy <= SUBCELLS; dy++) {
          const int ky = wrap(cy + dy, ny, periodic[1]);
          if (ky < 0) continue;
          for (int dx = -SUBCELLS; dx <= SUBCELLS; dx++) {
            const int kx = wrap(cx + dx, nx, periodic[0]);
            if (kx < 0) continue;
            const int k = (kz * ny + ky) * nx + kx;
            near[k >> 6] |= uint64_t(1) << (k & 63);
          }
        }
      }
    }
  }

  bigint nactive = 0, joined = 0, left = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      if (wall_cell[i] < 0) wall_cell[i] = cell_of(x[i]);
      const int c = wall_cell[i];
      const bool was = mask[i] & active_groupbit;
      if ((near[c >> 6] >> (c & 63)) & 1) {
        mask[i] |= active_groupbit;
        nactive++;
        joined += !was;
      } else {
        mask[i] &= ~active_groupbit;
        left += was;
      }
    }
  nactive_local = nactive;
  nswitch_local[0] += joined;
  nswitch_local[1] += left;
  nupdates++;

  // LAMMPS does not sort atoms with atom_modify first: sort the active ones here, as
  // LAMMPS would (at the setup of a run and every sortfreq steps)
  if (sortfreq > 0 && (setup || update->ntimestep >= next_sort)) {
    sort_active();
    next_sort = (update->ntimestep / sortfreq) * sortfreq + sortfreq;
  }
}

/* ----------------------------------------------------------------------
   sort the owned atoms in space with LAMMPS's own atom sort (bins of half
   the neighbour cutoff over the sub-domain), which atom_modify first
   switches off; the atom_modify first reordering in comm->exchange(),
   right after this, then moves the active atoms to the front in that
   order.  Atom::sort() uses the slot behind the owned atoms for its swaps:
   here, before exchange() drops them, that is a ghost atom, so the atom
   map is cleared first, while it still matches the atoms (exchange()
   clears it again and borders() rebuilds it).
------------------------------------------------------------------------- */

void FixPfsphWallActive::sort_active()
{
  if (atom->map_style) atom->map_clear();
  const int keep_freq = atom->sortfreq;
  const bigint keep_next = atom->nextsort;
  atom->sortfreq = sortfreq;    // Atom::sort() and its bins need a frequency > 0
  SortBins::setup(atom);
  atom->sort();
  atom->sortfreq = keep_freq;
  atom->nextsort = keep_next;
}

/* ----------------------------------------------------------------------
   active wall atoms (all ranks), as of the last update
------------------------------------------------------------------------- */

double FixPfsphWallActive::compute_scalar()
{
  bigint all = 0;
  MPI_Allreduce(&nactive_local, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return static_cast<double>(all);
}

/* ----------------------------------------------------------------------
   1: active wall atoms, 2: wall atoms, 3: reach (distance units),
   4: updates (reneighbourings) since the fix was defined, 5, 6: wall
   atoms that joined, left the active group in all those updates
------------------------------------------------------------------------- */

double FixPfsphWallActive::compute_vector(int n)
{
  if (n == 0) return compute_scalar();
  if (n == 1) return static_cast<double>(group->count(igroup));
  if (n == 2) return reach;
  if (n == 3) return static_cast<double>(nupdates);
  bigint all = 0;
  MPI_Allreduce(&nswitch_local[n - 4], &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return static_cast<double>(all);
}

/* ----------------------------------------------------------------------
   per-atom callbacks: the cached cell moves with its atom
------------------------------------------------------------------------- */

void FixPfsphWallActive::grow_arrays(int n)
{
  if (n <= nmax) return;
  memory->grow(wall_cell, n, "pfsph/wall/active:wall_cell");
  for (int i = nmax; i < n; i++) wall_cell[i] = -1;
  nmax = n;
}

void FixPfsphWallActive::copy_arrays(int i, int j, int)
{
  wall_cell[j] = wall_cell[i];
}

int FixPfsphWallActive::pack_exchange(int i, double *buf)
{
  buf[0] = wall_cell[i];
  return 1;
}

int FixPfsphWallActive::unpack_exchange(int nlocal, double *buf)
{
  // the grid is global: a cell is the same on every rank
  wall_cell[nlocal] = static_cast<int>(buf[0]);
  return 1;
}

/* ---------------------------------------------------------------------- */

double FixPfsphWallActive::memory_usage()
{
  return nmax * sizeof(int) + 2.0 * core.size() * sizeof(uint64_t);
}
