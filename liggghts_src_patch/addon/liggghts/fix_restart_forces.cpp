/* ----------------------------------------------------------------------
   fix restart/forces: see fix_restart_forces.h.
------------------------------------------------------------------------- */

#include "fix_restart_forces.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "modify.h"
#include "update.h"
#include <cstdio>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char * const STORE_ID = "restart_forces_store";
const int NVALUES = 7;  // force (3), torque (3), stored flag
}

FixRestartForces::FixRestartForces(LAMMPS * lmp, int narg, char ** arg) :
  Fix(lmp, narg, arg), store(NULL), stored_step(-1.0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix restart/forces command: it takes no arguments (fix ID all restart/forces)");
  if (strcmp(arg[1], "all") != 0) error->all(FLERR, "fix restart/forces must be defined for group all");
  restart_global = 1;
  nevery = 1;
}

void FixRestartForces::post_create()
{
  // The property/atom is restored from a restart file when it is re-created with the same ID.
  store = static_cast<FixPropertyAtom *>(modify->find_fix_property(STORE_ID, "property/atom", "vector", NVALUES, 0, style, false));
  if (!store) {
    const char * fixarg[] = {STORE_ID, "all", "property/atom", STORE_ID, "vector", "yes", "no", "no",
                             "0", "0", "0", "0", "0", "0", "0"};
    store = modify->add_fix_property_atom(8 + NVALUES, const_cast<char **>(fixarg), style);
  }
}

int FixRestartForces::setmask()
{
  return END_OF_STEP;
}

void FixRestartForces::init()
{
  // The stored total replaces the recomputed one in setup: no force may be added after this fix's setup.
  const int me = modify->find_fix(id);
  for (int k = me + 1; k < modify->nfix; ++k)
    if (modify->fmask[k] & (POST_FORCE | PRE_FORCE)) {
      char msg[300];
      snprintf(msg, sizeof msg, "fix restart/forces must be defined after every fix that adds forces; "
               "fix %s (%s) comes after it", modify->fix[k]->id, modify->fix[k]->style);
      error->all(FLERR, msg);
    }
}

void FixRestartForces::setup(int)
{
  if (stored_step != static_cast<double>(update->ntimestep)) return;
  double ** const f = atom->f, ** const torque = atom->torque_flag ? atom->torque : NULL;
  double ** const saved = store->array_atom;
  int restored = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (saved[i][6] != 1.0) continue;
    for (int k = 0; k < 3; ++k) {
      f[i][k] = saved[i][k];
      if (torque) torque[i][k] = saved[i][3 + k];
    }
    ++restored;
  }
  int total = 0;
  MPI_Allreduce(&restored, &total, 1, MPI_INT, MPI_SUM, world);
  if (comm->me == 0 && screen)
    fprintf(screen, "fix restart/forces: the forces of %d particles at step " BIGINT_FORMAT " restored\n",
            total, update->ntimestep);
}

void FixRestartForces::end_of_step()
{
  double ** const f = atom->f, ** const torque = atom->torque_flag ? atom->torque : NULL;
  double ** const saved = store->array_atom;
  for (int i = 0; i < atom->nlocal; ++i) {
    for (int k = 0; k < 3; ++k) {
      saved[i][k] = f[i][k];
      saved[i][3 + k] = torque ? torque[i][k] : 0.0;
    }
    saved[i][6] = 1.0;
  }
  stored_step = static_cast<double>(update->ntimestep);
}

void FixRestartForces::write_restart(FILE * fp)
{
  if (comm->me != 0) return;
  const int size = sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&stored_step, sizeof(double), 1, fp);
}

void FixRestartForces::restart(char * buf)
{
  stored_step = reinterpret_cast<double *>(buf)[0];
}
