// Hertz normal force with damping after Wang & Ji (2019) eqs. 4-5 (header-only C++17, no LIGGGHTS
// includes): E*, m*, the elastic and damping magnitudes, and the validators of the material parameters.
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

// The weight w = (dU/dR*) / (dU/ddelta) of the Hertz energy U = 8/15 E* sqrt(R*) delta^2.5: delta / (5 R*).
// The energy-consistent force per unit normal force is -grad(delta + w R*) with w held fixed
// (ContactCapabilities::normal_radius_weight, patches/0010).
inline double hertzRadiusWeight(double overlap, double Rstar) { return overlap / (5.0 * Rstar); }

// F_dn = -C_n sqrt(8 m* E* sqrt(R* delta)) v_n: C_n times the critical damping 2 sqrt(m* k) of the Hertz
// tangent stiffness k = 2 E* sqrt(R* delta). v_n = (v_j - v_i) . normal, negative while approaching, so
// the damping adds to the repulsion then. Repulsive total: F_cn + F_dn.
inline double hertzDampingForce(double Cn, double mstar, double Estar, double Rstar, double overlap, double normalVelocity) {
  return overlap > 0.0 ? -Cn * std::sqrt(8.0 * mstar * Estar * std::sqrt(Rstar * overlap)) * normalVelocity : 0.0;
}

// The validators of the add-on's material parameters: "" if the value is valid, otherwise what is wrong,
// naming the parameter, its LIGGGHTS property and the value, e.g. "Young's modulus E (youngsModulus)
// must be finite and > 0 (got -2)". The LIGGGHTS wrappers add the model and the atom type (pair).
inline std::string invalidUnless(bool valid, const char* parameter, const char* requirement, double value) {
  if (valid) return "";
  std::ostringstream msg;
  msg << parameter << " must be " << requirement << " (got " << value << ")";
  return msg.str();
}
inline std::string validateYoungsModulus(double E) {
  return invalidUnless(E > 0.0 && std::isfinite(E), "Young's modulus E (youngsModulus)", "finite and > 0", E);
}
inline std::string validatePoissonsRatio(double nu) {
  return invalidUnless(nu > -1.0 && nu <= 0.5, "Poisson ratio nu (poissonsRatio)", "in (-1, 0.5]", nu);
}
inline std::string validateNormalDamping(double Cn) {
  return invalidUnless(Cn >= 0.0 && Cn <= 1.0, "normal damping coefficient C_n (coefficientNormalDamping)", "in [0, 1]", Cn);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_HERTZ_H
