/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   Per-bond history layout shared by atom style bond/gran, bond style
   gran/brittle and compute bond/broken, the record of a break that the
   bond style logs for fix bond/breaks, and the layout of the granular
   neighbor lists that keeps intactly bonded pairs out of the contact model.
------------------------------------------------------------------------- */

#ifndef LMP_BOND_GRAN_HISTORY_H
#define LMP_BOND_GRAN_HISTORY_H

#include <stdio.h>
#include <vector>
#include "atom.h"
#include "error.h"

namespace LAMMPS_NS {
namespace BondGran {

/* Values stored per bond: in the bond style's store (one row per entry of
   the neighbor's bond list, neighbor->bondhistlist) while a run evolves
   them, and in both atoms' copies (atom->bond_hist[atom][slot]) that travel
   with the atoms and go into restart files. */
enum HistoryValue {
  STATE = 0,      // UNSET until the bond's first force evaluation, then INTACT or BROKEN
  LENGTH0 = 1,    // centre distance when the bond was first evaluated
  SHEAR = 2,      // 2,3,4: shear force on the higher-tag particle (global frame)
  TWIST = 5,      // twisting moment on the higher-tag particle, along the bond axis
  BEND = 6,       // 6,7,8: bending moment on the higher-tag particle (full k_b * angle)
  BROKEN_AT = 9,  // time step at which the bond broke
  NHISTORY = 10
};

const double UNSET = 0.0;
const double INTACT = 1.0;
const double BROKEN = 2.0;

/* Restart files mark their BONDGRAN sections with a negative number where
   files of the first layout (12 values per bond, written before the store)
   hold a positive one: the readers tell the two apart and refuse the old.
   Format 4 adds bond style gran/brittle's breaking_step. */
const int RESTART_FORMAT = 4;

/* Stop, on every processor, when a restart section's format number (read
   on processor 0 and broadcast) is not this layout's. */
inline void require_restart_format(Error *error, double format, const char *section)
{
  char msg[512];
  if (format > 0.0) {
    snprintf(msg,sizeof(msg),"Restart file holds %s of an older BONDGRAN (written before the "
             "per-bond history store, with 12 history values per bond): it cannot be read; "
             "rerun from the data file",section);
    error->all(FLERR,msg);
  }
  if (format != -RESTART_FORMAT) {
    snprintf(msg,sizeof(msg),"Restart file holds %s in BONDGRAN format %g, this build reads "
             "format %d: rerun from the data file",section,-format,RESTART_FORMAT);
    error->all(FLERR,msg);
  }
}

inline bool is_broken(const double *history) { return history[STATE] == BROKEN; }

/* Which term of the failure criterion dominated a break (in the strengths
   of ESyS-Particle, see BondGranBrittle's breaks): F_n/F_nc (tension),
   |F_s|/F_sc (shear), |M_b|/M_bc (bending) or |M_t|/M_tc (twisting). */
enum BreakMode { TENSION_BREAK = 1, SHEAR_BREAK = 2, BENDING_BREAK = 3, TWISTING_BREAK = 4 };

/* One break as bond style gran/brittle logs it and fix bond/breaks writes
   it: doubles only, so that records gather across processors as doubles.
   Quantities in the deck's units. */
struct BreakRecord {
  double step, time;            // the step in which the bond broke, and its time
  double tag_a, tag_b;          // its atoms, the lower tag first
  double midpoint[3];           // halfway between the centres, at that step
  double mode;                  // BreakMode
  double energy;                // elastic energy its four springs held (the bending one as applied)
  double radius_a, radius_b;    // of atoms tag_a and tag_b
  double tension, shear, bending, twisting;  // the criterion's terms (BreakMode)
};
const int BREAK_RECORD_VALUES = sizeof(BreakRecord)/sizeof(double);

}  // namespace BondGran

/* True when local atom i holds an unbroken bond to atom j.  With newton_bond
   off every bond is listed by both its atoms, so looking at i suffices.
   Ghost i (never used by the granular pair lists) is answered with false.
   The neighbor lists are built right after the bond style has written its
   store back to the atoms, so the atoms' copies are current here. */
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

/* The granular neighbor lists (neigh_gran.cpp) keep an atom's pairs in reach
   that an intact bond joins after its contact candidates: numneigh counts
   the candidates only, so the pair style and every other reader of the list
   see none of the bonded pairs; they follow, with empty contact history, up
   to an END_OF_BONDED mark.  When a bond breaks, the bond style moves its
   pair among the candidates (BondGranBrittle::join_contact): the pair can
   touch from the next step on without a neighbor rebuild. */
const int END_OF_BONDED = -1;

class BondGranBondedTail {
 public:
  /* True, and j kept for i's tail, when local atom i holds an intact bond to j. */
  bool hold(Atom *atom, int i, int j)
  {
    if (!bondgran_intact_bond(atom,i,j)) return false;
    held.push_back(j);
    return true;
  }

  /* Write the kept partners after the n candidates of i, then the end mark;
     n and n_history grow by what was written to the neighbor page and to
     the contact-history pages (touch and history may be NULL: no history). */
  void append(int *neighbors, int &n, int *touch, double *history, int &n_history, int dnum)
  {
    for (size_t k = 0; k < held.size(); k++) {
      neighbors[n] = held[k];
      if (touch) {
        touch[n] = 0;
        for (int d = 0; d < dnum; d++) history[n_history++] = 0.0;
      }
      n++;
    }
    neighbors[n] = END_OF_BONDED;
    if (touch) touch[n] = 0;  // the touch page stays aligned with the neighbor page
    n++;
    held.clear();
  }

 private:
  std::vector<int> held;
};

}  // namespace LAMMPS_NS

#endif
