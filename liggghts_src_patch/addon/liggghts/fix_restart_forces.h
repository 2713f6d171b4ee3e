/* ----------------------------------------------------------------------
   Add-on `fix ID all restart/forces` for LIGGGHTS 3.8.0. GPL v2 or later;
   see doc/fix_restart_forces.md.

   Makes a continued run (after read_restart, or a second `run` command)
   reproduce the uninterrupted run. LIGGGHTS's Verlet::setup recomputes the
   forces of the current step with the full-step velocity v(n), while
   inside a run the force of step n was computed with the half-step
   velocity v(n-1/2); velocity-dependent forces (damping) therefore differ
   on the first step of every run. This fix stores the total force and
   torque of every particle at the end of each step (in a property/atom
   that goes into restart files) and, in the setup of a run that starts at
   the step they were stored at, puts them back in place of the recomputed
   ones. It must be defined after every fix that adds forces (checked).
   Atoms created after the forces were stored keep their recomputed force.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(restart/forces,FixRestartForces)

#else

#ifndef LMP_FIX_RESTART_FORCES_H
#define LMP_FIX_RESTART_FORCES_H

#include "fix.h"

namespace LAMMPS_NS {

class FixRestartForces : public Fix {
 public:
  FixRestartForces(class LAMMPS *, int, char **);
  void post_create();
  int setmask();
  void init();
  void setup(int vflag);
  void end_of_step();
  void write_restart(FILE *);
  void restart(char *);

 private:
  class FixPropertyAtom * store;  // per atom: fx fy fz tx ty tz, and 1 once stored
  double stored_step;             // the step the stored forces belong to (-1: none)
};

}

#endif // LMP_FIX_RESTART_FORCES_H
#endif // FIX_CLASS
