/* ----------------------------------------------------------------------
   Add-on surface model `surface superquadric/midway` (ID 6) for LIGGGHTS 3.8.0
   (Wang & Ji 2019, Acta Phys. Sin. 68:234501, section 2). GPL v2 or later,
   like LIGGGHTS. A thin wrapper: the geometry is sqmidway::solvePairContact
   and sqmidway::contactWithPlane (superquadric_midway_kernels.h); see
   doc/surface_superquadric_midway.md.

   sidata fields
     reads  (pair): i, j, contact_history, v_i, v_j, omega_i, omega_j
                    (+ atom->x, quaternion, shape, blockiness, tag)
     reads  (wall): i, en, deltan, contact_point, delta, radi, mesh,
                    contact_history, v_i, v_j, omega_i
     writes (both): is_non_spherical = true, deltan (overlap), en (unit,
                    from the partner into i), contact_point, reff (the
                    volume-equivalent R* = radi radj/(radi+radj), wall: radi,
                    i.e. what stock `hertz` uses with stock `surface
                    superquadric` and curvatureLimitFactor 0), vn, vtr1-3,
                    wr1-3, cri, crj (stock surfacesIntersectNonSpherical)
     writes (pair, not touching): contact_flags = 0 and the other models'
                    history values = 0 (what surfacesClose does for spheres)
     per particle:  shape, pose and solver counts in sqmidway::ParticleCache
                    (atom_style superquadric/midway's, else its own)
     history: sqmidway_warm (flag, offset x/y/z, mu): the midway point of
              the previous step, relative to the centre of the particle
              with the lower tag, so both ranks and both orders of a pair
              solve the same problem; sqmidway_reff: the mean-curvature R*
              (eq. 6, capped) for `hertz/curvature`, published through
              cmb->add_history_offset("sqmidway_reff"); sqmidway_ri, sqmidway_rj:
              the capped local radii R_i, R_j of sidata.i and sidata.j at their
              surface points (wall: R_i, and 0), for rolling_friction
              cdt/curvature (eq. 9).
   Walls: fix wall/gran detects superquadric-wall contacts itself (stock
   plane_intersection / resolveTriSuperquadricContact) and supplies the
   normal and a point of the (tangent) plane; this model then re-solves the
   overlap, the deepest point and R* exactly against that plane with
   sqmidway::contactWithPlane.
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
#include "math_extra_liggghts_nonspherical.h"
#include "pair_gran.h"
#include "superquadric_midway_kernels.h"
#include "superquadric_midway_particle_cache.h"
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
    enum { WARM_FLAG = 0, WARM_X, WARM_Y, WARM_Z, WARM_MU };
    int warm_offset;
    int reff_offset;
    int radius_offset;  // local radii of sidata.i and sidata.j at their surface points
    int history_end;    // pair history values [radius_offset + 2, history_end) belong to the other models
    sqmidway::SolverSettings solver;
    sqmidway::Diagnostics diag;
    bool warned_failure;
    sqmidway::ParticleCache own_cache;  // used with stock atom_style superquadric
    sqmidway::ParticleCache * cache;    // atom_style superquadric/midway's, or own_cache

    const sqmidway::Shape & shapeOf(int k)
    {
      std::string bad;
      const sqmidway::Shape & shape = cache->shape(k, atom->shape[k], atom->blockiness[k], bad);
      if (!bad.empty()) error->one(FLERR, ("surface superquadric/midway: " + bad).c_str());
      return shape;
    }
    sqmidway::Pose poseOf(int k) { return cache->pose(k, atom->x[k], atom->quaternion[k]); }
    void recordSolve(int k, int iterations, std::uint64_t fallbacksBefore, bool failed)
    {
      const std::uint64_t fallbacks = diag.dampedFallbacks + diag.robustFallbacks - fallbacksBefore;
      cache->record(k, update->ntimestep, iterations, static_cast<int>(fallbacks), failed);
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
        SurfaceModelBase(lmp, hsetup, cmb), history_end(-1), warned_failure(false), cache(&own_cache),
        curvatureCapFactor(10.0)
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
      reff_offset = hsetup->add_history_value("sqmidway_reff", "0");
      cmb->add_history_offset("sqmidway_reff", reff_offset);
      radius_offset = hsetup->add_history_value("sqmidway_ri", "0");
      hsetup->add_history_value("sqmidway_rj", "0");
      cmb->add_history_offset("sqmidway_ri", radius_offset);
    }

    ~SurfaceModel()
    {
      if (comm->me == 0 && screen && (diag.coldSolves + diag.warmSolves + diag.closedFormSolves) > 0)
        fprintf(screen, "surface superquadric/midway (rank 0): %llu closed-form sphere solves, %llu bounding-box "
                "rejections, %llu cold solves (mean %.2f Newton iterations), "
                "%llu warm solves (mean %.2f), %llu line-searched and %llu bisection fallbacks, %llu failures\n",
                (unsigned long long)diag.closedFormSolves, (unsigned long long)diag.prescreened,
                (unsigned long long)diag.coldSolves, diag.meanColdIterations(),
                (unsigned long long)diag.warmSolves, diag.meanWarmIterations(),
                (unsigned long long)diag.dampedFallbacks, (unsigned long long)diag.robustFallbacks,
                (unsigned long long)diag.failures);
    }

    inline void registerSettings(Settings & settings)
    {
      settings.registerDoubleSetting("curvatureCapFactor", curvatureCapFactor, 10.0);
    }

    inline void postSettings(IContactHistorySetup * hsetup, ContactModelBase *)
    {
      // All models have registered their history by now (constructors run before postSettings).
      if (PairGran * pair = dynamic_cast<PairGran *>(hsetup)) history_end = pair->dnum_pair();
      const std::string bad = sqmidway::validateCurvatureCapFactor(curvatureCapFactor);
      if (!bad.empty()) error->all(FLERR, ("surface superquadric/midway: curvatureCapFactor: " + bad).c_str());
      solver.curvatureCapFactor = curvatureCapFactor;
    }

    inline void connectToProperties(PropertyRegistry &) {}

    // Pair narrow phase: the midway-point solve, in the canonical order (lower tag first).
    inline bool checkSurfaceIntersect(SurfacesIntersectData & sidata)
    {
      sidata.is_non_spherical = true;
      double * const hist = sidata.contact_history;
      const bool iFirst = atom->tag[sidata.i] <= atom->tag[sidata.j];
      const int a = iFirst ? sidata.i : sidata.j, b = iFirst ? sidata.j : sidata.i;
      cache->reserve(atom->nmax);  // no reallocation below: shapeOf's references stay valid
      const sqmidway::Pose poseA = poseOf(a), poseB = poseOf(b);

      sqmidway::MidwayPoint warm;
      const bool haveWarm = hist && hist[warm_offset + WARM_FLAG] > 0.5;
      if (haveWarm) {
        warm.offsetFromCentreI = sqmidway::Vec3{hist[warm_offset + WARM_X], hist[warm_offset + WARM_Y], hist[warm_offset + WARM_Z]};
        warm.mu = hist[warm_offset + WARM_MU];
      }
      const std::uint64_t fallbacksBefore = diag.dampedFallbacks + diag.robustFallbacks;
      const sqmidway::PairContact c =
          sqmidway::solvePairContact(shapeOf(a), poseA, shapeOf(b), poseB, haveWarm ? &warm : nullptr, solver, diag);
      const bool failed = c.status == sqmidway::ContactStatus::FAILED;
      recordSolve(sidata.i, c.iterations, fallbacksBefore, failed);
      if (sidata.j < atom->nlocal) recordSolve(sidata.j, c.iterations, fallbacksBefore, failed);

      if (failed) countFailure("pair");
      if (hist) {
        const bool usable = !failed && sqmidway::isUsable(c.midway);
        hist[warm_offset + WARM_FLAG] = usable ? 1.0 : 0.0;  // otherwise the next step starts cold
        if (usable) {
          put(c.midway.offsetFromCentreI, &hist[warm_offset + WARM_X]);
          hist[warm_offset + WARM_MU] = c.midway.mu;
        }
      }
      if (c.status != sqmidway::ContactStatus::CONTACT) {
        separated(sidata);
        return false;
      }

      // c.normal points out of a into b; sidata.en points from j into i.
      const double sign = iFirst ? -1.0 : 1.0;
      put(sign * c.normal, sidata.en);
      put(c.contactPoint, sidata.contact_point);
      sidata.deltan = c.overlap;
      sidata.reff = sidata.radi * sidata.radj / (sidata.radi + sidata.radj);
      if (hist) {
        hist[reff_offset] = c.effectiveRadius;
        hist[radius_offset] = iFirst ? c.radiusI : c.radiusJ;
        hist[radius_offset + 1] = iFirst ? c.radiusJ : c.radiusI;
      }
      return true;
    }

    inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData &, ForceData &)
    {
      if (sidata.is_wall) wallContact(sidata);
      MathExtraLiggghtsNonspherical::surfacesIntersectNonSpherical(sidata, atom->x);
    }

    inline void endSurfacesIntersect(SurfacesIntersectData &, TriMesh *, double * const) {}
    inline void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}
    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    inline void tally_pp(double, int, int, int) {}
    inline void tally_pw(double, int, int, int) {}

  private:
    // A pair that does not touch: what surfacesClose does for spheres, which LIGGGHTS never calls for
    // superquadrics. The other models' history (e.g. the tangential spring) restarts from zero, and
    // the contact flag is cleared so that the pair's history is dropped at the next neighbour-list
    // build. Stock surface superquadric does neither: a stale tangential spring returns when a pair
    // touches again.
    void separated(SurfacesIntersectData & sidata)
    {
      if (sidata.contact_history)
        for (int k = radius_offset + 2; k < history_end; ++k) sidata.contact_history[k] = 0.0;
      if (sidata.contact_flags) *sidata.contact_flags = 0;
    }

    // fix wall/gran found the contact; re-solve it against the plane it reports. sidata.en is the
    // plane normal into the particle side. A point of the plane: for a primitive wall the foot of the
    // centre (x_i - sidata.delta), for a mesh the face/edge point resolveTriSuperquadricContact wrote.
    void wallContact(SurfacesIntersectData & sidata)
    {
      sidata.is_non_spherical = true;
      const int i = sidata.i;
      const sqmidway::Vec3 m{sidata.en[0], sidata.en[1], sidata.en[2]};
      sqmidway::Vec3 p{sidata.contact_point[0], sidata.contact_point[1], sidata.contact_point[2]};
      if (!sidata.mesh)
        p = sqmidway::Vec3{atom->x[i][0] - sidata.delta[0], atom->x[i][1] - sidata.delta[1], atom->x[i][2] - sidata.delta[2]};
      cache->reserve(atom->nmax);
      const sqmidway::WallContact w = sqmidway::contactWithPlane(shapeOf(i), poseOf(i), p, m, solver);
      recordSolve(i, 0, diag.dampedFallbacks + diag.robustFallbacks, w.status == sqmidway::ContactStatus::FAILED);
      sidata.reff = sidata.radi;
      if (w.status == sqmidway::ContactStatus::CONTACT) {
        sidata.deltan = w.overlap;
        put(w.contactPoint, sidata.contact_point);
        if (sidata.contact_history) {
          sidata.contact_history[reff_offset] = w.effectiveRadius;
          sidata.contact_history[radius_offset] = w.particleRadius;
          sidata.contact_history[radius_offset + 1] = 0.0;  // a wall has no curvature radius of its own here
        }
      } else {
        // stock detection and the exact plane disagree at grazing incidence, or the solve failed: no force
        if (w.status == sqmidway::ContactStatus::FAILED) { ++diag.failures; countFailure("wall"); }
        sidata.deltan = 0.0;
        if (sidata.contact_history) {
          sidata.contact_history[reff_offset] = w.particleRadius > 0.0 ? w.particleRadius : sidata.radi;
          sidata.contact_history[radius_offset] = sidata.contact_history[reff_offset];
          sidata.contact_history[radius_offset + 1] = 0.0;
        }
      }
    }

  protected:
    double curvatureCapFactor;
  };
}
}

#else  // SUPERQUADRIC_ACTIVE_FLAG

SURFACE_MODEL_DUMMY(SURFACE_SUPERQUADRIC_MIDWAY, "surface superquadric/midway needs a build with SUPERQUADRIC_ACTIVE_FLAG")

#endif // SUPERQUADRIC_ACTIVE_FLAG

#endif // SURFACE_MODEL_SUPERQUADRIC_MIDWAY_H_
#endif // SURFACE_MODEL
