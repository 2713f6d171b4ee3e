/* ----------------------------------------------------------------------
   Add-on tangential model `tangential mindlin/nonlinear` (ID 5) for
   LIGGGHTS 3.8.0 (Wang & Ji 2019, Acta Phys. Sin. 68:234501, eqs. 7-8).
   GPL v2 or later, like LIGGGHTS. A thin wrapper around
   sqmidway::mindlinTangentialForce (superquadric_midway_friction.h); see
   doc/tangential_mindlin_nonlinear.md.

     F_cs = -mu_s |F_cn| [1 - (1 - min(|dt|, dt_max)/dt_max)^1.5] dt/|dt|
     F_ds = -C_t sqrt(6 mu_s m* |F_cn| sqrt(1 - min(|dt|, dt_max)/dt_max) / dt_max) v_t
     |F_cs + F_ds| <= mu_s |F_cn|,  dt_max = mu_s E* / (4 G*) delta_n

   Works with any normal model whose kn*deltan is the elastic normal force
   |F_cn| (hertz/curvature, stock hertz and hooke) and any surface model.

   Properties: youngsModulus (E, finite and > 0), poissonsRatio (nu in
   (-1, 0.5]) (peratomtype), coefficientFriction (mu_s finite and >= 0,
   peratomtypepair), coefficientTangentialDamping (C_t in [0, 1],
   peratomtypepair). Read and checked once, in connectToProperties, i.e.
   after they are read (superquadric_midway_model_inputs.h: the messages
   name the type or pair, the property and the bad value).

   sidata fields
     reads : itype, jtype, en, kn, deltan, vtr1-3, meff, is_wall, area_ratio,
             is_non_spherical, contact_point, cri, crj, i, j, computeflag,
             shearupdate, contact_history, contact_flags
     writes: the force/torque increments of i (and j)
     history: mindlin_dtx, mindlin_dty, mindlin_dtz: the tangential
              displacement delta_t (newton flag 1: it flips sign with the
              pair order, like stock history's shear)
------------------------------------------------------------------------- */

#ifdef TANGENTIAL_MODEL
TANGENTIAL_MODEL(TANGENTIAL_MINDLIN_NONLINEAR,mindlin/nonlinear,5)
#else
#ifndef TANGENTIAL_MODEL_MINDLIN_NONLINEAR_H_
#define TANGENTIAL_MODEL_MINDLIN_NONLINEAR_H_

#include "contact_models.h"
#include "tangential_model_base.h"
#include "global_properties.h"
#include "fix_property_global.h"
#include "math_extra_liggghts.h"
#include "update.h"
#include "atom.h"
#include "error.h"
#include "superquadric_midway_friction.h"
#include "superquadric_midway_model_inputs.h"

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class TangentialModel<TANGENTIAL_MINDLIN_NONLINEAR> : public TangentialModelBase
  {
  public:
    TangentialModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      TangentialModelBase(lmp, hsetup, c)
    {
      history_offset = hsetup->add_history_value("mindlin_dtx", "1");
      hsetup->add_history_value("mindlin_dty", "1");
      hsetup->add_history_value("mindlin_dtz", "1");
    }

    void registerSettings(Settings &) {}
    void postSettings(IContactHistorySetup *, ContactModelBase *) {}

    void connectToProperties(PropertyRegistry & registry)
    {
      using namespace SqmidwayInputs;
      const char * caller = "tangential mindlin/nonlinear";
      const PerTypeElasticity elastic = perTypeElasticity(registry, error, caller);
      coeffFrict = perTypePairProperty(registry, error, caller, "coefficientFriction", sqmidway::validateSlidingFriction);
      dampingCt = perTypePairProperty(registry, error, caller, "coefficientTangentialDamping",
                                      sqmidway::validateTangentialDamping);
      slipFactor.fill(registry.max_type(), [&](int i, int j) {
        return sqmidway::mindlinSlipFactor(elastic.E[i], elastic.nu[i], elastic.E[j], elastic.nu[j]);
      });
    }

    inline void surfacesIntersect(const SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_TANGENTIAL_MODEL;
      const int itype = sidata.itype, jtype = sidata.jtype;
      double * const hist = &sidata.contact_history[history_offset];
      const sqmidway::Vec3 en{sidata.en[0], sidata.en[1], sidata.en[2]};
      const sqmidway::Vec3 vt{sidata.vtr1, sidata.vtr2, sidata.vtr3};
      const double deltan = sidata.deltan > 0.0 ? sidata.deltan : 0.0;
      const double Fcn = sidata.kn * deltan;
      const bool advance = sidata.computeflag && sidata.shearupdate;
      const sqmidway::TangentialForce t = sqmidway::mindlinTangentialForce(
          sqmidway::Vec3{hist[0], hist[1], hist[2]}, en, vt, update->dt, advance, coeffFrict(itype, jtype),
          slipFactor(itype, jtype), Fcn > 0.0 ? Fcn : 0.0, deltan, dampingCt(itype, jtype), sidata.meff);
      if (advance) {
        hist[0] = t.displacement.x;
        hist[1] = t.displacement.y;
        hist[2] = t.displacement.z;
      }

      const double scale = sidata.is_wall ? sidata.area_ratio : 1.0;
      const double Fi[3] = {scale * t.force.x, scale * t.force.y, scale * t.force.z};
      double arm[3], torque[3];
      leverArm(sidata, sidata.i, sidata.cri, arm);
      vectorCross3D(arm, Fi, torque);
      vectorAdd3D(i_forces.delta_F, Fi, i_forces.delta_F);
      vectorAdd3D(i_forces.delta_torque, torque, i_forces.delta_torque);
      if (!sidata.is_wall) {
        const double Fj[3] = {-Fi[0], -Fi[1], -Fi[2]};
        leverArm(sidata, sidata.j, -sidata.crj, arm);
        vectorCross3D(arm, Fj, torque);
        vectorAdd3D(j_forces.delta_F, Fj, j_forces.delta_F);
        vectorAdd3D(j_forces.delta_torque, torque, j_forces.delta_torque);
      }
    }

    void surfacesClose(SurfacesCloseData & scdata, ForceData &, ForceData &)
    {
      if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_TANGENTIAL_MODEL;
      if (!scdata.contact_history) return;
      double * const hist = &scdata.contact_history[history_offset];
      hist[0] = hist[1] = hist[2] = 0.0;
    }

    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

  private:
    // contact point minus the centre of particle k; a sphere's contact point is the centre minus
    // signed_radius * en (i: +cri, j: -crj, en points from j into i)
    void leverArm(const SurfacesIntersectData & sidata, int k, double signed_radius, double * arm) const
    {
#ifdef NONSPHERICAL_ACTIVE_FLAG
      if (sidata.is_non_spherical) {
        vectorSubtract3D(sidata.contact_point, atom->x[k], arm);
        return;
      }
#endif
      vectorScalarMult3D(sidata.en, -signed_radius, arm);
    }

    SqmidwayInputs::TypePairTable coeffFrict, dampingCt, slipFactor;
    int history_offset;
  };
}
}

#endif // TANGENTIAL_MODEL_MINDLIN_NONLINEAR_H_
#endif // TANGENTIAL_MODEL
