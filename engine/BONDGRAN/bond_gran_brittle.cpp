/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <algorithm>
#include <vector>
#include "bond_gran_brittle.h"
#include "bond_gran_history.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "math_const.h"
#include "math_extra.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace BondGran;
using MathConst::MY_PI;

static const char HISTORY_FIX_ID[] = "failcast_bond_history";
static const double NO_BOND_LIMIT = 1.0e300;
static const double PRINTED_ROUNDING = 1.0e-12;
static const char UNWRITTEN_LOADS[] =
  "Bond gran/brittle: the bond list was rebuilt before the bonds' loads were written back";

/* Cross-section and spring constants of one bond. */
struct BondGranBrittle::BondSprings {
  double radius, area, inertia, polar;  // R, A = pi R^2, I = pi R^4/4, J = 2I
  double normal, shear, twist, bend;    // k_n, k_s, k_t, k_b
};

/* What the force loop needs of one bond that does not change while the bond
   lives: its springs, dashpots, lever arms and strength.  Worked out once
   per bond-list entry (see bond_terms) after every bond-list build. */
struct BondGranBrittle::BondTerms {
  double k_normal, k_shear, k_twist, k_bend;
  double per_area, radius_per_inertia, radius_per_polar;  // sigma, tau from forces
  double tensile_strength, cohesion, tan_friction;         // c_b/tan_phi_b, c_b, tan_phi_b
  double damp_normal, damp_shear, damp_twist, damp_bend;   // dashpot coefficients
  // lever arm of each end, where its shear force acts = its share of the
  // centre distance + a fixed length; the arm with which its spin makes
  // slip = its slip share of the centre distance + the same fixed length
  double lever_share_a, lever_share_b, lever_fixed_a, lever_fixed_b;
  double slip_share_a, slip_share_b;
  double length0;                                          // rest length
};

/* The loads a bond's springs hold (its history but the state, rest length
   and break step), as stored: shear force, twisting and bending moment. */
struct BondGranBrittle::SpringLoads {
  double shear[3], twist, bend[3];
};

/* What the force loop works out for one bond besides its springs' new loads
   (which replace the old in their columns): the loads on its ends, and
   whether it breaks (then the loads act in this step or not, as
   breaking_step says). */
struct BondGranBrittle::BondOutcome {
  double force_b[3];            // force on b; a receives the opposite
  double torque_a[3], torque_b[3];
  double length;                // centre distance
  double breaks;                // 1 when the bond breaks in this step, else 0
};

