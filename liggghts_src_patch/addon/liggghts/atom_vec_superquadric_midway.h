/* ----------------------------------------------------------------------
   Add-on atom style `atom_style superquadric/midway` for LIGGGHTS 3.8.0.
   GPL v2 or later, like LIGGGHTS; see doc/atom_superquadric_midway.md.

   Stock atom_style superquadric (same per-atom data, communication, restart
   and data-file layout) plus a per-atom sqmidway::ParticleCache that
   surface superquadric/midway fills: the Shape with its evaluation path
   (sphere / ellipsoid / general), the Pose (rotation matrix) built once per
   particle and step instead of once per contact, and the solver counts of
   the current step, which compute superquadric/midway/diagnostics exposes
   to dump custom. The cache is never communicated: every rank fills it for
   its own local and ghost atoms.

   Before every run (init) it checks the shape of each local particle once:
   sqmidway::validateShape (semi-axes > 0 and in [1e-150, 1e150], blockiness
   in [2, 10], a finite volume) and finite, positive bounding radius, mass
   and moments of inertia, which LIGGGHTS derived from the shape. The first
   bad particle stops the run; the message names it, its type and the bad
   values. Particles inserted during
   a run are checked by surface superquadric/midway at their first contact.
------------------------------------------------------------------------- */

#ifdef SUPERQUADRIC_ACTIVE_FLAG
#ifdef ATOM_CLASS

AtomStyle(superquadric/midway,AtomVecSuperquadricMidway)

#else

#ifndef LMP_ATOM_VEC_SUPERQUADRIC_MIDWAY_H
#define LMP_ATOM_VEC_SUPERQUADRIC_MIDWAY_H

#include "atom_vec_superquadric.h"
#include "superquadric_midway_particle_cache.h"

namespace LAMMPS_NS {

class AtomVecSuperquadricMidway : public AtomVecSuperquadric {
 public:
  AtomVecSuperquadricMidway(class LAMMPS * lmp) : AtomVecSuperquadric(lmp) {}
  void init();
  void grow(int n);
  void copy(int i, int j, int delflag);
  bigint memory_usage();
  sqmidway::ParticleCache & particleCache() { return cache; }

 private:
  sqmidway::ParticleCache cache;
};

}

#endif // LMP_ATOM_VEC_SUPERQUADRIC_MIDWAY_H
#endif // ATOM_CLASS
#endif // SUPERQUADRIC_ACTIVE_FLAG
