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

   The store (store yes): LAMMPS still loops over every owned atom (fix
   nve, fix gravity, exchange, pbc, ...).  Wall atoms whose cell lies
   farther than HOLD_OUT cells from every fluid cell leave the atom arrays
   for a store of this fix (one record per atom: the atom style's per-atom
   arrays, read through Atom::peratom, and the per-atom values of the
   fixes, through their pack_exchange()); stored atoms whose cell comes
   within HOLD_IN cells come back through lammps_create_atoms() and their
   records.  The active set needs SUBCELLS < HOLD_IN cells, so every wall
   atom that can be active before the next rebuild is held.  All come back
   at the end of a run and at a step that writes a restart file.  The
   plugin is built against headers without atom_vec.h (the PyPI wheel), so
   AtomVec's own pack/unpack/copy are out of reach.
------------------------------------------------------------------------- */

#include "fix_pfsph_wall_active.h"

#include "fix_pfsph_density.h"
#include "pair_pfsph.h"
#include "pfsph_citation.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "library.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

using namespace LAMMPS_NS;
using namespace FixConst;

// largest grid, in cells (1 bit each): beyond it the cells grow
static constexpr double MAX_CELLS = 67108864.0;    // 2^26, 8 MB of bits
// cells per reach: cells of side >= reach / SUBCELLS, dilated by SUBCELLS cells; the active
// set reaches (1 + 1/SUBCELLS) reach at most from the fluid, diagonals aside (2: 1.5 reach)
static constexpr int SUBCELLS = 2;
// the store's hysteresis: a stored atom returns when its cell comes within HOLD_IN cells of a
// fluid cell, a held one is stored when its cell is farther than HOLD_OUT cells
static constexpr int HOLD_IN = SUBCELLS + 1;
static constexpr int HOLD_OUT = SUBCELLS + 2;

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

// Atom::peratom, the registry of the atom style's per-atom arrays: an array of nperatom
// entries in LAMMPS before 2023 (29 Sep 2021), a std::vector since
template <class A> auto peratom_size(A *atom, int) -> decltype(atom->nperatom)
{
  return atom->nperatom;
}
template <class A> int peratom_size(A *atom, long)
{
  return static_cast<int>(atom->peratom.size());
}

inline bool test_bit(const std::vector<uint64_t> &bits, int c)
{
  return (bits[c >> 6] >> (c & 63)) & 1;
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixPfsphWallActive::FixPfsphWallActive(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), fluid_group(-1), fluid_groupbit(0), active_group(-1), active_groupbit(0),
    margin(0.0), sortfreq(1000), next_sort(0), summed_wall(false), reach(0.0), nactive_local(0), nupdates(0), grid_natoms(-1),
    wall_cell(nullptr), nmax(0), store(false), keep_name(nullptr), keep_groupbit(0),
    slot(0), nstored_all(0), nstored_peak(0), setup_since_run(false)
{
  PFSPH::cite(lmp);    // the papers of the model (pfsph_citation.h)
  for (int d = 0; d < 3; d++) {
    ncell[d] = 1;
    cell_lo[d] = cell_inv[d] = grid_prd[d] = 0.0;
  }
  nswitch_local[0] = nswitch_local[1] = 0;
  nstore_local[0] = nstore_local[1] = nstore_local[2] = 0;
  if (narg < 4)
    error->all(FLERR, "Illegal fix pfsph/wall/active command: expected 'fix ID WALLGROUP "
               "pfsph/wall/active FLUIDGROUP [margin D] [sort N] [store yes/no] [keep GROUP]'");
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
    } else if (strcmp(arg[iarg], "store") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/wall/active keyword store needs a value");
      if (strcmp(arg[iarg + 1], "yes") == 0) store = true;
      else if (strcmp(arg[iarg + 1], "no") == 0) store = false;
      else
        error->all(FLERR, "Fix pfsph/wall/active store must be yes or no, not '{}'", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "keep") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/wall/active keyword keep needs a group");
      if (group->find(arg[iarg + 1]) < 0)
        error->all(FLERR, "Fix pfsph/wall/active: keep group '{}' does not exist", arg[iarg + 1]);
      delete[] keep_name;
      keep_name = utils::strdup(arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Unknown fix pfsph/wall/active keyword '{}' (expected margin, sort, store or keep)",
                 arg[iarg]);
    }
  }
  if (keep_name && !store)
    error->all(FLERR, "Fix pfsph/wall/active: keep {} needs store yes (without the store every "
               "wall atom is kept)", keep_name);
  if (store) {
    if (!atom->tag_enable)
      error->all(FLERR, "Fix pfsph/wall/active store yes needs atom IDs (atom_modify id yes)");
    // the store starts at the first step of each run, on a rebuild this fix asks for
    force_reneighbor = 1;
    next_reneighbor = -1;
  }

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 11;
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
  delete[] keep_name;
}

