// Hertz normal force with damping after Wang & Ji (2019) eqs. 4-5 (header-only C++17, no LIGGGHTS
// includes): E*, m*, the elastic and damping magnitudes, and the validation of their parameters.
// The wrapper is normal_model_hertz_curvature.h.
#ifndef SUPERQUADRIC_MIDWAY_HERTZ_H
#define SUPERQUADRIC_MIDWAY_HERTZ_H

#include <cmath>
#include <sstream>
#include <string>

namespace sqmidway {

inline double effectiveYoungsModulus(double Ei, double nui, double Ej, double nuj) {
  return 1.0 / ((1.0 - nui * nui) / Ei + (1.0 - nuj * nuj) / Ej);
}
inline double effectiveMass(double mi, double mj) { return mi * mj / (mi + mj); }

// Elastic repulsion F_cn = 4/3 E* sqrt(R*) delta^1.5 (a magnitude along the normal).
inline double hertzElasticForce(double Estar, double Rstar, double overlap) {
  return overlap > 0.0 ? (4.0 / 3.0) * Estar * std::sqrt(Rstar) * overlap * std::sqrt(overlap) : 0.0;
}

// F_dn = -C_n sqrt(8 m* E* sqrt(R* delta)) v_n: C_n times the critical damping 2 sqrt(m* k) of the Hertz
// tangent stiffness k = 2 E* sqrt(R* delta). v_n = (v_j - v_i) . normal, negative while approaching, so
// the damping adds to the repulsion then. Repulsive total: F_cn + F_dn.
inline double hertzDampingForce(double Cn, double mstar, double Estar, double Rstar, double overlap, double normalVelocity) {
  return overlap > 0.0 ? -Cn * std::sqrt(8.0 * mstar * Estar * std::sqrt(Rstar * overlap)) * normalVelocity : 0.0;
}

// Empty string if the material parameters are valid, otherwise a message naming the bad value.
inline std::string validateHertzParameters(double youngsModulus, double poissonRatio, double dampingCn) {
  std::ostringstream msg;
  if (!(youngsModulus > 0.0))
    msg << "Young's modulus E must be > 0 (got " << youngsModulus << ")";
  else if (!(poissonRatio > -1.0 && poissonRatio <= 0.5))
    msg << "Poisson ratio nu must be in (-1, 0.5] (got " << poissonRatio << ")";
  else if (!(dampingCn >= 0.0 && dampingCn <= 1.0))
    msg << "normal damping coefficient C_n must be in [0, 1] (got " << dampingCn << ")";
  return msg.str();
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_HERTZ_H
