/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   compute ID group bond/broken/atom

   Per-atom vector: how many of each atom's bonds have broken (0 for atoms
   outside the group), counted from the bond histories as compute
   bond/broken counts, for dump custom (c_ID).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS

ComputeStyle(bond/broken/atom,ComputeBondBrokenAtom)

#else

#ifndef LMP_COMPUTE_BOND_BROKEN_ATOM_H
#define LMP_COMPUTE_BOND_BROKEN_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeBondBrokenAtom : public Compute {
 public:
  ComputeBondBrokenAtom(class LAMMPS *, int &, int, char **);
  ~ComputeBondBrokenAtom();
  void init();
  void compute_peratom();
  double memory_usage();

 private:
  int nmax;
  double *broken;
  class BondGranBrittle *bond;
};

}

#endif
#endif
