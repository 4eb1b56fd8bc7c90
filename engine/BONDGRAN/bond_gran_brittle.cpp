/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include <math.h>
#include <stdlib.h>
#include <string.h>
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
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace BondGran;
using MathConst::MY_PI;

static const char REBUILD_FIX_ID[] = "failcast_bond_rebuild";
static const double NO_BOND_LIMIT = 1.0e300;
static const double PRINTED_ROUNDING = 1.0e-12;

/* What the force loop needs of one bond that does not change while the bond
   lives: its springs, dashpots and strength factors.  Worked out once per
   bond-list entry (see bond_terms) instead of at every step, which saves the
   loop a dozen divisions and square roots per bond. */
struct BondGranBrittle::BondTerms {
  double k_normal, k_shear, k_twist, k_bend;
  double per_area, radius_per_inertia, radius_per_polar;  // sigma, tau from forces
  double tensile_strength;                                 // c_b / tan_phi_b
  double damp_normal, damp_shear, damp_twist, damp_bend;   // dashpot coefficients
};

namespace {

/* A vector stored perpendicular to the bond axis (shear force, bending
   moment) follows the pair: spin it with the pair's mean rotation about the
   axis, then drop what now points along the new axis, keeping its length. */
inline void carry_into_frame(double *vec, const double *axis, double spin_angle)
{
  const double length_sq = MathExtra::dot3(vec,vec);
  if (length_sq == 0.0) return;
  double turned[3];
  MathExtra::cross3(axis,vec,turned);
  for (int k = 0; k < 3; k++) vec[k] += spin_angle*turned[k];
  const double along = MathExtra::dot3(vec,axis);
  for (int k = 0; k < 3; k++) vec[k] -= along*axis[k];
  const double new_length_sq = MathExtra::dot3(vec,vec);
  if (new_length_sq > 0.0) {
    const double scale = sqrt(length_sq/new_length_sq);
    for (int k = 0; k < 3; k++) vec[k] *= scale;
  }
}

/* Cross-section and spring constants of one bond. */
struct BondSprings {
  double radius, area, inertia, polar;  // R, A = pi R^2, I = pi R^4/4, J = 2I
  double normal, shear, twist, bend;    // k_n, k_s, k_t, k_b

