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
   pfsphplugin.so: the file LAMMPS loads (`plugin load`, LAMMPS_PLUGIN_PATH).
   It is a small loader that depends on nothing of LAMMPS but two functions
   whose binary interface is the same in every LAMMPS version with plugins:
   the C library call lammps_version() and utils::logmesg(LAMMPS *, string).
   So it can check the version even in a LAMMPS it was not built for, where
   the styles themselves (other class layouts, missing symbols) would fail
   to load or, worse, load and compute garbage.  Only when the version
   matches does it open pfsphstyles.so (same folder) and register the styles.
------------------------------------------------------------------------- */

#include "pfsph_plugin_abi.h"

#include <dlfcn.h>
#include <string>

#ifndef PFSPH_LAMMPS_VERSION
#error "PFSPH_LAMMPS_VERSION (the LAMMPS version string this plugin is built for) must be defined"
#endif
#ifndef PFSPH_LAMMPS_VERSION_NUMBER
#error "PFSPH_LAMMPS_VERSION_NUMBER (YYYYMMDD of that version) must be defined"
#endif
#ifndef PFSPH_STYLES_LIBRARY
#define PFSPH_STYLES_LIBRARY "pfsphstyles.so"
#endif

extern "C" int lammps_version(void *handle);
namespace LAMMPS_NS {
class LAMMPS;
namespace utils {
  void logmesg(LAMMPS *lmp, const std::string &mesg);
}
}    // namespace LAMMPS_NS

typedef void (*pfsph_register_func)(void *, void *, void *);

// 20210929 -> "29 Sep 2021", LAMMPS's own spelling
static std::string version_text(int number)
{
  static const char *const months[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                       "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  const int month = (number / 100) % 100;
  if (month < 1 || month > 12) return std::to_string(number);
  return std::to_string(number % 100) + " " + months[month - 1] + " " + std::to_string(number / 10000);
}

static void refuse(void *lmp, const std::string &why)
{
  LAMMPS_NS::utils::logmesg(static_cast<LAMMPS_NS::LAMMPS *>(lmp),
                            "ERROR: " + why + " No pfsph styles were registered.\n");
}

extern "C" PFSPH_PLUGIN_EXPORT void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  const int host = lammps_version(lmp);
  if (host != PFSPH_LAMMPS_VERSION_NUMBER) {
    refuse(lmp,
           "pfsph plugin was built for LAMMPS version '" PFSPH_LAMMPS_VERSION
           "' but is loaded into LAMMPS version '" +
               version_text(host) + "'; rebuild pfsph against this LAMMPS.");
    return;
  }

  Dl_info self;
  if (!dladdr(reinterpret_cast<void *>(&lammpsplugin_init), &self) || !self.dli_fname) {
    refuse(lmp, "pfsph plugin cannot find its own file (dladdr failed).");
    return;
  }
  std::string path(self.dli_fname);
  const auto slash = path.rfind('/');
  path = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + PFSPH_STYLES_LIBRARY;

  void *styles = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!styles) {
    const char *err = dlerror();
    refuse(lmp, "pfsph plugin cannot open " + path + ": " + (err ? err : "unknown error") + ".");
    return;
  }
  auto reg = reinterpret_cast<pfsph_register_func>(dlsym(styles, "pfsph_register_styles"));
  if (!reg) {
    refuse(lmp, "pfsph plugin: " + path + " has no pfsph_register_styles().");
    return;
  }
  (*reg)(lmp, handle, regfunc);
}
