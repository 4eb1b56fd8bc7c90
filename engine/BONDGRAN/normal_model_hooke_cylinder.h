/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   pair_style gran model hooke/cylinder tangential history

   Linear contact between two spheres as stiff as an elastic cylinder that
   joins their centres, of diameter and length r_i + r_j:
     k_n = pi R^2 / (r_i/E_i + r_j/E_j),  k_t = pi R^2 / (r_i/G_i + r_j/G_j),
   R = (r_i + r_j)/2, G = E/(2(1 + nu)), from the per-type youngsModulus and
   poissonsRatio (for one material k_n = pi E (r_i + r_j)/4).  This is
   ESyS-Particle's frictional interaction with its stiffness scaled from a
   Young's modulus (RotFrictionPrms from E and nu), the contact of broken
   bonds in the paper's engine: a broken pair touches about as stiffly as
   its bond did.  Normal and tangential dashpots follow from the
   coefficient of restitution as in model hooke/stiffness (ESyS damps
   through a global viscosity instead: restitution 1 leaves them out);
   friction comes from the tangential model.  For particle pairs only.  At
   a run's setup every contact hands its springs to the time-step guard of
   bond style gran/brittle.
------------------------------------------------------------------------- */

#ifdef NORMAL_MODEL
NORMAL_MODEL(HOOKE_CYLINDER,hooke/cylinder,13)
#else
#ifndef NORMAL_MODEL_HOOKE_CYLINDER_H_
#define NORMAL_MODEL_HOOKE_CYLINDER_H_
#include "contact_models.h"
#include <cmath>
#include "error.h"
#include "force.h"
#include "global_properties.h"
#include "math_const.h"
#include "normal_model_base.h"
#include "bond_gran_brittle.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class NormalModel<HOOKE_CYLINDER> : public NormalModelBase
  {
  public:
    NormalModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      NormalModelBase(lmp, hsetup, c),
      youngs(NULL),
      poisson(NULL),
      coeffRestLog(NULL),
      tangential_damping(true),
      cmb(c)
    {
    }

    void registerSettings(Settings & settings)
    {
      settings.registerOnOff("tangential_damping", tangential_damping, true);
    }

    inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

    void connectToProperties(PropertyRegistry & registry)
    {
      if (cmb->is_wall())
        error->all(FLERR,"model hooke/cylinder is for particle pairs only, not walls");
      registry.registerProperty("youngsModulus", &MODEL_PARAMS::createYoungsModulus);
      registry.registerProperty("poissonsRatio", &MODEL_PARAMS::createPoissonsRatio);
      registry.registerProperty("coeffRestLog", &MODEL_PARAMS::createCoeffRestLog);
      registry.connect("youngsModulus", youngs, "model hooke/cylinder");
      registry.connect("poissonsRatio", poisson, "model hooke/cylinder");
      registry.connect("coeffRestLog", coeffRestLog, "model hooke/cylinder");
      if (force->cg_active())
        error->cg(FLERR,"model hooke/cylinder");
    }

    inline double stressStrainExponent() { return 1.; }

    inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.contact_flags)
        *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
      const int itype = sidata.itype, jtype = sidata.jtype;
      const double radi = sidata.radi, radj = sidata.radj;

      // the cylinder's halves, of lengths r_i and r_j, in series
      const double mean_radius = 0.5*(radi + radj);
      const double area = MathConst::MY_PI*mean_radius*mean_radius;
      const double shear_i = youngs[itype]/(2.0*(1.0 + poisson[itype]));
      const double shear_j = youngs[jtype]/(2.0*(1.0 + poisson[jtype]));
      const double kn = area/(radi/youngs[itype] + radj/youngs[jtype]) / force->nktv2p;
      const double kt = area/(radi/shear_i + radj/shear_j) / force->nktv2p;

      // critical damping times the restitution's fraction of it
      const double log_e = coeffRestLog[itype][jtype];
      const double gamman = sqrt(4.*sidata.meff*kn*log_e*log_e/(log_e*log_e + M_PI*M_PI));
      const double gammat = tangential_damping ? gamman : 0.0;

      const double Fn = kn*sidata.deltan - gamman*sidata.vn;
      sidata.Fn = Fn;
      sidata.kn = kn;
      sidata.kt = kt;
      sidata.gamman = gamman;
      sidata.gammat = gammat;

      i_forces.delta_F[0] += Fn*sidata.en[0];
      i_forces.delta_F[1] += Fn*sidata.en[1];
      i_forces.delta_F[2] += Fn*sidata.en[2];
      j_forces.delta_F[0] -= Fn*sidata.en[0];
      j_forces.delta_F[1] -= Fn*sidata.en[1];
      j_forces.delta_F[2] -= Fn*sidata.en[2];

      // the tangential spring turns each particle at its contact radius
      if (update->setupflag) {
        BondGranBrittle *guard = dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
        if (guard) {
          guard->add_contact_stiffness(sidata.i,kn,kt*sidata.cri*sidata.cri);
          guard->add_contact_stiffness(sidata.j,kn,kt*sidata.crj*sidata.crj);
        }
      }
    }

    void surfacesClose(SurfacesCloseData & scdata, ForceData &, ForceData &)
    {
      if (scdata.contact_flags)
        *scdata.contact_flags |= CONTACT_NORMAL_MODEL;
    }

    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

  protected:
    double * youngs;
    double * poisson;
    double ** coeffRestLog;
    bool tangential_damping;
    ContactModelBase * cmb;
  };
}
}
#endif // NORMAL_MODEL_HOOKE_CYLINDER_H_
#endif
