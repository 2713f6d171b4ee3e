/* ----------------------------------------------------------------------
   The inputs of the add-on contact models (hertz/curvature, mindlin/nonlinear,
   cdt/curvature, superquadric/midway) for LIGGGHTS 3.8.0. GPL v2 or later,
   like LIGGGHTS.

   Material properties: read from fix property/global once, in
   connectToProperties (after the whole input is read), each value checked by
   an sqmidway validator, and kept per atom type or per pair of atom types. A
   bad value stops the run with
     "<model>: atom type 2: <what is wrong>"  or
     "<model>: atom types 1-2: <what is wrong>",
   where the validator's <what is wrong> names the parameter, its property and
   the value. A missing property, or one with too few values, gets LIGGGHTS's
   own message, which names the property and the model.

   Keywords: LIGGGHTS's Settings reads a number with atof ("abc" is 0, "2x"
   is 2) and reads past the end of the command when a keyword comes last (a
   crash). checkKeywordValues checks the add-on's own keywords in the command
   being read (pair_style gran or fix wall/gran) before Settings parses it.
------------------------------------------------------------------------- */

#ifndef SUPERQUADRIC_MIDWAY_MODEL_INPUTS_H_
#define SUPERQUADRIC_MIDWAY_MODEL_INPUTS_H_

#include "error.h"
#include "fix_property_global.h"
#include "input.h"
#include "property_registry.h"
#include "superquadric_midway_hertz.h"
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace LIGGGHTS {
namespace ContactModels {
namespace SqmidwayInputs {

// "" if the value is valid, otherwise what is wrong with it (the sqmidway::validate* functions).
typedef std::string (*ValueCheck)(double value);

// One value per pair of atom types; row and column 0 are unused (LIGGGHTS types start at 1).
class TypePairTable {
 public:
  TypePairTable() : ntypes(0) {}
  template <class ValueOf> void fill(int n, ValueOf valueOf)
  {
    ntypes = n;
    values.assign((n + 1) * (n + 1), 0.0);
    for (int i = 1; i <= n; i++)
      for (int j = 1; j <= n; j++) values[i * (n + 1) + j] = valueOf(i, j);
  }
  double operator()(int itype, int jtype) const { return values[itype * (ntypes + 1) + jtype]; }

 private:
  int ntypes;
  std::vector<double> values;
};

inline void stopIfInvalid(LAMMPS_NS::Error * error, const char * caller, const char * where, const std::string & problem)
{
  if (!problem.empty()) error->all(FLERR, (std::string(caller) + ": " + where + ": " + problem).c_str());
}

// The peratomtype property `name`, checked: element t is atom type t's value (element 0 is unused).
inline std::vector<double> perTypeProperty(PropertyRegistry & registry, LAMMPS_NS::Error * error, const char * caller,
                                           const char * name, ValueCheck check)
{
  const int ntypes = registry.max_type();
  FixPropertyGlobal * property = registry.getGlobalProperty(name, "property/global", "peratomtype", ntypes, 0, caller);
  std::vector<double> values(ntypes + 1, 0.0);
  for (int t = 1; t <= ntypes; t++) {
    values[t] = property->compute_vector(t - 1);
    char where[32];
    snprintf(where, sizeof where, "atom type %d", t);
    stopIfInvalid(error, caller, where, check(values[t]));
  }
  return values;
}

// youngsModulus and poissonsRatio of every atom type, checked: the inputs of E* and G*.
struct PerTypeElasticity {
  std::vector<double> E, nu;
};
inline PerTypeElasticity perTypeElasticity(PropertyRegistry & registry, LAMMPS_NS::Error * error, const char * caller)
{
  PerTypeElasticity elasticity;
  elasticity.E = perTypeProperty(registry, error, caller, "youngsModulus", sqmidway::validateYoungsModulus);
  elasticity.nu = perTypeProperty(registry, error, caller, "poissonsRatio", sqmidway::validatePoissonsRatio);
  return elasticity;
}

// The peratomtypepair property `name`, checked (pair 1-2 before 2-1).
inline TypePairTable perTypePairProperty(PropertyRegistry & registry, LAMMPS_NS::Error * error, const char * caller,
                                         const char * name, ValueCheck check)
{
  const int ntypes = registry.max_type();
  FixPropertyGlobal * property = registry.getGlobalProperty(name, "property/global", "peratomtypepair", ntypes, ntypes, caller);
  TypePairTable table;
  table.fill(ntypes, [&](int i, int j) {
    const double value = property->compute_array(i - 1, j - 1);
    char where[48];
    snprintf(where, sizeof where, "atom types %d-%d", i, j);
    stopIfInvalid(error, caller, where, check(value));
    return value;
  });
  return table;
}

enum KeywordValue { NUMBER, ON_OFF };
struct Keyword {
  const char * name;
  KeywordValue value;
};

// Checks the value after each of `keywords` in the command that Input is executing.
template <size_t N>
void checkKeywordValues(LAMMPS_NS::Input * input, LAMMPS_NS::Error * error, const char * caller, const Keyword (&keywords)[N])
{
  for (int k = 0; k < input->narg; k++)
    for (size_t n = 0; n < N; n++) {
      const Keyword & keyword = keywords[n];
      if (strcmp(input->arg[k], keyword.name) != 0) continue;
      const char * expected = keyword.value == NUMBER ? "a number" : "on or off";
      const char * value = k + 1 < input->narg ? input->arg[k + 1] : NULL;
      bool valid = value != NULL;
      if (valid && keyword.value == NUMBER) {
        char * end = NULL;
        strtod(value, &end);
        valid = end != value && *end == '\0';
      } else if (valid) {
        valid = strcmp(value, "on") == 0 || strcmp(value, "off") == 0;
      }
      if (valid) continue;
      const std::string got = value ? std::string("'") + value + "'" : "nothing: the command ends there";
      stopIfInvalid(error, caller, keyword.name, std::string("needs ") + expected + " (got " + got + ")");
    }
}

}  // namespace SqmidwayInputs
}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif  // SUPERQUADRIC_MIDWAY_MODEL_INPUTS_H_
