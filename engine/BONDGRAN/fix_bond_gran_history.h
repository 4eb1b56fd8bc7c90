/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   Internal fix created by bond_style gran/brittle, not meant for decks.
   While a run goes on, the bond style keeps the bond histories in its
   per-bond store; this fix writes the store back to the per-atom copies
   before atoms are exchanged between processors and sorted (both happen
   on re-neighboring steps, after pre_exchange) and at the end of every run,
   so every command that moves, writes or reads atoms in between sees
   current histories.  (Restart files written during a run get current
   copies through the atom style.)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(bond/gran/history,FixBondGranHistory)

#else

#ifndef LMP_FIX_BOND_GRAN_HISTORY_H
#define LMP_FIX_BOND_GRAN_HISTORY_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondGranHistory : public Fix {
 public:
  FixBondGranHistory(class LAMMPS *, int, char **);
  int setmask();
  void setup_pre_exchange();
  void pre_exchange();
  void post_run();

 private:
  void store_to_atoms();
};

}

#endif
#endif
