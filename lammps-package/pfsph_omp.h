/* -*- c++ -*- ----------------------------------------------------------
   pfsph - pairwise-force SPH for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
   Copyright (C) the pfsph contributors

   This file is part of pfsph.  You may use, change and share it under the
   terms of the GNU General Public License version 2 only (not any later
   version); it comes with no warranty of any kind.  The licence is declared
   in the project's pyproject.toml.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Threading helpers of the /omp styles (pair pfsph/omp, fix
   pfsph/density/omp).  Plain OpenMP: LAMMPS's installed headers (the PyPI
   wheel's among them) lack the OPENMP package's thr_omp.h and fix_omp.h.

   The scheme of both styles: thread t of a team of nt takes the contiguous
   slice t of the half neighbour list, the slices holding equal numbers of
   pairs (they depend on the list only, so a run is reproducible at a given
   thread count).  Thread 0 adds into LAMMPS's own
   arrays, threads 1..nt-1 into private copies of them (nall rows each),
   which are added to LAMMPS's arrays in thread order, the atoms split
   among the threads.  The thread count is comm->nthreads, the number that
   `package omp N` (or `-pk omp N`) sets.  Built without OpenMP, the pragmas
   are ignored and the styles run on one thread.
------------------------------------------------------------------------- */

#ifndef PFSPH_OMP_H
#define PFSPH_OMP_H

#include "error.h"
#include "fix.h"
#include "modify.h"

#include <algorithm>
#include <cstring>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace PFSPH {

inline int thread_id()
{
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

inline int team_size()
{
#if defined(_OPENMP)
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Slice [from, to) of ilist[0..inum) for thread tid of nt: contiguous, with
// about equal numbers of pairs (neighbours + 1 per atom), so that atoms at
// a free surface or a box face, which have fewer neighbours, do not leave one
// thread waiting.  The same list gives the same slices on every thread.
inline void thread_range(int inum, const int *ilist, const int *numneigh, int tid, int nt,
                         int &from, int &to)
{
  from = 0;
  to = inum;
  if (nt == 1) return;
  double total = 0.0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]] + 1;
  const double lo = tid * (total / nt), hi = (tid + 1) * (total / nt);
  double acc = 0.0;
  int ii = 0;
  if (tid > 0) {
    while (ii < inum && acc < lo) acc += numneigh[ilist[ii++]] + 1;
    from = ii;
  }
  if (tid < nt - 1) {
    while (ii < inum && acc < hi) acc += numneigh[ilist[ii++]] + 1;
    to = ii;
  }
}

// Inside a parallel region, called by every thread of the team: for i < n,
// dst[dst_stride*i + k] += src[t*src_stride + width*i + k] over t = 0..nsrc-1
// (in that order) and k < width.  Each i is written by one thread.
inline void add_thread_arrays(double *dst, int dst_stride, const double *src, long src_stride,
                              int nsrc, int n, int width)
{
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
  for (int i = 0; i < n; i++)
    for (int t = 0; t < nsrc; t++) {
      const double *s = src + t * src_stride + (long) width * i;
      for (int k = 0; k < width; k++) dst[(long) dst_stride * i + k] += s[k];
    }
}

// the /omp styles need `package omp` (or -sf omp, which issues it), as
// LAMMPS's own /omp styles do: it sets the thread count and makes the
// neighbour lists multi-threaded
inline void require_package_omp(LAMMPS_NS::Modify *modify, LAMMPS_NS::Error *error,
                                const std::string &file, int line)
{
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->id, "package_omp") == 0) return;
  error->all(file, line, "The 'package omp' command is required for /omp styles");
}

}    // namespace PFSPH

#endif