/* ---------------------------------------------------------------------- */

int FixPfsphWallActive::setmask()
{
  int mask = 0;
  mask |= PRE_EXCHANGE;
  mask |= MIN_PRE_EXCHANGE;
  // the store: a run without the setup of the atoms is refused at its first step
  if (store) mask |= INITIAL_INTEGRATE;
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

  if (store) {
    keep_groupbit = 0;
    if (keep_name) {
      const int keep = group->find(keep_name);
      if (keep < 0)
        error->all(FLERR, "Fix pfsph/wall/active: keep group '{}' does not exist (any more)",
                   keep_name);
      keep_groupbit = group->bitmask[keep];
    }
    if (atom->molecular != Atom::ATOMIC)
      error->all(FLERR, "Fix pfsph/wall/active store yes needs an atomic (not molecular) atom "
                 "style; this one is {}", atom->atom_style);
    if (atom->ellipsoid_flag || atom->line_flag || atom->tri_flag || atom->body_flag)
      error->all(FLERR, "Fix pfsph/wall/active store yes cannot hold atoms with bonus data "
                 "(atom style {})", atom->atom_style);
    if (domain->deform_flag)
      error->all(FLERR, "Fix pfsph/wall/active store yes needs a box that no fix deform "
                 "changes (the stored wall atoms would not be remapped)");
    // the per-atom arrays of the atom style a record carries: those allocated now
    store_fields.clear();
    slot = 1;
    const int nper = peratom_size(atom, 0);
    for (int k = 0; k < nper; k++) {
      const auto &pa = atom->peratom[k];
      if (*(void **) pa.address == nullptr) continue;
      if (pa.cols < 0)
        error->all(FLERR, "Fix pfsph/wall/active store yes cannot hold the per-atom array {} of "
                   "atom style {} (its length varies)", pa.name, atom->atom_style);
      store_fields.push_back({pa.address, pa.datatype, pa.cols});
      slot += MAX(pa.cols, 1);
    }
    // and the per-atom values of the fixes, as they travel in Comm::exchange()
    for (int k = 0; k < atom->nextra_grow; k++)
      slot += MAX(modify->fix[atom->extra_grow[k]]->maxexchange, 0);
  }
}

/* ---------------------------------------------------------------------- */

