/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.

   fix wall/gran model hooke/platen tangential history ... [reference_radius R]

   A particle's contact with a wall (a platen) as ESyS-Particle's elastic
   wall (NRotElasticWallPrms, Model/EWallInteraction.hpp): a linear normal
   spring proportional to the particle's radius,
     k_n = pi r K_n,  and a tangential spring k_t = pi r K_t,
   with the moduli K_n, K_t of the per-type-pair properties platenModulus
   and platenShearModulus (pressure units).  ESyS' wall has no tangential
   part: K_t = 0 (or a friction coefficient of 0) leaves it out; a K_t above
   0 with friction makes a frictional platen for laboratory comparisons.
   With a reference_radius R above 0 every particle meets the springs of a
   particle of radius R instead (a uniform platen).
   No dashpots.  At a run's setup each contact is checked against the
   time-step guard of bond style gran/brittle.  For walls only.
------------------------------------------------------------------------- */

#ifdef NORMAL_MODEL
NORMAL_MODEL(HOOKE_PLATEN,hooke/platen,14)
#else
#ifndef NORMAL_MODEL_HOOKE_PLATEN_H_
#define NORMAL_MODEL_HOOKE_PLATEN_H_
#include "contact_models.h"
#include "bond_gran_brittle.h"
#include "error.h"
#include "force.h"
#include "global_properties.h"
#include "math_const.h"
#include "normal_model_base.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels
{
  inline MatrixProperty *createPlatenModulus(PropertyRegistry &registry, const char *caller,
                                             bool sanity_checks)
  {
    return MODEL_PARAMS::createPerTypePairProperty(registry,"platenModulus",caller,
                                                   sanity_checks,0.0);
  }

  inline MatrixProperty *createPlatenShearModulus(PropertyRegistry &registry, const char *caller,
                                                  bool sanity_checks)
  {
    return MODEL_PARAMS::createPerTypePairProperty(registry,"platenShearModulus",caller,
                                                   sanity_checks,0.0);
  }

  template<>
  class NormalModel<HOOKE_PLATEN> : public NormalModelBase
  {
  public:
    NormalModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      NormalModelBase(lmp, hsetup, c),
      normal_modulus(NULL),
      shear_modulus(NULL),
      reference_radius(0.0),
      cmb(c)
    {
    }

    void registerSettings(Settings & settings)
    {
      settings.registerDoubleSetting("reference_radius", reference_radius, 0.0);
    }

    inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

    void connectToProperties(PropertyRegistry & registry)
    {
      if (!cmb->is_wall())
        error->all(FLERR,"model hooke/platen is for walls only, not particle pairs");
      registry.registerProperty("platenModulus", &createPlatenModulus);
      registry.registerProperty("platenShearModulus", &createPlatenShearModulus);
      registry.connect("platenModulus", normal_modulus, "model hooke/platen");
      registry.connect("platenShearModulus", shear_modulus, "model hooke/platen");
      if (reference_radius < 0.0)
        error->all(FLERR,"model hooke/platen: reference_radius must be >= 0 (0: each particle's own)");
      if (force->cg_active())
        error->cg(FLERR,"model hooke/platen");
    }

    inline double stressStrainExponent() { return 1.; }

    inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.contact_flags)
        *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
      const int itype = sidata.itype, jtype = sidata.jtype;
      const double radius = reference_radius > 0.0 ? reference_radius : sidata.radi;
      const double scale = MathConst::MY_PI*radius/force->nktv2p;
      const double kn = scale*normal_modulus[itype][jtype];
      const double kt = scale*shear_modulus[itype][jtype];

      const double Fn = kn*sidata.deltan;
      sidata.Fn = Fn;
      sidata.kn = kn;
      sidata.kt = kt;
      sidata.gamman = 0.0;
      sidata.gammat = 0.0;

      i_forces.delta_F[0] += Fn*sidata.en[0];
      i_forces.delta_F[1] += Fn*sidata.en[1];
      i_forces.delta_F[2] += Fn*sidata.en[2];
      j_forces.delta_F[0] -= Fn*sidata.en[0];
      j_forces.delta_F[1] -= Fn*sidata.en[1];
      j_forces.delta_F[2] -= Fn*sidata.en[2];

      // the tangential spring turns the particle at its contact radius
      if (update->setupflag) {
        const BondGranBrittle *guard =
          dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
        if (guard) guard->check_wall_contact(sidata.i,kn,kt*sidata.cri*sidata.cri);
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
    double ** normal_modulus;
    double ** shear_modulus;
    double reference_radius;  // 0: each particle's own radius
    ContactModelBase * cmb;
  };
}
}
#endif // NORMAL_MODEL_HOOKE_PLATEN_H_
#endif
