/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include "compute_bond_broken_atom.h"
#include "bond_gran_brittle.h"
#include "bond_gran_history.h"
#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace BondGran;

ComputeBondBrokenAtom::ComputeBondBrokenAtom(LAMMPS *lmp, int &iarg, int narg, char **arg) :
  Compute(lmp, iarg, narg, arg), nmax(0), broken(NULL), bond(NULL)
{
  if (narg != iarg)
    error->all(FLERR,"Illegal compute bond/broken/atom command: no arguments expected");
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputeBondBrokenAtom::~ComputeBondBrokenAtom()
{
  memory->destroy(broken);
}

void ComputeBondBrokenAtom::init()
{
  if (atom->bond_hist == NULL)
    error->all(FLERR,"Compute bond/broken/atom requires atom style hybrid granular bond/gran");
  bond = dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
  if (bond == NULL) error->all(FLERR,"Compute bond/broken/atom requires bond_style gran/brittle");
}

void ComputeBondBrokenAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(broken);
    nmax = atom->nmax;
    memory->create(broken,nmax,"bond/broken/atom:broken");
    vector_atom = broken;
  }
  // the atoms' copies hold the bond states once the store is written back
  bond->store_to_atoms();
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    broken[i] = 0.0;
    if (!(mask[i] & groupbit)) continue;
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (is_broken(atom->bond_hist[i][m])) broken[i] += 1.0;
  }
}

double ComputeBondBrokenAtom::memory_usage()
{
  return (double) nmax*sizeof(double);
}
