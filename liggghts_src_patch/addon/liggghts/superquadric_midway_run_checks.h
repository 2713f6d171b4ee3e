/* ----------------------------------------------------------------------
   Run-level checks (fix check/particles) and the solver summary of `surface superquadric/midway`
   for LIGGGHTS 3.8.0. GPL v2 or later, like LIGGGHTS.

   requireFinite, requireFiniteAndInside (used by fix check/particles):
   stop the run with error->one, on the rank that owns the particle, naming
   the particle, the value and the step, instead of letting a NaN spread or
   LIGGGHTS drop the particle (silently with thermo_modify lost ignore).
   printSolverSummary: one line per model (the pair style's, each wall
   fix's), the counters summed over all ranks with MPI_Allreduce.
------------------------------------------------------------------------- */

#ifndef SUPERQUADRIC_MIDWAY_RUN_CHECKS_H_
#define SUPERQUADRIC_MIDWAY_RUN_CHECKS_H_

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "lammps.h"
#include "lmptype.h"
#include "update.h"
#include "superquadric_midway_contact.h"
#include <mpi.h>
#include <cmath>
#include <cstdio>

namespace sqmidway {

// Stops the run at the first local particle with a non-finite value in a (aValues per particle) or b
// (bValues; an array the atom style does not have is null and skipped). `who` starts the message.
inline void requireFinite(LAMMPS_NS::LAMMPS * lmp, const char * who, const char * what, double ** a, int aValues,
                          double ** b, int bValues)
{
  LAMMPS_NS::Atom * const atom = lmp->atom;
  for (int k = 0; k < atom->nlocal; ++k) {
    double sum = 0.0;
    for (int v = 0; a && v < aValues; ++v) sum += a[k][v];
    for (int v = 0; b && v < bValues; ++v) sum += b[k][v];
    if (std::isfinite(sum)) continue;
    char msg[400];
    int used = snprintf(msg, sizeof msg, "%s: particle %d has a non-finite %s at step " BIGINT_FORMAT " (", who,
                        (int)atom->tag[k], what, lmp->update->ntimestep);
    for (int v = 0; a && v < aValues && used < 380; ++v) used += snprintf(msg + used, sizeof msg - used, v ? " %g" : "%g", a[k][v]);
    for (int v = 0; b && v < bValues && used < 380; ++v) used += snprintf(msg + used, sizeof msg - used, v ? " %g" : "; %g", b[k][v]);
    snprintf(msg + used, sizeof msg - used, ")");
    lmp->error->one(FLERR, msg);
  }
}

// Every local particle has a finite position, velocity, angular velocity and quaternion (those the atom
// style has), and lies inside the box along its fixed (`f`) boundaries.
inline void requireFiniteAndInside(LAMMPS_NS::LAMMPS * lmp, const char * who)
{
  LAMMPS_NS::Atom * const atom = lmp->atom;
  LAMMPS_NS::Domain * const domain = lmp->domain;
  requireFinite(lmp, who, "position or velocity", atom->x, 3, atom->v, 3);
  requireFinite(lmp, who, "angular velocity or quaternion", atom->omega, 3, atom->quaternion, 4);
  for (int d = 0; d < 3; ++d) {
    if (domain->boundary[d][0] != 1 && domain->boundary[d][1] != 1) continue;  // periodic or shrink-wrapped
    for (int k = 0; k < atom->nlocal; ++k)
      if (atom->x[k][d] < domain->boxlo[d] || atom->x[k][d] > domain->boxhi[d]) {
        char msg[300];
        snprintf(msg, sizeof msg, "%s: particle %d left the simulation box at step " BIGINT_FORMAT
                 " (%c = %g, box %g to %g)", who, (int)atom->tag[k], lmp->update->ntimestep, "xyz"[d],
                 atom->x[k][d], domain->boxlo[d], domain->boxhi[d]);
        lmp->error->one(FLERR, msg);
      }
  }
}

// Collective: every rank destroys its models together (at exit, or by pair_style / unfix).
inline void printSolverSummary(LAMMPS_NS::LAMMPS * lmp, const Diagnostics & d, bool walls)
{
  unsigned long long local[] = {d.closedFormSolves, d.prescreened, d.culled, d.coldSolves, d.coldIterations, d.warmSolves,
                                d.warmIterations, d.dampedFallbacks, d.robustFallbacks, d.failures, d.failedTouching,
                                d.wallSolves, d.wallFallbacks, d.wallFailures, d.meshDuplicates, d.degenerateTriangles};
  const int count = sizeof local / sizeof local[0];
  unsigned long long t[count];
  MPI_Allreduce(local, t, count, MPI_UNSIGNED_LONG_LONG, MPI_SUM, lmp->world);
  // from MPI, not lmp->comm: LAMMPS deletes comm before force, whose pair style runs this at exit
  int rank = 0, ranks = 1;
  MPI_Comm_rank(lmp->world, &rank);
  MPI_Comm_size(lmp->world, &ranks);
  if (rank != 0) return;
  auto mean = [](unsigned long long sum, unsigned long long n) { return n ? double(sum) / double(n) : 0.0; };
  char line[700];
  if (!walls && t[0] + t[1] + t[2] + t[3] + t[5] > 0)
    snprintf(line, sizeof line, "surface superquadric/midway, pairs (sum over %d ranks): %llu closed-form sphere solves, "
             "%llu pre-screen rejections, %llu cold solves (mean %.2f Newton iterations), %llu warm solves (mean %.2f), "
             "%llu line-searched and %llu bisection fallbacks, %llu failures (%llu of touching pairs, history kept), "
             "%llu culled pairs\n",
             ranks, t[0], t[1], t[3], mean(t[4], t[3]), t[5], mean(t[6], t[5]), t[7], t[8], t[9], t[10], t[2]);
  else if (walls && t[11] > 0)
    snprintf(line, sizeof line, "surface superquadric/midway, walls (sum over %d ranks): %llu wall contact solves, "
             "%llu cylinder refinements, %llu failures, %llu mesh triangles skipped as the same flat patch, "
             "%llu contacts with degenerate triangles skipped\n",
             ranks, t[11], t[12], t[13], t[14], t[15]);
  else
    return;
  if (lmp->screen) fputs(line, lmp->screen);
  if (lmp->logfile) fputs(line, lmp->logfile);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_RUN_CHECKS_H_
