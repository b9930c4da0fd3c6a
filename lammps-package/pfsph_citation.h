/* -*- c++ -*- ----------------------------------------------------------
   pfsph - pairwise-force SPH for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
   Copyright (C) the pfsph contributors

   This file is part of pfsph.  You may use, change and share it under the
   terms of the GNU General Public License version 2 only (not any later
   version); it comes with no warranty of any kind.  The licence is declared
   in the project's pyproject.toml and its text is in LICENSE.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The publications a pfsph run rests on, registered with LAMMPS's citation
   reminder (class CiteMe): the model for droplets and films on fracture
   surfaces that the styles implement (Kordilla, Tartakovsky & Geyer 2013)
   and the pairwise-force surface tension it is built on (Tartakovsky &
   Meakin 2005).  Every pfsph style calls PFSPH::cite() in its constructor;
   the /omp styles do so through the constructor of the style they extend.

   LAMMPS prints the first line of the text (the DOIs) on screen and the
   whole text, BibTeX included, in the log file, or with the command-line
   switch `-cite FILE` in FILE (`-cite both`: all of it on screen too).  It
   keeps each text once however many styles register it; `-nocite` turns
   the reminder off (lmp->citeme is then null).
------------------------------------------------------------------------- */

#ifndef PFSPH_CITATION_H
#define PFSPH_CITATION_H

#include "citeme.h"
#include "lammps.h"

namespace PFSPH {

inline void cite(LAMMPS_NS::LAMMPS *lmp)
{
  // one text, kept here only: the header line LAMMPS shows, then a BibTeX entry for each paper
  static const char cite_pfsph[] =
      "pfsph package: doi:10.1016/j.advwatres.2013.04.009, doi:10.1103/PhysRevE.72.026301\n\n"
      "@Article{Kordilla2013,\n"
      " author = {J. Kordilla and A. M. Tartakovsky and T. Geyer},\n"
      " title = {A smoothed particle hydrodynamics model for droplet and film flow\n"
      "          on smooth and rough fracture surfaces},\n"
      " journal = {Advances in Water Resources},\n"
      " year = 2013,\n"
      " volume = 59,\n"
      " pages = {1--14},\n"
      " doi = {10.1016/j.advwatres.2013.04.009}\n"
      "}\n\n"
      "@Article{TartakovskyMeakin2005,\n"
      " author = {A. M. Tartakovsky and P. Meakin},\n"
      " title = {Modeling of surface tension and contact angles with smoothed\n"
      "          particle hydrodynamics},\n"
      " journal = {Phys.\\ Rev.~E},\n"
      " year = 2005,\n"
      " volume = 72,\n"
      " pages = {026301},\n"
      " doi = {10.1103/PhysRevE.72.026301}\n"
      "}\n\n";
  if (lmp->citeme) lmp->citeme->add(cite_pfsph);
}

}    // namespace PFSPH

#endif
