/* ----------------------------------------------------------------------
   Add-on normal model `model hertz/curvature` (ID 13) for LIGGGHTS 3.8.0
   (Wang & Ji 2019, Acta Phys. Sin. 68:234501, eqs. 4-6). GPL v2 or later,
   like LIGGGHTS. A thin wrapper around sqmidway::hertzElasticForce and
   sqmidway::hertzDampingForce; see doc/normal_hertz_curvature.md.

     F_n = 4/3 E* sqrt(R*) delta^1.5 - C_n sqrt(8 m* E* sqrt(R* delta)) v_n

   R* is the capped mean-curvature radius that `surface superquadric/midway`
   supplies; the model refuses any surface model that does not declare
   surface_supplies_curvature (ContactCapabilities, patches/0010).

   Capabilities (set in the constructor): normal_uses_curvature_reff (the
   surface model sets sidata.reff to the curvature R*, which the rolling models
   after this one read too) and normal_radius_weight = sqmidway::hertzRadiusWeight
   (w = (dU/dR*)/(dU/ddelta) = delta/(5 R*) of U = 8/15 E* R*^(1/2) delta^(5/2):
   the surface model supplies the gradient of U per unit force when its
   energyConsistent is on).

   Properties: youngsModulus (E, finite and > 0), poissonsRatio (nu in
   (-1, 0.5]) (peratomtype), coefficientNormalDamping (peratomtypepair, C_n
   in [0, 1]). Read and checked once, in connectToProperties, i.e. after
   they are read (superquadric_midway_model_inputs.h: the messages name the
   type or pair, the property and the bad value; a missing property gets
   LIGGGHTS's own message, naming it).

   sidata fields
     reads : itype, jtype, deltan, vn, meff, en, contact_point, i, j,
             is_wall, area_ratio, reff (= curvature.reff, R*), curvature
             .gradient_valid and .gradient (the force on i and the torques
             on i and, for pairs, j are F times the per-unit-force gradient
             of the Hertz potential; walls too)
     writes: Fn, kn
             (= 4/3 E* sqrt(R* delta), so kn*deltan is the elastic force),
             kt (= 8 G* sqrt(R* delta), for tangential history), gamman,
             gammat (= 2 C_n sqrt(kt m*), 0 with tangential_damping off),
             and the force/torque increments of i (and j).
------------------------------------------------------------------------- */

#ifdef NORMAL_MODEL
NORMAL_MODEL(HERTZ_CURVATURE,hertz/curvature,13)
#else
#ifndef NORMAL_MODEL_HERTZ_CURVATURE_H_
#define NORMAL_MODEL_HERTZ_CURVATURE_H_

