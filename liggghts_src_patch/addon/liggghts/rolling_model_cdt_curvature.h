/* ----------------------------------------------------------------------
   Add-on rolling model `rolling_friction cdt/curvature` (ID 7) for
   LIGGGHTS 3.8.0 (Wang & Ji 2019, Acta Phys. Sin. 68:234501, eq. 9).
   GPL v2 or later, like LIGGGHTS. A thin wrapper around
   sqmidway::rollingTorque (superquadric_midway_friction.h); see
   doc/rolling_cdt_curvature.md.

     M_r,i = -mu_r R_i |F_n| e,  M_r,j = +mu_r R_j |F_n| e,
     e = (omega_i - omega_j) / |omega_i - omega_j|   (wall: omega_j = 0, no M_r,j)

   R_i, R_j: the local curvature radii of i and j at their surface points,
   from a surface model that supplies the contact's curvature (`surface
   superquadric/midway`: ContactCapabilities::surface_supplies_curvature,
   sidata.curvature, patches/0010); with `rollingEffectiveRadius on` both are
   its R* (angular momentum conserved).
   Regularised: the torques are scaled down so that within one step they
   can stop the relative rotation but never reverse it.
   Without superquadric/midway: spheres use R_i = their radius (exact) and
   R* = radi radj/(radi+radj) (wall: radi); superquadric particles need
   rollingEffectiveRadius on, R* then is sidata.reff as the normal model
   leaves it (error otherwise).

   Settings: rollingEffectiveRadius on/off (default off).
   Properties: coefficientRollingFriction (mu_r finite and >= 0,
   peratomtypepair), read and checked once, in connectToProperties
   (superquadric_midway_model_inputs.h).

   sidata fields
     reads : itype, jtype, i, j, is_wall, area_ratio, Fn, radi, radj, reff,
             is_non_spherical, omega_i, omega_j (pair only), curvature.radius_i,
             .radius_j and .reff (with a surface model that supplies them)
             (+ atom->rmass, radius, inertia, quaternion)
     writes: the torque increments of i (and j)
     history: none of its own
------------------------------------------------------------------------- */

#ifdef ROLLING_MODEL
ROLLING_MODEL(ROLLING_CDT_CURVATURE,cdt/curvature,7)
#else
#ifndef ROLLING_MODEL_CDT_CURVATURE_H_
#define ROLLING_MODEL_CDT_CURVATURE_H_

#include "contact_models.h"
#include "rolling_model_base.h"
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
  class RollingModel<ROLLING_CDT_CURVATURE> : public RollingModelBase
  {
  public:
    RollingModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      RollingModelBase(lmp, hsetup, c), curvatureSupplied(false), radiiAreRstar(false)
    {}

    void registerSettings(Settings & settings)
    {
      static const SqmidwayInputs::Keyword keywords[] = {{"rollingEffectiveRadius", SqmidwayInputs::ON_OFF}};
      SqmidwayInputs::checkKeywordValues(input, error, "rolling_friction cdt/curvature", keywords);
      settings.registerOnOff("rollingEffectiveRadius", radiiAreRstar, false);
    }

    void postSettings(IContactHistorySetup *, ContactModelBase * cmb)
    {
      curvatureSupplied = cmb->capabilities.surface_supplies_curvature;
      if (!curvatureSupplied && !radiiAreRstar && atom->superquadric_flag)
        error->all(FLERR, "rolling_friction cdt/curvature: the local radius R_i of superquadric particles needs "
                   "surface superquadric/midway; use it, or rollingEffectiveRadius on");
    }

    void connectToProperties(PropertyRegistry & registry)
    {
      coeffRollFrict = SqmidwayInputs::perTypePairProperty(registry, error, "rolling_friction cdt/curvature",
                                                           "coefficientRollingFriction", sqmidway::validateRollingFriction);
    }

    void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      const double muR = coeffRollFrict(sidata.itype, sidata.jtype);
      // a wall does not rotate here (like stock cdt on superquadrics): omega_j = 0
      sqmidway::Vec3 omegaRelative{sidata.omega_i[0], sidata.omega_i[1], sidata.omega_i[2]};
      if (!sidata.is_wall)
        omegaRelative = omegaRelative - sqmidway::Vec3{sidata.omega_j[0], sidata.omega_j[1], sidata.omega_j[2]};
      const double omegaMagnitude = sqmidway::norm(omegaRelative);
      if (!(omegaMagnitude > 0.0) || !(muR > 0.0)) return;

      double Ri, Rj;
      radii(sidata, Ri, Rj);
      const sqmidway::Vec3 e = (1.0 / omegaMagnitude) * omegaRelative;
      const double invIi = inverseInertia(sidata.i, e);
      const double invIj = sidata.is_wall ? 0.0 : inverseInertia(sidata.j, e);
      const double Fn = sidata.is_wall ? sidata.Fn * sidata.area_ratio : sidata.Fn;
      const sqmidway::RollingTorque r = sqmidway::rollingTorque(omegaRelative, muR, Ri, Rj, Fn, invIi, invIj, update->dt);

      i_forces.delta_torque[0] += r.torqueI.x;
      i_forces.delta_torque[1] += r.torqueI.y;
      i_forces.delta_torque[2] += r.torqueI.z;
      if (!sidata.is_wall) {
        j_forces.delta_torque[0] += r.torqueJ.x;
        j_forces.delta_torque[1] += r.torqueJ.y;
        j_forces.delta_torque[2] += r.torqueJ.z;
      }
    }

    void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}
    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

  private:
    // R_i, R_j as documented above (wall: R_j = 0)
    void radii(const SurfacesIntersectData & sidata, double & Ri, double & Rj) const
    {
      if (radiiAreRstar) {
        double Rstar = curvatureSupplied ? sidata.curvature.reff : 0.0;
        if (!(Rstar > 0.0) && sidata.is_non_spherical) Rstar = sidata.reff;
        if (!(Rstar > 0.0)) Rstar = sidata.is_wall ? sidata.radi : sidata.radi * sidata.radj / (sidata.radi + sidata.radj);
        Ri = Rstar;
        Rj = sidata.is_wall ? 0.0 : Rstar;
        return;
      }
      Ri = curvatureSupplied ? sidata.curvature.radius_i : 0.0;
      Rj = curvatureSupplied ? sidata.curvature.radius_j : 0.0;
      if (!(Ri > 0.0)) Ri = sidata.radi;
      if (sidata.is_wall) Rj = 0.0;
      else if (!(Rj > 0.0)) Rj = sidata.radj;
    }

    // 1 / (moment of inertia of particle k about the world direction e)
    double inverseInertia(int k, const sqmidway::Vec3 & e) const
    {
#ifdef SUPERQUADRIC_ACTIVE_FLAG
      if (atom->superquadric_flag) {
        const double * q = atom->quaternion[k], * I = atom->inertia[k];  // q is unit (the integrator normalises it)
        return sqmidway::inverseInertiaAboutBody(sqmidway::Vec3{I[0], I[1], I[2]}, sqmidway::rotateToBody(q[0], q[1], q[2], q[3], e));
      }
#endif
      const double r = atom->radius[k];
      return 1.0 / (0.4 * atom->rmass[k] * r * r);
    }

    SqmidwayInputs::TypePairTable coeffRollFrict;
    bool curvatureSupplied;  // the surface model supplies sidata.curvature (R_i, R_j, R*)
    bool radiiAreRstar;               // rollingEffectiveRadius on: R_i = R_j = R*
  };
}
}

#endif // ROLLING_MODEL_CDT_CURVATURE_H_
#endif // ROLLING_MODEL
