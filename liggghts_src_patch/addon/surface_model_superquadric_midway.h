/* ----------------------------------------------------------------------
   Add-on surface model `surface superquadric/midway` (ID 6) for LIGGGHTS 3.8.0
   (Wang & Ji 2019, Acta Phys. Sin. 68:234501, section 2). GPL v2 or later,
   like LIGGGHTS. A thin wrapper: the geometry is sqmidway::solvePairContact
   and sqmidway::contactWithPlane (superquadric_midway_kernels.h); see
   doc/surface_superquadric_midway.md.

   sidata fields
     reads  (pair): i, j, contact_history, v_i, v_j, omega_i, omega_j
                    (+ atom->x, quaternion, shape, blockiness, tag)
     reads  (wall): i, radi, contact_history, v_i, omega_i; primitive walls:
                    primitive_wall_type, primitive_wall_param, primitive_wall_omega;
                    meshes: en, contact_point, mesh, j (the triangle), v_j
     writes (both): is_non_spherical = true, deltan (overlap), en (unit,
                    from the partner into i), contact_point, curvature (the
                    typed per-step contract, contact_interface.h, patches/0010:
                    reff = the mean-curvature R* of eq. 6, capped; radius_i,
                    radius_j = the capped local radii R_i, R_j of sidata.i and
                    sidata.j at their surface points (wall: R_i, and 0), for
                    rolling_friction cdt/curvature (eq. 9); with energyConsistent
                    on and a normal model that declares its potential
                    (ContactCapabilities::normal_potential_exponent_ratio b/a), the
                    force on i and the torques on i and j per unit normal force,
                    -grad(delta + delta/((b/a) R*) R*), which hertz/curvature applies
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
     history: sqmidway_warm (state: 0 none, 1 apart, 2 touching; offset
              x/y/z, mu; last separating box axis + 1; the change of offset
              and mu over the last step, to extrapolate): the midway point of
              the previous step, relative to the centre of the particle
              with the lower tag, so both ranks and both orders of a pair
              solve the same problem; a touching pair skips the pre-screens;
              pairs: sqmidway_cull_* (a SeparationCertificate of an apart pair,
              superquadric_midway_culling.h). Only state kept from step to
              step: what one step computes for the next models is in curvature.
   Capabilities (ContactCapabilities, set in the constructor):
   surface_resolves_primitive_walls and surface_supplies_curvature.
   Walls: primitive planes and cylinders are detected and solved here, exactly
   (sqmidway::contactWithPlane, sqmidway::contactInsideCylinder): fix
   wall/gran (patches/0003, 0010) sees surface_resolves_primitive_walls and
   calls checkSurfaceIntersect for them instead of its tangent-plane test. Meshes: fix wall/gran detects the contact
   (resolveTriSuperquadricContact) and supplies the normal and a point of the
   face or edge plane; this model re-solves the overlap, the deepest point and
   R* exactly against the triangle's plane (face contacts, counted once per
   flat patch: superquadric_midway_mesh_patches.h) or stock's edge plane. The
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
#include "atom_vec_superquadric_midway.h"
#include "comm.h"
#include "error.h"
#include "fix_wall_gran.h"
#include "math_extra_liggghts_nonspherical.h"
#include "pair_gran.h"
#include "primitive_wall_definitions.h"
#include "tri_mesh.h"
#include "superquadric_midway_culling.h"
#include "superquadric_midway_kernels.h"
#include "superquadric_midway_mesh_patches.h"
#include "superquadric_midway_model_inputs.h"
#include "superquadric_midway_particle_cache.h"
#include "superquadric_midway_run_checks.h"  // printSolverSummary
#include "superquadric_midway_wall_gradient.h"
#include "update.h"
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace LIGGGHTS {
namespace ContactModels
{
  template<>
  class SurfaceModel<SURFACE_SUPERQUADRIC_MIDWAY> : public SurfaceModelBase
  {
    // The warm-start history: a state, the midway point (offset x/y/z, mu) and the last separating box axis + 1.
    enum { WARM_STATE = 0, WARM_X, WARM_Y, WARM_Z, WARM_MU, WARM_AXIS, WARM_DX, WARM_DY, WARM_DZ, WARM_DMU };
    // NONE: a new pair or a failed solve; APART: not touching, the other models' history cleared (a
    // midway point if WARM_MU > 0); TOUCHING: in contact at the stored midway point.
    enum { STATE_NONE = 0, STATE_APART = 1, STATE_TOUCHING = 2 };
    enum { WARM_VALUES = WARM_DMU + 1 };
    int warm_offset;
    int certificate_offset;  // pairs: a SeparationCertificate of an apart pair (superquadric_midway_culling.h)
    int others_offset;  // history values [others_offset, history_end) belong to the other models
    int history_end;
    bool wallModel;     // the model of a fix wall/gran (else of pair gran)
    sqmidway::SolverSettings solver;
    sqmidway::Diagnostics diag;
    bool warned_failure;
    bool inPass;  // between beginPass and endPass of the pair loop (see beginPass)
    sqmidway::ParticleCache own_cache;  // used with stock atom_style superquadric
    sqmidway::ParticleCache * cache;    // atom_style superquadric/midway's, or own_cache
    sqmidway::FlatPatchClaims patchClaims;  // meshes: the flat patches each particle touches in this pass
    std::vector<double> extents;  // in a pass, each particle's largest extent (separationCulling)
    bool warned_degenerate;

    const sqmidway::Shape & shapeOf(int k)
    {
      std::string bad;
      const sqmidway::Shape & shape = cache->shape(k, atom->shape[k], atom->blockiness[k], bad);
      if (!bad.empty()) error->one(FLERR, ("surface superquadric/midway: " + bad).c_str());
      return shape;
    }
    // The pose carries the world quadric of shape, which is shapeOf(k).
    const sqmidway::Pose & poseOf(int k, const sqmidway::Shape & shape)
    {
      return cache->pose(k, atom->x[k], atom->quaternion[k], shape);
    }
    void recordSolve(int k, int iterations, int fallbacks, bool failed)
    {
      cache->record(k, update->ntimestep, iterations, fallbacks, failed);
    }
    void recordWallSolve(int k, bool failed)
    {
      ++diag.wallSolves;
      if (failed) { ++diag.wallFailures; countFailure("wall"); }
      cache->recordWall(k, update->ntimestep, 0, failed);
    }
    static void put(const sqmidway::Vec3 & v, double * out) { out[0] = v.x; out[1] = v.y; out[2] = v.z; }
    void countFailure(const char * where)
    {
      if (!warned_failure) {
        warned_failure = true;
        char msg[200];
        snprintf(msg, sizeof msg, "surface superquadric/midway: a %s contact solve FAILED; no force applied "
                 "(counted, see the summary at exit)", where);
        error->warning(FLERR, msg);
      }
    }

  public:
    SurfaceModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * cmb) :
        SurfaceModelBase(lmp, hsetup, cmb), history_end(-1), wallModel(dynamic_cast<FixWallGran *>(hsetup) != NULL),
        warned_failure(false), inPass(false), cache(&own_cache), warned_degenerate(false),
        curvatureCapFactor(sqmidway::SolverSettings{}.curvatureCapFactor), energyConsistent(true), separationCulling(true),
        reffIsCurvature(false), potentialExponentRatio(0.0)
    {
      if (!atom->superquadric_flag)
        error->one(FLERR, "surface superquadric/midway needs atom_style superquadric or superquadric/midway");
      if (AtomVecSuperquadricMidway * avec = dynamic_cast<AtomVecSuperquadricMidway *>(atom->avec))
        cache = &avec->particleCache();
      warm_offset = hsetup->add_history_value("sqmidway_warm", "0");
      hsetup->add_history_value("sqmidway_wx", "0");
      hsetup->add_history_value("sqmidway_wy", "0");
      hsetup->add_history_value("sqmidway_wz", "0");
      hsetup->add_history_value("sqmidway_mu", "0");
      hsetup->add_history_value("sqmidway_axis", "0");
      for (const char * name : {"sqmidway_dwx", "sqmidway_dwy", "sqmidway_dwz", "sqmidway_dmu"})
        hsetup->add_history_value(name, "0");
      certificate_offset = -1;  // walls keep no certificate
      if (!wallModel) {
        certificate_offset = hsetup->add_history_value("sqmidway_cull_margin", "0");
        for (int k = 1; k < sqmidway::CERTIFICATE_VALUES; ++k)
          hsetup->add_history_value(("sqmidway_cull_" + std::to_string(k)).c_str(), "0");
      }
      others_offset = wallModel ? warm_offset + WARM_VALUES : certificate_offset + sqmidway::CERTIFICATE_VALUES;
      cmb->capabilities.surface_resolves_primitive_walls = true;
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
      potentialExponentRatio = energyConsistent ? cmb->capabilities.normal_potential_exponent_ratio : 0.0;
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
      if (sidata.is_wall) return primitiveWallContact(sidata);  // fix wall/gran, primitive walls (patches/0003)
      sidata.is_non_spherical = true;
      double * const hist = sidata.contact_history;
      const bool iFirst = atom->tag[sidata.i] <= atom->tag[sidata.j];
      const int a = iFirst ? sidata.i : sidata.j, b = iFirst ? sidata.j : sidata.i;
      if (!inPass) cache->reserve(atom->nmax);  // no reallocation below: shapeOf's references stay valid
      const double state = hist ? hist[warm_offset + WARM_STATE] : STATE_NONE;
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
        if (state > 0.5) {
          warm.offsetFromCentreI = sqmidway::Vec3{hist[warm_offset + WARM_X], hist[warm_offset + WARM_Y], hist[warm_offset + WARM_Z]};
          warm.mu = hist[warm_offset + WARM_MU];
          warm.offsetChange = sqmidway::Vec3{hist[warm_offset + WARM_DX], hist[warm_offset + WARM_DY], hist[warm_offset + WARM_DZ]};
          warm.muChange = hist[warm_offset + WARM_DMU];
          warm.touching = state > 1.5;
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
        // none for spheres (their closed form is cheaper than the certificate test) and without culling (so
        // that no stale certificate outlives a run without it)
        sqmidway::storeCertificate(separationCulling && !spheres
                                       ? sqmidway::certificateFor(shapeA, poseA, atom->quaternion[a], shapeB, poseB,
                                                                  atom->quaternion[b], c)
                                       : sqmidway::SeparationCertificate{},
                                   &hist[certificate_offset]);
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
      // A potential U = k R*^a delta^b (Hertz: a = 1/2, b = 5/2): -grad U = -F_n grad(delta + delta/((b/a) R*) R*),
      // F_n = dU/d(delta). Per unit F_n, in sidata's order of i and j.
      if (potentialExponentRatio > 0.0 &&
          sqmidway::potentialGradient(shapeA, poseA, shapeB, poseB, c,
                                      c.overlap / (potentialExponentRatio * c.effectiveRadius), solver, g)) {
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

    // A pair that does not touch: what surfacesClose does for spheres, which LIGGGHTS never calls for
    // superquadrics. The other models' history (e.g. the tangential spring) restarts from zero, and
    // the contact flag is cleared so that the pair's history is dropped at the next neighbour-list
    // build. Stock surface superquadric does neither: a stale tangential spring returns when a pair
    // touches again.
    void separated(SurfacesIntersectData & sidata)
    {
      if (sidata.contact_history)
        for (int k = others_offset; k < history_end; ++k) sidata.contact_history[k] = 0.0;
      if (sidata.contact_flags) *sidata.contact_flags = 0;
    }

    double wallVelocity[3];  // scratch for sidata.v_j: the wall's velocity at the current contact point

    // A point of the axis of a primitive cylinder, level with x along the axis. Stock's Cylinder<axis>
    // convention: param = (radius, centre coordinate (axis+1)%3, centre coordinate (axis+2)%3).
    static sqmidway::Vec3 cylinderAxisPoint(int axis, const double * param, sqmidway::Vec3 x)
    {
      x[(axis + 1) % 3] = param[1];
      x[(axis + 2) % 3] = param[2];
      return x;
    }

    // Stores a solved wall contact: deltan, contact_point, the curvature (R_i; the wall's own is 0) and,
    // with a declared potential, the force and torque per unit normal force, -grad(delta + delta/((b/a) R*) R*)
    // (superquadric_midway_wall_gradient.h). False, with zero overlap, if there is no contact or the
    // solve failed (counted).
    bool publishWallContact(SurfacesIntersectData & sidata, const sqmidway::WallContact & w,
                            const sqmidway::Shape & shape, const sqmidway::Pose & pose)
    {
      const bool contact = w.status == sqmidway::ContactStatus::CONTACT;
      recordWallSolve(sidata.i, w.status == sqmidway::ContactStatus::FAILED);
      sidata.deltan = contact ? w.overlap : 0.0;
      if (contact) put(w.contactPoint, sidata.contact_point);
      ContactCurvature & curvature = sidata.curvature;
      const double radius = w.particleRadius > 0.0 ? w.particleRadius : sidata.radi;
      curvature.reff = contact ? w.effectiveRadius : radius;
      curvature.radius_i = radius;
      curvature.radius_j = 0.0;
      curvature.gradient_valid = false;
      sqmidway::WallGradient g;
      if (contact && potentialExponentRatio > 0.0 &&
          sqmidway::wallPotentialGradient(shape, pose, w, w.overlap / (potentialExponentRatio * w.effectiveRadius),
                                          solver, g)) {
        curvature.gradient_valid = true;
        put(-1.0 * g.centre, &curvature.gradient[0]);
        put(-1.0 * g.rotation, &curvature.gradient[3]);
        put(sqmidway::Vec3{}, &curvature.gradient[6]);
      }
      return contact;
    }

    // A mesh triangle whose contact is counted elsewhere (or not at all): no force, and the other models'
    // history of this particle-triangle contact restarts from zero.
    void skipMeshContact(SurfacesIntersectData & sidata)
    {
      sidata.deltan = 0.0;
      sidata.curvature = ContactCurvature();
      sidata.curvature.reff = sidata.curvature.radius_i = sidata.radi;
      if (double * const hist = sidata.contact_history)
        for (int k = others_offset; k < history_end; ++k) hist[k] = 0.0;
    }

    // Primitive wall (fix wall/gran calls checkSurfaceIntersect with is_wall, patches/0003): the exact
    // contact with the plane, or with the inside of the cylinder, of sidata.primitive_wall_type/param.
    // Writes deltan, en, delta and contact_point (see publishWallContact); false if there is no contact.
    bool primitiveWallContact(SurfacesIntersectData & sidata)
    {
      using namespace PRIMITIVE_WALL_DEFINITIONS;
      sidata.is_non_spherical = true;
      cache->reserve(atom->nmax);  // no reallocation below: shapeOf's references stay valid
      const int i = sidata.i, type = sidata.primitive_wall_type;
      const double * const param = sidata.primitive_wall_param;
      const sqmidway::Vec3 x{atom->x[i][0], atom->x[i][1], atom->x[i][2]};
      const sqmidway::Shape & shape = shapeOf(i);
      const sqmidway::Pose & pose = poseOf(i, shape);
      sqmidway::WallContact w;
      if (type == XPLANE || type == YPLANE || type == ZPLANE) {
        sqmidway::Vec3 point = x, normal;
        point[type] = param[0];
        normal[type] = x[type] > param[0] ? 1.0 : -1.0;  // towards the particle's side, as stock's Plane
        w = sqmidway::contactWithPlane(shape, pose, point, normal, solver);
      } else if (type == XCYLINDER || type == YCYLINDER || type == ZCYLINDER) {
        const int axis = type - XCYLINDER;
        const double radius = param[0];  // > 0, checked by fix wall/gran (patches/0003)
        const sqmidway::Vec3 axisPoint = cylinderAxisPoint(axis, param, x);
        const double distance = norm(x - axisPoint);
        if (!(distance < radius)) {
          char msg[300];
          snprintf(msg, sizeof msg, "surface superquadric/midway: particle %d is outside the primitive %s (its centre "
                   "is %g from the axis, radius %g); only contacts with the inside of a cylinder are supported",
                   (int)atom->tag[i], wallString[type], distance, radius);
          error->one(FLERR, msg);
        }
        sqmidway::Vec3 direction;
        direction[axis] = 1.0;
        w = sqmidway::contactInsideCylinder(shape, pose, axisPoint, direction, radius, solver, diag);
      } else
        error->one(FLERR, "surface superquadric/midway: unknown primitive wall type");
      if (!publishWallContact(sidata, w, shape, pose)) return false;
      const sqmidway::Vec3 en = -w.normal;  // into the particle
      put(en, sidata.en);
      put(dot(x - w.contactPoint, en) * en, sidata.delta);  // fix wall/gran's compute_force takes en from it
      return true;
    }

    // In surfacesIntersect, after compute_force has set radi to the volume-equivalent radius and v_j to
    // the fix's wall velocity. Primitive walls were solved in primitiveWallContact; a cylinder turned by
    // `shear` moves with omega x r at the contact point.
    void wallContact(SurfacesIntersectData & sidata)
    {
      sidata.is_non_spherical = true;
      cache->reserve(atom->nmax);
      if (sidata.mesh) {
        meshContact(sidata);
      } else if (sidata.primitive_wall_omega) {
        const int axis = sidata.primitive_wall_type - PRIMITIVE_WALL_DEFINITIONS::XCYLINDER;
        const double * const om = sidata.primitive_wall_omega;
        const sqmidway::Vec3 cp{sidata.contact_point[0], sidata.contact_point[1], sidata.contact_point[2]};
        const sqmidway::Vec3 r = cp - cylinderAxisPoint(axis, sidata.primitive_wall_param, cp);
        put(cross(sqmidway::Vec3{om[0], om[1], om[2]}, r), wallVelocity);
        sidata.v_j = wallVelocity;
      }
      sidata.reff = reffIsCurvature ? sidata.curvature.reff : sidata.radi;
    }

    // A contact fix wall/gran found with triangle sidata.j (resolveTriSuperquadricContact), solved exactly
    // against a plane. A face contact (reported as one, or with the projection of the particle's deepest
    // point in the triangle): the triangle's own plane, once per plane for the particle, so a flat patch
    // of triangles counts once (superquadric_midway_mesh_patches.h). Otherwise an edge or corner contact:
    // the plane through the point of the edge or corner that fix wall/gran wrote to contact_point, normal
    // to the direction it reports (sidata.en). A moving mesh moves with the barycentric interpolation of
    // its node velocities at the new contact point.
    void meshContact(SurfacesIntersectData & sidata)
    {
      const int i = sidata.i, tri = sidata.j;
      double node[3][3], faceNormal[3];
      for (int k = 0; k < 3; ++k) sidata.mesh->node(tri, k, node[k]);
      const sqmidway::Vec3 a{node[0][0], node[0][1], node[0][2]}, b{node[1][0], node[1][1], node[1][2]},
                           c{node[2][0], node[2][1], node[2][2]};
      if (sqmidway::isDegenerateTriangle(a, b, c)) {
        ++diag.degenerateTriangles;
        warnDegenerate(sidata.mesh->id(tri));
        skipMeshContact(sidata);
        return;
      }
      const sqmidway::Shape & shape = shapeOf(i);
      const sqmidway::Pose & pose = poseOf(i, shape);
      sidata.mesh->surfaceNorm(tri, faceNormal);
      sqmidway::Vec3 face{faceNormal[0], faceNormal[1], faceNormal[2]};
      if (dot(pose.centre - a, face) < 0.0) face = -face;  // towards the particle
      const sqmidway::Vec3 reported{sidata.en[0], sidata.en[1], sidata.en[2]};
      sqmidway::WallContact w = sqmidway::contactWithPlane(shape, pose, a, face, solver);
      const sqmidway::Vec3 foot = w.particlePoint + w.overlap * face;  // the deepest point projected onto the plane
      const bool faceReported = std::fabs(dot(reported, face)) > 1.0 - 1e-12;
      if (faceReported || sqmidway::faceHoldsPoint(foot, a, b, c)) {
        if (!patchClaims.claim(i, atom->tag[i], update->ntimestep, tri, face, dot(face, a),
                               1e-9 * shape.volumeEquivalentRadius)) {
          ++diag.meshDuplicates;
          skipMeshContact(sidata);
          return;
        }
      } else {
        const sqmidway::Vec3 edgePoint{sidata.contact_point[0], sidata.contact_point[1], sidata.contact_point[2]};
        w = sqmidway::contactWithPlane(shape, pose, edgePoint, reported, solver);
      }
      if (!publishWallContact(sidata, w, shape, pose)) {
        skipMeshContact(sidata);
        return;
      }
      MultiVectorContainer<double,3,3> * const nodeVelocity =
          sidata.mesh->prop().getElementProperty<MultiVectorContainer<double,3,3> >("v");
      if (!nodeVelocity) return;  // a fixed mesh: v_j is zero
      const sqmidway::Vec3 weight = sqmidway::barycentricWeights(w.contactPoint, a, b, c);
      double ** const v = nodeVelocity->begin()[tri];
      for (int d = 0; d < 3; ++d) wallVelocity[d] = weight[0] * v[0][d] + weight[1] * v[1][d] + weight[2] * v[2][d];
      sidata.v_j = wallVelocity;
    }

    void warnDegenerate(int triangleId)
    {
      if (warned_degenerate) return;
      warned_degenerate = true;
      char msg[240];
      snprintf(msg, sizeof msg, "surface superquadric/midway: mesh triangle %d (and maybe others) is degenerate (zero "
               "area or a sliver): it gives no contact force (counted, see the summary at exit)", triangleId);
      error->warning(FLERR, msg);
    }

  protected:
    double curvatureCapFactor;
    bool energyConsistent;
    bool separationCulling;
    bool reffIsCurvature;  // the normal model takes sidata.reff to be the curvature R*
    double potentialExponentRatio;  // b/a of the normal model's potential with energyConsistent on; 0: no gradient
  };
}
}

#else  // SUPERQUADRIC_ACTIVE_FLAG

SURFACE_MODEL_DUMMY(SURFACE_SUPERQUADRIC_MIDWAY, "surface superquadric/midway needs a build with SUPERQUADRIC_ACTIVE_FLAG")

#endif // SUPERQUADRIC_ACTIVE_FLAG

#endif // SURFACE_MODEL_SUPERQUADRIC_MIDWAY_H_
#endif // SURFACE_MODEL