void FixPfsphWallActive::setup_pre_exchange()
{
  check_setup();
  grid_natoms = -1;    // a new grid at every run: the box or the atoms may have changed
  // every stored atom came back at the end of the last run (post_run())
  if (store && !soff.empty())
    error->all(FLERR, "Fix pfsph/wall/active: {} stored atoms at the setup of a run", soff.size());
  // write_restart and write_data call this too, between runs (whichflag 0): no run setup
  if (update->whichflag) setup_since_run = true;
  update_active(true);
  // the store starts at the first step (a rebuild this fix asks for): the setup of the run,
  // which other fixes may use to look at the whole wall (fix pfsph/check leak), sees it all
  if (store && update->whichflag == 1) next_reneighbor = update->ntimestep + 1;
  const double nactive = compute_scalar();    // collective, as group->count()
  const bigint nwall = group->count(igroup);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix pfsph/wall/active: wall density {}, reach {:.6g}: {:.0f} of {} wall atoms "
                   "active\n",
                   summed_wall ? "summed" : "constant", reach, nactive, nwall);
  if (store && comm->me == 0)
    utils::logmesg(lmp,
                   "fix pfsph/wall/active: store yes: wall atoms far from the fluid leave the "
                   "atom arrays from the next step on (the atom count then counts held atoms){}\n",
                   keep_name ? fmt::format("; group {} is always held", keep_name) : std::string());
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
   a run without the setup of the atoms (run ... pre no) after a run that
   put the stored atoms back: ghost atoms and neighbour lists are gone.
   With pre no LAMMPS calls no setup method of any fix: the first step is
   the first place to see it.
------------------------------------------------------------------------- */

void FixPfsphWallActive::initial_integrate(int)
{
  if (!setup_since_run)
    error->all(FLERR, "Fix pfsph/wall/active store yes needs the full setup of every run: "
               "'run ... pre no' is not possible (the stored atoms came back at the end of the "
               "last run)");
}

/* ----------------------------------------------------------------------
   the end of a run: every stored atom comes back, so that commands
   between runs (write_data, write_restart, write_dump, group, ...) see
   the whole wall
------------------------------------------------------------------------- */

void FixPfsphWallActive::post_run()
{
  setup_since_run = false;
  if (!store) return;
  if (stored_count() == 0) return;
  update_store(true);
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
  if (store) {
    hold_in.assign(nwords, 0);
    hold_out.assign(nwords, 0);
  }
  for (int i = 0; i < nmax; i++) wall_cell[i] = -1;
  for (size_t k = 0; k < scell.size(); k++) scell[k] = cell_of(&sx[3 * k]);
  grid_natoms = atom->natoms + nstored_all;
}

/* ----------------------------------------------------------------------
   a periodic box length or origin changed (fix deform, change_box), or
   atoms were added or removed: the cached cells do not hold
------------------------------------------------------------------------- */

bool FixPfsphWallActive::grid_is_stale() const
{
  if (grid_natoms != atom->natoms + nstored_all) return true;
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
    if (store) {
      std::fill(hold_in.begin(), hold_in.end(), 0);
      std::fill(hold_out.begin(), hold_out.end(), 0);
    }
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

  dilate();
  // the store: far wall atoms leave the atom arrays, near stored ones come back (at a step
  // that writes a restart file all come back: the file holds the whole wall)
  if (store && !setup && update->whichflag == 1) {
    const bool restart_step =
        output->restart_flag && output->next_restart == update->ntimestep;
    update_store(restart_step);
    if (restart_step) next_reneighbor = update->ntimestep + 1;
  }
  x = atom->x;
  mask = atom->mask;
  const int nheld = atom->nlocal;

  bigint nactive = 0, joined = 0, left = 0;
  for (int i = 0; i < nheld; i++)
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
   near = core dilated by SUBCELLS cells in every direction (periodic
   images wrap); with the store also hold_in and hold_out, dilated by
   HOLD_IN and HOLD_OUT cells (Chebyshev distance in cells)
------------------------------------------------------------------------- */

void FixPfsphWallActive::dilate()
{
  const int nx = ncell[0], ny = ncell[1], nz = ncell[2];
  const int *periodic = domain->periodicity;
  const int r = store ? HOLD_OUT : SUBCELLS;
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
      for (int dz = -r; dz <= r; dz++) {
        const int kz = wrap(cz + dz, nz, periodic[2]);
        if (kz < 0) continue;
        for (int dy = -r; dy <= r; dy++) {
          const int ky = wrap(cy + dy, ny, periodic[1]);
          if (ky < 0) continue;
          const int dyz = MAX(std::abs(dy), std::abs(dz));
          for (int dx = -r; dx <= r; dx++) {
            const int kx = wrap(cx + dx, nx, periodic[0]);
            if (kx < 0) continue;
            const int k = (kz * ny + ky) * nx + kx;
            const uint64_t bit = uint64_t(1) << (k & 63);
            const int d = MAX(dyz, std::abs(dx));
            if (d <= SUBCELLS) near[k >> 6] |= bit;
            if (store) {
              if (d <= HOLD_IN) hold_in[k >> 6] |= bit;
              hold_out[k >> 6] |= bit;
            }
          }
        }
      }
    }
  }
}