namespace {

/* Bonds evaluated together before their loads reach the atoms: their
   outcomes (11 doubles each) then stay in the first-level cache between
   the two passes instead of streaming through memory. */
const int BOND_BLOCK = 128;

using BondSprings = BondGranBrittle::BondSprings;
using BondTerms = BondGranBrittle::BondTerms;
using BondOutcome = BondGranBrittle::BondOutcome;
using SpringLoads = BondGranBrittle::SpringLoads;

/* Entry n of a structure of arrays of records T made of doubles only: member
   k of all entries lies in column k (values[k*rows + n]), so that a loop over
   the entries reads and writes every member with unit stride.  The members
   are reached as the doubles they are (no copy of the record as a whole,
   which the vectoriser cannot split). */
template <class T> inline void column_get(const double *values, int rows, int n, T &record)
{
  double *members = reinterpret_cast<double *>(&record);
#pragma GCC unroll 32
  for (size_t k = 0; k < sizeof(T)/sizeof(double); k++) members[k] = values[k*rows + n];
}

template <class T> inline void column_put(double *values, int rows, int n, const T &record)
{
  const double *members = reinterpret_cast<const double *>(&record);
#pragma GCC unroll 32
  for (size_t k = 0; k < sizeof(T)/sizeof(double); k++) values[k*rows + n] = members[k];
}

/* Record i of an array of records T made of doubles only, reached member
   by member as in column_get. */
template <class T> inline void row_get(const double *values, int i, T &record)
{
  column_get(&values[(size_t) i*(sizeof(T)/sizeof(double))],1,0,record);
}

template <class T> inline void row_put(double *values, int i, const T &record)
{
  column_put(&values[(size_t) i*(sizeof(T)/sizeof(double))],1,0,record);
}

/* What the force loop reads of one atom, copied into a row per local and
   ghost atom at every evaluation.  A bond's far end may lie anywhere among
   the atoms: its row costs one or two cache lines, where columns cost one
   per member (the 62.7k-particle sample ran 1.10x faster so; its states
   outgrow the second-level cache). */
struct AtomState {
  double x[3], v[3], omega[3];
};

/* Relative motion of a bonded pair, b against a, in the bond's frame. */
struct PairMotion {
  double axis[3];            // unit vector from a to b
  double length;             // centre distance
  double lever_a, lever_b;   // distances from the centres to where the shear force acts
  double slip_n, slip_t[3];  // velocity of b's slip point relative to a's: along, across the axis
  double spin_n, spin_t[3];  // angular velocity of b relative to a: along, across the axis
  double pair_spin;          // mean angular velocity of the pair about the axis
};

/* Loads on b (a receives the opposite force): normal force along the axis
   (negative pulls b towards a), shear force, twisting and bending moment. */
struct BondLoads {
  double normal;
  double shear[3];
  double twist;
  double bend[3];
};

/* A vector stored perpendicular to the bond axis (shear force, bending
   moment) follows the pair: spin it with the pair's mean rotation about the
   axis, then drop what now points along the new axis, keeping its length.
   Without branches (a zero vector stays zero), for the force loop. */
inline void carry_into_frame(double *vec, const double *axis, double spin_angle)
{
  const double length_sq = MathExtra::dot3(vec,vec);
  double turned[3];
  MathExtra::cross3(axis,vec,turned);
  for (int k = 0; k < 3; k++) vec[k] += spin_angle*turned[k];
  const double along = MathExtra::dot3(vec,axis);
  for (int k = 0; k < 3; k++) vec[k] -= along*axis[k];
  const double new_length_sq = MathExtra::dot3(vec,vec);
  // no branch: a zero vector gets the scale 0, and a vector turned onto the
  // axis (new_length_sq below DBL_MIN, never seen) a finite one
  const double scale = sqrt(length_sq/(new_length_sq > DBL_MIN ? new_length_sq : DBL_MIN));
  for (int k = 0; k < 3; k++) vec[k] *= scale;
}

/* Elastic energy of one bond: its four springs, the bending one as applied. */
inline double spring_energy(const BondSprings &k, double stretch, const SpringLoads &loads,
                            double bending_factor)
{
  return 0.5*k.normal*stretch*stretch + 0.5*MathExtra::dot3(loads.shear,loads.shear)/k.shear
         + 0.5*loads.twist*loads.twist/k.twist
         + 0.5*bending_factor*MathExtra::dot3(loads.bend,loads.bend)/k.bend;
}

/* The spring loads in a store row, read and written: SHEAR, TWIST and BEND
   follow each other, as the members of SpringLoads do. */
inline SpringLoads stored_loads(const double *hist)
{
  SpringLoads loads;
  memcpy(&loads,&hist[SHEAR],sizeof(SpringLoads));
  return loads;
}

inline void store_loads(double *hist, const SpringLoads &loads)
{
  memcpy(&hist[SHEAR],&loads,sizeof(SpringLoads));
}

/* The unit vector from a to b and the centre distance; the axis is not
   finite when the centres coincide (the caller checks the length). */
inline void bond_axis(const AtomState &a, const AtomState &b, PairMotion &m)
{
  MathExtra::sub3(b.x,a.x,m.axis);
  m.length = sqrt(MathExtra::dot3(m.axis,m.axis));
  const double inverse_length = 1.0/m.length;
  for (int c = 0; c < 3; c++) m.axis[c] *= inverse_length;
}

/* The velocities of b's slip point (on the axis, at b's slip arm from its
   centre) and spin relative to a's, split along and across the axis. */
inline void relative_motion(const AtomState &a, const AtomState &b, const BondTerms &k,
                            PairMotion &m)
{
  const double *v_a = a.v, *v_b = b.v, *omega_a = a.omega, *omega_b = b.omega;
  m.lever_a = k.lever_share_a*m.length + k.lever_fixed_a;
  m.lever_b = k.lever_share_b*m.length + k.lever_fixed_b;
  const double slip_arm_a = k.slip_share_a*m.length + k.lever_fixed_a;
  const double slip_arm_b = k.slip_share_b*m.length + k.lever_fixed_b;
  double spin_a[3], spin_b[3];
  MathExtra::cross3(omega_a,m.axis,spin_a);
  MathExtra::cross3(omega_b,m.axis,spin_b);
  double slip[3], rel_spin[3];
  for (int c = 0; c < 3; c++) {
    slip[c] = (v_b[c] - slip_arm_b*spin_b[c]) - (v_a[c] + slip_arm_a*spin_a[c]);
    rel_spin[c] = omega_b[c] - omega_a[c];
  }
  m.slip_n = MathExtra::dot3(slip,m.axis);
  m.spin_n = MathExtra::dot3(rel_spin,m.axis);
  for (int c = 0; c < 3; c++) {
    m.slip_t[c] = slip[c] - m.slip_n*m.axis[c];
    m.spin_t[c] = rel_spin[c] - m.spin_n*m.axis[c];
  }
  double mean_spin[3];
  for (int c = 0; c < 3; c++) mean_spin[c] = 0.5*(omega_a[c] + omega_b[c]);
  m.pair_spin = MathExtra::dot3(mean_spin,m.axis);
}

/* Springs: carry the stored shear force and bending moment along with the
   pair's rotation, add this step's increments (next: the springs' new
   loads), return the elastic loads. */
inline void elastic_forces(const SpringLoads &stored, const PairMotion &m, const BondTerms &k,
                           double dt, double bending_factor, SpringLoads &next,
                           BondLoads &elastic)
{
  next = stored;
  double *shear = next.shear, *bend = next.bend;
  const double pair_spin = m.pair_spin*dt;
  carry_into_frame(shear,m.axis,pair_spin);
  carry_into_frame(bend,m.axis,pair_spin);
  for (int c = 0; c < 3; c++) {
    shear[c] -= k.k_shear*m.slip_t[c]*dt;
    bend[c] -= k.k_bend*m.spin_t[c]*dt;
  }
  next.twist = stored.twist - k.k_twist*m.spin_n*dt;

  elastic.normal = -k.k_normal*(m.length - k.length0);  // a stretched bond pulls b back
  for (int c = 0; c < 3; c++) {
    elastic.shear[c] = shear[c];
    elastic.bend[c] = bending_factor*bend[c];
  }
  elastic.twist = next.twist;
}

/* Mohr-Coulomb test on the bond's cross-section: sigma from the normal
   force and the applied bending moment (tension positive), tau from the
   shear force and the twisting moment.  In the strengths of ESyS-Particle
   this is F_n/F_nc + |M_b|/M_bc >= 1, or that plus |F_s|/F_sc + |M_t|/M_tc
   >= 1, with F_nc = c_b A/tan_phi_b, M_bc = c_b I/(R tan_phi_b), F_sc =
   c_b A and M_tc = c_b J/R. */
inline bool breaks(const BondLoads &elastic, const BondTerms &k)
{
  const double normal_force = -elastic.normal;  // tension positive
  const double sigma = normal_force*k.per_area
                       + sqrt(MathExtra::dot3(elastic.bend,elastic.bend))*k.radius_per_inertia;
  const double tau = sqrt(MathExtra::dot3(elastic.shear,elastic.shear))*k.per_area
                     + fabs(elastic.twist)*k.radius_per_polar;
  return (sigma >= k.tensile_strength) | (tau >= k.cohesion - sigma*k.tan_friction);
}

/* Dashpots: viscous loads on b against the relative velocities. */
inline void damping_forces(const PairMotion &m, const BondTerms &k, BondLoads &damping)
{
  damping.normal = -(k.damp_normal*m.slip_n);
  damping.twist = -(k.damp_twist*m.spin_n);
  for (int c = 0; c < 3; c++) {
    damping.shear[c] = -(k.damp_shear*m.slip_t[c]);
    damping.bend[c] = -(k.damp_bend*m.spin_t[c]);
  }
}

/* The loads on both ends: b gets the force and the moment, a the opposite,
   and the shear force turns each particle at its lever arm. */
inline void end_loads(const PairMotion &m, const BondLoads &elastic, const BondLoads &damping,
                      BondOutcome &out)
{
  double moment_b[3], shear_b[3];
  for (int c = 0; c < 3; c++) {
    shear_b[c] = elastic.shear[c] + damping.shear[c];
    out.force_b[c] = (elastic.normal + damping.normal)*m.axis[c] + shear_b[c];
    moment_b[c] = (elastic.twist + damping.twist)*m.axis[c] + elastic.bend[c] + damping.bend[c];
  }
  double arm_torque[3];
  MathExtra::cross3(m.axis,shear_b,arm_torque);
  for (int c = 0; c < 3; c++) {
    out.torque_a[c] = -m.lever_a*arm_torque[c] - moment_b[c];
    out.torque_b[c] = -m.lever_b*arm_torque[c] + moment_b[c];
  }
}

/* The count bonds of the list from entry first on: each one's outcome from
   its atoms' states (rows of AtomState), its terms and its springs' loads
   (in columns of rows entries), into columns of BondOutcome of BOND_BLOCK
   rows; the springs' new loads replace the old.  Nothing here is written
   that another bond reads, and there are no branches, so the compiler
   evaluates several bonds per instruction; broken bonds are evaluated too
   and their outcome is ignored. */
void evaluate_bonds(int first, int count, int rows, const int *end_a, const int *end_b,
                    const double *states, const double *terms, double dt,
                    double bending_factor, double *springs, double *outcomes)
{
#pragma GCC ivdep
  for (int block_row = 0; block_row < count; block_row++) {
    const int n = first + block_row;
    AtomState a, b;
    row_get(states,end_a[n],a);
    row_get(states,end_b[n],b);
    BondTerms k;
    column_get(terms,rows,n,k);
    PairMotion motion;
    bond_axis(a,b,motion);
    relative_motion(a,b,k,motion);
    BondOutcome out;
    out.length = motion.length;
    BondLoads elastic, damping;
    SpringLoads stored, next;
    column_get(springs,rows,n,stored);
    elastic_forces(stored,motion,k,dt,bending_factor,next,elastic);
    out.breaks = breaks(elastic,k) ? 1.0 : 0.0;
    damping_forces(motion,k,damping);
    end_loads(motion,elastic,damping,out);
    column_put(springs,rows,n,next);
    column_put(outcomes,BOND_BLOCK,block_row,out);
  }
}

}  // namespace

