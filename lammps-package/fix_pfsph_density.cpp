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
   fix pfsph/density: summation density (Kordilla et al. 2013, eq. 16) and
   pressure from the van der Waals (eq. 17) or a linear equation of state.
------------------------------------------------------------------------- */

#include "fix_pfsph_density.h"

#include "pair_pfsph.h"
#include "pfsph_citation.h"
#include "pfsph_lammps_compat.h"
#include "pfsph_pair_loops.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ----------------------------------------------------------------------
   equation of state
------------------------------------------------------------------------- */

double PfsphEquationOfState::pressure(double rho) const
{
  if (kind == LINEAR) return c * c * (rho - rho0) + p0;
  const double rhohat = rho / scale;
  return kT * rhohat / (1.0 - b * rhohat) - a * rhohat * rhohat;
}

double PfsphEquationOfState::sound_speed_sq(double rho) const
{
  if (kind == LINEAR) return c * c;
  const double rhohat = rho / scale;
  const double denom = 1.0 - b * rhohat;
  return (kT / (denom * denom) - 2.0 * a * rhohat) / scale;
}

double PfsphEquationOfState::internal_energy(double rho) const
{
  if (kind == LINEAR) return c * c * std::log(rho) + (c * c * rho0 - p0) / rho;
  const double rhohat = rho / scale;
  return (kT * std::log(rhohat / (1.0 - b * rhohat)) - a * rhohat) / scale;
}

/* ---------------------------------------------------------------------- */

FixPfsphDensity::FixPfsphDensity(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), fields(nullptr), inv_rho(nullptr), p_rho2(nullptr), nmax(0), h(0.0), constant_group(-1),
    constant_groupbit(0), constant_rho(0.0), list(nullptr), list_owner(nullptr)
{
  PFSPH::cite(lmp);    // the papers of the model (pfsph_citation.h)
  if (narg < 5) PFSPH::missing_args(FLERR, "fix pfsph/density", error);
  if (strcmp(arg[3], "eos") != 0)
    error->all(FLERR, "Fix pfsph/density expects 'eos vdw ...' or 'eos linear ...', not '{}'",
               arg[3]);

  bool p0_given = false;
  int iarg = 4;
  if (strcmp(arg[iarg], "vdw") == 0) {
    if (iarg + 4 > narg) error->all(FLERR, "Fix pfsph/density eos vdw needs kT a b");
    eos.kind = PfsphEquationOfState::VDW;
    eos.kT = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    eos.a = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    eos.b = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    if (eos.kT <= 0.0) error->all(FLERR, "Fix pfsph/density eos vdw kT must be > 0, not {}", eos.kT);
    if (eos.a < 0.0) error->all(FLERR, "Fix pfsph/density eos vdw a must be >= 0, not {}", eos.a);
    if (eos.b < 0.0) error->all(FLERR, "Fix pfsph/density eos vdw b must be >= 0, not {}", eos.b);
    iarg += 4;
  } else if (strcmp(arg[iarg], "linear") == 0) {
    if (iarg + 3 > narg) error->all(FLERR, "Fix pfsph/density eos linear needs c rho0");
    eos.kind = PfsphEquationOfState::LINEAR;
    eos.c = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    eos.rho0 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    if (eos.c <= 0.0) error->all(FLERR, "Fix pfsph/density eos linear c must be > 0, not {}", eos.c);
    if (eos.rho0 <= 0.0)
      error->all(FLERR, "Fix pfsph/density eos linear rho0 must be > 0, not {}", eos.rho0);
    iarg += 3;
    // deprecated form 'eos linear c rho0 P0': a bare number right after rho0 is p0.
    // Anything else is read as a keyword, so a mistyped keyword is named as such.
    if (iarg < narg && utils::is_double(arg[iarg])) {
      eos.p0 = utils::numeric(FLERR, arg[iarg], false, lmp);
      p0_given = true;
      if (comm->me == 0)
        error->warning(FLERR,
                       "Fix pfsph/density: a bare p0 after rho0 is deprecated; write "
                       "'eos linear {} {} p0 {}'",
                       arg[iarg - 2], arg[iarg - 1], arg[iarg]);
      iarg += 1;
    }
  } else {
    error->all(FLERR, "Unknown fix pfsph/density equation of state '{}' (use vdw or linear)",
               arg[iarg]);
  }

  // keywords, in any order; one given more than once: the last one counts
  while (iarg < narg) {
    if (strcmp(arg[iarg], "scale") == 0) {
      if (eos.kind != PfsphEquationOfState::VDW)
        error->all(FLERR, "Fix pfsph/density keyword scale belongs to eos vdw, not eos linear");
      if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/density keyword scale needs a value");
      eos.scale = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (eos.scale <= 0.0)
        error->all(FLERR, "Fix pfsph/density eos vdw scale must be > 0, not {}", eos.scale);
      iarg += 2;
    } else if (strcmp(arg[iarg], "p0") == 0) {
      if (eos.kind != PfsphEquationOfState::LINEAR)
        error->all(FLERR, "Fix pfsph/density keyword p0 belongs to eos linear, not eos vdw");
      if (iarg + 2 > narg) error->all(FLERR, "Fix pfsph/density keyword p0 needs a value");
      if (p0_given)
        error->all(FLERR,
                   "Fix pfsph/density eos linear: p0 is given twice (a bare number after rho0 "
                   "and keyword p0); keep 'p0 P0' only");
      eos.p0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "constant") == 0) {
      if (iarg + 3 > narg) error->all(FLERR, "Fix pfsph/density keyword constant needs GROUP RHO");
      constant_group = group->find(arg[iarg + 1]);
      if (constant_group < 0)
        error->all(FLERR, "Fix pfsph/density constant: group '{}' does not exist", arg[iarg + 1]);
      constant_groupbit = group->bitmask[constant_group];
      constant_rho = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (constant_rho <= 0.0)
        error->all(FLERR, "Fix pfsph/density constant density must be > 0, not {}", constant_rho);
      iarg += 3;
    } else {
      error->all(FLERR, "Unknown fix pfsph/density keyword '{}' (expected {} or constant)",
                 arg[iarg], eos.kind == PfsphEquationOfState::VDW ? "scale" : "p0");
    }
  }
  // after all keywords: scale may follow constant
  if (constant_groupbit && eos.singular(constant_rho))
    error->all(FLERR,
               "Fix pfsph/density constant density {} is beyond the van der Waals limit "
               "scale/b = {}",
               constant_rho, eos.scale / eos.b);

  peratom_flag = 1;
  size_peratom_cols = 2;
  peratom_freq = 1;
  scalar_flag = 1;
  extscalar = 1;
  global_freq = 1;
  energy_global_flag = 1;
  thermo_energy = 0;    // the EOS energy joins pe only with fix_modify energy yes
  comm_forward = 2;
  comm_reverse = 1;
  maxexchange = 2;

  // the fields travel with their atoms (sort, exchange, atom_modify first): atoms
  // without neighbour lists (fix pfsph/wall/active) keep theirs between rebuilds
  grow_fields(atom->nmax);
  atom->add_callback(Atom::GROW);
}

