/* ----------------------------------------------------------------------
   Add-on surface model `surface superquadric/midway` (ID 6) for LIGGGHTS 3.8.0
   (Wang & Ji 2019, Acta Phys. Sin. 68:234501, section 2). GPL v2 or later,
   like LIGGGHTS. A thin wrapper: the geometry is sqmidway::solvePairContact
   and sqmidway::contactWithPlane (superquadric_midway_kernels.h); see
   doc/surface_superquadric_midway.md. This header is the LIGGGHTS interface
   and the pair adapter; the wall adapter is superquadric_midway_wall_contacts.h
   and what both share superquadric_midway_surface_core.h.

   sidata fields
     reads  (pair): i, j, contact_history, v_i, v_j, omega_i, omega_j
                    (+ atom->x, quaternion, shape, blockiness, tag)
     reads  (wall): i, radi, v_i, omega_i; primitive walls:
                    primitive_wall_type, primitive_wall_param, primitive_wall_omega;
                    meshes: en, contact_point, mesh, j (the triangle), v_j
     writes (both): is_non_spherical = true, deltan (overlap), en (unit,
                    from the partner into i), contact_point, curvature (the
                    typed per-step contract, contact_interface.h, patches/0010:
                    reff = the mean-curvature R* of eq. 6, capped; radius_i,
                    radius_j = the capped local radii R_i, R_j of sidata.i and
                    sidata.j at their surface points (wall: R_i, and 0), for
                    rolling_friction cdt/curvature (eq. 9); with energyConsistent
                    on and a normal model that supplies the weight of its potential
                    (ContactCapabilities::normal_radius_weight, w(delta, R*)), the
                    force on i and the torques on i and j per unit normal force,
                    -grad(delta + w R*), which hertz/curvature applies
                    instead of F_n en at contact_point), reff (curvature.reff if
                    the normal model declares normal_uses_curvature_reff, else the
                    volume-equivalent R* = radi radj/(radi+radj), wall: radi, i.e.
                    what stock `hertz` uses with stock `surface superquadric` and
                    curvatureLimitFactor 0), vn, vtr1-3, wr1-3, cri, crj (stock
                    surfacesIntersectNonSpherical); wall: v_j (the wall's velocity
                    at the contact point), and for primitive walls delta (centre
                    minus wall point, along en)
     writes (pair, not touching): contact_flags = 0 and the other models'
                    history values = 0 (what surfacesClose does for spheres)
     per particle:  shape, pose and solver counts in sqmidway::ParticleCache
                    (atom_style superquadric/midway's, else its own)
     history (pairs only, layout 3; a wall contact keeps none):
              sqmidway_warm (state: 0 none, 31 apart, 32 touching, i.e.
              10 x layout + kind, checked on every read; offset x/y/z, mu;
              last separating box axis + 1; the change of offset and mu over
              the last step, to extrapolate): the midway point of the
              previous step, relative to the centre of the particle with the
              lower tag, so both ranks and both orders of a pair solve the
              same problem; a touching pair skips the pre-screens;
              sqmidway_cull_* (a SeparationCertificate of an apart pair,
              superquadric_midway_culling.h). Only state kept from step to
              step: what one step computes for the next models is in curvature.
   Capabilities (ContactCapabilities, set in the constructor):
   surface_resolves_primitive_walls, surface_resolves_mesh_triangles and
   surface_supplies_curvature.
   Walls (the wall adapter, superquadric_midway_wall_contacts.h): primitive
   planes and cylinders are detected and solved exactly
   (sqmidway::contactWithPlane, sqmidway::contactInsideCylinder): fix
   wall/gran (patches/0003, 0010) sees surface_resolves_primitive_walls and
   calls checkSurfaceIntersect for them instead of its tangent-plane test.
   Meshes: fix wall/gran (patches/0011) sees surface_resolves_mesh_triangles
   and hands over each triangle within the bounding sphere; this model
   detects and solves the contact with its face, an edge or a corner
   (sqmidway::contactWithTriangle; face contacts counted once per flat patch:
   superquadric_midway_mesh_patches.h). The
   wall velocity at the contact point is omega x r for a cylinder turned by
   `shear`, and the barycentric interpolation of the node velocities for a
   moving mesh. Wall contacts supply curvature.gradient too (force and torque
   on i per unit normal force, superquadric_midway_wall_gradient.h).
   Non-finite and escaped particles are stopped by fix check/particles
   (every model's decks use it); the solver summary at exit is summed over
   all ranks (superquadric_midway_run_checks.h).
------------------------------------------------------------------------- */