  BondSprings(double youngs, double poisson, double multiplier,
              double ri, double rj, double length0)
  {
    radius = multiplier*0.5*(ri + rj);
    area = MY_PI*radius*radius;
    inertia = 0.25*MY_PI*radius*radius*radius*radius;
    polar = 2.0*inertia;
    const double shear_modulus = youngs/(2.0*(1.0 + poisson));
    normal = youngs*area/length0;
    shear = shear_modulus*area/length0;
    twist = shear_modulus*polar/length0;
    bend = youngs*inertia/length0;
  }
};

/* Elastic energy of one bond: its four springs, the bending one as applied. */
inline double spring_energy(const BondSprings &k, double stretch, const double *hist,
                            double bending_factor)
{
  const double *shear = &hist[BondGran::SHEAR], *bend = &hist[BondGran::BEND];
  const double twist = hist[BondGran::TWIST];
  return 0.5*k.normal*stretch*stretch + 0.5*MathExtra::dot3(shear,shear)/k.shear
         + 0.5*twist*twist/k.twist + 0.5*bending_factor*MathExtra::dot3(bend,bend)/k.bend;
}

using BondTerms = BondGranBrittle::BondTerms;

/* Relative motion of a bonded pair, b against a, in the bond's frame. */
struct PairMotion {
  double axis[3];            // unit vector from a to b
  double length;             // centre distance
  double lever_a, lever_b;   // distances from the centres to where the shear force acts
  double slip_n, slip_t[3];  // velocity of b's shear-force point relative to a's: along, across the axis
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

/* The axis, and the velocities of b's shear-force point and spin relative
   to a's, split along and across the axis.  False when the centres coincide. */
inline bool relative_motion(double **x, double **v, double **omega, const double *radius,
                            int a, int b, bool lever_midpoint, PairMotion &m)
{
  MathExtra::sub3(x[b],x[a],m.axis);
  m.length = sqrt(MathExtra::dot3(m.axis,m.axis));
  if (m.length <= 0.0) return false;
  const double inverse_length = 1.0/m.length;
  for (int c = 0; c < 3; c++) m.axis[c] *= inverse_length;

  m.lever_a = lever_midpoint ? 0.5*m.length : radius[a];
  m.lever_b = lever_midpoint ? 0.5*m.length : radius[b];
  double spin_a[3], spin_b[3];
  MathExtra::cross3(omega[a],m.axis,spin_a);
  MathExtra::cross3(omega[b],m.axis,spin_b);
  double slip[3], rel_spin[3];
  for (int c = 0; c < 3; c++) {
    slip[c] = (v[b][c] - m.lever_b*spin_b[c]) - (v[a][c] + m.lever_a*spin_a[c]);
    rel_spin[c] = omega[b][c] - omega[a][c];
  }
  m.slip_n = MathExtra::dot3(slip,m.axis);
  m.spin_n = MathExtra::dot3(rel_spin,m.axis);
  for (int c = 0; c < 3; c++) {
    m.slip_t[c] = slip[c] - m.slip_n*m.axis[c];
    m.spin_t[c] = rel_spin[c] - m.spin_n*m.axis[c];
  }
  double mean_spin[3];
  for (int c = 0; c < 3; c++) mean_spin[c] = 0.5*(omega[a][c] + omega[b][c]);
  m.pair_spin = MathExtra::dot3(mean_spin,m.axis);
  return true;
}

/* Springs: carry the stored shear force and bending moment along with the
   pair's rotation, add this step's increments, return the elastic loads. */
inline void elastic_forces(double *hist, const PairMotion &m, const BondTerms &k, double dt,
                           double bending_factor, BondLoads &elastic)
{
  double *shear = &hist[SHEAR], *bend = &hist[BEND];
  const double pair_spin = m.pair_spin*dt;
  carry_into_frame(shear,m.axis,pair_spin);
  carry_into_frame(bend,m.axis,pair_spin);
  for (int c = 0; c < 3; c++) {
    shear[c] -= k.k_shear*m.slip_t[c]*dt;
    bend[c] -= k.k_bend*m.spin_t[c]*dt;
  }
  hist[TWIST] -= k.k_twist*m.spin_n*dt;

  elastic.normal = -k.k_normal*(m.length - hist[LENGTH0]);  // a stretched bond pulls b back
  for (int c = 0; c < 3; c++) {
    elastic.shear[c] = shear[c];
    elastic.bend[c] = bending_factor*bend[c];
  }
  elastic.twist = hist[TWIST];
}

/* Mohr-Coulomb test on the bond's cross-section: sigma from the normal
   force and the applied bending moment (tension positive), tau from the
   shear force and the twisting moment. */
inline bool breaks(const double *hist, const BondLoads &elastic, const BondTerms &k,
                   double bending_factor, double cohesion, double tan_friction)
{
  const double normal_force = -elastic.normal;  // tension positive
  const double bend_applied = bending_factor*sqrt(MathExtra::dot3(&hist[BEND],&hist[BEND]));
  const double sigma = normal_force*k.per_area + bend_applied*k.radius_per_inertia;
  const double tau = sqrt(MathExtra::dot3(&hist[SHEAR],&hist[SHEAR]))*k.per_area
                     + fabs(hist[TWIST])*k.radius_per_polar;
  return sigma >= k.tensile_strength || tau >= cohesion - sigma*tan_friction;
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

/* Add the loads to the local ends: b gets the force and the moment, a the
   opposite, and the shear force turns each particle at its lever arm. */
inline void apply_loads(double **f, double **torque, int nlocal, int a, int b,
                        const PairMotion &m, const BondLoads &elastic, const BondLoads &damping)
{
  double force_b[3], moment_b[3], shear_b[3];
  for (int c = 0; c < 3; c++) {
    shear_b[c] = elastic.shear[c] + damping.shear[c];
    force_b[c] = (elastic.normal + damping.normal)*m.axis[c] + shear_b[c];
    moment_b[c] = (elastic.twist + damping.twist)*m.axis[c] + elastic.bend[c] + damping.bend[c];
  }
  double arm_torque[3];
  MathExtra::cross3(m.axis,shear_b,arm_torque);
  if (a < nlocal) {
    for (int c = 0; c < 3; c++) {
      f[a][c] -= force_b[c];
      torque[a][c] += -m.lever_a*arm_torque[c] - moment_b[c];
    }
  }
  if (b < nlocal) {
    for (int c = 0; c < 3; c++) {
      f[b][c] += force_b[c];
      torque[b][c] += -m.lever_b*arm_torque[c] + moment_b[c];
    }
  }
}

}  // namespace

/* ---------------------------------------------------------------------- */

BondGranBrittle::BondGranBrittle(LAMMPS *lmp) : Bond(lmp)
{
  youngs = poisson = cohesion = tan_friction = radius_multiplier = damping = NULL;
  bending_factor = 0.5;
  lever_midpoint = 0;
  dt_safety = 1.0;
  contact_delay = 1;
  dt_critical = NO_BOND_LIMIT;
  check_pending = true;
  rebuild_fix = NULL;
  terms_build = -1;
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
  for (int i = 1; i <= n; i++) setflag[i] = 0;
}

/* ---------------------------------------------------------------------- */

void BondGranBrittle::settings(int narg, char **arg)
{
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (iarg+1 >= narg)
      error->all(FLERR,"Illegal bond_style gran/brittle command: keyword without value");
    if (strcmp(arg[iarg],"bending_factor") == 0) {
      bending_factor = force->numeric(FLERR,arg[iarg+1]);
      if (bending_factor <= 0.0)
        error->all(FLERR,"bond_style gran/brittle: bending_factor must be > 0");
    } else if (strcmp(arg[iarg],"lever_arm") == 0) {
      if (strcmp(arg[iarg+1],"radius") == 0) lever_midpoint = 0;
      else if (strcmp(arg[iarg+1],"midpoint") == 0) lever_midpoint = 1;
      else error->all(FLERR,"bond_style gran/brittle: lever_arm must be radius or midpoint");
    } else if (strcmp(arg[iarg],"dt_safety") == 0) {
      dt_safety = force->numeric(FLERR,arg[iarg+1]);
      if (dt_safety <= 0.0)
        error->all(FLERR,"bond_style gran/brittle: dt_safety must be > 0");
    } else if (strcmp(arg[iarg],"contact_delay") == 0) {
      contact_delay = force->inumeric(FLERR,arg[iarg+1]);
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
               "'T E_b nu_b c_b tan_phi_b [radius_multiplier L] [damping B]'");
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
  for (int iarg = 5; iarg < narg; iarg += 2) {
    if (strcmp(arg[iarg],"radius_multiplier") == 0)
      multiplier = positive_value(error,force,"radius_multiplier",arg[iarg+1],false);
    else if (strcmp(arg[iarg],"damping") == 0)
      beta = positive_value(error,force,"damping",arg[iarg+1],true);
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
    setflag[i] = 1;
  }
  terms_build = -1;
}

/* ---------------------------------------------------------------------- */

void BondGranBrittle::init_style()
{
  if (atom->bond_hist == NULL || !atom->radius_flag || !atom->omega_flag || !atom->rmass_flag)
    error->all(FLERR,"Bond style gran/brittle requires atom style hybrid granular bond/gran");
  if (force->newton_bond)
    error->all(FLERR,"Bond style gran/brittle requires newton_bond off (use 'newton off')");
  if (!comm->ghost_velocity)
    error->all(FLERR,"Bond style gran/brittle requires ghost velocities "
               "('communicate single vel yes')");

  if (modify->find_fix(REBUILD_FIX_ID) < 0) {
    char *fixarg[3];
    fixarg[0] = (char *) REBUILD_FIX_ID;
    fixarg[1] = (char *) "all";
    fixarg[2] = (char *) "bond/gran/rebuild";
    modify->add_fix(3,fixarg);
  }
  rebuild_fix = modify->fix[modify->find_fix(REBUILD_FIX_ID)];
  check_pending = true;
  terms_build = -1;
}

/* ----------------------------------------------------------------------
   constant terms of the bond between a and b, of the given type and rest
   length
------------------------------------------------------------------------- */

BondGranBrittle::BondTerms BondGranBrittle::bond_terms(int type, int a, int b,
                                                       double length0) const
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const BondSprings k(youngs[type],poisson[type],radius_multiplier[type],
                      radius[a],radius[b],length0);
  BondTerms terms;
  terms.k_normal = k.normal;
  terms.k_shear = k.shear;
  terms.k_twist = k.twist;
  terms.k_bend = k.bend;
  terms.per_area = 1.0/k.area;
  terms.radius_per_inertia = k.radius/k.inertia;
  terms.radius_per_polar = k.radius/k.polar;
  terms.tensile_strength = cohesion[type]/tan_friction[type];
  // a fraction of critical damping of the pair's reduced mass and inertia
  const double beta = damping[type];
  const double mass = rmass[a]*rmass[b]/(rmass[a] + rmass[b]);
  const double inertia_a = 0.4*rmass[a]*radius[a]*radius[a];
  const double inertia_b = 0.4*rmass[b]*radius[b]*radius[b];
  const double inertia = inertia_a*inertia_b/(inertia_a + inertia_b);
  terms.damp_normal = 2.0*beta*sqrt(mass*k.normal);
  terms.damp_shear = 2.0*beta*sqrt(mass*k.shear);
  terms.damp_twist = 2.0*beta*sqrt(inertia*k.twist);
  terms.damp_bend = 2.0*beta*sqrt(inertia*bending_factor*k.bend);
  return terms;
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
   twisting and the shear spring acting at the lever arm)
------------------------------------------------------------------------- */

void BondGranBrittle::check_time_step()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  double **x = atom->x;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;

