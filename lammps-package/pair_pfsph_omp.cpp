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
   pair_style pfsph/omp: the pair loop of pair pfsph (PairPfsph::eval) run
   by comm->nthreads OpenMP threads, each on its slice of the half list,
   with private force (and per-atom energy/virial) arrays for threads 1..
   added into LAMMPS's at the end (pfsph_omp.h).  Global energy and virial
   are summed per thread and added in thread order; with newton on the
   virial comes from F.r over local and ghost atoms after the reduction
   (virial_fdotr_compute), as in pair pfsph.

   The style does not set Suffix::OMP in suffix_flag: that flag makes fix
   OMP pick it as the "last /omp style", which then has to reduce the
   per-thread force slices of the OPENMP package's own styles (ThrOMP);
   this style keeps its own arrays and reduces only those.
------------------------------------------------------------------------- */

#include "pair_pfsph_omp.h"

#include "pfsph_lammps_compat.h"
#include "pfsph_omp.h"
#include "pfsph_pair_loops.h"

#include "atom.h"
#include "comm.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

PairPfsphOMP::PairPfsphOMP(LAMMPS *lmp) :
    PairPfsph(lmp), nmax_thr(0), nextra(0), f_thr(nullptr), eatom_thr(nullptr), vatom_thr(nullptr),
    frandom_thr(nullptr)
{
}

/* ---------------------------------------------------------------------- */

PairPfsphOMP::~PairPfsphOMP()
{
  free_thread_arrays();
}

/* ---------------------------------------------------------------------- */

void PairPfsphOMP::init_style()
{
  PairPfsph::init_style();
  PFSPH::require_package_omp(modify, error, FLERR);
}

/* ---------------------------------------------------------------------- */

void PairPfsphOMP::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  const int nthreads = MAX(comm->nthreads, 1);
  const int nall = atom->nlocal + atom->nghost;
  // rows that receive contributions: ghosts only with newton on
  const int nreduce = force->newton_pair ? nall : atom->nlocal;
  const int inum = list->inum;
  const Noise noise = noise_of_this_step();
  grow_thread_arrays(nthreads, noise.amplitude > 0.0);

  double *const f0 = atom->f ? atom->f[0] : nullptr;
  double *const eatom0 = eatom;
  double *const vatom0 = vatom ? vatom[0] : nullptr;
  const long fstride = 3L * nmax_thr, estride = nmax_thr, vstride = 6L * nmax_thr;
  for (int t = 0; t < nthreads; t++) {
    ThreadTally &tally = tallies[t];
    tally = ThreadTally();
    tally.eflag_global = eflag_global;
    tally.eflag_atom = eflag_atom;
    tally.vflag_global = vflag_global;
    tally.vflag_atom = vflag_atom;
    tally.eatom = t == 0 ? eatom0 : (eflag_atom ? eatom_thr + (t - 1) * estride : nullptr);
    tally.vatom = t == 0 ? vatom0 : (vflag_atom ? vatom_thr + (t - 1) * vstride : nullptr);
  }