/* ---------------------------------------------------------------------- */

BondGranBrittle::BondGranBrittle(LAMMPS *lmp) : Bond(lmp)
{
  youngs = poisson = cohesion = tan_friction = radius_multiplier = damping = NULL;
  stiffness_ratio = NULL;
  bond_radius = HALF_LENGTH;
  lever_arm = ESYS;
  bending_factor = 0.5;
  breaking_step = LOADED;
  dt_safety = 1.0;
  contact_delay = 1;
  dt_critical = NO_BOND_LIMIT;
  check_pending = true;
  setups = 0;
  contacts_setup = guard_setup = -1;
  store_changed = false;
  logging_breaks = false;
  terms_rows = -1;
  terms_build = -1;
  springs_build = -1;
  join_step = -1;
  unjoined_build = -1;
  // the neighbor's bond list then carries a store row per entry, gathered
  // from the listing atom's copy at every build
  n_granhistory(NHISTORY);
}

BondGranBrittle::~BondGranBrittle()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(youngs);
    memory->destroy(poisson);
    memory->destroy(cohesion);
    memory->destroy(tan_friction);
    memory->destroy(radius_multiplier);
    memory->destroy(damping);
    memory->destroy(stiffness_ratio);
  }
}

void BondGranBrittle::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes;
  memory->create(setflag,n+1,"bond:setflag");
  memory->create(youngs,n+1,"bond:youngs");
  memory->create(poisson,n+1,"bond:poisson");
  memory->create(cohesion,n+1,"bond:cohesion");
  memory->create(tan_friction,n+1,"bond:tan_friction");
  memory->create(radius_multiplier,n+1,"bond:radius_multiplier");
  memory->create(damping,n+1,"bond:damping");
  memory->create(stiffness_ratio,n+1,"bond:stiffness_ratio");
  for (int i = 1; i <= n; i++) setflag[i] = 0;
}

/* ---------------------------------------------------------------------- */

void BondGranBrittle::settings(int narg, char **arg)
{
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (iarg+1 >= narg)
      error->all(FLERR,"Illegal bond_style gran/brittle command: keyword without value");
    const char *value = arg[iarg+1];
    if (strcmp(arg[iarg],"bond_radius") == 0) {
      if (strcmp(value,"half_length") == 0) bond_radius = HALF_LENGTH;
      else if (strcmp(value,"mean_radius") == 0) bond_radius = MEAN_RADIUS;
      else error->all(FLERR,"bond_style gran/brittle: bond_radius must be half_length or mean_radius");
    } else if (strcmp(arg[iarg],"lever_arm") == 0) {
      if (strcmp(value,"esys") == 0) lever_arm = ESYS;
      else if (strcmp(value,"proportional") == 0) lever_arm = PROPORTIONAL;
      else if (strcmp(value,"radius") == 0) lever_arm = OWN_RADIUS;
      else if (strcmp(value,"midpoint") == 0) lever_arm = MIDPOINT;
      else error->all(FLERR,"bond_style gran/brittle: lever_arm must be esys, proportional, "
                      "radius or midpoint");
    } else if (strcmp(arg[iarg],"breaking_step") == 0) {
      if (strcmp(value,"loaded") == 0) breaking_step = LOADED;
      else if (strcmp(value,"unloaded") == 0) breaking_step = UNLOADED;
      else error->all(FLERR,"bond_style gran/brittle: breaking_step must be loaded or unloaded");
    } else if (strcmp(arg[iarg],"bending_factor") == 0) {
      bending_factor = force->numeric(FLERR,value);
      if (bending_factor <= 0.0)
        error->all(FLERR,"bond_style gran/brittle: bending_factor must be > 0");
    } else if (strcmp(arg[iarg],"dt_safety") == 0) {
      dt_safety = force->numeric(FLERR,value);
      if (dt_safety <= 0.0)
        error->all(FLERR,"bond_style gran/brittle: dt_safety must be > 0");
    } else if (strcmp(arg[iarg],"contact_delay") == 0) {
      contact_delay = force->inumeric(FLERR,value);
      if (contact_delay < 1)
        error->all(FLERR,"bond_style gran/brittle: contact_delay must be >= 1 (steps)");
    } else {
      char msg[256];
      snprintf(msg,sizeof(msg),"bond_style gran/brittle: unknown keyword '%s'",arg[iarg]);
      error->all(FLERR,msg);
    }
  }
}

/* ---------------------------------------------------------------------- */

static double positive_value(Error *error, Force *force, const char *name, char *text,
                             bool zero_allowed)
{
  const double value = force->numeric(FLERR,text);
  if (value < 0.0 || (value == 0.0 && !zero_allowed)) {
    char msg[256];
    snprintf(msg,sizeof(msg),"bond_coeff gran/brittle: %s must be %s, got %s",
             name, zero_allowed ? ">= 0" : "> 0", text);
    error->all(FLERR,msg);
  }
  return value;
}

void BondGranBrittle::coeff(int narg, char **arg)
{
  if (narg < 5 || (narg-5) % 2 != 0)
    error->all(FLERR,"Illegal bond_coeff gran/brittle command: expected "
               "'T E_b nu_b c_b tan_phi_b [radius_multiplier L] [damping B] [stiffness_ratio S]'");
  if (!allocated) allocate();

  int ilo,ihi;
  force->bounds(arg[0],atom->nbondtypes,ilo,ihi);

  const double e_b = positive_value(error,force,"E_b",arg[1],false);
  const double nu_b = force->numeric(FLERR,arg[2]);
  if (nu_b <= -1.0 || nu_b >= 0.5)
    error->all(FLERR,"bond_coeff gran/brittle: nu_b must lie in (-1, 0.5)");
  const double c_b = positive_value(error,force,"c_b",arg[3],false);
  const double tan_phi_b = positive_value(error,force,"tan_phi_b",arg[4],false);
  double multiplier = 1.0, beta = 0.0;
  // the shear modulus follows from nu_b as for an isotropic solid unless the
  // ratio of normal to shear stiffness is given: it steers the rock's Poisson's
  // ratio beyond what nu_b < 0.5 allows
  double ratio = 2.0*(1.0 + nu_b);
  for (int iarg = 5; iarg < narg; iarg += 2) {
    if (strcmp(arg[iarg],"radius_multiplier") == 0)
      multiplier = positive_value(error,force,"radius_multiplier",arg[iarg+1],false);
    else if (strcmp(arg[iarg],"damping") == 0)
      beta = positive_value(error,force,"damping",arg[iarg+1],true);
    else if (strcmp(arg[iarg],"stiffness_ratio") == 0)
      ratio = positive_value(error,force,"stiffness_ratio",arg[iarg+1],false);
    else {
      char msg[256];
      snprintf(msg,sizeof(msg),"bond_coeff gran/brittle: unknown keyword '%s'",arg[iarg]);
      error->all(FLERR,msg);
    }
  }

  for (int i = ilo; i <= ihi; i++) {
    youngs[i] = e_b;
    poisson[i] = nu_b;
    cohesion[i] = c_b;
    tan_friction[i] = tan_phi_b;
    radius_multiplier[i] = multiplier;
    damping[i] = beta;
    stiffness_ratio[i] = ratio;
    setflag[i] = 1;
  }
  terms_build = -1;
}

