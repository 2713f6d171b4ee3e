/* ----------------------------------------------------------------------
   compute superquadric/midway/diagnostics: see its header.
------------------------------------------------------------------------- */

#ifdef SUPERQUADRIC_ACTIVE_FLAG

#include "compute_superquadric_midway_diagnostics.h"
#include "atom.h"
#include "atom_vec_superquadric_midway.h"
#include "error.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeSuperquadricMidwayDiagnostics::ComputeSuperquadricMidwayDiagnostics(LAMMPS * lmp, int & iarg, int narg, char ** arg) :
  Compute(lmp, iarg, narg, arg), nmax(0), counts(NULL)
{
  if (narg != iarg)
    error->all(FLERR, "Illegal compute superquadric/midway/diagnostics command: it takes no arguments");
  if (!dynamic_cast<AtomVecSuperquadricMidway *>(atom->avec))
    error->all(FLERR, "compute superquadric/midway/diagnostics needs atom_style superquadric/midway "
               "(it holds the per-particle solver counts)");
  peratom_flag = 1;
  size_peratom_cols = 7;
}

ComputeSuperquadricMidwayDiagnostics::~ComputeSuperquadricMidwayDiagnostics()
{
  memory->destroy(counts);
}

void ComputeSuperquadricMidwayDiagnostics::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(counts);
    nmax = atom->nmax;
    memory->create(counts, nmax, size_peratom_cols, "superquadric/midway/diagnostics:counts");
    array_atom = counts;
  }
  const sqmidway::ParticleCache & cache = static_cast<AtomVecSuperquadricMidway *>(atom->avec)->particleCache();
  for (int i = 0; i < atom->nlocal; ++i) {
    const sqmidway::SolverCounts c = (atom->mask[i] & groupbit) ? cache.counts(i, update->ntimestep)
                                                                 : sqmidway::SolverCounts{};
    counts[i][0] = c.solves;
    counts[i][1] = c.newtonIterations;
    counts[i][2] = c.maxIterations;
    counts[i][3] = c.fallbacks;
    counts[i][4] = c.failures;
    counts[i][5] = c.wallSolves;
    counts[i][6] = c.wallFailures;
  }
}

double ComputeSuperquadricMidwayDiagnostics::memory_usage()
{
  return static_cast<double>(nmax) * size_peratom_cols * sizeof(double);
}

#endif // SUPERQUADRIC_ACTIVE_FLAG
