/* ----------------------------------------------------------------------
   Add-on rolling model `rolling_friction cdt/curvature` (ID 7) for
   LIGGGHTS 3.8.0 (Wang & Ji 2019, Acta Phys. Sin. 68:234501, eq. 9).
   GPL v2 or later, like LIGGGHTS. A thin wrapper around
   sqmidway::rollingTorque (superquadric_midway_friction.h); see
   doc/rolling_cdt_curvature.md.

     M_r,i = -mu_r R_i |F_n| w^,  M_r,j = +mu_r R_j |F_n| w^,
     w^ = (w_i - w_j) / |w_i - w_j|   (wall: w_j = 0, no M_r,j)

   R_i, R_j: the local curvature radii of i and j at their surface points,
   from `surface superquadric/midway` (history "sqmidway_ri", "sqmidway_rj");
   with `rollingEffectiveRadius on` both are R* (angular momentum conserved).
   Regularised: the torques are scaled down so that within one step they
   can stop the relative rotation but never reverse it.
   Without superquadric/midway: spheres use R_i = their radius (exact) and
   R* = radi radj/(radi+radj) (wall: radi); superquadric particles need
   rollingEffectiveRadius on, R* then is the surface model's reff (error otherwise).

   Settings: rollingEffectiveRadius on/off (default off).
   Properties: coefficientRollingFriction (mu_r >= 0, peratomtypepair),
   validated in connectToProperties.

   sidata fields
     reads : itype, jtype, i, j, is_wall, area_ratio, Fn, radi, radj, reff,
             is_non_spherical, omega_i, omega_j (pair only),
             contact_history[sqmidway_ri, sqmidway_rj, sqmidway_reff]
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
#include <cstdio>
#include <string>
#include <vector>

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class RollingModel<ROLLING_CDT_CURVATURE> : public RollingModelBase
  {
  public:
    RollingModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      RollingModelBase(lmp, hsetup, c), ntypes(0), radius_offset(-1), reff_offset(-1), useEffectiveRadius(false)
    {}

    void registerSettings(Settings & settings)
    {
      settings.registerOnOff("rollingEffectiveRadius", useEffectiveRadius, false);
    }

    void postSettings(IContactHistorySetup *, ContactModelBase * cmb)
    {
      radius_offset = cmb->get_history_offset("sqmidway_ri");
      reff_offset = cmb->get_history_offset("sqmidway_reff");
      if (radius_offset < 0 && !useEffectiveRadius && atom->superquadric_flag)
        error->all(FLERR, "rolling_friction cdt/curvature: the local radius R_i of superquadric particles needs "
                   "surface superquadric/midway; use it, or rollingEffectiveRadius on");
    }

    void connectToProperties(PropertyRegistry & registry)
    {
      ntypes = registry.max_type();
      FixPropertyGlobal * mur = registry.getGlobalProperty("coefficientRollingFriction", "property/global", "peratomtypepair",
                                                          ntypes, ntypes, "rolling_friction cdt/curvature");
      coeffRollFrict.assign((ntypes + 1) * (ntypes + 1), 0.0);
      for (int i = 1; i <= ntypes; i++)
        for (int j = 1; j <= ntypes; j++) {
          const double value = mur->compute_array(i - 1, j - 1);
          const std::string bad = sqmidway::validateRollingFriction(value);
          if (!bad.empty()) {
            char where[64];
            snprintf(where, sizeof where, "atom types %d-%d: ", i, j);
            error->all(FLERR, ("rolling_friction cdt/curvature: " + std::string(where) + bad).c_str());
          }
          coeffRollFrict[i * (ntypes + 1) + j] = value;
        }
    }

    void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      const double muR = coeffRollFrict[sidata.itype * (ntypes + 1) + sidata.jtype];
      // a wall does not rotate here (like stock cdt on superquadrics): w_j = 0
      sqmidway::Vec3 w{sidata.omega_i[0], sidata.omega_i[1], sidata.omega_i[2]};
      if (!sidata.is_wall) w = w - sqmidway::Vec3{sidata.omega_j[0], sidata.omega_j[1], sidata.omega_j[2]};
      const double wmag = sqmidway::norm(w);
      if (!(wmag > 0.0) || !(muR > 0.0)) return;

      double Ri, Rj;
      radii(sidata, Ri, Rj);
      const sqmidway::Vec3 e = (1.0 / wmag) * w;
      const double invIi = inverseInertia(sidata.i, e);
      const double invIj = sidata.is_wall ? 0.0 : inverseInertia(sidata.j, e);
      const double Fn = sidata.is_wall ? sidata.Fn * sidata.area_ratio : sidata.Fn;
      const sqmidway::RollingTorque r = sqmidway::rollingTorque(w, muR, Ri, Rj, Fn, invIi, invIj, update->dt);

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
      const double * hist = sidata.contact_history;
      if (useEffectiveRadius) {
        double reff = (hist && reff_offset >= 0) ? hist[reff_offset] : 0.0;
        if (!(reff > 0.0) && sidata.is_non_spherical) reff = sidata.reff;
        if (!(reff > 0.0)) reff = sidata.is_wall ? sidata.radi : sidata.radi * sidata.radj / (sidata.radi + sidata.radj);
        Ri = reff;
        Rj = sidata.is_wall ? 0.0 : reff;
        return;
      }
      Ri = (hist && radius_offset >= 0) ? hist[radius_offset] : 0.0;
      Rj = (hist && radius_offset >= 0) ? hist[radius_offset + 1] : 0.0;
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

    std::vector<double> coeffRollFrict;  // (ntypes+1)^2, row-major, index 0 unused
    int ntypes;
    int radius_offset, reff_offset;
    bool useEffectiveRadius;
  };
}
}

#endif // ROLLING_MODEL_CDT_CURVATURE_H_
#endif // ROLLING_MODEL