/* ---------------------------------------------------------------------- */

void BondGranBrittle::init_style()
{
  if (atom->bond_hist == NULL || !atom->radius_flag || !atom->omega_flag || !atom->rmass_flag)
    error->all(FLERR,"Bond style gran/brittle requires atom style hybrid granular bond/gran");
  // newton off also for pairs: only the granular lists of newton off keep
  // bonded pairs apart from the contact candidates
  if (force->newton_bond || force->newton_pair)
    error->all(FLERR,"Bond style gran/brittle requires newton off for pairs and bonds "
               "(use 'newton off')");
  if (!comm->ghost_velocity)
    error->all(FLERR,"Bond style gran/brittle requires ghost velocities "
               "('communicate single vel yes')");
  if (atom->n_bondhist != NHISTORY)
    error->all(FLERR,"Bond style gran/brittle: another bond style changed the bond history size");

  if (modify->find_fix(HISTORY_FIX_ID) < 0) {
    char *fixarg[3];
    fixarg[0] = (char *) HISTORY_FIX_ID;
    fixarg[1] = (char *) "all";
    fixarg[2] = (char *) "bond/gran/history";
    modify->add_fix(3,fixarg);
  }
  // the neighbor counts its builds from 0 again in every run (post_run has
  // written the last run's loads back)
  check_pending = true;
  // breaks are logged while a fix asks for them: its init follows this one
  logging_breaks = false;
  break_log.clear();
  setups++;
  terms_build = springs_build = unjoined_build = -1;
}

/* ----------------------------------------------------------------------
   cross-section and springs of a bond of the given type between i and j,
   of rest length length0
------------------------------------------------------------------------- */

BondGranBrittle::BondSprings BondGranBrittle::springs(int type, int i, int j,
                                                      double length0) const
{
  const double *radius = atom->radius;
  BondSprings k;
  // ESyS-Particle's meanR_scaling: half the bond's initial length, which is
  // the mean radius for touching particles and larger across a gap
  const double base = bond_radius == HALF_LENGTH ? 0.5*length0 : 0.5*(radius[i] + radius[j]);
  k.radius = radius_multiplier[type]*base;
  k.area = MY_PI*k.radius*k.radius;
  k.inertia = 0.25*MY_PI*k.radius*k.radius*k.radius*k.radius;
  k.polar = 2.0*k.inertia;
  const double shear_modulus = youngs[type]/stiffness_ratio[type];
  k.normal = youngs[type]*k.area/length0;
  k.shear = shear_modulus*k.area/length0;
  k.twist = shear_modulus*k.polar/length0;
  k.bend = youngs[type]*k.inertia/length0;
  return k;
}

/* ----------------------------------------------------------------------
   distance from i's centre, along the bond to j, to where the bond's shear
   force acts on i, at centre distance length: the esys and proportional
   arms of both particles add up to the centre distance, so the shear
   force's torques balance its couple (angular momentum is kept)
------------------------------------------------------------------------- */

double BondGranBrittle::lever(int i, int j, double length) const
{
  const double *radius = atom->radius;
  if (lever_arm == ESYS || lever_arm == PROPORTIONAL)
    return radius[i]*length/(radius[i] + radius[j]);
  if (lever_arm == MIDPOINT) return 0.5*length;
  return radius[i];
}

/* ----------------------------------------------------------------------
   arm with which i's spin moves its end of the shear spring: its lever arm,
   but for ESyS-Particle's convention, which takes both spins with the same
   arm, half the centre distance ((r_i + r_j)/2 for touching particles, as
   in ESyS' RotBondedInteraction; L/2 keeps a rigid rotation free of slip
   at any length).  Where the slip and lever arms differ, the rotational
   stiffness is not symmetric: see doc/bond_gran.txt
------------------------------------------------------------------------- */

double BondGranBrittle::slip_lever(int i, int j, double length) const
{
  if (lever_arm == ESYS) return 0.5*length;
  return lever(i,j,length);
}

/* ----------------------------------------------------------------------
   constant terms of the bond between a and b, of the given type and rest
   length
------------------------------------------------------------------------- */

BondGranBrittle::BondTerms BondGranBrittle::bond_terms(int type, int a, int b,
                                                       double length0) const
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const BondSprings k = springs(type,a,b,length0);
  BondTerms terms;
  terms.k_normal = k.normal;
  terms.k_shear = k.shear;
  terms.k_twist = k.twist;
  terms.k_bend = k.bend;
  terms.per_area = 1.0/k.area;
  terms.radius_per_inertia = k.radius/k.inertia;
  terms.radius_per_polar = k.radius/k.polar;
  terms.tensile_strength = cohesion[type]/tan_friction[type];
  terms.cohesion = cohesion[type];
  terms.tan_friction = tan_friction[type];
  terms.length0 = length0;

  // every arm is affine in the centre distance, a slip arm with the fixed
  // part of its lever arm
  terms.lever_fixed_a = lever(a,b,0.0);
  terms.lever_fixed_b = lever(b,a,0.0);
  terms.lever_share_a = lever(a,b,1.0) - terms.lever_fixed_a;
  terms.lever_share_b = lever(b,a,1.0) - terms.lever_fixed_b;
  terms.slip_share_a = slip_lever(a,b,1.0) - terms.lever_fixed_a;
  terms.slip_share_b = slip_lever(b,a,1.0) - terms.lever_fixed_b;

  // each dashpot a fraction of critical damping of its mode of the pair's
  // relative motion: the stretch moves against the reduced mass; the slip
  // also turns both particles, the shear force at the lever arm and the
  // spin at the slip arm, so its inverse mass adds lever * slip arm /
  // inertia of each; twisting and bending turn the particles against each
  // other (reduced moment of inertia)
  const double beta = damping[type];
  const double inertia_a = 0.4*rmass[a]*radius[a]*radius[a];
  const double inertia_b = 0.4*rmass[b]*radius[b]*radius[b];
  const double lever_a = lever(a,b,length0), lever_b = lever(b,a,length0);
  const double slip_a = slip_lever(a,b,length0), slip_b = slip_lever(b,a,length0);
  const double mass_normal = rmass[a]*rmass[b]/(rmass[a] + rmass[b]);
  const double mass_slip = 1.0/(1.0/rmass[a] + 1.0/rmass[b] + lever_a*slip_a/inertia_a
                                + lever_b*slip_b/inertia_b);
  const double inertia = inertia_a*inertia_b/(inertia_a + inertia_b);
  terms.damp_normal = 2.0*beta*sqrt(mass_normal*k.normal);
  terms.damp_shear = 2.0*beta*sqrt(mass_slip*k.shear);
  terms.damp_twist = 2.0*beta*sqrt(inertia*k.twist);
  terms.damp_bend = 2.0*beta*sqrt(inertia*bending_factor*k.bend);
  return terms;
}

