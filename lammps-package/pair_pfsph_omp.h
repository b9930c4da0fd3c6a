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
   pair_style pfsph/omp: pair pfsph with its pair loop split over OpenMP
   threads (pfsph_omp.h); the same forces, energies and virial.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pfsph/omp,PairPfsphOMP);
// clang-format on
#else

#ifndef LMP_PAIR_PFSPH_OMP_H
#define LMP_PAIR_PFSPH_OMP_H

#include "pair_pfsph.h"

#include <vector>

namespace LAMMPS_NS {

class PairPfsphOMP : public PairPfsph {
 public:
  PairPfsphOMP(class LAMMPS *);
  ~PairPfsphOMP() override;
  void compute(int, int) override;
  void init_style() override;
  double memory_usage() override;

 protected:
  // energy/virial of one thread's pairs: the rules of Pair::ev_tally_xyz,
  // into the thread's own sums and per-atom arrays
  struct ThreadTally {
    int eflag_global = 0, eflag_atom = 0, vflag_global = 0, vflag_atom = 0;
    double eng_vdwl = 0.0;
    double virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double *eatom = nullptr;    // nall
    double *vatom = nullptr;    // nall x 6, flat
    void operator()(int i, int j, int nlocal, int newton_pair, double evdwl, double fx, double fy,
                    double fz, double delx, double dely, double delz);
    bool energy_only() const { return eflag_global && !eflag_atom && !vflag_global && !vflag_atom; }
    void add_energy(double evdwl) { eng_vdwl += evdwl; }
  };

  int nmax_thr;          // rows of each private array
  int nextra;            // private copies allocated: threads 1..nextra
  double *f_thr;         // nextra x nmax_thr x 3
  double *eatom_thr;     // nextra x nmax_thr, when per-atom energy is asked for
  double *vatom_thr;     // nextra x nmax_thr x 6, when per-atom virial is asked for
  double *frandom_thr;  // nextra x nmax_thr x 3, when the noise is on
  std::vector<ThreadTally> tallies;

  void grow_thread_arrays(int nthreads, bool noise);
  void free_thread_arrays();
};

}    // namespace LAMMPS_NS

#endif
#endif
