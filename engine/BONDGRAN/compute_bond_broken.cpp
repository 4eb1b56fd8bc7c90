/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include <string.h>
#include "compute_bond_broken.h"
#include "bond_gran_brittle.h"
#include "bond_gran_history.h"
#include "atom.h"
#include "error.h"
#include "force.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace BondGran;

ComputeBondBroken::ComputeBondBroken(LAMMPS *lmp, int &iarg, int narg, char **arg) :
  Compute(lmp, iarg, narg, arg), bond(NULL)
{
  if (narg != iarg) error->all(FLERR,"Illegal compute bond/broken command: no arguments expected");
  vector_flag = 1;
  size_vector = 5;
  extvector = 0;
  vector = new double[size_vector];
}

ComputeBondBroken::~ComputeBondBroken()
{
  delete [] vector;
}

void ComputeBondBroken::init()
{
  if (atom->bond_hist == NULL)
    error->all(FLERR,"Compute bond/broken requires atom style hybrid granular bond/gran");
  bond = dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
  if (bond == NULL) error->all(FLERR,"Compute bond/broken requires bond_style gran/brittle");
}

void ComputeBondBroken::compute_vector()
{
  invoked_vector = update->ntimestep;

  // the atoms' copies hold the bond states once the store is written back;
  // every bond is listed by both its atoms: count it at its lower-tag end
  bond->store_to_atoms();
  double counts_local[3] = {0.0, 0.0, bond->elastic_energy()}, counts[3];
  int *tag = atom->tag;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      if (atom->bond_atom[i][m] < tag[i]) continue;
      counts_local[1] += 1.0;
      if (is_broken(atom->bond_hist[i][m])) counts_local[0] += 1.0;
    }
  MPI_Allreduce(counts_local,counts,3,MPI_DOUBLE,MPI_SUM,world);

  vector[0] = counts[0];
  vector[1] = counts[1];
  vector[2] = counts[1] > 0.0 ? counts[0]/counts[1] : 0.0;
  vector[3] = bond->critical_timestep();
  vector[4] = counts[2];
}
