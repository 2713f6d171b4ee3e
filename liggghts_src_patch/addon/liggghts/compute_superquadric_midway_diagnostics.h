/* ----------------------------------------------------------------------
   Add-on compute `compute ID group superquadric/midway/diagnostics` for
   LIGGGHTS 3.8.0. GPL v2 or later; see doc/atom_superquadric_midway.md.

   Per-atom array of the contact-solver counts that surface
   superquadric/midway recorded for each particle in the current step
   (pair and wall contacts; atoms outside the group get zeros):
     c_ID[1] solves, c_ID[2] Newton iterations (sum), c_ID[3] iterations of
     the worst solve, c_ID[4] fallbacks (line-searched restarts and
     bisections), c_ID[5] failures (no force applied), c_ID[6] of the
     solves, those with walls, c_ID[7] of the failures, those with walls.
   Needs atom_style superquadric/midway, which holds the counts.
   Use with dump custom (e.g. dump ... c_ID[2] c_ID[5]) or fix ave/atom.
------------------------------------------------------------------------- */

#ifdef SUPERQUADRIC_ACTIVE_FLAG
#ifdef COMPUTE_CLASS

ComputeStyle(superquadric/midway/diagnostics,ComputeSuperquadricMidwayDiagnostics)

#else

#ifndef LMP_COMPUTE_SUPERQUADRIC_MIDWAY_DIAGNOSTICS_H
#define LMP_COMPUTE_SUPERQUADRIC_MIDWAY_DIAGNOSTICS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeSuperquadricMidwayDiagnostics : public Compute {
 public:
  ComputeSuperquadricMidwayDiagnostics(class LAMMPS *, int &iarg, int narg, char **arg);
  ~ComputeSuperquadricMidwayDiagnostics();
  void init() {}
  void compute_peratom();
  double memory_usage();

 private:
  int nmax;
  double ** counts;
};

}

#endif // LMP_COMPUTE_SUPERQUADRIC_MIDWAY_DIAGNOSTICS_H
#endif // COMPUTE_CLASS
#endif // SUPERQUADRIC_ACTIVE_FLAG