/* ----------------------------------------------------------------------
   after a bond-list build: each entry's ends, the lower-tag end first, so
   that the two processors holding a bond across their boundary compute
   bit-identical histories; the rest length of bonds evaluated for the first
   time (their length now); the constant terms of each entry, in columns
------------------------------------------------------------------------- */

void BondGranBrittle::prepare_bonds()
{
  int **bondlist = neighbor->bondlist;
  double **store = neighbor->bondhistlist;
  const int nbondlist = neighbor->nbondlist;
  double **x = atom->x;
  const int *tag = atom->tag;
  // the store was gathered from the atoms: the loads in the columns must be there
  if (store_changed)
    error->one(FLERR,UNWRITTEN_LOADS);
  ends_a.resize(nbondlist);
  ends_b.resize(nbondlist);
  intact.assign(nbondlist,0);
  terms.assign((size_t) nbondlist*sizeof(BondTerms)/sizeof(double),0.0);
  spring_loads.assign((size_t) nbondlist*sizeof(SpringLoads)/sizeof(double),0.0);
  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    const int a = tag[i1] < tag[i2] ? i1 : i2;
    const int b = a == i1 ? i2 : i1;
    ends_a[n] = a;
    ends_b[n] = b;
    double *hist = store[n];
    if (is_broken(hist)) continue;
    intact[n] = 1;
    if (hist[STATE] == UNSET) {
      double d[3];
      MathExtra::sub3(x[b],x[a],d);
      for (int k = 0; k < NHISTORY; k++) hist[k] = 0.0;
      hist[STATE] = INTACT;
      hist[LENGTH0] = sqrt(MathExtra::dot3(d,d));
    }
    column_put(&terms[0],nbondlist,n,bond_terms(type,a,b,hist[LENGTH0]));
    column_put(&spring_loads[0],nbondlist,n,stored_loads(hist));
  }
  terms_rows = nbondlist;
  terms_build = springs_build = neighbor->ncalls;
}

/* ----------------------------------------------------------------------
   the springs' loads of the intact bonds, from their columns (where the
   force loop keeps them between bond-list builds) into the store
------------------------------------------------------------------------- */

void BondGranBrittle::springs_to_store()
{
  if (springs_build != neighbor->ncalls)
    error->one(FLERR,UNWRITTEN_LOADS);
  double **store = neighbor->bondhistlist;
  const int rows = neighbor->nbondlist;
  for (int n = 0; n < rows; n++) {
    if (is_broken(store[n])) continue;
    SpringLoads loads;
    column_get(&spring_loads[0],rows,n,loads);
    store_loads(store[n],loads);
  }
}

/* ----------------------------------------------------------------------
   slot of the bond to partner_tag in local atom i's bond list
------------------------------------------------------------------------- */

int BondGranBrittle::partner_slot(int i, int partner_tag) const
{
  const int *partners = atom->bond_atom[i];
  for (int m = 0; m < atom->num_bond[i]; m++)
    if (partners[m] == partner_tag) return m;
  error->one(FLERR,"Bond gran/brittle: bond missing from its partner's list");
  return -1;
}

/* ----------------------------------------------------------------------
   critical time step of the bond network: for every particle, the square
   root of its mass over the summed normal stiffness of its bonds, and of
   its moment of inertia over the summed rotational stiffness (bending,
   twisting and the shear spring, whose force turns the particle at its
   lever arm for a slip made at its slip arm).  The guard then adds the
   contacts between particles acting at this setup (add_contact_stiffness),
   and keeps each particle's springs for the wall contacts that follow
   (check_wall_contact)
------------------------------------------------------------------------- */

void BondGranBrittle::check_time_step()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  double **x = atom->x;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int **bondlist = neighbor->bondlist;
  double **store = neighbor->bondhistlist;
  const int nbondlist = neighbor->nbondlist;

  std::vector<double> k_translation(nall,0.0), k_rotation(nall,0.0);
  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    const double *hist = store[n];
    if (is_broken(hist)) continue;
    double d[3];
    MathExtra::sub3(x[i2],x[i1],d);
    const double length = sqrt(MathExtra::dot3(d,d));
    const double length0 = hist[STATE] == UNSET ? length : hist[LENGTH0];
    const BondSprings k = springs(type,i1,i2,length0);
    const int ends[2] = {i1,i2};
    for (int e = 0; e < 2; e++) {
      const int i = ends[e];
      if (i >= nlocal) continue;
      const double arm = lever(i,ends[1-e],length), slip_arm = slip_lever(i,ends[1-e],length);
      k_translation[i] += k.normal;
      k_rotation[i] += bending_factor*k.bend + k.twist + k.shear*arm*slip_arm;
    }
  }

  // the contacts reported at this setup, if any (else those of an earlier one are stale)
  const bool contacts_now = contacts_setup == setups;
  guard_translation.assign(nlocal,0.0);
  guard_rotation.assign(nlocal,0.0);
  double dt_bonds = NO_BOND_LIMIT, dt_all = NO_BOND_LIMIT;
  for (int i = 0; i < nlocal; i++) {
    const double inertia = 0.4*rmass[i]*radius[i]*radius[i];
    if (k_translation[i] > 0.0) {
      dt_bonds = fmin(dt_bonds,sqrt(rmass[i]/k_translation[i]));
      dt_bonds = fmin(dt_bonds,sqrt(inertia/k_rotation[i]));
    }
    guard_translation[i] = k_translation[i] + (contacts_now ? contact_translation[i] : 0.0);
    guard_rotation[i] = k_rotation[i] + (contacts_now ? contact_rotation[i] : 0.0);
    if (guard_translation[i] > 0.0) dt_all = fmin(dt_all,sqrt(rmass[i]/guard_translation[i]));
    if (guard_rotation[i] > 0.0) dt_all = fmin(dt_all,sqrt(inertia/guard_rotation[i]));
  }
  guard_setup = setups;
  MPI_Allreduce(&dt_bonds,&dt_critical,1,MPI_DOUBLE,MPI_MIN,world);
  double dt_contacts = NO_BOND_LIMIT;
  MPI_Allreduce(&dt_all,&dt_contacts,1,MPI_DOUBLE,MPI_MIN,world);

  // a deck sets its time step from this estimate as printed text: a time step
  // of exactly the safe limit may come back larger in its last digits
  const double allowed = dt_safety*(1.0 + PRINTED_ROUNDING);
  char msg[512];
  if (update->dt > allowed*dt_critical) {
    snprintf(msg,sizeof(msg),"Time step exceeds the safe fraction of the bond network's "
             "critical time step: dt = %g s > dt_safety %g x critical %g s; lower the time step",
             update->dt,dt_safety,dt_critical);
    error->all(FLERR,msg);
  }
  if (update->dt > allowed*dt_contacts) {
    snprintf(msg,sizeof(msg),"Time step exceeds the safe fraction of the critical time step "
             "of the bonds and the contacts acting now: dt = %g s > dt_safety %g x critical "
             "%g s (the bonds alone: %g s); lower the time step or the contacts' stiffness",
             update->dt,dt_safety,dt_contacts,dt_critical);
    error->all(FLERR,msg);
  }
}