  double *k_translation, *k_rotation;
  memory->create(k_translation,nall,"bond:k_translation");
  memory->create(k_rotation,nall,"bond:k_rotation");
  for (int i = 0; i < nall; i++) k_translation[i] = k_rotation[i] = 0.0;

  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    const double *hist = atom->bond_hist[i1][bondlist[n][3]];
    if (is_broken(hist)) continue;
    double d[3] = {x[i2][0]-x[i1][0], x[i2][1]-x[i1][1], x[i2][2]-x[i1][2]};
    const double length = sqrt(MathExtra::dot3(d,d));
    const double length0 = hist[STATE] == UNSET ? length : hist[LENGTH0];
    BondSprings k(youngs[type],poisson[type],radius_multiplier[type],
                  radius[i1],radius[i2],length0);
    const int ends[2] = {i1,i2};
    for (int e = 0; e < 2; e++) {
      const int i = ends[e];
      if (i >= nlocal) continue;
      const double lever = lever_midpoint ? 0.5*length : radius[i];
      k_translation[i] += k.normal;
      k_rotation[i] += bending_factor*k.bend + k.twist + k.shear*lever*lever;
    }
  }

  double dt_local = NO_BOND_LIMIT;
  for (int i = 0; i < nlocal; i++) {
    if (k_translation[i] <= 0.0) continue;
    const double inertia = 0.4*rmass[i]*radius[i]*radius[i];
    dt_local = fmin(dt_local,sqrt(rmass[i]/k_translation[i]));
    dt_local = fmin(dt_local,sqrt(inertia/k_rotation[i]));
  }
  memory->destroy(k_translation);
  memory->destroy(k_rotation);
  MPI_Allreduce(&dt_local,&dt_critical,1,MPI_DOUBLE,MPI_MIN,world);

  // a deck sets its time step from this estimate as printed text: a time step
  // of exactly the safe limit may come back larger in its last digits
  if (update->dt > dt_safety*dt_critical*(1.0 + PRINTED_ROUNDING)) {
    char msg[512];
    snprintf(msg,sizeof(msg),"Time step exceeds the safe fraction of the bond network's "
             "critical time step: dt = %g s > dt_safety %g x critical %g s; lower the time step",
             update->dt,dt_safety,dt_critical);
    error->all(FLERR,msg);
  }
}

