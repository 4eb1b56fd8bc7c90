/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   fix ID group damping/global [linear nu] [rotational nu_r]

   Global viscous damping of the particles' translation and rotation, as
   ESyS-Particle's LinDampingPrms and RotDampingPrms: a force -nu m v and a
   torque -nu_r I omega (I = 0.4 m r^2), nu and nu_r in 1/time, with the
   velocity and spin the particle has at the end of the step, found
   implicitly from all other forces of the step (ESyS solves the same
   equation by iteration); so a free particle's velocity decays as
   exp(-nu t) at any time step.  fix viscous damps -gamma v with one gamma
   per type, not in proportion to the mass.  Define it after every fix that
   adds forces (walls): it reads the total force.  See doc/bond_gran.txt.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(damping/global,FixDampingGlobal)

#else

#ifndef LMP_FIX_DAMPING_GLOBAL_H
#define LMP_FIX_DAMPING_GLOBAL_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDampingGlobal : public Fix {
 public:
  FixDampingGlobal(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void post_force(int);

 private:
  double linear, rotational;  // viscosities nu, nu_r (1/time)
  void damp(bool end_of_step);
};

}

#endif
#endif

/* ERROR/WARNING messages:

E: Fix damping/global requires atom style sphere (radius, rmass, omega, torque)

E: Illegal fix damping/global command

Expected 'fix ID group damping/global [linear nu] [rotational nu_r]' with
nu, nu_r >= 0.
*/
