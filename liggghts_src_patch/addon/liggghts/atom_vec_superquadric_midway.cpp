/* ----------------------------------------------------------------------
   atom_style superquadric/midway: see atom_vec_superquadric_midway.h.
------------------------------------------------------------------------- */

#ifdef SUPERQUADRIC_ACTIVE_FLAG

#include "atom_vec_superquadric_midway.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "superquadric_midway_shape.h"
#include <mpi.h>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using namespace LAMMPS_NS;

namespace {
// What LIGGGHTS derived from a valid shape can still overflow (mass and inertia scale with a^3 and a^5).
std::string validateDerivedSize(double boundingRadius, double mass, const double * inertia)
{
  const auto usable = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (usable(boundingRadius) && usable(mass) && usable(inertia[0]) && usable(inertia[1]) && usable(inertia[2])) return "";
  char msg[256];
  snprintf(msg, sizeof msg, "bounding radius %g, mass %g and moments of inertia (%g, %g, %g) must be finite and > 0",
           boundingRadius, mass, inertia[0], inertia[1], inertia[2]);
  return msg;
}
}

// Reported collectively (error->all, which flushes the screen and the log): the first bad particle in
// tag order over all ranks. error->one would lose the message of a singleton run whose output is a file.
void AtomVecSuperquadricMidway::init()
{
  AtomVecSuperquadric::init();
  std::string bad;
  struct { double tag; int rank; } mine = {std::numeric_limits<double>::infinity(), comm->me}, first;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->tag[i] < mine.tag)) continue;
    const double * const axes = atom->shape[i], * const blockiness = atom->blockiness[i];
    std::string problem = sqmidway::validateShape(axes[0], axes[1], axes[2], blockiness[0], blockiness[1]);
    if (problem.empty()) problem = validateDerivedSize(atom->radius[i], atom->rmass[i], atom->inertia[i]);
    if (problem.empty()) continue;
    char where[96];
    snprintf(where, sizeof where, "atom_style superquadric/midway: particle %ld (type %d): ", (long)atom->tag[i], atom->type[i]);
    bad = where + problem;
    mine.tag = atom->tag[i];
  }
  MPI_Allreduce(&mine, &first, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  if (first.tag == std::numeric_limits<double>::infinity()) return;
  int length = static_cast<int>(bad.size());
  MPI_Bcast(&length, 1, MPI_INT, first.rank, world);
  bad.resize(length);
  MPI_Bcast(&bad[0], length, MPI_CHAR, first.rank, world);
  error->all(FLERR, bad.c_str());
}

void AtomVecSuperquadricMidway::grow(int n)
{
  AtomVecSuperquadric::grow(n);
  cache.reserve(atom->nmax);
}

void AtomVecSuperquadricMidway::copy(int i, int j, int delflag)
{
  AtomVecSuperquadric::copy(i, j, delflag);
  cache.copy(i, j);
}

bigint AtomVecSuperquadricMidway::memory_usage()
{
  return AtomVecSuperquadric::memory_usage() + static_cast<bigint>(cache.memoryBytes());
}

#endif // SUPERQUADRIC_ACTIVE_FLAG
