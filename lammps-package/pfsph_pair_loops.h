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
#include "pfsph_random.h"

#include "atom.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"

#include <cmath>

namespace LAMMPS_NS {

/* ----------------------------------------------------------------------
   Both loops take the neighbours of atom i in blocks of PAIR_BLOCK.  A SIMD
   loop computes the contributions of a block from gathered positions,
   velocities and densities, adds them to atom i's sums and keeps them in a
   small buffer; a scalar loop then adds the buffer to the j atoms.  Only the
   first loop is vectorised: the j atoms of one list are distinct, but the
   compiler cannot know it.  On AVX-512 the block loop runs 8 pairs at once.
------------------------------------------------------------------------- */

static constexpr int PAIR_BLOCK = 128;

// where a pair loop takes the masses from: one mass for every type (the
// common case, which saves two gathers per pair), per type, or per atom
enum PairMasses { MASS_UNIFORM, MASS_PER_TYPE, MASS_PER_ATOM };

inline PairMasses pair_masses(const Atom *atom)
{
  if (atom->rmass) return MASS_PER_ATOM;
  for (int t = 2; t <= atom->ntypes; t++)
    if (atom->mass[t] != atom->mass[1]) return MASS_PER_TYPE;
  return MASS_UNIFORM;
}

/* ----------------------------------------------------------------------
   forces of the pairs of ilist[iifrom..iito) into f (nall x 3, flat);
   energy and virial of each pair inside the cutoff go to tally(...), with
   the arguments of Pair::ev_tally_xyz less ecoul.  With noise.amplitude > 0
   each pair also gets its random force (docs/model.md, fluctuating pfsph):
     F^R_ij = +-sqrt(2 kB T zeta_ij / dt) xi_ij,   zeta_ij = -fvisc >= 0
   the friction coefficient of the pair's Morris viscosity, xi_ij the pair's
   random 3-vector (pfsph_random.h), + on the atom of the smaller ID; the
   random forces go into f and, once more, into noise.f_random
------------------------------------------------------------------------- */

template <class Tally>
void PairPfsph::eval(int iifrom, int iito, int eflag, double *const f, const Noise &noise,
                     Tally &tally)
{
  // W2 has the support of W when cohesion f2 = 1 (the default): one kernel less per pair
  const bool w2_is_w = kernel2.q_per_r == kernel.q_per_r;
  // the short-range repulsion has its own loop, so that runs without it
  // (every F0_ij = 0, the default) run the loop they ran before it existed;
  // checked on every call, as fix adapt may switch it on or off
  const bool repulsion = repulsion_active();
  const bool with_noise = noise.amplitude > 0.0;
  switch (pair_masses(atom)) {
    case MASS_UNIFORM:
      if (with_noise) eval_variant<Tally, MASS_UNIFORM, true>(w2_is_w, repulsion, iifrom, iito, eflag, f, noise, tally);
      else eval_variant<Tally, MASS_UNIFORM, false>(w2_is_w, repulsion, iifrom, iito, eflag, f, noise, tally);
      break;
    case MASS_PER_TYPE:
      if (with_noise) eval_variant<Tally, MASS_PER_TYPE, true>(w2_is_w, repulsion, iifrom, iito, eflag, f, noise, tally);
      else eval_variant<Tally, MASS_PER_TYPE, false>(w2_is_w, repulsion, iifrom, iito, eflag, f, noise, tally);
      break;
    case MASS_PER_ATOM:
      if (with_noise) eval_variant<Tally, MASS_PER_ATOM, true>(w2_is_w, repulsion, iifrom, iito, eflag, f, noise, tally);
      else eval_variant<Tally, MASS_PER_ATOM, false>(w2_is_w, repulsion, iifrom, iito, eflag, f, noise, tally);
      break;
  }
}

template <class Tally, int MASSES, bool NOISE>
void PairPfsph::eval_variant(bool w2_is_w, bool repulsion, int iifrom, int iito, int eflag,
                             double *const f, const Noise &noise, Tally &tally)
{
  if (w2_is_w) {
    if (repulsion) eval_masses<Tally, MASSES, NOISE, true, true>(iifrom, iito, eflag, f, noise, tally);
    else eval_masses<Tally, MASSES, NOISE, true, false>(iifrom, iito, eflag, f, noise, tally);
  } else {
    if (repulsion) eval_masses<Tally, MASSES, NOISE, false, true>(iifrom, iito, eflag, f, noise, tally);
    else eval_masses<Tally, MASSES, NOISE, false, false>(iifrom, iito, eflag, f, noise, tally);
  }
}

template <class Tally, int MASSES, bool NOISE, bool W2_IS_W, bool REPULSION>
void PairPfsph::eval_masses(int iifrom, int iito, int eflag, double *const f, const Noise &noise,
                            Tally &tally)
{
  // atom->x and atom->v are contiguous nmax x 3 blocks (memory->create)
  const double *const x = atom->x[0];
  const double *const v = atom->v[0];
  const int *const type = atom->type;
  const double *const mass = atom->mass;
  const double *const rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double *const inv_rho = density->inv_rho;
  const double *const p_rho2 = density->p_rho2;
  const double cutsq_global = cut_global * cut_global;
  const double q_per_r = kernel.q_per_r, q1_per_r = kernel1.q_per_r, q2_per_r = kernel2.q_per_r;
  const double dwdr_scale = kernel.alpha * kernel.q_per_r;
  const tagint *const tag = atom->tag;
  const uint32_t seed32 = noise.seed;
  const uint64_t step = noise.step;
  const double noise_amplitude = noise.amplitude;
  double *const fr = noise.f_random;

  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  // a step that asks for the global energy alone sums it in the vectorised energy loop,
  // weighted as Pair::ev_tally_xyz weighs it (half for a ghost j with newton off), and
  // calls no tally per pair; the sum goes to the tally once, after the loop
  const bool energy_only = evflag && tally.energy_only();
  double energy_sum = 0.0;

  double bfx[PAIR_BLOCK], bfy[PAIR_BLOCK], bfz[PAIR_BLOCK], bev[PAIR_BLOCK];
  // the random words and forces of the block's pairs
  constexpr int NB = NOISE ? PAIR_BLOCK : 1;
  uint32_t bwx[NB], bwy[NB], bwz[NB];
  double brx[NB], bry[NB], brz[NB];

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xtmp = x[3 * i + 0], ytmp = x[3 * i + 1], ztmp = x[3 * i + 2];
    const double vxtmp = v[3 * i + 0], vytmp = v[3 * i + 1], vztmp = v[3 * i + 2];
    const double mi = MASSES == MASS_PER_ATOM ? rmass[i] : mass[itype];
    const double inv_rhoi = inv_rho[i];
    const double p_rho2_i = p_rho2[i];
    const double *mu_i = mu[itype];
    const double *coh1_i = coh1[itype];
    const double *coh2_i = coh2[itype];
    const double *rep_f0_i = rep_f0[itype];
    const double *rep_inv_i = rep_inv[itype];
    const double *rep_rc_i = rep_rc[itype];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const tagint itag = tag[i];
    double fxtmp = 0.0, fytmp = 0.0, fztmp = 0.0;
    double rxtmp = 0.0, rytmp = 0.0, rztmp = 0.0;
    // the pair energy, for both energy loops below: the cohesion potential U(r) of
    // cohesion_energy() and the repulsion's of repulsion_energy(), the same expressions;
    // exactly 0 for a pair with s = 0 and F0 = 0
    const auto pair_energy = [=](int jtype, double r) {
      double e = coh1_i[jtype] * PFSPH::kernel_shape_tail(q1_per_r * r) / q1_per_r +
          coh2_i[jtype] * PFSPH::kernel_shape_tail(q2_per_r * r) / q2_per_r;
      if (REPULSION) {
        const double t = PFSPH::clamp_zero(1.0 - r * rep_inv_i[jtype]);
        e += rep_f0_i[jtype] * rep_rc_i[jtype] * t * t * t / 3.0;
      }
      return e;
    };

    for (int jfrom = 0; jfrom < jnum; jfrom += PAIR_BLOCK) {
      const int nblock = jnum - jfrom < PAIR_BLOCK ? jnum - jfrom : PAIR_BLOCK;
      const int *const jblock = jlist + jfrom;

      if (NOISE) {
        // the random words of the block's pairs, in a SIMD loop of their own
        // (integer work only, apart from the force arithmetic).  The pair's
        // words are keyed on its IDs in order, and complemented (the vector
        // negated) when i has the larger ID, so every rank and thread gives the
        // pair the same force
#pragma omp simd
        for (int k = 0; k < nblock; k++) {
          const tagint jtag = tag[jblock[k] & NEIGHMASK];
          const bool i_first = itag < jtag;
          const tagint lo = i_first ? itag : jtag, hi = i_first ? jtag : itag;
          // 32-bit IDs (LAMMPS_SMALLBIG) have no high word
          const uint32_t high = sizeof(tagint) > 4 ? PFSPH::id_high_word((uint64_t) lo, (uint64_t) hi) : 0u;
          uint32_t wx, wy, wz;
          PFSPH::pair_noise_words(seed32, high, (uint32_t) lo, (uint32_t) hi, step, wx, wy, wz);
          const uint32_t flip = i_first ? 0u : ~0u;
          bwx[k] = wx ^ flip;
          bwy[k] = wy ^ flip;
          bwz[k] = wz ^ flip;
        }
      }

      // every neighbour is evaluated: beyond the support h the clamped kernels
      // are exactly 0.  Coincident atoms have no direction: rinv = 0 makes
      // their pair add exactly nothing.
#pragma omp simd reduction(+ : fxtmp, fytmp, fztmp, rxtmp, rytmp, rztmp)
      for (int k = 0; k < nblock; k++) {
        const int j = jblock[k] & NEIGHMASK;
        const double delx = xtmp - x[3 * j + 0];
        const double dely = ytmp - x[3 * j + 1];
        const double delz = ztmp - x[3 * j + 2];
        const double rsq = delx * delx + dely * dely + delz * delz;
        const int jtype = type[j];
        const double r = sqrt(rsq);
        const double rinv = rsq > 0.0 ? 1.0 / r : 0.0;
        const double mj = MASSES == MASS_PER_ATOM ? rmass[j] : MASSES == MASS_PER_TYPE ? mass[jtype] : mi;

        double w, dwdq;
        PFSPH::kernel_shape_and_dq(q_per_r * r, w, dwdq);
        const double mimj_dwdr = mi * mj * (dwdr_scale * dwdq);

        const double w2 = W2_IS_W ? w : PFSPH::kernel_shape(q2_per_r * r);
        double fcentral = coh1_i[jtype] * PFSPH::kernel_shape(q1_per_r * r) + coh2_i[jtype] * w2;
        if (REPULSION) {
          // F0 (1 - r/rc)^2, exactly 0 from rc on (and for pairs with F0 = 0)
          const double t = PFSPH::clamp_zero(1.0 - r * rep_inv_i[jtype]);
          fcentral += rep_f0_i[jtype] * t * t;
        }
        const double fpair = (fcentral - mimj_dwdr * (p_rho2_i + p_rho2[j])) * rinv;
        const double fvisc = 2.0 * mu_i[jtype] * mimj_dwdr * rinv * inv_rhoi * inv_rho[j];

        double fx = delx * fpair + fvisc * (vxtmp - v[3 * j + 0]);
        double fy = dely * fpair + fvisc * (vytmp - v[3 * j + 1]);
        double fz = delz * fpair + fvisc * (vztmp - v[3 * j + 2]);
        if (NOISE) {
          // fvisc = -zeta_ij <= 0, exactly 0 beyond h
          const double amp = noise_amplitude * sqrt(PFSPH::clamp_zero(-fvisc));
          const double rx = amp * PFSPH::unit_variance_uniform(bwx[k]);
          const double ry = amp * PFSPH::unit_variance_uniform(bwy[k]);
          const double rz = amp * PFSPH::unit_variance_uniform(bwz[k]);
          fx += rx;
          fy += ry;
          fz += rz;
          brx[k] = rx;
          bry[k] = ry;
          brz[k] = rz;
          rxtmp += rx;
          rytmp += ry;
          rztmp += rz;
        }
        bfx[k] = fx;
        bfy[k] = fy;
        bfz[k] = fz;
        fxtmp += fx;
        fytmp += fy;
        fztmp += fz;
      }

      for (int k = 0; k < nblock; k++) {
        const int j = jblock[k] & NEIGHMASK;
        if (newton_pair || j < nlocal) {
          f[3 * j + 0] -= bfx[k];
          f[3 * j + 1] -= bfy[k];
          f[3 * j + 2] -= bfz[k];
          if (NOISE) {
            fr[3 * j + 0] -= brx[k];
            fr[3 * j + 1] -= bry[k];
            fr[3 * j + 2] -= brz[k];
          }
        }
      }

      if (energy_only) {
        double esum = 0.0;
#pragma omp simd reduction(+ : esum)
        for (int k = 0; k < nblock; k++) {
          const int j = jblock[k] & NEIGHMASK;
          const double delx = xtmp - x[3 * j + 0];
          const double dely = ytmp - x[3 * j + 1];
          const double delz = ztmp - x[3 * j + 2];
          const double rsq = delx * delx + dely * dely + delz * delz;
          const double e = pair_energy(type[j], sqrt(rsq));
          const double weight = (rsq == 0.0 || rsq >= cutsq_global) ? 0.0
              : (newton_pair || j < nlocal) ? 1.0 : 0.5;
          esum += weight * e;
        }
        energy_sum += esum;
      } else if (evflag) {
        if (eflag) {
          // the pair energies of the block, vectorised as the forces are
#pragma omp simd
          for (int k = 0; k < nblock; k++) {
            const int j = jblock[k] & NEIGHMASK;
            const double delx = xtmp - x[3 * j + 0];
            const double dely = ytmp - x[3 * j + 1];
            const double delz = ztmp - x[3 * j + 2];
            bev[k] = pair_energy(type[j], sqrt(delx * delx + dely * dely + delz * delz));
          }
        }
        for (int k = 0; k < nblock; k++) {
          const int j = jblock[k] & NEIGHMASK;
          const double delx = xtmp - x[3 * j + 0];
          const double dely = ytmp - x[3 * j + 1];
          const double delz = ztmp - x[3 * j + 2];
          const double rsq = delx * delx + dely * dely + delz * delz;
          if (rsq == 0.0 || rsq >= cutsq_global) continue;
          tally(i, j, nlocal, newton_pair, eflag ? bev[k] : 0.0, bfx[k], bfy[k], bfz[k], delx, dely, delz);
        }
      }
    }
    f[3 * i + 0] += fxtmp;
    f[3 * i + 1] += fytmp;
    f[3 * i + 2] += fztmp;
    if (NOISE) {
      fr[3 * i + 0] += rxtmp;
      fr[3 * i + 1] += rytmp;
      fr[3 * i + 2] += rztmp;
    }
  }
  if (energy_only) tally.add_energy(energy_sum);
}

