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
   fix pfsph/wall/active: the wall economy.  On every reneighbouring step,
   before atoms are exchanged, wall atoms within reach of any fluid atom
   join the group of `atom_modify first` (the "active" group), the others
   leave it.  With `neigh_modify include` and `comm_modify group` set to
   that group, LAMMPS bins, lists and communicates only active atoms, so a
   frozen wall far from the fluid costs (almost) nothing.  With `store yes`
   wall atoms far from the fluid also leave LAMMPS's atom arrays (a store of
   this fix holds them) and come back when the fluid nears them.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(pfsph/wall/active,FixPfsphWallActive);
// clang-format on
#else

#ifndef LMP_FIX_PFSPH_WALL_ACTIVE_H
#define LMP_FIX_PFSPH_WALL_ACTIVE_H

#include "fix.h"

#include <cstdint>
#include <vector>

namespace LAMMPS_NS {

class FixPfsphWallActive : public Fix {
 public:
  FixPfsphWallActive(class LAMMPS *, int, char **);
  ~FixPfsphWallActive() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void min_pre_exchange() override;
  void initial_integrate(int) override;
  void post_run() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

 private:
  int fluid_group, fluid_groupbit;    // the atoms that make wall atoms active
  int active_group, active_groupbit;  // the atom_modify first group
  double margin;                      // extra reach beyond the neighbour cutoff
  int sortfreq;                       // steps between spatial sorts of the active atoms, 0: none
  bigint next_sort;                   // first step of the next sort
  bool summed_wall;                   // wall density summed: one more support
  double reach;                       // activation distance of the last update
  bigint nactive_local;               // active wall atoms owned here, last update
  bigint nupdates;                    // updates since the fix was defined
  bigint nswitch_local[2];            // owned wall atoms that joined / left the group, in all

  // global cell grid (orthogonal box): cells of side >= reach / SUBCELLS, laid over the box
  // of the run's setup (a shrink-wrapped dimension clamps, periodic ones wrap)
  int ncell[3];
  double cell_lo[3], cell_inv[3], grid_prd[3];
  bigint grid_natoms;            // atom count the cached cells belong to
  std::vector<uint64_t> core;    // cells holding a fluid atom (all ranks)
  std::vector<uint64_t> near;    // those cells and all within SUBCELLS cells of them
  int *wall_cell;                // per atom: its cell (wall atoms never move), -1 unknown
  int nmax;

  // the store (store yes): wall atoms held outside LAMMPS's atom arrays, one record each
  bool store;                      // store far wall atoms
  char *keep_name;                 // group of wall atoms never stored, nullptr: none
  int keep_groupbit;
  std::vector<uint64_t> hold_in;   // cells within SUBCELLS + 1 cells of fluid: stored atoms return
  std::vector<uint64_t> hold_out;  // cells within SUBCELLS + 2 cells: held atoms beyond are stored
  std::vector<double> sbuf;        // the records, one after the other
  std::vector<size_t> soff;        // record k: its offset in sbuf
  std::vector<int> scell;          // record k: the cell of its atom
  std::vector<tagint> stag;        // record k: its atom ID
  std::vector<double> sx;          // record k: its position (3 values)
  std::vector<int> stype;          // record k: its atom type
  struct StoreField {              // a per-atom array of the atom style (Atom::peratom)
    void *address;                 // address of the Atom member that points to it
    int datatype, cols;            // Atom::INT, DOUBLE or BIGINT; 0: a vector, else columns
  };
  std::vector<StoreField> store_fields;
  int slot;                        // values per record: its length, the fields, the fixes' values
  bigint nstored_all;              // atoms in the stores of all ranks, last update
  bigint nstored_peak;             // the most atoms stored at once, since the fix was defined
  bigint nstore_local[3];          // atoms this rank stored, put back, put back as fluid neared
  bool setup_since_run;            // setup_pre_exchange() ran since the last post_run()

  void check_setup();
  void update_active(bool setup);
  void sort_active();
  void setup_grid();
  bool grid_is_stale() const;
  int cell_of(const double *x) const;
  void dilate();
  void update_store(bool all_back);
  int pack_record(int, std::vector<double> &);
  void unpack_record(int, const double *);
  void remove_atom(int);
  void reinsert(const std::vector<int> &);
  bigint stored_count();
};

}    // namespace LAMMPS_NS

#endif
#endif