/* ---------------------------------------------------------------------- */

FixPfsphDensity::~FixPfsphDensity()
{
  // fixes deleted when LAMMPS is: unregister while the fix is still known
  if (modify->nfix) atom->delete_callback(id, Atom::GROW);
  memory->destroy(fields);
  memory->destroy(inv_rho);
  memory->destroy(p_rho2);
}

/* ---------------------------------------------------------------------- */

int FixPfsphDensity::setmask()
{
  int mask = 0;
  mask |= PRE_FORCE;
  mask |= MIN_PRE_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::init()
{
  auto pair = PairPfsph::find(force);
  if (!pair) error->all(FLERR, "Fix pfsph/density requires pair_style pfsph");
  h = pair->support();
  kernel = PFSPH::Kernel(h, PFSPH::kernel_alpha(h));

  if (find(modify).size() > 1)
    error->all(FLERR, "Only one fix pfsph/density may be defined");

  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix pfsph/density does not support run_style respa");

#if PFSPH_LEGACY_LAMMPS_API
  // a fix's own request needs neigh_request.h, which installed LAMMPS trees
  // of these versions lack: use the half list of pair pfsph (same cutoff,
  // same newton setting: the list LAMMPS would otherwise copy for this fix)
  list_owner = pair;
#else
  neighbor->add_request(this);
#endif
}

/* ---------------------------------------------------------------------- */

std::vector<FixPfsphDensity *> FixPfsphDensity::find(Modify *modify)
{
  std::vector<FixPfsphDensity *> found;
  for (const char *style : {"pfsph/density", "pfsph/density/omp"})
    for (auto fix : PFSPH::fixes_of_style(modify, style))
      found.push_back(dynamic_cast<FixPfsphDensity *>(fix));
  return found;
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::init_list(int, NeighList *ptr)
{
  list = ptr;
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::setup_pre_force(int vflag)
{
  check_group_coverage();
  pre_force(vflag);
  if (nlisted() < atom->nlocal) set_unlisted(true);
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::min_pre_force(int vflag)
{
  pre_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::pre_force(int)
{
  if (atom->nmax > nmax) grow_fields(atom->nmax);
  compute_density();
  compute_pressure();
  // on a rebuild, atoms may have left the lists
  if (nlisted() < atom->nlocal && neighbor->ago == 0) set_unlisted(false);
  PFSPH::forward_comm(comm, this);
}

/* ----------------------------------------------------------------------
   owned atoms that have neighbour lists: with 'neigh_modify include' (the
   wall economy of fix pfsph/wall/active) only the first atom->nfirst; the
   per-step loops run over these only
------------------------------------------------------------------------- */

int FixPfsphDensity::nlisted() const
{
  return neighbor->includegroup ? atom->nfirst : atom->nlocal;
}

/* ----------------------------------------------------------------------
   owned atoms nlisted()..nlocal, which have no neighbour lists: atoms of
   the constant group hold its density and pressure (all: set them; else
   they carry them since they were last listed or set), any other atom
   gets density 0, not computed (skipped by compute_scalar() and fix
   pfsph/dt)
------------------------------------------------------------------------- */

void FixPfsphDensity::set_unlisted(bool all)
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double p_constant = constant_groupbit ? eos.pressure(constant_rho) : 0.0;
  // the values compute_pressure() gives the constant density
  const double inv_constant = constant_groupbit ? 1.0 / constant_rho : 0.0;
  const double p_rho2_constant = p_constant * inv_constant * inv_constant;
  for (int i = nlisted(); i < nlocal; i++) {
    if (mask[i] & constant_groupbit) {
      if (!all) continue;
      fields[i][0] = constant_rho;
      fields[i][1] = p_constant;
      inv_rho[i] = inv_constant;
      p_rho2[i] = p_rho2_constant;
    } else {
      fields[i][0] = fields[i][1] = inv_rho[i] = p_rho2[i] = 0.0;
    }
  }
}

/* ----------------------------------------------------------------------
   every atom that pair pfsph acts on must be in the fix group: the SPH sums
   run over fluid and wall atoms alike
------------------------------------------------------------------------- */

void FixPfsphDensity::check_group_coverage()
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  bigint outside = 0;
  for (int i = 0; i < nlocal; i++)
    if (!(mask[i] & groupbit)) outside++;
  bigint outside_all = 0;
  MPI_Allreduce(&outside, &outside_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (outside_all > 0)
    error->all(FLERR,
               "Fix pfsph/density: {} atoms are outside group {}; the SPH sums run over every "
               "atom, so use group all",
               outside_all, group->names[igroup]);
}

/* ----------------------------------------------------------------------
   rho_i = sum_j m_j W(r_ij, h), self term included (eq. 16)
------------------------------------------------------------------------- */

void FixPfsphDensity::compute_density()
{
  const int *type = atom->type;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  const int nlist = nlisted();
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const double w0 = kernel.value(0.0);

  // fields is one contiguous block: rho of atom i is rho[2*i]
  double *const rho = &fields[0][0];
  for (int i = 0; i < nlist; i++) rho[2 * i] = (rmass ? rmass[i] : mass[type[i]]) * w0;
  for (int i = nlocal; i < nall; i++) rho[2 * i] = 0.0;

  // half neighbour list: each pair once, ghost sums sent home below
#if PFSPH_LEGACY_LAMMPS_API
  list = list_owner->list;
#endif
  sum_density();
  if (newton_pair) PFSPH::reverse_comm(comm, this);

  if (constant_groupbit) {
    const int *mask = atom->mask;
    for (int i = 0; i < nlist; i++)
      if (mask[i] & constant_groupbit) fields[i][0] = constant_rho;
  }
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::sum_density()
{
  sum_density_range<2>(0, list->inum, &fields[0][0]);
}

/* ----------------------------------------------------------------------
   P_i from the EOS; a van der Waals EOS beyond its singularity stops the run
   naming the atom with the lowest ID that crossed it
------------------------------------------------------------------------- */

void FixPfsphDensity::compute_pressure()
{
  const int nlist = nlisted();
  const tagint *tag = atom->tag;
  tagint bad = MAXTAGINT;
  double bad_rho = 0.0;

  for (int i = 0; i < nlist; i++) {
    const double rho = fields[i][0];
    if (eos.singular(rho) && tag[i] < bad) {
      bad = tag[i];
      bad_rho = rho;
    }
    fields[i][1] = eos.pressure(rho);
    set_derived(i);
  }

  tagint bad_all;
  MPI_Allreduce(&bad, &bad_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (bad_all == MAXTAGINT) return;

  double rho_mine = (bad == bad_all) ? bad_rho : 0.0, rho_all = 0.0;
  MPI_Allreduce(&rho_mine, &rho_all, 1, MPI_DOUBLE, MPI_MAX, world);
  error->all(FLERR,
             "Fix pfsph/density: van der Waals EOS is singular for atom {} at step {}: density "
             "{} reaches the limit scale/b = {} (b*rho/scale >= 1). Raise 'scale' so that the "
             "fluid density stays below scale/b (see the fix pfsph/density doc page)",
             bad_all, update->ntimestep, rho_all, eos.scale / eos.b);
}

/* ----------------------------------------------------------------------
   EOS internal energy sum_i m_i u(rho_i)
------------------------------------------------------------------------- */

double FixPfsphDensity::compute_scalar()
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  double energy = 0.0;
  // density 0: an atom without lists (fix pfsph/wall/active) and not of the constant group
  for (int i = 0; i < nlocal; i++)
    if (fields[i][0] > 0.0)
      energy += (rmass ? rmass[i] : mass[type[i]]) * eos.internal_energy(fields[i][0]);
  double energy_all = 0.0;
  MPI_Allreduce(&energy, &energy_all, 1, MPI_DOUBLE, MPI_SUM, world);
  return energy_all;
}

/* ---------------------------------------------------------------------- */

int FixPfsphDensity::pack_forward_comm(int n, int *sendlist, double *buf, int, int *)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = sendlist[k];
    buf[m++] = fields[j][0];
    buf[m++] = fields[j][1];
  }
  return m;
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    fields[i][0] = buf[m++];
    fields[i][1] = buf[m++];
    set_derived(i);
  }
}

/* ---------------------------------------------------------------------- */

int FixPfsphDensity::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) buf[m++] = fields[i][0];
  return m;
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int k = 0; k < n; k++) fields[list[k]][0] += buf[k];
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensity::grow_fields(int n)
{
  if (n <= nmax) return;
  const int old = nmax;
  nmax = n;
  memory->grow(fields, nmax, 2, "pfsph/density:fields");
  memory->grow(inv_rho, nmax, "pfsph/density:inv_rho");
  memory->grow(p_rho2, nmax, "pfsph/density:p_rho2");
  for (int i = old; i < nmax; i++) fields[i][0] = fields[i][1] = inv_rho[i] = p_rho2[i] = 0.0;
  array_atom = fields;
}

/* ----------------------------------------------------------------------
   per-atom callbacks: the fields move with their atoms
------------------------------------------------------------------------- */

void FixPfsphDensity::grow_arrays(int n)
{
  grow_fields(n);
}

void FixPfsphDensity::copy_arrays(int i, int j, int)
{
  fields[j][0] = fields[i][0];
  fields[j][1] = fields[i][1];
  inv_rho[j] = inv_rho[i];
  p_rho2[j] = p_rho2[i];
}

int FixPfsphDensity::pack_exchange(int i, double *buf)
{
  buf[0] = fields[i][0];
  buf[1] = fields[i][1];
  return 2;
}

int FixPfsphDensity::unpack_exchange(int nlocal, double *buf)
{
  fields[nlocal][0] = buf[0];
  fields[nlocal][1] = buf[1];
  if (fields[nlocal][0] > 0.0) set_derived(nlocal);
  else inv_rho[nlocal] = p_rho2[nlocal] = 0.0;
  return 2;
}

/* ---------------------------------------------------------------------- */

double FixPfsphDensity::memory_usage()
{
  return 4.0 * nmax * sizeof(double);
}