/* ----------------------------------------------------------------------
   a contact between particles (pair style gran) acting on local atom i at
   this run's setup: its springs join the guard's
------------------------------------------------------------------------- */

void BondGranBrittle::add_contact_stiffness(int i, double k_translation, double k_rotation)
{
  if (!update->setupflag || i >= atom->nlocal) return;
  if (contacts_setup != setups) {
    contact_translation.assign(atom->nlocal,0.0);
    contact_rotation.assign(atom->nlocal,0.0);
    contacts_setup = setups;
  }
  contact_translation[i] += k_translation;
  contact_rotation[i] += k_rotation;
}

/* ----------------------------------------------------------------------
   a wall contact of local atom i at this run's setup (wall fixes compute
   after the bonds): stop if the particle with its bonds, its contacts and
   this wall spring needs a smaller time step than the safe fraction
   allows, naming the largest wall spring that would be stable
------------------------------------------------------------------------- */

void BondGranBrittle::check_wall_contact(int i, double k_translation, double k_rotation) const
{
  if (!update->setupflag || i >= atom->nlocal || guard_setup != setups) return;
  const double mass = atom->rmass[i], radius = atom->radius[i];
  const double inertia = 0.4*mass*radius*radius;
  // the largest spring whose critical step is the time step over dt_safety
  const double limit = dt_safety*(1.0 + PRINTED_ROUNDING)/update->dt;
  const double translation_room = mass*limit*limit - guard_translation[i];
  const double rotation_room = inertia*limit*limit - guard_rotation[i];
  if (k_translation <= translation_room && k_rotation <= rotation_room) return;
  const double dt_here = fmin(sqrt(mass/(guard_translation[i] + k_translation)),
                              k_rotation > 0.0 ? sqrt(inertia/(guard_rotation[i] + k_rotation))
                                               : NO_BOND_LIMIT);
  char msg[640];
  snprintf(msg,sizeof(msg),"Time step exceeds the safe fraction of the critical time step of "
           "a particle on a wall: dt = %g s > dt_safety %g x critical %g s of a particle of "
           "radius %g m with its bonds and contacts (%g N/m) and the wall's spring %g N/m; "
           "stable up to a wall spring of %g N/m (and %g N m/rad in rotation, this one %g): "
           "lower the wall's stiffness or the time step",
           update->dt,dt_safety,dt_here,radius,guard_translation[i],k_translation,
           fmax(translation_room,0.0),fmax(rotation_room,0.0),k_rotation);
  error->one(FLERR,msg);
}

/* ---------------------------------------------------------------------- */

void BondGranBrittle::compute(int eflag, int vflag)
{
  if (eflag || vflag) ev_setup(eflag,vflag);
  else evflag = 0;

  double **store = neighbor->bondhistlist;
  const int nbondlist = neighbor->nbondlist;
  if (nbondlist > 0 && store == NULL)
    error->one(FLERR,"Bond gran/brittle: the neighbor's bond history store is missing");

  if (check_pending) {
    check_time_step();
    check_pending = false;
  }

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  // a run's setup evaluates forces at a step already integrated: it must not
  // add a second increment to the springs (as LIGGGHTS' contact history)
  const double dt = update->setupflag ? 0.0 : update->dt;

  // a new bond list (or new coefficients) needs new constant terms
  if (terms_build != neighbor->ncalls || terms_rows != nbondlist) prepare_bonds();
  if (nbondlist > 0) store_changed = true;
  // a neighbor build has put every broken pair among the contact candidates
  if (unjoined_build != neighbor->ncalls) {
    unjoined.clear();
    unjoined_build = neighbor->ncalls;
  }

  const int nall = atom->nlocal + atom->nghost;
  atom_states.resize((size_t) nall*sizeof(AtomState)/sizeof(double));
  for (int i = 0; i < nall; i++) {
    AtomState state;
    for (int c = 0; c < 3; c++) {
      state.x[c] = x[i][c];
      state.v[c] = v[i][c];
      state.omega[c] = omega[i][c];
    }
    row_put(&atom_states[0],i,state);
  }
  outcomes.resize((size_t) BOND_BLOCK*sizeof(BondOutcome)/sizeof(double));
  bool broke_here = false;
  for (int first = 0; first < nbondlist; first += BOND_BLOCK) {
    const int count = std::min(BOND_BLOCK,nbondlist - first);
    evaluate_bonds(first,count,nbondlist,&ends_a[0],&ends_b[0],&atom_states[0],&terms[0],
                   dt,bending_factor,&spring_loads[0],&outcomes[0]);
    broke_here |= apply_outcomes(first,count);
  }

  // broken pairs join the contact model contact_delay steps after the first
  // break since the last join (a neighbor build joins them earlier).  With a
  // delay of one step every pair joins at the next step, wherever it broke;
  // a longer delay starts at the first break on any processor, so that the
  // result does not depend on how the sample is split.
  bool broke_anywhere = broke_here;
  if (contact_delay > 1 && comm->nprocs > 1) {
    int here = broke_here, anywhere = 0;
    MPI_Allreduce(&here,&anywhere,1,MPI_INT,MPI_MAX,world);
    broke_anywhere = anywhere;
  }
  if (broke_anywhere && join_step < update->ntimestep)
    join_step = update->ntimestep + contact_delay - 1;
  if (join_step == update->ntimestep) {
    for (size_t k = 0; k < unjoined.size(); k += 2) join_contact(unjoined[k],unjoined[k+1]);
    unjoined.clear();
  }
}

/* ----------------------------------------------------------------------
   the outcomes of the count bonds from entry first on (in the columns of
   outcomes) reach the atoms, in bond-list order, read member by member (a
   record assembled from them would be read back in other widths than
   written, which stalls); a bond that breaks breaks after its loads acted
   (breaking_step loaded: ESyS-Particle tests a bond on the forces it has
   already applied) or instead (unloaded).  True when one broke.
------------------------------------------------------------------------- */