/* ----------------------------------------------------------------------
   the store.  A record is one atom as it leaves the atom arrays: its
   length, the values of every per-atom array of the atom style
   (Atom::peratom, those allocated) and the per-atom values of every fix
   with per-atom arrays (their pack_exchange(), as Comm::exchange() sends
   them), in slots of `slot` values.  Removing an atom moves the last owned
   atom into its place (the fields and the fixes' copy_arrays(), as
   Comm::exchange() does); a record comes back as a new atom created by
   the library call lammps_create_atoms() on the processor that owns its
   position, whose fields and fix values are then overwritten from the
   record.  The atom map is cleared before the arrays change and the ghost
   atoms are dropped (both as comm->exchange(), which follows, does);
   lammps_create_atoms() sizes the map for the new IDs, borders() fills it.
------------------------------------------------------------------------- */

int FixPfsphWallActive::pack_record(int i, std::vector<double> &buf)
{
  const size_t start = buf.size();
  buf.resize(start + slot, 0.0);
  double *out = &buf[start + 1];
  int m = 0;
  for (const auto &f : store_fields) {
    const int n = MAX(f.cols, 1);
    if (f.datatype == Atom::DOUBLE) {
      const double *v = f.cols ? (*(double ***) f.address)[i] : &(*(double **) f.address)[i];
      for (int c = 0; c < n; c++) out[m++] = v[c];
    } else if (f.datatype == Atom::INT) {
      const int *v = f.cols ? (*(int ***) f.address)[i] : &(*(int **) f.address)[i];
      for (int c = 0; c < n; c++) out[m++] = v[c];
    } else {
      // 64-bit integers (image flags of a bigbig build) travel bit for bit
      const int64_t *v = f.cols ? (*(int64_t ***) f.address)[i] : &(*(int64_t **) f.address)[i];
      for (int c = 0; c < n; c++) memcpy(&out[m++], &v[c], sizeof(double));
    }
  }
  for (int k = 0; k < atom->nextra_grow; k++) {
    Fix *fix = modify->fix[atom->extra_grow[k]];
    // the fix writes at most its maxexchange values (a fix that sets it dynamically may have
    // grown it since init())
    const int room = slot - 1 - m;
    if (fix->maxexchange > room)
      error->one(FLERR, "Fix pfsph/wall/active: fix {} ({}) now sends {} values per atom, more "
                 "than the {} of the setup", fix->id, fix->style, fix->maxexchange, room);
    m += fix->pack_exchange(i, &out[m]);
  }
  buf[start] = m;
  return m;
}

void FixPfsphWallActive::unpack_record(int i, const double *rec)
{
  const double *in = rec + 1;
  int m = 0;
  for (const auto &f : store_fields) {
    const int n = MAX(f.cols, 1);
    if (f.datatype == Atom::DOUBLE) {
      double *v = f.cols ? (*(double ***) f.address)[i] : &(*(double **) f.address)[i];
      for (int c = 0; c < n; c++) v[c] = in[m++];
    } else if (f.datatype == Atom::INT) {
      int *v = f.cols ? (*(int ***) f.address)[i] : &(*(int **) f.address)[i];
      for (int c = 0; c < n; c++) v[c] = static_cast<int>(in[m++]);
    } else {
      int64_t *v = f.cols ? (*(int64_t ***) f.address)[i] : &(*(int64_t **) f.address)[i];
      for (int c = 0; c < n; c++) memcpy(&v[c], &in[m++], sizeof(double));
    }
  }
  for (int k = 0; k < atom->nextra_grow; k++)
    m += modify->fix[atom->extra_grow[k]]->unpack_exchange(i, const_cast<double *>(&in[m]));
  if (m != static_cast<int>(rec[0]))
    error->one(FLERR, "Fix pfsph/wall/active: a stored atom came back with {} values, not its {}",
               m, static_cast<int>(rec[0]));
}

