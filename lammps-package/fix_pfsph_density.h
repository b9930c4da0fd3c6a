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
   fix pfsph/density: the hub of the pfsph styles.  Owns the per-atom
   summation density (eq. 16) and the pressure from the equation of state
   (eq. 17 or a linear EOS), computes both before every force evaluation and
   sends them to ghost atoms.  pair_style pfsph and fix pfsph/dt read them.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(pfsph/density,FixPfsphDensity);
// clang-format on
#else

#ifndef LMP_FIX_PFSPH_DENSITY_H
#define LMP_FIX_PFSPH_DENSITY_H

#include "fix.h"
#include "pfsph_kernel.h"

#include <vector>

namespace LAMMPS_NS {

// equation of state P(rho) with its sound speed and specific internal energy
struct PfsphEquationOfState {
  enum Kind { VDW, LINEAR };
  Kind kind = VDW;
  // van der Waals (eq. 17) in the scaled density rhohat = rho / scale
  double kT = 0.0, a = 0.0, b = 0.0, scale = 1.0;
  // linear: P = c^2 (rho - rho0) + p0
  double c = 0.0, rho0 = 0.0, p0 = 0.0;

  double pressure(double rho) const;
  double sound_speed_sq(double rho) const;     // dP/drho
  double internal_energy(double rho) const;    // u(rho) per unit mass, du/drho = P/rho^2
  bool singular(double rho) const { return kind == VDW && b * rho >= scale; }
};

class FixPfsphDensity : public Fix {
 public:
  FixPfsphDensity(class LAMMPS *, int, char **);
  ~FixPfsphDensity() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void min_pre_force(int) override;
  double compute_scalar() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

  // per-atom state, local and ghost atoms: fields[i][0] = rho, fields[i][1] = P
  double **fields;
  // derived per-atom values for the pair loop: 1/rho and P/rho^2
  double *inv_rho, *p_rho2;
  PfsphEquationOfState eos;

  double sound_speed_sq(double rho) const { return eos.sound_speed_sq(rho); }
  // group bit of the atoms with a constant density (0: none)
  int constant_bit() const { return constant_groupbit; }
  // every fix pfsph/density or pfsph/density/omp
  static std::vector<FixPfsphDensity *> find(class Modify *);

 protected:
  int nmax;
  double h;                 // kernel support, from pair_style pfsph
  PFSPH::Kernel kernel;
  int constant_group, constant_groupbit;
  double constant_rho;
  class NeighList *list;
  class PairPfsph *list_owner;    // pair whose list is used (LAMMPS before 2 Aug 2023)

  void grow_fields(int n);
  int nlisted() const;    // owned atoms with neighbour lists: the first nlisted()
  void set_unlisted(bool all);
  void set_derived(int i)
  {
    inv_rho[i] = 1.0 / fields[i][0];
    p_rho2[i] = fields[i][1] * inv_rho[i] * inv_rho[i];
  }
  void check_group_coverage();
  void compute_density();    // self terms, sum_density(), ghost sums sent home, constant group
  // the pair sums of eq. 16 over the half list (threaded in pfsph/density/omp)
  virtual void sum_density();
  // the density loop (pfsph_pair_loops.h): pairs of ilist[iifrom..iito) into rho[STRIDE*i]
  template <int STRIDE> void sum_density_range(int iifrom, int iito, double *rho);
  template <int STRIDE, int MASSES> void sum_density_masses(int iifrom, int iito, double *rho);
  void compute_pressure();
};

}    // namespace LAMMPS_NS

#endif
#endif