bool BondGranBrittle::apply_outcomes(int first, int count)
{
  double **store = neighbor->bondhistlist;
  int **bondlist = neighbor->bondlist;
  // the per-atom arrays are contiguous rows of 3 (memory->create): indexed
  // from their first row, an update needs no row pointer
  double *f = atom->f[0], *torque = atom->torque[0];
  const int nlocal = atom->nlocal;
  // in locals: the loop's calls (a break, an error) keep the compiler from
  // holding members in registers
  const int *end_a = &ends_a[0], *end_b = &ends_b[0];
  unsigned char *bond_intact = &intact[0];
  const bool tally = evflag;
  const bool load_breaking = breaking_step == LOADED;
  const size_t rows = BOND_BLOCK, bond_rows = neighbor->nbondlist;
  const double *outcome = &outcomes[0];
  const double *length = &outcome[offsetof(BondOutcome,length)/sizeof(double)*rows];
  const double *breaking = &outcome[offsetof(BondOutcome,breaks)/sizeof(double)*rows];
  const double *force_b = &outcome[offsetof(BondOutcome,force_b)/sizeof(double)*rows];
  const double *torque_a = &outcome[offsetof(BondOutcome,torque_a)/sizeof(double)*rows];
  const double *torque_b = &outcome[offsetof(BondOutcome,torque_b)/sizeof(double)*rows];
  bool broke = false;
  for (int block_row = 0; block_row < count; block_row++) {
    const int n = first + block_row;
    if (!bond_intact[n]) continue;
    const int a = end_a[n], b = end_b[n];
    if (!(length[block_row] > 0.0))
      error->one(FLERR,"Bond gran/brittle: bonded particles at one position");
    const bool breaks_now = breaking[block_row] != 0.0;
    if (!breaks_now || load_breaking) {
      double force[3];
      for (int c = 0; c < 3; c++) force[c] = force_b[c*rows + block_row];
      if (a < nlocal) {
        for (int c = 0; c < 3; c++) {
          f[3*a + c] -= force[c];
          torque[3*a + c] += torque_a[c*rows + block_row];
        }
      }
      if (b < nlocal) {
        for (int c = 0; c < 3; c++) {
          f[3*b + c] += force[c];
          torque[3*b + c] += torque_b[c*rows + block_row];
        }
      }
      if (tally) {
        SpringLoads loads;
        column_get(&spring_loads[0],bond_rows,n,loads);
        tally_energy_and_virial(a,b,bondlist[n][2],length[block_row],store[n][LENGTH0],loads,
                                force);
      }
    }
    if (breaks_now) {
      // one record per break: both processors holding a bond evaluate it
      // alike, the one owning its lower-tag end logs it
      if (logging_breaks && a < nlocal) log_break(n,a,b,bondlist[n][2],length[block_row]);
      break_bond(store[n]);
      bond_intact[n] = 0;
      column_put(&spring_loads[0],bond_rows,n,SpringLoads());
      unjoined.push_back(a);
      unjoined.push_back(b);
      broke = true;
    }
  }
  return broke;
}

/* ----------------------------------------------------------------------
   let the pair of a broken bond (local or ghost atoms a and b) touch from the
   next pair evaluation on: in every granular list built at each neighbor
   build, move it from the listing atom's bonded pairs among its contact
   candidates, with empty contact history (see bond_gran_history.h).  A pair
   not listed was out of the lists' reach at the build and cannot touch
   before the next one.
------------------------------------------------------------------------- */

void BondGranBrittle::join_contact(int a, int b) const
{
  const int nlocal = atom->nlocal;
  const int *tag = atom->tag;
  // the lists of this run, made from the requests Neighbor::init keeps as old_requests
  for (int m = 0; m < neighbor->nlist; m++) {
    const NeighRequest *request = neighbor->old_requests[m];
    if (!request->gran || request->skip || request->copy || request->occasional) continue;
    NeighList *list = neighbor->lists[m];
    if (a < nlocal) join_in_list(list,a,tag[b]);
    if (b < nlocal) join_in_list(list,b,tag[a]);
  }
}

void BondGranBrittle::join_in_list(NeighList *list, int i, int partner_tag) const
{
  int *neighbors = list->firstneigh[i];
  int &ncandidates = list->numneigh[i];
  const NeighList *history = list->listgranhistory;
  int *touch = history ? history->firstneigh[i] : NULL;
  double *values = history ? history->firstdouble[i] : NULL;
  const int dnum = history ? history->dnum : 0;
  // every image of the partner (several across a periodic boundary)
  for (int jj = ncandidates; neighbors[jj] != END_OF_BONDED; jj++) {
    if (atom->tag[neighbors[jj]] != partner_tag) continue;
    const int first = ncandidates++;
    std::swap(neighbors[jj],neighbors[first]);
    if (touch) {
      std::swap(touch[jj],touch[first]);
      std::swap_ranges(&values[jj*dnum],&values[(jj+1)*dnum],&values[first*dnum]);
    }
  }
}

/* ----------------------------------------------------------------------
   a broken bond carries no more load; the rest length stays.  The
   write-back gives it type 0 in both atoms, which takes it out of the bond
   list at the next build (so its atoms may drift apart beyond the ghost
   cut-off) and out of write_data
------------------------------------------------------------------------- */

void BondGranBrittle::break_bond(double *hist) const
{
  for (int c = SHEAR; c <= BEND+2; c++) hist[c] = 0.0;
  hist[STATE] = BROKEN;
  hist[BROKEN_AT] = (double) update->ntimestep;
}

/* ----------------------------------------------------------------------
   log the break of entry n (ends a, b, the lower tag first; centre distance
   length), before its loads are dropped: the springs' loads that the test
   found too large are this step's, in their columns
------------------------------------------------------------------------- */

void BondGranBrittle::log_break(int n, int a, int b, int type, double length)
{
  BondTerms k;
  column_get(&terms[0],terms_rows,n,k);
  SpringLoads loads;
  column_get(&spring_loads[0],terms_rows,n,loads);
  double **x = atom->x;
  BreakRecord record;
  record.step = (double) update->ntimestep;
  record.time = update->get_cur_time();
  record.tag_a = atom->tag[a];
  record.tag_b = atom->tag[b];
  for (int c = 0; c < 3; c++) record.midpoint[c] = 0.5*(x[a][c] + x[b][c]);
  record.radius_a = atom->radius[a];
  record.radius_b = atom->radius[b];
  const double stretch = length - k.length0;
  record.energy = spring_energy(springs(type,a,b,k.length0),stretch,loads,bending_factor);
  // the criterion's terms in ESyS-Particle's strengths (see breaks):
  // F_nc = c_b A/tan_phi_b, F_sc = c_b A, M_bc = c_b I/(R tan_phi_b), M_tc = c_b J/R
  record.tension = k.k_normal*stretch*k.per_area/k.tensile_strength;
  record.shear = sqrt(MathExtra::dot3(loads.shear,loads.shear))*k.per_area/k.cohesion;
  record.bending = bending_factor*sqrt(MathExtra::dot3(loads.bend,loads.bend))
                   *k.radius_per_inertia/k.tensile_strength;
  record.twisting = fabs(loads.twist)*k.radius_per_polar/k.cohesion;
  const double terms_of_modes[4] = {record.tension,record.shear,record.bending,record.twisting};
  int dominant = 0;
  for (int m = 1; m < 4; m++)
    if (terms_of_modes[m] > terms_of_modes[dominant]) dominant = m;
  record.mode = TENSION_BREAK + dominant;
  const double *values = reinterpret_cast<const double *>(&record);
  break_log.insert(break_log.end(),values,values + BREAK_RECORD_VALUES);
}

void BondGranBrittle::take_breaks(std::vector<double> &records)
{
  records.insert(records.end(),break_log.begin(),break_log.end());
  break_log.clear();
}

/* ----------------------------------------------------------------------
   write the store back to both atoms' copies, where the atoms are local;
   a bond across processors is evolved identically on both, so each
   processor writes its own atom's copy
------------------------------------------------------------------------- */

