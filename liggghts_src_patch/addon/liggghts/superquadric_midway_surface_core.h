/* ----------------------------------------------------------------------
   What both halves of `surface superquadric/midway` share: the particle
   access (each particle's validated shape and pose in the ParticleCache of
   atom_style superquadric/midway, or the model's own), the solver settings,
   the solver counts, the model's settings and the history range of the other
   models. surface_model_superquadric_midway.h (the pair adapter and the
   LIGGGHTS interface) derives from superquadric_midway_wall_contacts.h (the
   wall adapter), which derives from this. GPL v2 or later, like LIGGGHTS.

   sidata fields: none (see the two adapters).
------------------------------------------------------------------------- */

#ifndef SUPERQUADRIC_MIDWAY_SURFACE_CORE_H_
#define SUPERQUADRIC_MIDWAY_SURFACE_CORE_H_

#include "surface_model_base.h"
#include "atom.h"
#include "atom_vec_superquadric_midway.h"
#include "error.h"
#include "fix_wall_gran.h"
#include "update.h"
#include "superquadric_midway_kernels.h"
#include "superquadric_midway_particle_cache.h"
#include <cstdio>
#include <string>

namespace LIGGGHTS {
namespace ContactModels
{
  class SqmidwaySurfaceCore : public SurfaceModelBase
  {
  protected:
    SqmidwaySurfaceCore(LAMMPS * lmp, IContactHistorySetup * hsetup, ContactModelBase * cmb) :
        SurfaceModelBase(lmp, hsetup, cmb), own_begin(-1), own_end(-1), history_end(-1),
        wallModel(dynamic_cast<FixWallGran *>(hsetup) != NULL), warned_failure(false), cache(&own_cache),
        curvatureCapFactor(sqmidway::SolverSettings{}.curvatureCapFactor), energyConsistent(true),
        separationCulling(true), reffIsCurvature(false), radiusWeight(NULL)
    {
      if (!atom->superquadric_flag)
        error->one(FLERR, "surface superquadric/midway needs atom_style superquadric or superquadric/midway");
      if (AtomVecSuperquadricMidway * avec = dynamic_cast<AtomVecSuperquadricMidway *>(atom->avec))
        cache = &avec->particleCache();
    }

    // This model's history values are [own_begin, own_end) of a contact's [0, history_end); the other
    // models' values are the rest, wherever LIGGGHTS placed them.
    int own_begin, own_end;
    int history_end;
    // A contact that has ended: the other models' history (e.g. the tangential spring) restarts from zero,
    // what their surfacesClose does for spheres, which LIGGGHTS never calls for superquadrics.
    void clearOtherModelsHistory(double * hist) const
    {
      for (int k = 0; k < own_begin; ++k) hist[k] = 0.0;
      for (int k = own_end; k < history_end; ++k) hist[k] = 0.0;
    }
    bool wallModel;     // the model of a fix wall/gran (else of pair gran)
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

    double curvatureCapFactor;
    bool energyConsistent;
    bool separationCulling;
    bool reffIsCurvature;  // the normal model takes sidata.reff to be the curvature R*
    // the normal model's w(delta, R*) of its potential (ContactCapabilities) with energyConsistent on; NULL: no gradient
    double (*radiusWeight)(double overlap, double reff);
  };
}
}

#endif // SUPERQUADRIC_MIDWAY_SURFACE_CORE_H_