void FixPfsphWallActive::remove_atom(int i)
{
  const int j = atom->nlocal - 1;
  if (i != j) {
    for (const auto &f : store_fields) {
      const int n = MAX(f.cols, 1);
      if (f.datatype == Atom::DOUBLE) {
        if (f.cols) memcpy((*(double ***) f.address)[i], (*(double ***) f.address)[j], n * sizeof(double));
        else (*(double **) f.address)[i] = (*(double **) f.address)[j];
      } else if (f.datatype == Atom::INT) {
        if (f.cols) memcpy((*(int ***) f.address)[i], (*(int ***) f.address)[j], n * sizeof(int));
        else (*(int **) f.address)[i] = (*(int **) f.address)[j];
      } else {
        if (f.cols) memcpy((*(int64_t ***) f.address)[i], (*(int64_t ***) f.address)[j], n * sizeof(int64_t));
        else (*(int64_t **) f.address)[i] = (*(int64_t **) f.address)[j];
      }
    }
  }
  // as AtomVec::copy(j, i, 1) in Comm::exchange(): the fixes move their values (delflag 1)
  for (int k = 0; k < atom->nextra_grow; k++)
    modify->fix[atom->extra_grow[k]]->copy_arrays(j, i, 1);
  atom->nlocal--;
}

/* ----------------------------------------------------------------------
   atoms in the stores of all ranks (collective)
------------------------------------------------------------------------- */

bigint FixPfsphWallActive::stored_count()
{
  bigint mine = static_cast<bigint>(soff.size()), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return all;
}

/* ----------------------------------------------------------------------
   one update of the store (collective): held wall atoms (not in the keep
   group) whose cell is farther than HOLD_OUT cells from every fluid cell
   are stored, stored atoms whose cell is within HOLD_IN cells come back;
   all_back: all come back, none is stored
------------------------------------------------------------------------- */

