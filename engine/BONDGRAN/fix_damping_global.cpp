/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include <string.h>
#include "fix_damping_global.h"
#include "atom.h"
#include "error.h"
#include "force.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixDampingGlobal::FixDampingGlobal(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg), linear(0.0), rotational(0.0)
{
  if (narg < 5 || (narg-3) % 2 != 0)
    error->all(FLERR,"Illegal fix damping/global command: expected "
               "'fix ID group damping/global [linear nu] [rotational nu_r]'");
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const double value = force->numeric(FLERR,arg[iarg+1]);
    if (value < 0.0) error->all(FLERR,"Illegal fix damping/global command: a viscosity below 0");
    if (strcmp(arg[iarg],"linear") == 0) linear = value;
    else if (strcmp(arg[iarg],"rotational") == 0) rotational = value;
    else error->all(FLERR,"Illegal fix damping/global command: unknown keyword");
  }
}

int FixDampingGlobal::setmask()
{
  return POST_FORCE;
}

void FixDampingGlobal::init()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,"Fix damping/global requires atom style sphere (radius, rmass, omega, torque)");
}

/* a run's setup holds the velocities of the end of the step before: the
   damping follows from them directly */
void FixDampingGlobal::setup(int)
{
  damp(false);
}

void FixDampingGlobal::post_force(int)
{
  damp(true);
}

/* ----------------------------------------------------------------------
   the force -nu m v_end and torque -nu_r I omega_end on each particle of
   the group.  In the middle of a velocity-Verlet step a particle holds its
   half-step velocity v: with the step's other forces f it ends the step at
   v_end = v + dt/2 (f - nu m v_end)/m, so v_end = (v + dt/2 f/m)/(1 + nu dt/2)
------------------------------------------------------------------------- */

void FixDampingGlobal::damp(bool end_of_step)
{
  double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *rmass = atom->rmass, *radius = atom->radius;
  const int *mask = atom->mask;
  const double half_step = end_of_step ? 0.5*update->dt*force->ftm2v : 0.0;
  const double linear_share = 1.0/(1.0 + linear*half_step);
  const double rotational_share = 1.0/(1.0 + rotational*half_step);
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double mass = rmass[i], inertia = 0.4*rmass[i]*radius[i]*radius[i];
    for (int c = 0; c < 3; c++) {
      const double v_end = (v[i][c] + half_step*f[i][c]/mass)*linear_share;
      const double omega_end = (omega[i][c] + half_step*torque[i][c]/inertia)*rotational_share;
      f[i][c] -= linear*mass*v_end;
      torque[i][c] -= rotational*inertia*omega_end;
    }
  }
}
