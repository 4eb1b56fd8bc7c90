/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include "fix_bond_gran_history.h"
#include "bond_gran_brittle.h"
#include "force.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixBondGranHistory::FixBondGranHistory(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg)
{
}

int FixBondGranHistory::setmask()
{
  return PRE_EXCHANGE | POST_RUN;
}

void FixBondGranHistory::setup_pre_exchange() { store_to_atoms(); }
void FixBondGranHistory::pre_exchange() { store_to_atoms(); }
void FixBondGranHistory::post_run() { store_to_atoms(); }

void FixBondGranHistory::store_to_atoms()
{
  BondGranBrittle *bond = dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
  if (bond) bond->store_to_atoms();
}
