/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   bond_style gran/brittle [bending_factor F] [lever_arm radius|midpoint]
                           [dt_safety S (default 1)] [contact_delay N (default 1)]
   bond_coeff T E_b nu_b c_b tan_phi_b [radius_multiplier L] [damping B]

   Brittle beam (parallel bond) between two spheres, after Potyondy & Cundall
   (2004) and Wang (2009): normal, shear, twisting and bending springs of a
   circular cross-section of radius R = L*(r_i+r_j)/2, stiffnesses
     k_n = E_b A/L0, k_s = G_b A/L0, k_t = G_b J/L0, k_b = E_b I/L0,
   shear force and moments accumulated incrementally as bond history, and a
   permanent Mohr-Coulomb break when tau >= c_b - sigma*tan_phi_b or
   sigma >= c_b/tan_phi_b, with sigma = F_n/A + |M_b| R/I (tension positive)
   and tau = |F_s|/A + |M_t| R/J.  Defaults follow ESyS-Particle's
   BrittleBeam: the applied bending moment is half of k_b*angle
   (bending_factor 0.5) and the shear force acts at each particle's surface
   (lever_arm radius).  Damping B is a fraction of critical on the relative
   velocities of the bonded pair.

   Needs newton_bond off (every bond listed by both atoms) and ghost
   velocities (communicate single vel yes).  On the first force evaluation of
   every run it computes the critical time step of the bond network and stops
   with an error if the time step exceeds dt_safety times it.  A broken pair
   joins the contact model (pair_style gran) at a neighbor rebuild at most
   contact_delay steps after the break: 1 rebuilds on the next step, more
   lets the breaks of a burst share one rebuild.
------------------------------------------------------------------------- */

#ifdef BOND_CLASS

BondStyle(gran/brittle,BondGranBrittle)

#else

#ifndef LMP_BOND_GRAN_BRITTLE_H
#define LMP_BOND_GRAN_BRITTLE_H

#include <vector>
#include "bond.h"
#include "lmptype.h"

namespace LAMMPS_NS {

class BondGranBrittle : public Bond {
 public:
  BondGranBrittle(class LAMMPS *);
  ~BondGranBrittle();
  void settings(int, char **);
  void coeff(int, char **);
  void init_style();
  void compute(int, int);
  double equilibrium_distance(int);
  void write_restart(FILE *);
  void read_restart(FILE *);
  double single(int, double, int, int, double &);

  double critical_timestep() const { return dt_critical; }
  // elastic energy of this processor's share of the intact bonds, now
  double elastic_energy() const;

  // constant terms of one bond (springs, dashpots, strength factors)
  struct BondTerms;

 private:
  // per bond type
  double *youngs, *poisson, *cohesion, *tan_friction, *radius_multiplier, *damping;

  double bending_factor;   // applied bending moment / (k_b * angle)
  int lever_midpoint;      // 1: shear force acts at the bond midpoint
  double dt_safety;        // largest allowed dt / critical dt
  int contact_delay;       // steps from a break to the neighbor rebuild
  double dt_critical;      // of the current bond network, set each run
  bool check_pending;      // compute the critical step at the next evaluation
  class Fix *rebuild_fix;  // forces a neighbor rebuild after a break

  // constant terms of each entry of the neighbor's bond list, valid while
  // that list is (terms_build: neighbor build they belong to, -1 = none)
  std::vector<BondTerms> terms;
  std::vector<char> terms_ready;
  bigint terms_build;
  BondTerms bond_terms(int type, int a, int b, double length0) const;

  void allocate();
  void check_time_step();
  int partner_slot(int i, int partner_tag) const;
  double *current_copy(int n, int a, double length, int &slot2, double *&twin);
  void break_bond(double *hist, int i1, int slot1, int i2, int slot2, double *twin) const;
  void tally_energy_and_virial(int a, int b, int type, double length, const double *axis,
                               const double *hist, double normal_on_b);
};

}

#endif
#endif

/* ERROR/WARNING messages:

E: Bond style gran/brittle requires atom style hybrid granular bond/gran

E: Bond style gran/brittle requires newton_bond off (use 'newton off')

E: Bond style gran/brittle requires ghost velocities ('communicate single vel yes')

E: Time step exceeds the safe fraction of the bond network's critical time step

The message gives dt, the critical step and dt_safety: lower the time step.
*/