#ifdef SURFACE_MODEL
SURFACE_MODEL(SURFACE_SUPERQUADRIC_MIDWAY,superquadric/midway,6)
#else
#ifndef SURFACE_MODEL_SUPERQUADRIC_MIDWAY_H_
#define SURFACE_MODEL_SUPERQUADRIC_MIDWAY_H_

#include "surface_model_base.h"

#ifdef SUPERQUADRIC_ACTIVE_FLAG

#include "contact_models.h"
#include "atom.h"
#include "error.h"
#include "fix_wall_gran.h"
#include "math_extra_liggghts_nonspherical.h"
#include "pair_gran.h"
#include "superquadric_midway_culling.h"
#include "superquadric_midway_kernels.h"
#include "superquadric_midway_model_inputs.h"
#include "superquadric_midway_run_checks.h"  // printSolverSummary
#include "superquadric_midway_wall_contacts.h"  // the wall adapter, and the shared state (surface_core.h)
#include <string>
#include <vector>

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class SurfaceModel<SURFACE_SUPERQUADRIC_MIDWAY> : public SqmidwayWallContacts
  {
    // The warm-start history: a state, the midway point (offset x/y/z, mu) and the last separating box axis + 1.
    enum { WARM_STATE = 0, WARM_X, WARM_Y, WARM_Z, WARM_MU, WARM_AXIS, WARM_DX, WARM_DY, WARM_DZ, WARM_DMU };
    // NONE: a new pair or a failed solve; APART: not touching, the other models' history cleared (a
    // midway point if WARM_MU > 0); TOUCHING: in contact at the stored midway point. The states carry the
    // layout of the history (HISTORY_LAYOUT, 3: the warm start and the certificate), so that a restart
    // file of another layout with the same number of values is refused, not misread.
    enum { HISTORY_LAYOUT = 3 };
    enum { STATE_NONE = 0, STATE_APART = 10 * HISTORY_LAYOUT + 1, STATE_TOUCHING = 10 * HISTORY_LAYOUT + 2 };
    enum { WARM_VALUES = WARM_DMU + 1 };
    int warm_offset;
    int certificate_offset;  // pairs: a SeparationCertificate of an apart pair (superquadric_midway_culling.h)
    bool inPass;  // between beginPass and endPass of the pair loop (see beginPass)
    std::vector<double> extents;  // in a pass, each particle's largest extent (separationCulling)

  public:
    SurfaceModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * cmb) :
        SqmidwayWallContacts(lmp, hsetup, cmb), inPass(false)
    {
      warm_offset = certificate_offset = -1;  // a wall contact keeps nothing from step to step
      if (!wallModel) {
        warm_offset = hsetup->add_history_value("sqmidway_warm", "0");
        for (const char * name : {"sqmidway_wx", "sqmidway_wy", "sqmidway_wz", "sqmidway_mu", "sqmidway_axis",
                                  "sqmidway_dwx", "sqmidway_dwy", "sqmidway_dwz", "sqmidway_dmu"})
          hsetup->add_history_value(name, "0");
        certificate_offset = hsetup->add_history_value("sqmidway_cull_margin", "0");
        for (int k = 1; k < sqmidway::CERTIFICATE_VALUES; ++k)
          hsetup->add_history_value(("sqmidway_cull_" + std::to_string(k)).c_str(), "0");
        own_begin = warm_offset;
        own_end = certificate_offset + sqmidway::CERTIFICATE_VALUES;
        if (certificate_offset != warm_offset + WARM_VALUES)
          error->one(FLERR, "surface superquadric/midway: its history values are not contiguous");
      }
      cmb->capabilities.surface_resolves_primitive_walls = true;
      cmb->capabilities.surface_resolves_mesh_triangles = true;
      cmb->capabilities.surface_supplies_curvature = true;
    }

    ~SurfaceModel() { sqmidway::printSolverSummary(lmp, diag, wallModel); }

    inline void registerSettings(Settings & settings)
    {
      static const SqmidwayInputs::Keyword keywords[] = {{"curvatureCapFactor", SqmidwayInputs::NUMBER},
                                                         {"energyConsistent", SqmidwayInputs::ON_OFF},
                                                         {"separationCulling", SqmidwayInputs::ON_OFF}};
      SqmidwayInputs::checkKeywordValues(input, error, "surface superquadric/midway", keywords);
      settings.registerDoubleSetting("curvatureCapFactor", curvatureCapFactor, sqmidway::SolverSettings{}.curvatureCapFactor);
      settings.registerOnOff("energyConsistent", energyConsistent, true);
      settings.registerOnOff("separationCulling", separationCulling, true);
    }

    inline void postSettings(IContactHistorySetup * hsetup, ContactModelBase * cmb)
    {
      // All models have registered their history and declared their capabilities by now (constructors run
      // before postSettings).
      reffIsCurvature = cmb->capabilities.normal_uses_curvature_reff;
      radiusWeight = energyConsistent ? cmb->capabilities.normal_radius_weight : NULL;
      if (PairGran * pair = dynamic_cast<PairGran *>(hsetup)) history_end = pair->dnum_pair();
      else if (FixWallGran * wall = dynamic_cast<FixWallGran *>(hsetup)) history_end = wall->dnum();
      const std::string bad = sqmidway::validateCurvatureCapFactor(curvatureCapFactor);
      if (!bad.empty()) error->all(FLERR, ("surface superquadric/midway: curvatureCapFactor: " + bad).c_str());
      solver.curvatureCapFactor = curvatureCapFactor;
    }

    inline void connectToProperties(PropertyRegistry &) {}

    // Pair narrow phase: the midway-point solve, in the canonical order (lower tag first).
    inline bool checkSurfaceIntersect(SurfacesIntersectData & sidata)
    {
      // fix wall/gran: mesh triangles (patches/0011) and primitive walls (patches/0003)
      if (sidata.is_wall) return sidata.mesh ? meshTriangleContact(sidata) : primitiveWallContact(sidata);
      sidata.is_non_spherical = true;
      double * const hist = sidata.contact_history;
      const bool iFirst = atom->tag[sidata.i] <= atom->tag[sidata.j];
      const int a = iFirst ? sidata.i : sidata.j, b = iFirst ? sidata.j : sidata.i;
      if (!inPass) cache->reserve(atom->nmax);  // no reallocation below: shapeOf's references stay valid
      const double state = hist ? hist[warm_offset + WARM_STATE] : STATE_NONE;
      if (state != STATE_NONE && state != STATE_APART && state != STATE_TOUCHING) refuseHistoryLayout(state);
      if (separationCulling && hist && state == STATE_APART && stillApart(a, b, &hist[certificate_offset])) {
        ++diag.culled;  // the certificate proves the pair apart: its history stays as the pre-screen left it
        recordSolve(sidata.i, 0, 0, false);
        if (sidata.j < atom->nlocal) recordSolve(sidata.j, 0, 0, false);
        return false;
      }
      const sqmidway::Shape & shapeA = inPass ? prepared(a) : shapeOf(a);
      const sqmidway::Shape & shapeB = inPass ? prepared(b) : shapeOf(b);
      const sqmidway::Pose & poseA = inPass ? cache->preparedPose(a) : poseOf(a, shapeA);
      const sqmidway::Pose & poseB = inPass ? cache->preparedPose(b) : poseOf(b, shapeB);

      sqmidway::MidwayPoint warm;
      warm.mu = 0.0;  // no midway point unless the history has one
      if (hist) {
        if (state != STATE_NONE) {
          warm.offsetFromCentreI = sqmidway::Vec3{hist[warm_offset + WARM_X], hist[warm_offset + WARM_Y], hist[warm_offset + WARM_Z]};
          warm.mu = hist[warm_offset + WARM_MU];
          warm.offsetChange = sqmidway::Vec3{hist[warm_offset + WARM_DX], hist[warm_offset + WARM_DY], hist[warm_offset + WARM_DZ]};
          warm.muChange = hist[warm_offset + WARM_DMU];
          warm.touching = state == STATE_TOUCHING;
        }
        warm.separatingAxis = static_cast<int>(hist[warm_offset + WARM_AXIS]) - 1;
      }
      const sqmidway::MidwayPoint * const warmStart = hist ? &warm : nullptr;
      const bool spheres = shapeA.path == sqmidway::ShapePath::SPHERE && shapeB.path == sqmidway::ShapePath::SPHERE;
      const sqmidway::PairContact c = sqmidway::solvePairContact(shapeA, poseA, shapeB, poseB, warmStart, solver, diag);
      const bool failed = c.status == sqmidway::ContactStatus::FAILED;
      recordSolve(sidata.i, c.iterations, c.fallbacks, failed);
      if (sidata.j < atom->nlocal) recordSolve(sidata.j, c.iterations, c.fallbacks, failed);

      if (failed) countFailure("pair");
      if (failed && state == STATE_TOUCHING) {
        // no force this step; the warm start, the tangential spring and the contact flag stay as they
        // were, so the next step resumes from the last good contact
        ++diag.failedTouching;
        return false;
      }
      if (hist) {
        const bool usable = !failed && sqmidway::isUsable(c.midway);  // otherwise the next step starts cold
        hist[warm_offset + WARM_STATE] = failed ? STATE_NONE
                                       : (c.status == sqmidway::ContactStatus::CONTACT ? STATE_TOUCHING : STATE_APART);
        hist[warm_offset + WARM_MU] = usable ? c.midway.mu : 0.0;  // 0: no midway point
        if (usable) {
          put(c.midway.offsetFromCentreI, &hist[warm_offset + WARM_X]);
          put(c.midway.offsetChange, &hist[warm_offset + WARM_DX]);
          hist[warm_offset + WARM_DMU] = c.midway.muChange;
        } else {
          for (int k = WARM_DX; k <= WARM_DMU; ++k) hist[warm_offset + k] = 0.0;
        }
        hist[warm_offset + WARM_AXIS] = c.midway.separatingAxis + 1;
        // none (margin 0) for spheres (their closed form is cheaper than the certificate test) and without
        // culling (so that no stale certificate outlives a run without it); only a pair found apart stores one
        const sqmidway::SeparationCertificate certificate =
            separationCulling && !spheres
                ? sqmidway::certificateFor(shapeA, poseA, atom->quaternion[a], shapeB, poseB, atom->quaternion[b], c)
                : sqmidway::SeparationCertificate{};
        if (certificate.margin > 0.0) sqmidway::storeCertificate(certificate, &hist[certificate_offset]);
        else hist[certificate_offset] = 0.0;
      }
      if (c.status != sqmidway::ContactStatus::CONTACT) {
        if (state != STATE_APART) separated(sidata);  // an apart pair's other history is zero already
        return false;
      }

      // c.normal points out of a into b; sidata.en points from j into i.
      const double sign = iFirst ? -1.0 : 1.0;
      put(sign * c.normal, sidata.en);
      put(c.contactPoint, sidata.contact_point);
      ContactCurvature & curvature = sidata.curvature;
      curvature.reff = c.effectiveRadius;
      curvature.radius_i = iFirst ? c.radiusI : c.radiusJ;
      curvature.radius_j = iFirst ? c.radiusJ : c.radiusI;
      curvature.gradient_valid = false;
      sqmidway::RigidGradient g;
      // A potential U(delta, R*): -grad U = -F_n grad(delta + w R*), F_n = dU/d(delta), w = (dU/dR*) / F_n from the
      // normal model. Per unit F_n, in sidata's order of i and j.
      if (radiusWeight &&
          sqmidway::potentialGradient(shapeA, poseA, shapeB, poseB, c, radiusWeight(c.overlap, c.effectiveRadius),
                                      solver, g)) {
        curvature.gradient_valid = true;
        put(-1.0 * (iFirst ? g.centreI : g.centreJ), &curvature.gradient[0]);
        put(-1.0 * (iFirst ? g.rotationI : g.rotationJ), &curvature.gradient[3]);
        put(-1.0 * (iFirst ? g.rotationJ : g.rotationI), &curvature.gradient[6]);
      }
      sidata.deltan = c.overlap;
      sidata.reff = reffIsCurvature ? c.effectiveRadius : sidata.radi * sidata.radj / (sidata.radi + sidata.radj);
      return true;
    }

    inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData &, ForceData &)
    {
      if (sidata.is_wall) wallContact(sidata);
      MathExtraLiggghtsNonspherical::surfacesIntersectNonSpherical(sidata, atom->x);
    }

    inline void endSurfacesIntersect(SurfacesIntersectData &, TriMesh *, double * const) {}
    inline void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}
    // The pair loop (pair_gran_base.h) brackets its pairs with beginPass and endPass, and moves nothing in
    // between: a particle's shape is validated and its pose (with its quadric) built at its first pair
    // of the pass, once, and its later pairs read them unchecked. Wall fixes call neither and take the
    // checked path.
    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &)
    {
      cache->reserve(atom->nmax);  // no reallocation in the pass: the prepared references stay valid
      cache->beginPass();
      inPass = true;
      if (separationCulling) {  // one sweep, so that a culled pair reads two doubles and no shape
        extents.resize(atom->nlocal + atom->nghost);
        for (int k = 0; k < atom->nlocal + atom->nghost; ++k)
          extents[k] = sqmidway::largestExtent(atom->shape[k][0], atom->shape[k][1], atom->shape[k][2],
                                               atom->blockiness[k][0], atom->blockiness[k][1]);
      }
    }
    const sqmidway::Shape & prepared(int k)
    {
      if (!cache->isPrepared(k)) {
        poseOf(k, shapeOf(k));
        cache->markPrepared(k);
      }
      return cache->preparedShape(k);
    }
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &)
    {
      inPass = false;
    }
    inline void tally_pp(double, int, int, int) {}
    inline void tally_pw(double, int, int, int) {}

  private:
    // The pair (a, b) in canonical order is still apart by its certificate (history values `certificate`),
    // judged from the centres, quaternions and shapes alone, before any pose is built.
    bool stillApart(int a, int b, const double * certificate)
    {
      if (!(certificate[0] > 0.0)) return false;
      const double * const xa = atom->x[a], * const xb = atom->x[b];
      const sqmidway::Vec3 offset{xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]};
      const double extentA = inPass ? extents[a] : sqmidway::largestExtent(shapeOf(a));
      const double extentB = inPass ? extents[b] : sqmidway::largestExtent(shapeOf(b));
      return sqmidway::stillSeparated(sqmidway::loadCertificate(certificate), offset,
                                      sqmidway::unitQuaternion(atom->quaternion[a]),
                                      sqmidway::unitQuaternion(atom->quaternion[b]), extentA, extentB);
    }

    // A state that no layout-3 history holds: a restart file written by an older build (whose states were 1
    // and 2) with as many history values, which stock's check of their number lets through.
    void refuseHistoryLayout(double state)
    {
      const int layout = std::isfinite(state) && std::fabs(state) < 1e6 ? static_cast<int>(state) / 10 : -1;
      char written[80];
      if (layout < 0) snprintf(written, sizeof written, "or a corrupt file");
      else if (layout > 0) snprintf(written, sizeof written, "of layout %d", layout);
      else snprintf(written, sizeof written, "whose history had no layout number");
      char msg[500];
      snprintf(msg, sizeof msg, "surface superquadric/midway: the contact history holds state %g, which is not "
               "of layout %d: the restart file was written by another build of the add-on (one %s). Continue "
               "it with that build, or start from a data file (write_data, read_data), which keeps no contact "
               "history", state, int(HISTORY_LAYOUT), written);
      error->one(FLERR, msg);
    }

    // A pair that does not touch: the other models' history restarts from zero, and the contact flag is
    // cleared so that the pair's history is dropped at the next neighbour-list build. Stock surface
    // superquadric does neither: a stale tangential spring returns when a pair touches again.
    void separated(SurfacesIntersectData & sidata)
    {
      if (sidata.contact_history) clearOtherModelsHistory(sidata.contact_history);
      if (sidata.contact_flags) *sidata.contact_flags = 0;
    }

  };
}
}

#else  // SUPERQUADRIC_ACTIVE_FLAG

SURFACE_MODEL_DUMMY(SURFACE_SUPERQUADRIC_MIDWAY, "surface superquadric/midway needs a build with SUPERQUADRIC_ACTIVE_FLAG")

#endif // SUPERQUADRIC_ACTIVE_FLAG

#endif // SURFACE_MODEL_SUPERQUADRIC_MIDWAY_H_
#endif // SURFACE_MODEL
