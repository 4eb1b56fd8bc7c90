/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   fix ID group bond/breaks file

   The catalogue of bond breaks: bond style gran/brittle logs every break
   where it decides it (once, at the processor owning the bond's lower-tag
   end), and this fix gathers the logs on processor 0 at the end of every
   run and appends them to the file, one line per break, sorted by step and
   tags: step, time, both tags, the midpoint, the mode (1 tension, 2 shear,
   3 bending, 4 twisting: the dominant term of the criterion), the elastic
   energy the bond held, both radii and the criterion's four terms.  The
   group is ignored: every bond is recorded.  Without this fix the bond
   style logs nothing.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(bond/breaks,FixBondBreaks)

#else

#ifndef LMP_FIX_BOND_BREAKS_H
#define LMP_FIX_BOND_BREAKS_H

#include <stdio.h>
#include "fix.h"

namespace LAMMPS_NS {

class FixBondBreaks : public Fix {
 public:
  FixBondBreaks(class LAMMPS *, int, char **);
  ~FixBondBreaks();
  int setmask();
  void init();
  void post_run();

 private:
  FILE *file;  // on processor 0 only
  class BondGranBrittle *bond;
};

}

#endif
#endif

/* ERROR/WARNING messages:

E: Illegal fix bond/breaks command: expected one file name

E: Fix bond/breaks cannot open its file

E: Fix bond/breaks requires bond_style gran/brittle
*/
