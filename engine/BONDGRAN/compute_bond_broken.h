/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   compute ID group bond/broken

   Global vector of 5: [1] broken bonds, [2] bonds, [3] broken ratio,
   [4] critical time step of the bond network (s; from bond_style
   gran/brittle, set at the start of every run), [5] elastic energy stored
   in the intact bonds at the current positions (J).  Bonds are counted
   from the bond history, so the counts are right after read_restart too.
   The group is ignored: all bonds are counted.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS

ComputeStyle(bond/broken,ComputeBondBroken)

#else

#ifndef LMP_COMPUTE_BOND_BROKEN_H
#define LMP_COMPUTE_BOND_BROKEN_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeBondBroken : public Compute {
 public:
  ComputeBondBroken(class LAMMPS *, int &, int, char **);
  ~ComputeBondBroken();
  void init();
  void compute_vector();

 private:
  class BondGranBrittle *bond;
};

}

#endif
#endif
