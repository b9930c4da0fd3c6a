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
   The few LAMMPS calls whose spelling changed between the LAMMPS versions
   pfsph is built against.  PFSPH_LAMMPS_VERSION_NUMBER (YYYYMMDD) comes
   from the build (CMakeLists.txt or cmake/pfsph-in-tree.cmake).

   Tested: 22 Jul 2025 (the PyPI wheel), 4 Feb 2025 (Debian 13's `lammps`
   source package, with Open MPI, plugin and in-tree) and 29 Sep 2021
   (Debian 12's).  Versions before 2 Aug 2023 take the older spelling;
   versions between 29 Sep 2021 and 2 Aug 2023 are untested.
------------------------------------------------------------------------- */

#ifndef PFSPH_LAMMPS_COMPAT_H
#define PFSPH_LAMMPS_COMPAT_H

#include "comm.h"
#include "error.h"
#include "fix.h"
#include "modify.h"
#include "pair.h"
#include "utils.h"

#include <cstring>
#include <string>
#include <vector>

#ifndef PFSPH_LAMMPS_VERSION_NUMBER
#error "PFSPH_LAMMPS_VERSION_NUMBER (YYYYMMDD of the LAMMPS version built against) must be defined"
#endif

#if PFSPH_LAMMPS_VERSION_NUMBER < 20230802
// comm->forward_comm_fix / reverse_comm_fix, neighbor->request(), no Output::reset_dt()
#define PFSPH_LEGACY_LAMMPS_API 1
#else
#define PFSPH_LEGACY_LAMMPS_API 0
#endif

namespace PFSPH {

// "Illegal CMD command: missing argument(s)"
inline void missing_args(const std::string &file, int line, const std::string &cmd,
                         LAMMPS_NS::Error *error)
{
#if PFSPH_LEGACY_LAMMPS_API
  error->all(file, line, "Illegal {} command: missing argument(s)", cmd);
#else
  LAMMPS_NS::utils::missing_cmd_args(file, line, cmd, error);
#endif
}

// every fix whose style is exactly `style` (Modify::fix and nfix exist in all versions)
inline std::vector<LAMMPS_NS::Fix *> fixes_of_style(LAMMPS_NS::Modify *modify, const char *style)
{
  std::vector<LAMMPS_NS::Fix *> found;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, style) == 0) found.push_back(modify->fix[i]);
  return found;
}

inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if PFSPH_LEGACY_LAMMPS_API
  comm->forward_comm_fix(fix);
#else
  comm->forward_comm(fix);
#endif
}

inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if PFSPH_LEGACY_LAMMPS_API
  comm->reverse_comm_fix(fix);
#else
  comm->reverse_comm(fix);
#endif
}

inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if PFSPH_LEGACY_LAMMPS_API
  comm->reverse_comm_pair(pair);
#else
  comm->reverse_comm(pair);
#endif
}

}    // namespace PFSPH

#endif
