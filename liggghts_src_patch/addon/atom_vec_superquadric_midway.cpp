/* ----------------------------------------------------------------------
   atom_style superquadric/midway: see atom_vec_superquadric_midway.h.
------------------------------------------------------------------------- */

#ifdef SUPERQUADRIC_ACTIVE_FLAG

#include "atom_vec_superquadric_midway.h"
#include "atom.h"

using namespace LAMMPS_NS;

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