/* ---------------------------------------------------------------------- */

void BondGranBrittle::compute(int eflag, int vflag)
{
  if (eflag || vflag) ev_setup(eflag,vflag);
  else evflag = 0;

  if (check_pending) {
    check_time_step();
    check_pending = false;
  }

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **f = atom->f, **torque = atom->torque;
  double *radius = atom->radius;
  int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  // a run's setup evaluates forces at a step already integrated: it must not
  // add a second increment to the springs (as LIGGGHTS' contact history)
  const double dt = update->setupflag ? 0.0 : update->dt;

  // a new bond list (or new coefficients) needs new constant terms
  if (terms_build != neighbor->ncalls || (int) terms.size() != nbondlist) {
    terms.resize(nbondlist);
    terms_ready.assign(nbondlist,0);
    terms_build = neighbor->ncalls;
  }

  int nbroken_local = 0;

  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    const int slot1 = bondlist[n][3];
    if (is_broken(atom->bond_hist[i1][slot1])) continue;

    // Evaluate every bond from its lower-tag end so that the two processors
    // holding a bond across their boundary compute bit-identical histories.
    const int a = tag[i1] < tag[i2] ? i1 : i2;
    const int b = a == i1 ? i2 : i1;

    PairMotion motion;
    if (!relative_motion(x,v,omega,radius,a,b,lever_midpoint,motion))
      error->one(FLERR,"Bond gran/brittle: bonded particles at one position");
    int slot2;
    double *twin;
    double *hist = current_copy(n,a,motion.length,slot2,twin);
    if (!terms_ready[n]) {
      terms[n] = bond_terms(type,a,b,hist[LENGTH0]);
      terms_ready[n] = 1;
    }
    const BondTerms &k = terms[n];

    BondLoads elastic;
    elastic_forces(hist,motion,k,dt,bending_factor,elastic);
    if (breaks(hist,elastic,k,bending_factor,cohesion[type],tan_friction[type])) {
      break_bond(hist,i1,slot1,i2,slot2,twin);
      // count each bond once: a bond across processors is listed on both
      if (i2 < nlocal || i1 == a) nbroken_local++;
      continue;
    }
    BondLoads damping;
    damping_forces(motion,k,damping);
    apply_loads(f,torque,nlocal,a,b,motion,elastic,damping);
    if (evflag)
      tally_energy_and_virial(a,b,type,motion.length,motion.axis,hist,elastic.normal);
  }

  // a broken pair joins the contact model at a neighbor build at most
  // contact_delay steps later; breaks meanwhile wait for the same build
  int nbroken_step = nbroken_local;
  if (comm->nprocs > 1)
    MPI_Allreduce(&nbroken_local,&nbroken_step,1,MPI_INT,MPI_SUM,world);
  if (nbroken_step > 0 && rebuild_fix->next_reneighbor <= update->ntimestep)
    rebuild_fix->next_reneighbor = update->ntimestep + contact_delay;
}

