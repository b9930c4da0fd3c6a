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
   fix pfsph/density/omp: fix pfsph/density with the density sum of eq. 16
   split over OpenMP threads (pfsph_omp.h); the same densities and pressures.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(pfsph/density/omp,FixPfsphDensityOMP);
// clang-format on
#else

#ifndef LMP_FIX_PFSPH_DENSITY_OMP_H
#define LMP_FIX_PFSPH_DENSITY_OMP_H

#include "fix_pfsph_density.h"

namespace LAMMPS_NS {

class FixPfsphDensityOMP : public FixPfsphDensity {
 public:
  FixPfsphDensityOMP(class LAMMPS *, int, char **);
  ~FixPfsphDensityOMP() override;
  void init() override;
  double memory_usage() override;

 protected:
  int nmax_thr;       // rows of each private array
  int nextra;         // private copies allocated: threads 1..nextra
  double *rho_thr;    // nextra x nmax_thr

  void sum_density() override;
  void grow_thread_arrays(int nthreads);
};

}    // namespace LAMMPS_NS

#endif
#endif