void BondGranBrittle::store_to_atoms()
{
  if (!store_changed) return;
  springs_to_store();
  int **bondlist = neighbor->bondlist;
  double **store = neighbor->bondhistlist;
  double ***bond_hist = atom->bond_hist;
  int **bond_type = atom->bond_type;
  const int nlocal = atom->nlocal;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], slot1 = bondlist[n][3];
    const double *hist = store[n];
    const bool broken = is_broken(hist);
    memcpy(bond_hist[i1][slot1],hist,sizeof(double)*NHISTORY);
    if (broken) bond_type[i1][slot1] = 0;
    if (i2 < nlocal) {
      const int slot2 = partner_slot(i2,atom->tag[i1]);
      memcpy(bond_hist[i2][slot2],hist,sizeof(double)*NHISTORY);
      if (broken) bond_type[i2][slot2] = 0;
    }
  }
  store_changed = false;
}

/* ----------------------------------------------------------------------
   the bond's elastic energy, and the virial of its whole force on the
   pair (normal, shear and damping; the moments are couples and add none),
   half to each end this processor owns as Bond::ev_tally does
------------------------------------------------------------------------- */

void BondGranBrittle::tally_energy_and_virial(int a, int b, int type, double length,
                                              double length0, const SpringLoads &loads,
                                              const double *force_b)
{
  const int nlocal = atom->nlocal;
  const double ends_here = 0.5*((a < nlocal) + (b < nlocal));
  if (eflag_either) {
    const BondSprings k = springs(type,a,b,length0);
    const double ebond = spring_energy(k,length - length0,loads,bending_factor);
    if (eflag_global) energy += ends_here*ebond;
    if (eflag_atom) {
      if (a < nlocal) eatom[a] += 0.5*ebond;
      if (b < nlocal) eatom[b] += 0.5*ebond;
    }
  }
  if (vflag_either) {
    // sum over both ends of x_i (x) F_i = (x_b - x_a) (x) F_b
    double d[3];
    MathExtra::sub3(atom->x[b],atom->x[a],d);
    double v[6];
    v[0] = d[0]*force_b[0];
    v[1] = d[1]*force_b[1];
    v[2] = d[2]*force_b[2];
    v[3] = d[0]*force_b[1];
    v[4] = d[0]*force_b[2];
    v[5] = d[1]*force_b[2];
    if (vflag_global)
      for (int c = 0; c < 6; c++) virial[c] += ends_here*v[c];
    if (vflag_atom) {
      if (a < nlocal) for (int c = 0; c < 6; c++) vatom[a][c] += 0.5*v[c];
      if (b < nlocal) for (int c = 0; c < 6; c++) vatom[b][c] += 0.5*v[c];
    }
  }
}

/* ----------------------------------------------------------------------
   elastic energy of this processor's share of the intact bonds, from the
   current positions and the store (computed on demand: outputs need it
   rarely, the force loop every step)
------------------------------------------------------------------------- */

double BondGranBrittle::elastic_energy() const
{
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  double **store = neighbor->bondhistlist;
  double energy_here = 0.0;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    const double *hist = store[n];
    if (hist[STATE] != INTACT) continue;
    double d[3];
    MathExtra::sub3(x[i2],x[i1],d);
    const BondSprings k = springs(type,i1,i2,hist[LENGTH0]);
    const double stretch = sqrt(MathExtra::dot3(d,d)) - hist[LENGTH0];
    // half to each end this processor owns, so a bond across processors counts once
    energy_here += 0.5*spring_energy(k,stretch,stored_loads(hist),bending_factor)
                   *((i1 < nlocal) + (i2 < nlocal));
  }
  return energy_here;
}

/* ---------------------------------------------------------------------- */

double BondGranBrittle::equilibrium_distance(int)
{
  // each bond keeps its own rest length (its length when first evaluated)
  return 0.0;
}

/* ----------------------------------------------------------------------
   restart: a negative format number first (an older file has a positive
   Young's modulus there), then the coefficients and the conventions
------------------------------------------------------------------------- */

void BondGranBrittle::write_restart(FILE *fp)
{
  const double format = -RESTART_FORMAT;
  const int n = atom->nbondtypes;
  fwrite(&format,sizeof(double),1,fp);
  fwrite(&youngs[1],sizeof(double),n,fp);
  fwrite(&poisson[1],sizeof(double),n,fp);
  fwrite(&cohesion[1],sizeof(double),n,fp);
  fwrite(&tan_friction[1],sizeof(double),n,fp);
  fwrite(&radius_multiplier[1],sizeof(double),n,fp);
  fwrite(&damping[1],sizeof(double),n,fp);
  fwrite(&stiffness_ratio[1],sizeof(double),n,fp);
  fwrite(&bending_factor,sizeof(double),1,fp);
  fwrite(&dt_safety,sizeof(double),1,fp);
  fwrite(&bond_radius,sizeof(int),1,fp);
  fwrite(&lever_arm,sizeof(int),1,fp);
  fwrite(&contact_delay,sizeof(int),1,fp);
  fwrite(&breaking_step,sizeof(int),1,fp);
}

void BondGranBrittle::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  double *arrays[7] = {youngs,poisson,cohesion,tan_friction,radius_multiplier,damping,
                       stiffness_ratio};
  double format = 0.0;
  if (comm->me == 0) {
    size_t got = fread(&format,sizeof(double),1,fp);
    if (got == 1 && format == -RESTART_FORMAT) {
      for (int a = 0; a < 7; a++) got += fread(&arrays[a][1],sizeof(double),n,fp);
      got += fread(&bending_factor,sizeof(double),1,fp);
      got += fread(&dt_safety,sizeof(double),1,fp);
      got += fread(&bond_radius,sizeof(int),1,fp);
      got += fread(&lever_arm,sizeof(int),1,fp);
      got += fread(&contact_delay,sizeof(int),1,fp);
      got += fread(&breaking_step,sizeof(int),1,fp);
      if (got != (size_t) (7*n + 7)) error->one(FLERR,"Bond gran/brittle: truncated restart file");
    }
  }
  MPI_Bcast(&format,1,MPI_DOUBLE,0,world);
  require_restart_format(error,format,"bond style gran/brittle settings");
  for (int a = 0; a < 7; a++) MPI_Bcast(&arrays[a][1],n,MPI_DOUBLE,0,world);
  MPI_Bcast(&bending_factor,1,MPI_DOUBLE,0,world);
  MPI_Bcast(&dt_safety,1,MPI_DOUBLE,0,world);
  MPI_Bcast(&bond_radius,1,MPI_INT,0,world);
  MPI_Bcast(&lever_arm,1,MPI_INT,0,world);
  MPI_Bcast(&contact_delay,1,MPI_INT,0,world);
  MPI_Bcast(&breaking_step,1,MPI_INT,0,world);
  for (int i = 1; i <= n; i++) setflag[i] = 1;
}

/* ----------------------------------------------------------------------
   normal-spring energy and central force of the bond between i and j
------------------------------------------------------------------------- */

double BondGranBrittle::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (i >= atom->nlocal) return 0.0;
  store_to_atoms();
  const double *hist = atom->bond_hist[i][partner_slot(i,atom->tag[j])];
  if (hist[STATE] != INTACT) return 0.0;
  const double length = sqrt(rsq);
  const BondSprings k = springs(type,i,j,hist[LENGTH0]);
  const double stretch = length - hist[LENGTH0];
  if (length > 0.0) fforce = -k.normal*stretch/length;
  return 0.5*k.normal*stretch*stretch;
}