/* ----------------------------------------------------------------------
   the history copy kept current for bond-list entry n (the lower-tag
   atom's when both atoms are here, see current_history), set up at the
   bond's first evaluation; slot2 is the bond's slot in i2's list and twin
   i2's copy, when i2 is local (else -1 and NULL)
------------------------------------------------------------------------- */

double *BondGranBrittle::current_copy(int n, int a, double length, int &slot2, double *&twin)
{
  int **bondlist = neighbor->bondlist;
  const int i1 = bondlist[n][0], i2 = bondlist[n][1], slot1 = bondlist[n][3];
  double ***bond_hist = atom->bond_hist;
  double *own = bond_hist[i1][slot1];
  const bool partner_local = i2 < atom->nlocal;

  slot2 = -1;
  if (partner_local) {
    const double known = own[a == i1 ? SLOT_HIGHER : SLOT_LOWER];
    slot2 = (own[STATE] == UNSET || known < 0) ? partner_slot(i2,atom->tag[i1]) : (int) known;
  }
  double *hist = (a == i1 || !partner_local) ? own : bond_hist[i2][slot2];
  twin = partner_local ? (hist == own ? bond_hist[i2][slot2] : own) : NULL;

  if (hist[STATE] == UNSET || (partner_local && hist[a == i1 ? SLOT_HIGHER : SLOT_LOWER] < 0)) {
    if (hist[STATE] == UNSET) {
      for (int k = 0; k < NHISTORY; k++) hist[k] = 0.0;
      hist[STATE] = INTACT;
      hist[LENGTH0] = length;
    }
    hist[a == i1 ? SLOT_LOWER : SLOT_HIGHER] = slot1;
    hist[a == i1 ? SLOT_HIGHER : SLOT_LOWER] = slot2;
    if (twin) memcpy(twin,hist,sizeof(double)*NHISTORY);
  }
  return hist;
}

/* ----------------------------------------------------------------------
   a broken bond: no more loads, out of the bond list at the next build
   (type 0, so its atoms may drift apart beyond the ghost cut-off) and out
   of write_data; the rest length and the slots stay
------------------------------------------------------------------------- */

void BondGranBrittle::break_bond(double *hist, int i1, int slot1, int i2, int slot2,
                                 double *twin) const
{
  for (int c = SHEAR; c <= BEND+2; c++) hist[c] = 0.0;
  hist[STATE] = BROKEN;
  hist[BROKEN_AT] = (double) update->ntimestep;
  atom->bond_type[i1][slot1] = 0;
  if (twin) {
    memcpy(twin,hist,sizeof(double)*NHISTORY);
    atom->bond_type[i2][slot2] = 0;
  }
}

/* ----------------------------------------------------------------------
   the bond's elastic energy and its normal force's virial
------------------------------------------------------------------------- */

