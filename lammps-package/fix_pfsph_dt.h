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
   fix pfsph/dt: adaptive time step, the minimum of the stability limits of
   Kordilla et al. (2013), eqs. 20-22, an acoustic (CFL) limit and dtmax.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(pfsph/dt,FixPfsphDt);
// clang-format on
#else

#ifndef LMP_FIX_PFSPH_DT_H
#define LMP_FIX_PFSPH_DT_H

#include "fix.h"

namespace LAMMPS_NS {

class FixPfsphDt : public Fix {
 public:
  FixPfsphDt(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;

  // the criteria, in the order of compute_vector entries 3..7
  enum Criterion { VELOCITY = 1, ACCELERATION, VISCOUS, ACOUSTIC, DTMAX, NCRITERIA = DTMAX };

 private:
  double c_velocity, c_acceleration, c_viscous, c_acoustic;    // cv, ca, cmu, cs
  double dtmax;                                                // 0: no upper bound
  double h, mu_max;
  double limits[NCRITERIA];
  int bound_by;
  class FixPfsphDensity *density;
  class PairPfsph *pfsph_pair;

  void choose_timestep();
};

}    // namespace LAMMPS_NS

#endif
#endif
