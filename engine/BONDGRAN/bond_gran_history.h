/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   Per-bond history layout shared by atom style bond/gran, bond style
   gran/brittle and compute bond/broken, and the test the granular neighbor
   lists use to leave intactly bonded pairs out of the contact model.
------------------------------------------------------------------------- */

#ifndef LMP_BOND_GRAN_HISTORY_H
#define LMP_BOND_GRAN_HISTORY_H

#include "atom.h"

namespace LAMMPS_NS {
namespace BondGran {

// Values stored per bond slot (atom->bond_hist[atom][slot][value]).
enum HistoryValue {
  STATE = 0,      // UNSET until the bond's first force evaluation, then INTACT or BROKEN
  LENGTH0 = 1,    // centre distance when the bond was first evaluated
  SHEAR = 2,      // 2,3,4: shear force on the higher-tag particle (global frame)
  TWIST = 5,      // twisting moment on the higher-tag particle, along the bond axis
  BEND = 6,       // 6,7,8: bending moment on the higher-tag particle (full k_b * angle)
  BROKEN_AT = 9,  // time step at which the bond broke
  SLOT_LOWER = 10,   // the bond's slot in its lower-tag atom's list (-1: not yet known here)
  SLOT_HIGHER = 11,  // the bond's slot in its higher-tag atom's list
  NHISTORY = 12
};

const double UNSET = 0.0;
const double INTACT = 1.0;
const double BROKEN = 2.0;

inline bool is_broken(const double *history) { return history[STATE] == BROKEN; }

/* Both atoms of a bond keep a copy of its history.  The lower-tag atom's copy
   is the one kept current when both atoms are on this processor (a bond
   across processors is evolved identically on both); the other copy follows
   it on breaking, and whenever the atom's data leave the processor (exchange,
   restart) the current copy is what gets packed. */
inline const double *current_history(Atom *atom, int i, int m)
{
  double *own = atom->bond_hist[i][m];
  const int partner = atom->bond_atom[i][m];
  if (partner > atom->tag[i] || own[STATE] == UNSET || own[SLOT_LOWER] < 0) return own;
  const int j = atom->map(partner);
  if (j < 0 || j >= atom->nlocal) return own;
  return atom->bond_hist[j][(int) own[SLOT_LOWER]];
}

}  // namespace BondGran

/* True when local atom i holds an unbroken bond to atom j.  With newton_bond
   off every bond is listed by both its atoms, so looking at i suffices.
   Ghost i (never used by the granular pair lists) is answered with false. */
inline bool bondgran_intact_bond(Atom *atom, int i, int j)
{
  double ***history = atom->bond_hist;
  if (history == NULL || i >= atom->nlocal) return false;
  const int partner = atom->tag[j];
  const int *partners = atom->bond_atom[i];
  for (int m = 0; m < atom->num_bond[i]; m++)
    if (partners[m] == partner) return !BondGran::is_broken(history[i][m]);
  return false;
}

}  // namespace LAMMPS_NS

#endif