/* ----------------------------------------------------------------------
   density sums of the pairs of ilist[iifrom..iito) into rho[STRIDE * i]
   (STRIDE 2: the rho column of fields; 1: a plain per-atom array); the
   self terms are not included
------------------------------------------------------------------------- */

template <int STRIDE> void FixPfsphDensity::sum_density_range(int iifrom, int iito, double *const rho)
{
  switch (pair_masses(atom)) {
    case MASS_UNIFORM: sum_density_masses<STRIDE, MASS_UNIFORM>(iifrom, iito, rho); break;
    case MASS_PER_TYPE: sum_density_masses<STRIDE, MASS_PER_TYPE>(iifrom, iito, rho); break;
    case MASS_PER_ATOM: sum_density_masses<STRIDE, MASS_PER_ATOM>(iifrom, iito, rho); break;
  }
}

template <int STRIDE, int MASSES>
void FixPfsphDensity::sum_density_masses(int iifrom, int iito, double *const rho)
{
  const double *const x = atom->x[0];
  const int *const type = atom->type;
  const double *const mass = atom->mass;
  const double *const rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double q_per_r = kernel.q_per_r, alpha = kernel.alpha;

  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  double bw[PAIR_BLOCK];

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[3 * i + 0], ytmp = x[3 * i + 1], ztmp = x[3 * i + 2];
    const double mi = MASSES == MASS_PER_ATOM ? rmass[i] : mass[type[i]];
    double rhoi = 0.0;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jfrom = 0; jfrom < jnum; jfrom += PAIR_BLOCK) {
      const int nblock = jnum - jfrom < PAIR_BLOCK ? jnum - jfrom : PAIR_BLOCK;
      const int *const jblock = jlist + jfrom;

      // no test of rsq < h^2: the clamped kernel is exactly 0 beyond h
#pragma omp simd reduction(+ : rhoi)
      for (int k = 0; k < nblock; k++) {
        const int j = jblock[k] & NEIGHMASK;
        const double delx = xtmp - x[3 * j + 0];
        const double dely = ytmp - x[3 * j + 1];
        const double delz = ztmp - x[3 * j + 2];
        const double w = alpha * PFSPH::kernel_shape(q_per_r * sqrt(delx * delx + dely * dely + delz * delz));
        bw[k] = w;
        rhoi += (MASSES == MASS_PER_ATOM ? rmass[j] : MASSES == MASS_PER_TYPE ? mass[type[j]] : mi) * w;
      }

      for (int k = 0; k < nblock; k++) {
        const int j = jblock[k] & NEIGHMASK;
        if (newton_pair || j < nlocal) rho[STRIDE * j] += mi * bw[k];
      }
    }
    rho[STRIDE * i] += rhoi;
  }
}

}    // namespace LAMMPS_NS

#endif
