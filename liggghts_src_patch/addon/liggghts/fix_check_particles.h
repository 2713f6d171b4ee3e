/* ----------------------------------------------------------------------
   Add-on `fix ID group check/particles [every N]` for LIGGGHTS 3.8.0. GPL v2
   or later; see doc/fix_check_particles.md.

   Stops the run, naming the particle, the value and the step, when a local
   particle has a non-finite position, velocity, angular velocity or
   quaternion, or has left the box along a fixed boundary (checked after
   each move, before LIGGGHTS could drop it), or has a non-finite force or
   torque (checked at the end of the step); at step 0 all of it after the
   setup's forces. Works with every atom style and contact model (arrays a
   style lacks are skipped). The checks are sqmidway::requireFinite and
   requireFiniteAndInside (superquadric_midway_run_checks.h).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(check/particles,FixCheckParticles)

#else

#ifndef LMP_FIX_CHECK_PARTICLES_H
#define LMP_FIX_CHECK_PARTICLES_H

#include "fix.h"

namespace LAMMPS_NS {

class FixCheckParticles : public Fix {
 public:
  FixCheckParticles(class LAMMPS *, int, char **);
  int setmask();
  void setup(int vflag);
  void post_integrate();
  void end_of_step();

 private:
  bool due() const;
  void checkMotion();
  void checkForces();
};

}

#endif // LMP_FIX_CHECK_PARTICLES_H
#endif // FIX_CLASS
