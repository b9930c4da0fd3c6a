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
   The LAMMPS plugin interface as documented in the LAMMPS manual
   ("Writing plugins"): the struct a plugin fills in for each style and the
   signatures of the registration callback and of lammpsplugin_init().
   Declared here because installed LAMMPS trees do not ship lammpsplugin.h.
------------------------------------------------------------------------- */

#ifndef PFSPH_PLUGIN_ABI_H
#define PFSPH_PLUGIN_ABI_H

#define PFSPH_PLUGIN_EXPORT __attribute__((visibility("default")))

extern "C" {
typedef void *(lammpsplugin_factory1) (void *);
typedef void *(lammpsplugin_factory2) (void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);

PFSPH_PLUGIN_EXPORT void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