void FixPfsphWallActive::update_store(bool all_back)
{
  std::vector<int> back;
  for (size_t k = 0; k < soff.size(); k++)
    if (all_back || test_bit(hold_in, scell[k])) back.push_back(static_cast<int>(k));

  int *mask = atom->mask;
  double **x = atom->x;
  bigint local[2] = {0, static_cast<bigint>(back.size())}, all[2] = {0, 0};
  if (!all_back)
    for (int i = 0; i < atom->nlocal; i++)
      if ((mask[i] & groupbit) && !(mask[i] & keep_groupbit)) {
        if (wall_cell[i] < 0) wall_cell[i] = cell_of(x[i]);
        if (!test_bit(hold_out, wall_cell[i])) local[0]++;
      }
  MPI_Allreduce(local, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all[0] == 0 && all[1] == 0) return;

  // the arrays change: the map of IDs and the ghost atoms go now, while they still match the
  // atoms (comm->exchange() would drop them next)
  if (atom->map_style != Atom::MAP_NONE) atom->map_clear();
  atom->nghost = 0;

  // store: the record goes to the end of the store, the atom leaves the arrays
  if (local[0]) {
    for (int i = 0; i < atom->nlocal;) {
      mask = atom->mask;
      if ((mask[i] & groupbit) && !(mask[i] & keep_groupbit) && !test_bit(hold_out, wall_cell[i])) {
        soff.push_back(sbuf.size());
        scell.push_back(wall_cell[i]);
        stag.push_back(atom->tag[i]);
        stype.push_back(atom->type[i]);
        for (int d = 0; d < 3; d++) sx.push_back(atom->x[i][d]);
        pack_record(i, sbuf);
        remove_atom(i);
      } else {
        i++;
      }
    }
    nstore_local[0] += local[0];
  }

  if (all[1]) reinsert(back);
  nstore_local[1] += local[1];
  if (!all_back) nstore_local[2] += local[1];

  // natoms: the atoms LAMMPS holds (its lost-atom check compares it with their sum)
  bigint nheld = atom->nlocal;
  MPI_Allreduce(&nheld, &atom->natoms, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  nstored_all = stored_count();
  nstored_peak = MAX(nstored_peak, nstored_all);
}

/* ----------------------------------------------------------------------
   the records `back` (indices into this rank's store, ascending) come back
   as atoms (collective: every rank calls it when any rank has records to
   put back).  A record's atom is created by the rank that owns its
   position: first every rank creates its own records' atoms; those
   another rank owns (after a change of the sub-domains) are then sent to
   all and created there.  An atom no rank creates is an error.
------------------------------------------------------------------------- */

void FixPfsphWallActive::reinsert(const std::vector<int> &back)
{
  // lammps_create_atoms() gives new atoms the initial values of fixes and computes that ask
  // for it (create_attribute, set_arrays()); these atoms are not new: their values come from
  // their records, so the fixes and computes are not asked
  std::vector<int> fix_attr(modify->nfix), compute_attr(modify->ncompute);
  for (int k = 0; k < modify->nfix; k++) {
    fix_attr[k] = modify->fix[k]->create_attribute;
    modify->fix[k]->create_attribute = 0;
  }
  for (int k = 0; k < modify->ncompute; k++) {
    compute_attr[k] = modify->compute[k]->create_attribute;
    modify->compute[k]->create_attribute = 0;
  }

  const int n = static_cast<int>(back.size());
  const bool expand = domain->nonperiodic == 2;    // shrink-wrapped: the box may grow
  // never null pointers: lammps_create_atoms() gives atoms new IDs (a collective call) when the
  // ID pointer is null, as it would be for an empty vector on a rank with nothing to put back
  std::vector<tagint> ids(MAX(n, 1));
  std::vector<int> types(MAX(n, 1));
  std::vector<double> xs(3 * (size_t) MAX(n, 1));
  std::unordered_map<tagint, int> record_of;
  record_of.reserve(2 * (size_t) n);
  for (int q = 0; q < n; q++) {
    const int k = back[q];
    ids[q] = stag[k];
    types[q] = stype[k];
    for (int d = 0; d < 3; d++) xs[3 * q + d] = sx[3 * k + d];
    record_of[stag[k]] = k;
  }

  const int nlocal_start = atom->nlocal;
  int nlocal0 = atom->nlocal;
  lammps_create_atoms(lmp, n, ids.data(), types.data(), xs.data(), nullptr, nullptr, expand);
  std::vector<char> done(soff.size(), 0);
  for (int i = nlocal0; i < atom->nlocal; i++) {
    const auto it = record_of.find(atom->tag[i]);
    if (it == record_of.end())
      error->one(FLERR, "Fix pfsph/wall/active: created atom ID {} is not in the store",
                 atom->tag[i]);
    unpack_record(i, &sbuf[soff[it->second]]);
    done[it->second] = 1;
  }

  // records whose position another rank owns: to every rank, created by the owner
  std::vector<double> mine;
  for (int k : back)
    if (!done[k]) {
      mine.push_back(static_cast<double>(stag[k]));
      mine.push_back(stype[k]);
      for (int d = 0; d < 3; d++) mine.push_back(sx[3 * k + d]);
      mine.insert(mine.end(), &sbuf[soff[k]], &sbuf[soff[k]] + slot);
    }
  int nmine = static_cast<int>(mine.size()), nall = 0;
  MPI_Allreduce(&nmine, &nall, 1, MPI_INT, MPI_SUM, world);
  if (nall) {
    std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
    MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
    std::vector<double> every(nall);
    MPI_Allgatherv(mine.data(), nmine, MPI_DOUBLE, every.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, world);
    const int width = 5 + slot;
    const int nforeign = nall / width;
    std::vector<tagint> fids(MAX(nforeign, 1));
    std::vector<int> ftypes(MAX(nforeign, 1));
    std::vector<double> fxs(3 * (size_t) MAX(nforeign, 1));
    std::unordered_map<tagint, int> foreign_of;
    for (int q = 0; q < nforeign; q++) {
      const double *r = &every[(size_t) q * width];
      fids[q] = static_cast<tagint>(r[0]);
      ftypes[q] = static_cast<int>(r[1]);
      for (int d = 0; d < 3; d++) fxs[3 * q + d] = r[2 + d];
      foreign_of[fids[q]] = q;
    }
    nlocal0 = atom->nlocal;
    lammps_create_atoms(lmp, nforeign, fids.data(), ftypes.data(), fxs.data(), nullptr, nullptr,
                        expand);
    for (int i = nlocal0; i < atom->nlocal; i++) {
      const auto it = foreign_of.find(atom->tag[i]);
      if (it == foreign_of.end())
        error->one(FLERR, "Fix pfsph/wall/active: created atom ID {} is not in the store",
                   atom->tag[i]);
      unpack_record(i, &every[(size_t) it->second * width + 5]);
    }
  }

  for (int k = 0; k < modify->nfix; k++) modify->fix[k]->create_attribute = fix_attr[k];
  for (int k = 0; k < modify->ncompute; k++) modify->compute[k]->create_attribute = compute_attr[k];

  // every record came back exactly once
  bigint counts[2] = {n, atom->nlocal - nlocal_start}, counts_all[2] = {0, 0};
  MPI_Allreduce(counts, counts_all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (counts_all[0] != counts_all[1])
    error->all(FLERR, "Fix pfsph/wall/active: {} stored atoms should come back, {} did (an atom "
               "outside the box?)", counts_all[0], counts_all[1]);

  // the store loses the records (from the back: a later one moves into an earlier slot)
  for (int q = n - 1; q >= 0; q--) {
    const int k = back[q];
    const int last = static_cast<int>(soff.size()) - 1;
    if (k != last) {
      memcpy(&sbuf[soff[k]], &sbuf[soff[last]], slot * sizeof(double));
      scell[k] = scell[last];
      stag[k] = stag[last];
      stype[k] = stype[last];
      for (int d = 0; d < 3; d++) sx[3 * k + d] = sx[3 * last + d];
    }
    soff.pop_back();
    scell.pop_back();
    stag.pop_back();
    stype.pop_back();
    sx.resize(sx.size() - 3);
    sbuf.resize(sbuf.size() - slot);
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
   atoms that joined, left the active group in all those updates, 7: wall
   atoms in the store now, 8, 9: wall atoms that went into, came back
   from the store in all updates, 10: those of 9 that came back because
   fluid came near (not at a restart file or the end of a run), 11: the
   most wall atoms stored at once (2 counts held and stored wall atoms)
------------------------------------------------------------------------- */

double FixPfsphWallActive::compute_vector(int n)
{
  if (n == 0) return compute_scalar();
  if (n == 1) return static_cast<double>(group->count(igroup) + (store ? stored_count() : 0));
  if (n == 2) return reach;
  if (n == 3) return static_cast<double>(nupdates);
  if (n == 6) return static_cast<double>(store ? stored_count() : 0);
  if (n == 10) return static_cast<double>(nstored_peak);
  bigint all = 0;
  bigint mine = n < 6 ? nswitch_local[n - 4] : nstore_local[n - 7];    // n = 7, 8, 9
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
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
  return nmax * sizeof(int) + (2.0 * core.size() + hold_in.size() + hold_out.size()) * sizeof(uint64_t) +
      sbuf.capacity() * sizeof(double) + sx.capacity() * sizeof(double) +
      (scell.capacity() + stype.capacity()) * sizeof(int) + stag.capacity() * sizeof(tagint) +
      soff.capacity() * sizeof(size_t);
}
