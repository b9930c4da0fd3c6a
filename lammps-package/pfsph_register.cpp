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
   Style registration, in pfsphstyles.so next to pfsphplugin.so.  Called
   by the loader (pfsph_plugin.cpp) only after it has checked that the
   LAMMPS loading it is the version this library was compiled against.
------------------------------------------------------------------------- */

#include "pfsph_plugin_abi.h"

#include "fix_pfsph_check.h"
#include "fix_pfsph_density.h"
#include "fix_pfsph_density_omp.h"
#include "fix_pfsph_dt.h"
#include "fix_pfsph_wall_active.h"
#include "pair_pfsph.h"
#include "pair_pfsph_omp.h"

#include "lammps.h"

using namespace LAMMPS_NS;

#ifndef PFSPH_LAMMPS_VERSION
#error "PFSPH_LAMMPS_VERSION (the LAMMPS version string this plugin is built for) must be defined"
#endif
#ifndef PFSPH_VERSION
#define PFSPH_VERSION "unknown"
#endif

static Pair *create_pair_pfsph(LAMMPS *lmp)
{
  return new PairPfsph(lmp);
}

static Pair *create_pair_pfsph_omp(LAMMPS *lmp)
{
  return new PairPfsphOMP(lmp);
}

static Fix *create_fix_pfsph_density(LAMMPS *lmp, int narg, char **arg)
{
  return new FixPfsphDensity(lmp, narg, arg);
}

static Fix *create_fix_pfsph_density_omp(LAMMPS *lmp, int narg, char **arg)
{
  return new FixPfsphDensityOMP(lmp, narg, arg);
}

static Fix *create_fix_pfsph_dt(LAMMPS *lmp, int narg, char **arg)
{
  return new FixPfsphDt(lmp, narg, arg);
}

static Fix *create_fix_pfsph_check(LAMMPS *lmp, int narg, char **arg)
{
  return new FixPfsphCheck(lmp, narg, arg);
}

static Fix *create_fix_pfsph_wall_active(LAMMPS *lmp, int narg, char **arg)
{
  return new FixPfsphWallActive(lmp, narg, arg);
}

extern "C" PFSPH_PLUGIN_EXPORT void pfsph_register_styles(void *ptr, void *handle, void *regfunc)
{
  auto lmp = static_cast<LAMMPS *>(ptr);
  auto register_style = reinterpret_cast<lammpsplugin_regfunc>(regfunc);

  lammpsplugin_t plugin;
  plugin.version = PFSPH_LAMMPS_VERSION;
  plugin.author = "pfsph developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "pfsph";
  plugin.info = "pfsph " PFSPH_VERSION " pair style pfsph (pairwise-force SPH)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &create_pair_pfsph;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "pfsph/density";
  plugin.info = "pfsph " PFSPH_VERSION " fix pfsph/density (summation density + EOS)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_fix_pfsph_density;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "pfsph/dt";
  plugin.info = "pfsph " PFSPH_VERSION " fix pfsph/dt (adaptive time step)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_fix_pfsph_dt;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "pfsph/check";
  plugin.info = "pfsph " PFSPH_VERSION " fix pfsph/check (run-time failure detectors)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_fix_pfsph_check;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "pfsph/wall/active";
  plugin.info = "pfsph " PFSPH_VERSION " fix pfsph/wall/active (wall economy: only wall near fluid is listed)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_fix_pfsph_wall_active;
  (*register_style)(&plugin, lmp);

  // the OpenMP variants, found by `-sf omp` as "<style>/omp"; fix pfsph/dt
  // is O(N) and has none.  Built without OpenMP they run on one thread.
  plugin.style = "pair";
  plugin.name = "pfsph/omp";
  plugin.info = "pfsph " PFSPH_VERSION " pair style pfsph/omp (pair pfsph, OpenMP threads)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &create_pair_pfsph_omp;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "pfsph/density/omp";
  plugin.info = "pfsph " PFSPH_VERSION " fix pfsph/density/omp (fix pfsph/density, OpenMP threads)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &create_fix_pfsph_density_omp;
  (*register_style)(&plugin, lmp);
}
