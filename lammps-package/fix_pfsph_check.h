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
   fix pfsph/check: run-time detectors of a failing SPH run.  Every N steps,
   after the forces of the step, it looks for non-finite positions,
   velocities or forces, densities outside the EOS's usable range, lost
   atoms, fluid inside a wall and a collapsed time step, and stops the run
   (or warns) with a message naming the atom, the step and the quantity.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(pfsph/check,FixPfsphCheck);
// clang-format on
#else

#ifndef LMP_FIX_PFSPH_CHECK_H
#define LMP_FIX_PFSPH_CHECK_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixPfsphCheck : public Fix {
 public:
  FixPfsphCheck(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override {}
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;

  // the detectors, in the order their messages take precedence and of the
  // global vector entries 1..4 (the time step has no per-atom count)
  enum Detector { FINITE, DENSITY, LOST, LEAK, DT, NDETECTORS };

  // one offending atom: the worst of its rank, then of all ranks
  struct Offender {
    double score = 0.0;    // larger is worse; ties go to the lower atom ID
    tagint tag = 0;        // 0: none on this rank
    double values[4] = {0.0, 0.0, 0.0, 0.0};
  };

 private:
  enum Action { ERROR, WARN };
  enum Zwall { ZWALL_AUTO, ZWALL_GIVEN, ZWALL_LOCAL };

  int action;
  bool enabled[NDETECTORS];

  // density: the range (lo, hi); given or taken from the EOS at init()
  bool density_range_given;
  double rho_lo, rho_hi;
  std::string density_range_origin;
  class FixPfsphDensity *density;

  // lost: atoms of the group at the setup of the run, and which IDs they had
  bigint natoms_setup;
  bigint step_setup;
  tagint maxtag_setup;
  std::vector<bigint> tags_setup;    // 32 IDs per word, empty when too many IDs

  // leak
  int wall_group, wall_groupbit;
  int zwall_mode;
  double zwall_given, leak_depth, bin_size;
  double ztop;         // ZWALL_AUTO/GIVEN: the top of the wall
  int nbinx, nbiny;    // ZWALL_LOCAL: the height map of the wall's top
  double binx, biny;
  std::vector<double> local_top;    // per bin: the highest wall atom of its 3 x 3 bins

  // time step
  double dt_min, dt_factor, dt_first;
  bool dt_low;    // the last check found dt below its threshold
  class Fix *dt_fix;

  // the last check: offending atoms per detector, deepest leak
  bigint last_count[NDETECTORS];
  double last_depth;
  // warnings: the largest count reported so far, per detector
  bigint warned_count[NDETECTORS];

  // where a check runs: before the setup's neighbour lists (positions and
  // velocities only), after the setup's forces, after the forces of a step
  enum Stage { XV, SETUP, STEP };
  void check(int stage);
  void count_lost_ids(std::vector<tagint> &ids, bigint &nlost, int nshow);
  void setup_lost();
  void setup_leak();
  double wall_top_at(const double *x) const;
  double dt_threshold() const;
  std::string dt_message(double threshold);
  Offender reduce(const Offender &mine);
  void report(const std::string &message, const std::string &also);
};

}    // namespace LAMMPS_NS

#endif
#endif
