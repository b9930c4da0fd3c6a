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
   fix pfsph/density/omp: the density loop of fix pfsph/density
   (sum_density_range) run by comm->nthreads OpenMP threads, each on its
   slice of the half list; threads 1.. sum into private arrays that are
   added to rho before the reverse communication of ghost sums
   (pfsph_omp.h).  Everything else (self terms, reverse and forward
   communication, constant group, EOS) is fix pfsph/density's own code.
------------------------------------------------------------------------- */

#include "fix_pfsph_density_omp.h"

#include "pfsph_omp.h"
#include "pfsph_pair_loops.h"

#include "atom.h"
#include "comm.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

FixPfsphDensityOMP::FixPfsphDensityOMP(LAMMPS *lmp, int narg, char **arg) :
    FixPfsphDensity(lmp, narg, arg), nmax_thr(0), nextra(0), rho_thr(nullptr)
{
}

/* ---------------------------------------------------------------------- */

FixPfsphDensityOMP::~FixPfsphDensityOMP()
{
  memory->sfree(rho_thr);
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensityOMP::init()
{
  FixPfsphDensity::init();
  PFSPH::require_package_omp(modify, error, FLERR);
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensityOMP::sum_density()
{
  const int nthreads = MAX(comm->nthreads, 1);
  const int nall = atom->nlocal + atom->nghost;
  // rows that receive contributions: ghosts only with newton on
  const int nreduce = force->newton_pair ? nall : atom->nlocal;
  const int inum = list->inum;
  grow_thread_arrays(nthreads);

  double *const rho = &fields[0][0];
  const long stride = nmax_thr;

#if defined(_OPENMP)
#pragma omp parallel num_threads(nthreads)
#endif
  {
    const int tid = PFSPH::thread_id(), nt = PFSPH::team_size();
    int from, to;
    PFSPH::thread_range(inum, list->ilist, list->numneigh, tid, nt, from, to);
    if (tid == 0) {
      sum_density_range<2>(from, to, rho);
    } else {
      double *mine = rho_thr + (tid - 1) * stride;
      memset(mine, 0, sizeof(double) * nall);
      sum_density_range<1>(from, to, mine);
    }

    if (nt > 1) {
#if defined(_OPENMP)
#pragma omp barrier
#endif
      PFSPH::add_thread_arrays(rho, 2, rho_thr, stride, nt - 1, nreduce, 1);
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixPfsphDensityOMP::grow_thread_arrays(int nthreads)
{
  const int want = nthreads - 1;
  if (want == nextra && atom->nmax <= nmax_thr) return;
  memory->sfree(rho_thr);
  rho_thr = nullptr;
  nextra = want;
  nmax_thr = atom->nmax;
  if (nextra > 0)
    rho_thr = (double *) memory->smalloc(sizeof(double) * (bigint) nmax_thr * nextra,
                                         "pfsph/density:rho_thr");
}

/* ---------------------------------------------------------------------- */

double FixPfsphDensityOMP::memory_usage()
{
  return FixPfsphDensity::memory_usage() + (double) nmax_thr * nextra * sizeof(double);
}
