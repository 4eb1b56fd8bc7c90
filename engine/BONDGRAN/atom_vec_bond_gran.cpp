/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include <stdlib.h>
#include <string.h>
#include "atom_vec_bond_gran.h"
#include "bond_gran_brittle.h"
#include "bond_gran_history.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"

using namespace LAMMPS_NS;
using namespace BondGran;

AtomVecBondGran::AtomVecBondGran(LAMMPS *lmp) : AtomVecBond(lmp)
{
  // mass comes from the granular sub-style (per-particle density)
  mass_type = 0;
  declared_bonds_per_atom = 0;
  allocated_rows = 0;
  allocated_slots = 0;
}

/* ---------------------------------------------------------------------- */

void AtomVecBondGran::settings(int narg, char **arg)
{
  // read_restart recreates the style without arguments; read_restart_settings
  // then restores what the original atom_style line declared
  if (narg == 0) return;
  if (narg != 4 || strcmp(arg[0],"n_bondtypes") != 0 || strcmp(arg[2],"bonds_per_atom") != 0)
    error->all(FLERR,"Illegal atom_style bond/gran command: "
               "expected 'n_bondtypes N bonds_per_atom M'");
  int nbondtypes = atoi(arg[1]);
  declared_bonds_per_atom = atoi(arg[3]);
  if (nbondtypes <= 0 || declared_bonds_per_atom <= 0)
    error->all(FLERR,"Illegal atom_style bond/gran command: N and M must be positive");
  atom->nbondtypes = nbondtypes;
  atom->bond_per_atom = declared_bonds_per_atom;
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   a negative format number, then the declared capacity: files of the
   first layout hold the (positive) capacity where the format now stands
------------------------------------------------------------------------- */

void AtomVecBondGran::write_restart_settings(FILE *fp)
{
  AtomVecBond::write_restart_settings(fp);
  const int format = -RESTART_FORMAT;
  fwrite(&format,sizeof(int),1,fp);
  fwrite(&declared_bonds_per_atom,sizeof(int),1,fp);
}

void AtomVecBondGran::read_restart_settings(FILE *fp)
{
  AtomVecBond::read_restart_settings(fp);
  int format = 0;
  if (comm->me == 0 && fread(&format,sizeof(int),1,fp) != 1)
    error->one(FLERR,"atom_style bond/gran: truncated restart file");
  MPI_Bcast(&format,1,MPI_INT,0,world);
  require_restart_format(error,format,"atom_style bond/gran data");
  if (comm->me == 0 && fread(&declared_bonds_per_atom,sizeof(int),1,fp) != 1)
    error->one(FLERR,"atom_style bond/gran: truncated restart file");
  MPI_Bcast(&declared_bonds_per_atom,1,MPI_INT,0,world);
}

void AtomVecBondGran::init()
{
  AtomVecBond::init();
  if (declared_bonds_per_atom == 0)
    error->all(FLERR,"atom_style bond/gran needs 'n_bondtypes N bonds_per_atom M'");
  if (atom->bond_per_atom > declared_bonds_per_atom) {
    char msg[256];
    sprintf(msg,"Data file needs %d bonds per atom, atom_style bond/gran declares "
            "bonds_per_atom %d", atom->bond_per_atom, declared_bonds_per_atom);
    error->all(FLERR,msg);
  }
}

/* ----------------------------------------------------------------------
   grow the topology arrays, then the history; new rows start cleared so a
   bond added by read_data is recognised as not yet evaluated
------------------------------------------------------------------------- */

void AtomVecBondGran::grow(int n)
{
  AtomVecBond::grow(n);
  const int slots = atom->bond_per_atom > 0 ? atom->bond_per_atom : 1;
  if (slots != allocated_slots && atom->bond_hist) {
    // the slot count changed (read_data sized it): start afresh, nothing is defined yet
    memory->destroy(atom->bond_hist);
    atom->bond_hist = NULL;
    allocated_rows = 0;
  }
  memory->grow(atom->bond_hist,nmax,slots,NHISTORY,"atom:bond_hist");
  allocated_slots = slots;
  for (int i = allocated_rows; i < nmax; i++) clear_history(i);
  allocated_rows = nmax;
  size_exchange_record();
}

void AtomVecBondGran::grow_reset()
{
  AtomVecBond::grow_reset();
  size_exchange_record();  // Special::build calls it after setting maxspecial
}

/* ----------------------------------------------------------------------
   tell the exchange how long an atom's record can be, so its buffers keep
   room for the atom with the most bonds (by default they keep 1000 values,
   which an atom with some 70 bonds, their histories and specials overruns)
------------------------------------------------------------------------- */

void AtomVecBondGran::size_exchange_record()
{
  // the granular sub-style's record (its AtomVecSphere::pack_exchange)
  const int granular = 17;
  // atom style bond's record: length, x, v, tag, type, mask, image,
  // molecule, bond count, a type and a partner per bond, special counts
  // and specials; then the history
  const int bonds = atom->bond_per_atom;
  const int bond_record = 13 + 2*bonds + 3 + atom->maxspecial;
  comm->maxexchange_atom = granular + bond_record + NHISTORY*bonds;
}

void AtomVecBondGran::clear_history(int i)
{
  memset(atom->bond_hist[i][0],0,sizeof(double)*allocated_slots*NHISTORY);
}

/* ---------------------------------------------------------------------- */

void AtomVecBondGran::copy(int i, int j, int delflag)
{
  AtomVecBond::copy(i,j,delflag);
  const int nbond = atom->num_bond[j];
  memcpy(atom->bond_hist[j][0],atom->bond_hist[i][0],sizeof(double)*nbond*NHISTORY);
}

/* ----------------------------------------------------------------------
   history goes after the bond-style record (and any fix data it carries)
------------------------------------------------------------------------- */

int AtomVecBondGran::pack_history(int i, double *buf)
{
  const int n = atom->num_bond[i]*NHISTORY;
  memcpy(buf,atom->bond_hist[i][0],sizeof(double)*n);
  return n;
}

int AtomVecBondGran::unpack_history(int i, const double *buf)
{
  clear_history(i);
  const int n = atom->num_bond[i]*NHISTORY;
  memcpy(atom->bond_hist[i][0],buf,sizeof(double)*n);
  return n;
}

int AtomVecBondGran::pack_exchange(int i, double *buf)
{
  int m = AtomVecBond::pack_exchange(i,buf);
  m += pack_history(i,&buf[m]);
  buf[0] = m;
  return m;
}

int AtomVecBondGran::unpack_exchange(double *buf)
{
  int m = AtomVecBond::unpack_exchange(buf);
  m += unpack_history(atom->nlocal-1,&buf[m]);
  return m;
}

int AtomVecBondGran::size_restart()
{
  // a restart written during a run (restart command) packs the atoms' copies:
  // bring them up to date with the bond style's store first
  BondGranBrittle *bond = dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
  if (bond) bond->store_to_atoms();
  int n = AtomVecBond::size_restart();
  for (int i = 0; i < atom->nlocal; i++) n += atom->num_bond[i]*NHISTORY;
  return n;
}

int AtomVecBondGran::pack_restart(int i, double *buf)
{
  int m = AtomVecBond::pack_restart(i,buf);
  m += pack_history(i,&buf[m]);
  buf[0] = m;
  return m;
}

int AtomVecBondGran::unpack_restart(double *buf)
{
  if (atom->nextra_store)
    error->all(FLERR,"atom_style bond/gran must be used inside atom_style hybrid");
  int m = AtomVecBond::unpack_restart(buf);
  m += unpack_history(atom->nlocal-1,&buf[m]);
  return m;
}

/* ---------------------------------------------------------------------- */

void AtomVecBondGran::create_atom(int itype, double *coord)
{
  AtomVecBond::create_atom(itype,coord);
  clear_history(atom->nlocal-1);
}

void AtomVecBondGran::data_atom(double *coord, tagint imagetmp, char **values)
{
  AtomVecBond::data_atom(coord,imagetmp,values);
  clear_history(atom->nlocal-1);
}

int AtomVecBondGran::data_atom_hybrid(int nlocal, char **values)
{
  clear_history(nlocal);
  return AtomVecBond::data_atom_hybrid(nlocal,values);
}

/* ---------------------------------------------------------------------- */

bigint AtomVecBondGran::memory_usage()
{
  bigint bytes = AtomVecBond::memory_usage();
  bytes += (bigint) nmax*allocated_slots*NHISTORY*sizeof(double);
  return bytes;
}