#if defined(_OPENMP)
#pragma omp parallel num_threads(nthreads)
#endif
  {
    const int tid = PFSPH::thread_id(), nt = PFSPH::team_size();
    ThreadTally &tally = tallies[tid];
    double *f = f0;
    Noise thread_noise = noise;
    if (tid > 0) {
      f = f_thr + (tid - 1) * fstride;
      memset(f, 0, sizeof(double) * 3 * nall);
      if (noise.amplitude > 0.0) {
        thread_noise.f_random = frandom_thr + (tid - 1) * fstride;
        memset(thread_noise.f_random, 0, sizeof(double) * 3 * nall);
      }
      if (eflag_atom) memset(tally.eatom, 0, sizeof(double) * nall);
      if (vflag_atom) memset(tally.vatom, 0, sizeof(double) * 6 * nall);
    }

    int from, to;
    PFSPH::thread_range(inum, list->ilist, list->numneigh, tid, nt, from, to);
    eval(from, to, eflag, f, thread_noise, tally);

    if (nt > 1) {
#if defined(_OPENMP)
#pragma omp barrier
#endif
      PFSPH::add_thread_arrays(f0, 3, f_thr, fstride, nt - 1, nreduce, 3);
      if (noise.amplitude > 0.0)
        PFSPH::add_thread_arrays(noise.f_random, 3, frandom_thr, fstride, nt - 1, nreduce, 3);
      if (eflag_atom) PFSPH::add_thread_arrays(eatom0, 1, eatom_thr, estride, nt - 1, nreduce, 1);
      if (vflag_atom) PFSPH::add_thread_arrays(vatom0, 6, vatom_thr, vstride, nt - 1, nreduce, 6);
    }
  }

  if (noise.amplitude > 0.0 && force->newton_pair) PFSPH::reverse_comm(comm, this);

  for (int t = 0; t < nthreads; t++) {
    eng_vdwl += tallies[t].eng_vdwl;
    for (int k = 0; k < 6; k++) virial[k] += tallies[t].virial[k];
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ----------------------------------------------------------------------
   one pair's energy and virial, split as Pair::ev_tally_xyz splits them:
   whole with newton on, half to each local atom of the pair with newton off
------------------------------------------------------------------------- */

void PairPfsphOMP::ThreadTally::operator()(int i, int j, int nlocal, int newton_pair,
                                           double evdwl, double fx, double fy, double fz,
                                           double delx, double dely, double delz)
{
  if (eflag_global) {
    if (newton_pair) {
      eng_vdwl += evdwl;
    } else {
      const double half = 0.5 * evdwl;
      if (i < nlocal) eng_vdwl += half;
      if (j < nlocal) eng_vdwl += half;
    }
  }
  if (eflag_atom) {
    const double half = 0.5 * evdwl;
    if (newton_pair || i < nlocal) eatom[i] += half;
    if (newton_pair || j < nlocal) eatom[j] += half;
  }
  if (vflag_global || vflag_atom) {
    const double v[6] = {delx * fx, dely * fy, delz * fz, delx * fy, delx * fz, dely * fz};
    if (vflag_global) {
      if (newton_pair) {
        for (int k = 0; k < 6; k++) virial[k] += v[k];
      } else {
        if (i < nlocal)
          for (int k = 0; k < 6; k++) virial[k] += 0.5 * v[k];
        if (j < nlocal)
          for (int k = 0; k < 6; k++) virial[k] += 0.5 * v[k];
      }
    }
    if (vflag_atom) {
      if (newton_pair || i < nlocal)
        for (int k = 0; k < 6; k++) vatom[6 * i + k] += 0.5 * v[k];
      if (newton_pair || j < nlocal)
        for (int k = 0; k < 6; k++) vatom[6 * j + k] += 0.5 * v[k];
    }
  }
}

/* ----------------------------------------------------------------------
   private arrays of threads 1..nthreads-1, atom->nmax rows each; the
   per-atom energy/virial copies only once a step asks for them
------------------------------------------------------------------------- */

void PairPfsphOMP::grow_thread_arrays(int nthreads, bool noise)
{
  if ((int) tallies.size() < nthreads) tallies.resize(nthreads);
  const int want = nthreads - 1;
  if (want != nextra || atom->nmax > nmax_thr) {
    free_thread_arrays();
    nextra = want;
    nmax_thr = atom->nmax;
    if (nextra > 0)
      f_thr = (double *) memory->smalloc(sizeof(double) * 3 * (bigint) nmax_thr * nextra,
                                         "pair:f_thr");
  }
  if (nextra == 0) return;
  if (eflag_atom && !eatom_thr)
    eatom_thr =
        (double *) memory->smalloc(sizeof(double) * (bigint) nmax_thr * nextra, "pair:eatom_thr");
  if (noise && !frandom_thr)
    frandom_thr = (double *) memory->smalloc(sizeof(double) * 3 * (bigint) nmax_thr * nextra,
                                             "pair:frandom_thr");
  if (vflag_atom && !vatom_thr)
    vatom_thr = (double *) memory->smalloc(sizeof(double) * 6 * (bigint) nmax_thr * nextra,
                                           "pair:vatom_thr");
}

void PairPfsphOMP::free_thread_arrays()
{
  memory->sfree(f_thr);
  memory->sfree(eatom_thr);
  memory->sfree(vatom_thr);
  memory->sfree(frandom_thr);
  f_thr = eatom_thr = vatom_thr = frandom_thr = nullptr;
  nextra = 0;
  nmax_thr = 0;
}

/* ---------------------------------------------------------------------- */

double PairPfsphOMP::memory_usage()
{
  double bytes = PairPfsph::memory_usage();
  const double rows = (double) nmax_thr * nextra;
  if (f_thr) bytes += 3.0 * rows * sizeof(double);
  if (eatom_thr) bytes += rows * sizeof(double);
  if (vatom_thr) bytes += 6.0 * rows * sizeof(double);
  if (frandom_thr) bytes += 3.0 * rows * sizeof(double);
  return bytes;
}
