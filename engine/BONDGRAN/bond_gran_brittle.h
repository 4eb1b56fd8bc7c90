/* -*- c++ -*- ----------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   bond_style gran/brittle [bond_radius half_length|mean_radius]
                           [lever_arm esys|proportional|radius|midpoint]
                           [bending_factor F] [breaking_step loaded|unloaded]
                           [dt_safety S] [contact_delay N]
   bond_coeff T E_b nu_b c_b tan_phi_b [radius_multiplier lambda] [damping B]
              [stiffness_ratio S]

   Brittle beam (parallel bond) between two spheres, after Potyondy & Cundall
   (2004) and Wang (2009): normal, shear, twisting and bending springs of a
   circular cross-section of radius R, stiffnesses
     k_n = E_b A/L0, k_s = G_b A/L0, k_t = G_b J/L0, k_b = E_b I/L0,
   shear force and moments accumulated incrementally as bond history, and a
   permanent Mohr-Coulomb break when tau >= c_b - sigma*tan_phi_b or
   sigma >= c_b/tan_phi_b, with sigma = F_n/A + |M_b| R/I (tension positive)
   and tau = |F_s|/A + |M_t| R/J.  The defaults follow ESyS-Particle 2.3's
   BrittleBeam bond: R = lambda*L0/2 (bond_radius half_length); the slip of
   the shear spring takes both spins with the arm L/2 and the shear force
   turns particle i with the arm r_i*L/(r_i+r_j) (lever_arm esys); the
   applied bending moment is half of k_b*angle (bending_factor 0.5); a bond
   carries its load in the step it breaks (breaking_step loaded).  Damping
   B is a fraction of critical damping of each mode of the pair's relative
   motion.  See doc/bond_gran.txt.

   Needs newton off (every bond listed by both atoms; the granular
   neighbor lists of newton off keep bonded pairs apart, so that a broken
   pair joins the contact model without a rebuild) and ghost
   velocities (communicate single vel yes).  While a run goes on the
   histories live in a store with one row per bond-list entry (LIGGGHTS'
   neighbor->bondhistlist, gathered from the atoms at every bond-list
   build), the springs' loads in columns beside it; store_to_atoms writes
   both back to both atoms' copies.

   A fix bond/breaks asks the bond style to log every break (log_breaks,
   in force until the next init): the processor owning a bond's lower-tag
   end, which evaluates it like the other, logs it once (BreakRecord), off
   the force loop, and the fix takes the logs at the end of every run.

   The time-step guard, at every run's setup, takes each particle's bonds
   and the contacts acting on it then: the contact models of BONDGRAN
   (hooke/cylinder between particles, hooke/platen on walls) hand their
   springs to it (add_contact_stiffness, check_wall_contact).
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
  // the time-step guard, during a run's setup only: a contact between
  // particles acting on local atom i adds its springs (translation: N/m,
  // rotation: N m/rad); a wall contact is checked at once against i's bonds
  // and contacts (an error names the wall spring that would be stable)
  void add_contact_stiffness(int i, double k_translation, double k_rotation);
  void check_wall_contact(int i, double k_translation, double k_rotation) const;
  // elastic energy of this processor's share of the intact bonds, now
  double elastic_energy() const;
  // write the store back to the local atoms' copies, if the force loop
  // changed it since the last write-back
  void store_to_atoms();
  // log this processor's breaks from now until the next init (fix bond/breaks)
  void log_breaks() { logging_breaks = true; }
  // the breaks logged since the last call (BondGran::BreakRecord after
  // BreakRecord, as doubles), appended to records; the log is emptied
  void take_breaks(std::vector<double> &records);

  // cross-section and springs of one bond; the constant terms the force
  // loop needs (springs, dashpots, strength factors); what it works out
  struct BondSprings;
  struct BondTerms;
  struct SpringLoads;
  struct BondOutcome;

 private:
  // per bond type
  double *youngs, *poisson, *cohesion, *tan_friction, *radius_multiplier, *damping;
  double *stiffness_ratio;  // k_n/k_s = E_b/G_b; by default 2(1+nu_b), ESyS's relation

  enum BondRadius { HALF_LENGTH, MEAN_RADIUS };
  enum LeverArm { ESYS, PROPORTIONAL, OWN_RADIUS, MIDPOINT };
  enum BreakingStep { LOADED, UNLOADED };
  int bond_radius;         // how R follows from the pair (BondRadius)
  int lever_arm;           // where the slip is measured and the shear force acts (LeverArm)
  double bending_factor;   // applied bending moment / (k_b * angle)
  int breaking_step;       // whether a bond's load acts in the step it breaks (BreakingStep)
  double dt_safety;        // largest allowed dt / critical dt
  int contact_delay;       // steps from a break to its pair's first contact
  double dt_critical;      // of the current bond network, set each run
  bool check_pending;      // compute the critical step at the next evaluation
  // the guard's per-atom springs (translation, rotation), of local atoms in
  // the order of the setup they were gathered at (setups: inits so far):
  // the contacts' (contacts_setup) and the bonds' with them (guard_setup)
  bigint setups, contacts_setup, guard_setup;
  std::vector<double> contact_translation, contact_rotation;
  std::vector<double> guard_translation, guard_rotation;
  bool store_changed;      // the force loop changed the springs or the store since the last write-back
  bool logging_breaks;     // a fix bond/breaks asked for the breaks (since the last init)
  std::vector<double> break_log;  // this processor's breaks since take_breaks (BreakRecords)
  bigint join_step;        // step at whose end the broken pairs join the contact model
  // broken pairs (a, b, a, b, ...) that have not joined yet, as atom indices
  // of the neighbor build unjoined_build
  std::vector<int> unjoined;
  bigint unjoined_build;

  // of each entry of the neighbor's bond list, valid while that list is
  // (terms_build: neighbor build they belong to, -1 = none): its ends, the
  // lower-tag end first, and its constant terms in columns (BondTerms,
  // terms_rows entries)
  std::vector<int> ends_a, ends_b;
  // 1 while the entry's bond is intact: the store's state, in list order
  std::vector<unsigned char> intact;
  std::vector<double> terms;
  int terms_rows;
  bigint terms_build;
  // the springs' loads of each entry, in columns (SpringLoads): loaded from
  // the store at the build springs_build, then evolved here by the force
  // loop, and written back to the store only by springs_to_store
  std::vector<double> spring_loads;
  bigint springs_build;
  // what the force loop reads of the atoms, a row per atom (AtomState); its
  // outcomes for one block of bonds, in columns (BondOutcome)
  std::vector<double> atom_states, outcomes;
  void prepare_bonds();
  void springs_to_store();
  bool apply_outcomes(int first, int count);
  BondTerms bond_terms(int type, int a, int b, double length0) const;
  BondSprings springs(int type, int i, int j, double length0) const;
  double lever(int i, int j, double length) const;
  double slip_lever(int i, int j, double length) const;

  void allocate();
  void check_time_step();
  int partner_slot(int i, int partner_tag) const;
  void break_bond(double *hist) const;
  void log_break(int n, int a, int b, int type, double length);
  void join_contact(int a, int b) const;
  void join_in_list(class NeighList *list, int i, int partner_tag) const;
  void tally_energy_and_virial(int a, int b, int type, double length, double length0,
                               const SpringLoads &loads, const double *force_b);
};

}

#endif
#endif

/* ERROR/WARNING messages:

E: Bond style gran/brittle requires atom style hybrid granular bond/gran

E: Restart file holds bond style gran/brittle settings of an older BONDGRAN

Files written before the per-bond history store cannot be read: rerun from
the data file.

E: Bond style gran/brittle requires newton off for pairs and bonds (use 'newton off')

E: Bond style gran/brittle requires ghost velocities ('communicate single vel yes')

E: Time step exceeds the safe fraction of the bond network's critical time step

The message gives dt, the critical step and dt_safety: lower the time step.

E: Time step exceeds the safe fraction of the critical time step of the bonds and the contacts acting now

A contact between particles at the run's setup is stiff enough to make the
time step unstable: lower the time step or the contact stiffness.

E: Time step exceeds the safe fraction of the critical time step of a particle on a wall

The message gives the particle's radius, its springs, and the largest wall
spring that is stable at this time step: lower the wall (platen) stiffness
or the time step.
*/
