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
   The two pair loops of pfsph, written once and used by the plain styles
   and by their /omp variants:
     PairPfsph::eval()                    forces of eq. 13 and 15
     FixPfsphDensity::sum_density_range() summation density of eq. 16
   Each runs over a range [iifrom, iito) of the half neighbour list and adds
   its contributions to the arrays it is given: the plain styles pass the
   whole list and LAMMPS's own arrays, the /omp styles one contiguous slice
   per thread and, for threads other than the first, a private array that
   is added to LAMMPS's afterwards.  Include this file only from the .cpp
   files that instantiate the loops.
------------------------------------------------------------------------- */

#ifndef PFSPH_PAIR_LOOPS_H
#define PFSPH_PAIR_LOOPS_H

#include "fix_pfsph_density.h"
#include "pair_pfsph.h"

#include "atom.h"
#include "force.h"
#include "neigh_list.h"

#include <cmath>

namespace LAMMPS_NS {

/* ----------------------------------------------------------------------
   forces of the pairs of ilist[iifrom..iito) into f (nall x 3, flat);
   energy and virial of each pair inside the cutoff go to tally(...), with
   the arguments of Pair::ev_tally_xyz less ecoul
------------------------------------------------------------------------- */

template <class Tally>
void PairPfsph::eval(int iifrom, int iito, int eflag, double *const f, Tally &tally)
{
  double **x = atom->x;
  double **v = atom->v;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double *const inv_rho = density->inv_rho;
  const double *const p_rho2 = density->p_rho2;
  const bool w2_is_w = kernel2.q_per_r == kernel.q_per_r;
  const double cutsq_global = cut_global * cut_global;
  double evdwl = 0.0;

  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const double vxtmp = v[i][0], vytmp = v[i][1], vztmp = v[i][2];
    const double mi = rmass ? rmass[i] : mass[itype];
    const double inv_rhoi = inv_rho[i];
    const double p_rho2_i = p_rho2[i];
    const double *s_i = s[itype];
    const double *mu_i = mu[itype];
    const double *coh1_i = coh1[itype];
    const double *coh2_i = coh2[itype];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    double fxtmp = 0.0, fytmp = 0.0, fztmp = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      // every neighbour is evaluated: beyond the support h the clamped kernels
      // are exactly 0, and skipping them would cost a mispredicted branch for a
      // quarter of the pairs.  Coincident atoms have no direction: skipped.
      if (rsq == 0.0) continue;

      const int jtype = type[j];
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double mj = rmass ? rmass[j] : mass[jtype];

      double w, dwdq;
      PFSPH::kernel_shape_and_dq(kernel.q_per_r * r, w, dwdq);
      const double dwdr = kernel.alpha * kernel.q_per_r * dwdq;
      const double mimj_dwdr = mi * mj * dwdr;

      const double w2 = w2_is_w ? w : PFSPH::kernel_shape(kernel2.q_per_r * r);
      const double fcohesion =
          coh1_i[jtype] * PFSPH::kernel_shape(kernel1.q_per_r * r) + coh2_i[jtype] * w2;
      const double fpair = (fcohesion - mimj_dwdr * (p_rho2_i + p_rho2[j])) * rinv;
      const double fvisc = 2.0 * mu_i[jtype] * mimj_dwdr * rinv * inv_rhoi * inv_rho[j];

      const double fx = delx * fpair + fvisc * (vxtmp - v[j][0]);
      const double fy = dely * fpair + fvisc * (vytmp - v[j][1]);
      const double fz = delz * fpair + fvisc * (vztmp - v[j][2]);

      fxtmp += fx;
      fytmp += fy;
      fztmp += fz;
      if (newton_pair || j < nlocal) {
        f[3 * j + 0] -= fx;
        f[3 * j + 1] -= fy;
        f[3 * j + 2] -= fz;
      }

      if (evflag && rsq < cutsq_global) {
        if (eflag) evdwl = s_i[jtype] == 0.0 ? 0.0 : cohesion_energy(itype, jtype, r);
        tally(i, j, nlocal, newton_pair, evdwl, fx, fy, fz, delx, dely, delz);
      }
    }
    f[3 * i + 0] += fxtmp;
    f[3 * i + 1] += fytmp;
    f[3 * i + 2] += fztmp;
  }
}

/* ----------------------------------------------------------------------
   density sums of the pairs of ilist[iifrom..iito) into rho[STRIDE * i]
   (STRIDE 2: the rho column of fields; 1: a plain per-atom array); the
   self terms are not included
------------------------------------------------------------------------- */

template <int STRIDE>
void FixPfsphDensity::sum_density_range(int iifrom, int iito, double *const rho)
{
  double **x = atom->x;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const double *rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const double mi = rmass ? rmass[i] : mass[type[i]];
    double rhoi = 0.0;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      // no branch on rsq < h^2: the clamped kernel is exactly 0 beyond h, and a
      // branch on random distances would be mispredicted for a quarter of the pairs
      const double w = kernel.value(sqrt(rsq));
      rhoi += (rmass ? rmass[j] : mass[type[j]]) * w;
      if (newton_pair || j < nlocal) rho[STRIDE * j] += mi * w;
    }
    rho[STRIDE * i] += rhoi;
  }
}

}    // namespace LAMMPS_NS

#endif
