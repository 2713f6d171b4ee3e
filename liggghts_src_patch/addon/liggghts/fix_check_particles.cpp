/* ----------------------------------------------------------------------
   fix check/particles: see fix_check_particles.h.
------------------------------------------------------------------------- */

#include "fix_check_particles.h"
#include "atom.h"
#include "error.h"
#include "update.h"
#include "superquadric_midway_run_checks.h"
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char * const WHO = "fix check/particles";
}

FixCheckParticles::FixCheckParticles(LAMMPS * lmp, int narg, char ** arg) : Fix(lmp, narg, arg)
{
  nevery = 1;
  if (narg >= 2 && strcmp(arg[1], "all") != 0)
    error->all(FLERR, "fix check/particles must be defined for group all (it checks every particle)");
  if (narg == 5 && strcmp(arg[3], "every") == 0) {
    char * end = NULL;
    const long value = strtol(arg[4], &end, 10);
    if (end == arg[4] || *end != '\0' || value < 1 || value > 1000000000) {
      char msg[300];
      snprintf(msg, sizeof msg, "fix check/particles: every needs a whole number of steps >= 1 (got '%s')", arg[4]);
      error->all(FLERR, msg);
    }
    nevery = static_cast<int>(value);
  } else if (narg != 3) {
    error->all(FLERR, "Illegal fix check/particles command: fix ID group check/particles [every N]");
  }
}

int FixCheckParticles::setmask()
{
  return POST_INTEGRATE | END_OF_STEP;
}

bool FixCheckParticles::due() const
{
  return update->ntimestep % nevery == 0;
}

void FixCheckParticles::checkMotion()
{
  sqmidway::requireFiniteAndInside(lmp, WHO);
}

void FixCheckParticles::checkForces()
{
  sqmidway::requireFinite(lmp, WHO, "force or torque", atom->f, 3, atom->torque, 3);
}

void FixCheckParticles::setup(int)
{
  checkMotion();
  checkForces();
}

void FixCheckParticles::post_integrate()
{
  if (due()) checkMotion();
}

void FixCheckParticles::end_of_step()
{
  checkForces();
}
