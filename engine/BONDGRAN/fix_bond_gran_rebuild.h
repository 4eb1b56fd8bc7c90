/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   Internal fix created by bond_style gran/brittle: it asks the neighbor
   code to rebuild the lists soon after a bond broke (contact_delay steps),
   so the broken pair enters the contact model.  Not meant to be used in decks.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(bond/gran/rebuild,FixBondGranRebuild)

#else

#ifndef LMP_FIX_BOND_GRAN_REBUILD_H
#define LMP_FIX_BOND_GRAN_REBUILD_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondGranRebuild : public Fix {
 public:
  FixBondGranRebuild(class LAMMPS *, int, char **);
  int setmask() { return 0; }
};

}

#endif
#endif
