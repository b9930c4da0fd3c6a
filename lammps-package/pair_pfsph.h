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
   pair_style pfsph: the momentum equation of Kordilla, Tartakovsky & Geyer
   (2013), eq. 13 - SPH pressure gradient, Morris viscosity and the pairwise
   cohesion/adhesion force F_ij of eq. 15, plus an optional short-range
   repulsion per type pair (off by default).  Density and pressure come from
   fix pfsph/density.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(pfsph,PairPfsph);
// clang-format on
#else

#ifndef LMP_PAIR_PFSPH_H
#define LMP_PAIR_PFSPH_H

#include "pair.h"
#include "pfsph_kernel.h"

#include <cstdint>

namespace LAMMPS_NS {

class PairPfsph : public Pair {
 public:
  PairPfsph(class LAMMPS *);
  ~PairPfsph() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  void *extract(const char *, int &) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  double support() const { return cut_global; }
  double max_viscosity() const;
  // the thermal noise (keyword temperature): on in this force evaluation, and
  // the random part of the force of each local atom (f_random, nmax x 3 flat,
  // complete for the local atoms once compute() returns), for fix pfsph/dt
  bool noise_active() const;
  const double *random_force() const { return noise_active() ? f_random : nullptr; }
  // the active pair pfsph or pfsph/omp (also inside pair hybrid), or nullptr
  static PairPfsph *find(class Force *);

  enum Cohesion { EACH, SHARED };

 protected:
  double cut_global;                 // kernel support h
  double coh_A, coh_B;               // cohesion amplitudes A, B (eq. 15)
  double coh_f1, coh_f2;             // W1, W2 supports as fractions of h
  int cohesion;                      // EACH or SHARED normalisation of W1, W2
  double **s, **mu;                  // per type pair: interaction strength, viscosity
  double **coh1, **coh2;             // s*A*alpha_1 and s*B*alpha_2
  double **rep_f0, **rep_rc;         // per type pair: repulsion amplitude (force) and cutoff
  double **rep_inv;                  // 1/rep_rc (0 where no cutoff is set)
  PFSPH::Kernel kernel, kernel1, kernel2;    // W(h), W1(h1) and W2(h2) with unit amplitude
  class FixPfsphDensity *density;
  double temperature;                // of the thermal noise (0: off), temperature units
  int seed;                          // of the noise's random numbers (0: not given)
  double *f_random;                  // random force of each atom (nmax x 3, flat)
  int nmax_random;                   // rows of f_random

  // what a pair loop needs for the noise of one force evaluation
  struct Noise {
    uint32_t seed;         // the random numbers' key
    uint64_t step;         // the step, the counter's other half
    double amplitude;      // sqrt(2 kB T / dt): times sqrt(zeta_ij), the random force's scale
    double *f_random;      // where the random forces go (nall x 3, flat)
  };
  Noise noise_of_this_step();
  void check_noise();

  // the pair loop (pfsph_pair_loops.h), shared with pair pfsph/omp
  // (noise.amplitude 0: no noise; noise.f_random is then not used)
  template <class Tally>
  void eval(int iifrom, int iito, int eflag, double *f, const Noise &noise, Tally &tally);
  template <class Tally, int MASSES, bool NOISE>
  void eval_variant(bool w2_is_w, bool repulsion, int iifrom, int iito, int eflag, double *f,
                    const Noise &noise, Tally &tally);
  template <class Tally, int MASSES, bool NOISE, bool W2_IS_W, bool REPULSION>
  void eval_masses(int iifrom, int iito, int eflag, double *f, const Noise &noise, Tally &tally);
  // energy/virial of one pair for the serial loop: Pair::ev_tally_xyz
  struct SerialTally {
    PairPfsph *pair;
    void operator()(int i, int j, int nlocal, int newton_pair, double evdwl, double fx, double fy,
                    double fz, double delx, double dely, double delz) const
    {
      // thermo steps ask for the global energy only (the virial comes from
      // F.r, vflag_fdotr): add it here instead of calling into LAMMPS per pair
      if (!pair->vflag_either && !pair->eflag_atom) {
        if (!pair->eflag_global) return;
        if (newton_pair) {
          pair->eng_vdwl += evdwl;
        } else {
          if (i < nlocal) pair->eng_vdwl += 0.5 * evdwl;
          if (j < nlocal) pair->eng_vdwl += 0.5 * evdwl;
        }
        return;
      }
      pair->ev_tally_xyz(i, j, nlocal, newton_pair, evdwl, 0.0, fx, fy, fz, delx, dely, delz);
    }
    // true when a step asks for the global energy alone (thermo steps, and every step of a
    // fix driven by a variable): the pair loop then sums it in its vectorised energy loop
    bool energy_only() const { return pair->eflag_global && !pair->vflag_either && !pair->eflag_atom; }
    void add_energy(double evdwl) const { pair->eng_vdwl += evdwl; }
  };

  void allocate();
  void setup_kernels();
  double cohesion_force(int, int, double) const;
  double cohesion_energy(int, int, double) const;
  bool repulsion_active() const;
  double repulsion_force(int, int, double) const;
  double repulsion_energy(int, int, double) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