void BondGranBrittle::tally_energy_and_virial(int a, int b, int type, double length,
                                              const double *axis, const double *hist,
                                              double normal_on_b)
{
  double *radius = atom->radius;
  const BondSprings springs(youngs[type],poisson[type],radius_multiplier[type],
                            radius[a],radius[b],hist[LENGTH0]);
  const double ebond = spring_energy(springs,length - hist[LENGTH0],hist,bending_factor);
  const double fbond = normal_on_b/length;
  ev_tally(a,b,atom->nlocal,0,ebond,fbond,-axis[0]*length,-axis[1]*length,-axis[2]*length);
}

/* ----------------------------------------------------------------------
   elastic energy of this processor's share of the intact bonds, from the
   current positions and histories (computed on demand: outputs need it
   rarely, the force loop every step)
------------------------------------------------------------------------- */

double BondGranBrittle::elastic_energy() const
{
  double **x = atom->x;
  double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  double energy = 0.0;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    const double *hist = current_history(atom,i1,bondlist[n][3]);
    if (hist[STATE] != INTACT) continue;
    const double d[3] = {x[i2][0]-x[i1][0], x[i2][1]-x[i1][1], x[i2][2]-x[i1][2]};
    const BondSprings k(youngs[type],poisson[type],radius_multiplier[type],
                        radius[i1],radius[i2],hist[LENGTH0]);
    const double stretch = sqrt(MathExtra::dot3(d,d)) - hist[LENGTH0];
    // half to each end this processor owns, so a bond across processors counts once
    energy += 0.5*spring_energy(k,stretch,hist,bending_factor)*((i1 < nlocal) + (i2 < nlocal));
  }
  return energy;
}

/* ---------------------------------------------------------------------- */

double BondGranBrittle::equilibrium_distance(int)
{
  // each bond keeps its own rest length (its length when first evaluated)
  return 0.0;
}

void BondGranBrittle::write_restart(FILE *fp)
{
  const int n = atom->nbondtypes;
  fwrite(&youngs[1],sizeof(double),n,fp);
  fwrite(&poisson[1],sizeof(double),n,fp);
  fwrite(&cohesion[1],sizeof(double),n,fp);
  fwrite(&tan_friction[1],sizeof(double),n,fp);
  fwrite(&radius_multiplier[1],sizeof(double),n,fp);
  fwrite(&damping[1],sizeof(double),n,fp);
  fwrite(&bending_factor,sizeof(double),1,fp);
  fwrite(&dt_safety,sizeof(double),1,fp);
  fwrite(&lever_midpoint,sizeof(int),1,fp);
  fwrite(&contact_delay,sizeof(int),1,fp);
}

void BondGranBrittle::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  double *arrays[6] = {youngs,poisson,cohesion,tan_friction,radius_multiplier,damping};
  if (comm->me == 0) {
    size_t got = 0;
    for (int a = 0; a < 6; a++) got += fread(&arrays[a][1],sizeof(double),n,fp);
    got += fread(&bending_factor,sizeof(double),1,fp);
    got += fread(&dt_safety,sizeof(double),1,fp);
    got += fread(&lever_midpoint,sizeof(int),1,fp);
    got += fread(&contact_delay,sizeof(int),1,fp);
    if (got != (size_t) (6*n + 4)) error->one(FLERR,"Bond gran/brittle: truncated restart file");
  }
  for (int a = 0; a < 6; a++) MPI_Bcast(&arrays[a][1],n,MPI_DOUBLE,0,world);
  MPI_Bcast(&bending_factor,1,MPI_DOUBLE,0,world);
  MPI_Bcast(&dt_safety,1,MPI_DOUBLE,0,world);
  MPI_Bcast(&lever_midpoint,1,MPI_INT,0,world);
  MPI_Bcast(&contact_delay,1,MPI_INT,0,world);
  for (int i = 1; i <= n; i++) setflag[i] = 1;
}

/* ----------------------------------------------------------------------
   normal-spring energy and central force of the bond between i and j
------------------------------------------------------------------------- */

double BondGranBrittle::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (i >= atom->nlocal) return 0.0;
  const double *hist = atom->bond_hist[i][partner_slot(i,atom->tag[j])];
  if (hist[STATE] != INTACT) return 0.0;
  const double length = sqrt(rsq);
  const BondSprings k(youngs[type],poisson[type],radius_multiplier[type],
                      atom->radius[i],atom->radius[j],hist[LENGTH0]);
  const double stretch = length - hist[LENGTH0];
  if (length > 0.0) fforce = -k.normal*stretch/length;
  return 0.5*k.normal*stretch*stretch;
}
