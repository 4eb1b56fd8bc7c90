/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   atom_style hybrid granular bond/gran n_bondtypes N bonds_per_atom M

   The bond part of a bonded-particle atom: molecule ID and bond topology as
   atom style bond, plus BondGran::NHISTORY values of history per bond slot
   (atom->bond_hist), which travel with the atom when it changes processor
   and are written to and read from restart files.  The exchange buffers
   are sized for the atom with the most bonds (comm->maxexchange_atom).
------------------------------------------------------------------------- */

#ifdef ATOM_CLASS

AtomStyle(bond/gran,AtomVecBondGran)

#else

#ifndef LMP_ATOM_VEC_BOND_GRAN_H
#define LMP_ATOM_VEC_BOND_GRAN_H

#include "atom_vec_bond.h"

namespace LAMMPS_NS {

class AtomVecBondGran : public AtomVecBond {
 public:
  AtomVecBondGran(class LAMMPS *);
  void settings(int, char **);
  void write_restart_settings(FILE *);
  void read_restart_settings(FILE *);
  void init();
  void grow(int);
  void grow_reset();
  void copy(int, int, int);
  int pack_exchange(int, double *);
  int unpack_exchange(double *);
  int size_restart();
  int pack_restart(int, double *);
  int unpack_restart(double *);
  void create_atom(int, double *);
  void data_atom(double *, tagint, char **);
  int data_atom_hybrid(int, char **);
  bigint memory_usage();

 private:
  int declared_bonds_per_atom;  // capacity promised by the atom_style line
  int allocated_rows;           // rows of atom->bond_hist holding defined values
  int allocated_slots;          // bond slots per row when bond_hist was sized

  void clear_history(int i);
  void size_exchange_record();
  int pack_history(int i, double *buf);
  int unpack_history(int i, const double *buf);
};

}

#endif
#endif

/* ERROR/WARNING messages:

E: Illegal atom_style bond/gran command

The arguments must be "n_bondtypes N bonds_per_atom M" with N, M > 0.

E: Data file needs more bonds per atom than atom_style bond/gran declares

Raise bonds_per_atom on the atom_style line.
*/