#include "contact_models.h"
#include "normal_model_base.h"
#include "global_properties.h"
#include "fix_property_global.h"
#include "math_extra_liggghts.h"
#include "atom.h"
#include "error.h"
#include "superquadric_midway_kernels.h"
#include "superquadric_midway_model_inputs.h"
#include <cmath>

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class NormalModel<HERTZ_CURVATURE> : public NormalModelBase
  {
  public:
    NormalModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      NormalModelBase(lmp, hsetup, c), Geff(NULL), tangential_damping(true), limitForce(false)
    {
      c->capabilities.normal_uses_curvature_reff = true;
      c->capabilities.normal_radius_weight = sqmidway::hertzRadiusWeight;
    }

    void registerSettings(Settings & settings)
    {
      static const SqmidwayInputs::Keyword keywords[] = {{"tangential_damping", SqmidwayInputs::ON_OFF},
                                                         {"limitForce", SqmidwayInputs::ON_OFF}};
      SqmidwayInputs::checkKeywordValues(input, error, "model hertz/curvature", keywords);
      settings.registerOnOff("tangential_damping", tangential_damping, true);
      settings.registerOnOff("limitForce", limitForce, false);
    }

    inline void postSettings(IContactHistorySetup *, ContactModelBase * cmb)
    {
      if (!cmb->capabilities.surface_supplies_curvature)
        error->all(FLERR, "model hertz/curvature needs surface superquadric/midway (it supplies the curvature radius R*)");
    }

    void connectToProperties(PropertyRegistry & registry)
    {
      using namespace SqmidwayInputs;
      const char * caller = "model hertz/curvature";
      const PerTypeElasticity elastic = perTypeElasticity(registry, error, caller);
      Cn = perTypePairProperty(registry, error, caller, "coefficientNormalDamping", sqmidway::validateNormalDamping);
      Estar.fill(registry.max_type(), [&](int i, int j) {
        return sqmidway::effectiveYoungsModulus(elastic.E[i], elastic.nu[i], elastic.E[j], elastic.nu[j]);
      });
      registry.registerProperty("Geff", &MODEL_PARAMS::createGeff, caller);
      registry.connect("Geff", Geff, caller);
    }

    inline double stressStrainExponent() { return 1.5; }

    inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
      const double pairEstar = Estar(sidata.itype, sidata.jtype), pairCn = Cn(sidata.itype, sidata.jtype);
      const double Rstar = sidata.reff;  // the curvature R*, as declared (normal_uses_curvature_reff)
      const double deltan = sidata.deltan > 0.0 ? sidata.deltan : 0.0;
      const double meff = sidata.meff;

      const double Fn_contact = sqmidway::hertzElasticForce(pairEstar, Rstar, deltan);
      const double Fn_damping = sqmidway::hertzDampingForce(pairCn, meff, pairEstar, Rstar, deltan, sidata.vn);
      double Fn = Fn_contact + Fn_damping;
      if (limitForce && Fn < 0.0) Fn = 0.0;

      const double sqrtval = std::sqrt(Rstar * deltan);
      sidata.Fn = Fn;
      sidata.kn = 4. / 3. * pairEstar * sqrtval;
      sidata.kt = 8. * Geff[sidata.itype][sidata.jtype] * sqrtval;
      sidata.gamman = pairCn * std::sqrt(8. * meff * pairEstar * sqrtval);
      sidata.gammat = tangential_damping ? 2. * pairCn * std::sqrt(sidata.kt * meff) : 0.0;

      const double F = sidata.is_wall ? Fn * sidata.area_ratio : Fn;
      if (sidata.curvature.gradient_valid) {
        // energyConsistent: force and torques are F times the gradient of the Hertz potential per unit F_n
        const double * const gradient = sidata.curvature.gradient;
        const double Fi[3] = {F * gradient[0], F * gradient[1], F * gradient[2]};
        const double torque_i[3] = {F * gradient[3], F * gradient[4], F * gradient[5]};
        vectorAdd3D(i_forces.delta_F, Fi, i_forces.delta_F);
        vectorAdd3D(i_forces.delta_torque, torque_i, i_forces.delta_torque);
        if (!sidata.is_wall) {
          const double Fj[3] = {-Fi[0], -Fi[1], -Fi[2]};
          const double torque_j[3] = {F * gradient[6], F * gradient[7], F * gradient[8]};
          vectorAdd3D(j_forces.delta_F, Fj, j_forces.delta_F);
          vectorAdd3D(j_forces.delta_torque, torque_j, j_forces.delta_torque);
        }
        return;
      }
      // force along en (from the partner into i) at the contact point: it also exerts a torque
      const double Fi[3] = {F * sidata.en[0], F * sidata.en[1], F * sidata.en[2]};
      double xci[3], torque_i[3];
      vectorSubtract3D(sidata.contact_point, atom->x[sidata.i], xci);
      vectorCross3D(xci, Fi, torque_i);
      vectorAdd3D(i_forces.delta_F, Fi, i_forces.delta_F);
      vectorAdd3D(i_forces.delta_torque, torque_i, i_forces.delta_torque);
      if (!sidata.is_wall) {
        const double Fj[3] = {-Fi[0], -Fi[1], -Fi[2]};
        double xcj[3], torque_j[3];
        vectorSubtract3D(sidata.contact_point, atom->x[sidata.j], xcj);
        vectorCross3D(xcj, Fj, torque_j);
        vectorAdd3D(j_forces.delta_F, Fj, j_forces.delta_F);
        vectorAdd3D(j_forces.delta_torque, torque_j, j_forces.delta_torque);
      }
    }

    void surfacesClose(SurfacesCloseData & scdata, ForceData &, ForceData &)
    {
      if (scdata.contact_flags) *scdata.contact_flags |= CONTACT_NORMAL_MODEL;
    }
    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

  private:
    SqmidwayInputs::TypePairTable Estar, Cn;
    double ** Geff;
    bool tangential_damping;
    bool limitForce;
  };
}
}

#endif // NORMAL_MODEL_HERTZ_CURVATURE_H_
#endif // NORMAL_MODEL
