// Stateless friction kernels after Wang & Ji (2019), Acta Phys. Sin. 68:234501, section 2.3:
// the nonlinear Mindlin-type tangential force with its damping (eqs. 7-8) and the rolling torque
// with a local curvature radius (eq. 9), regularised near rest. Header-only C++17, no LIGGGHTS
// includes; the LIGGGHTS wrappers are tangential_model_mindlin_nonlinear.h and
// rolling_model_cdt_curvature.h, see doc/tangential_mindlin_nonlinear.md and
// doc/rolling_cdt_curvature.md.
#ifndef SUPERQUADRIC_MIDWAY_FRICTION_H
#define SUPERQUADRIC_MIDWAY_FRICTION_H

#include "superquadric_midway_algebra.h"
#include "superquadric_midway_hertz.h"
#include "superquadric_midway_shape.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace sqmidway {

// delta_t,max = mu_s * slipFactor * delta_n with slipFactor = E* / (4 G*): the slip distance at which
// the Mindlin tangent stiffness 8 G* a has fallen to zero under the load 4/3 E* a delta_n. For equal
// materials it is the paper's (2 - nu) / (2 (1 - nu)).
inline double mindlinSlipFactor(double E1, double nu1, double E2, double nu2) {
  const double invEstar = 1.0 / effectiveYoungsModulus(E1, nu1, E2, nu2);
  const double invGstar = 2.0 * (2.0 - nu1) * (1.0 + nu1) / E1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / E2;
  return invGstar / (4.0 * invEstar);
}

struct TangentialForce {
  Vec3 force;          // on particle i: elastic (eq. 7) + damping (eq. 8), capped at mu_s |F_cn|
  Vec3 elastic;        // the elastic part F_cs alone
  Vec3 displacement;   // the tangential displacement history after this step
  bool sliding = false;  // |delta_t| reached delta_t,max (the history is held there)
};

// The paper's tangential law for one contact and one step.
//   history : delta_t of the previous step; normal: the current unit normal; vt: the relative
//   tangential velocity of i against j at the contact point; update: accumulate vt dt into the history
//   (false when LIGGGHTS evaluates forces without advancing the history, e.g. at a run's setup).
//   elasticNormal = |F_cn| (>= 0), overlap = delta_n, meff = m*.
// The history is first rotated into the current tangent plane (its magnitude kept), then vt dt is
// added, then it is clamped to delta_t,max. mu_s = 0 or a vanishing overlap give zero force and history.
inline TangentialForce mindlinTangentialForce(const Vec3& history, const Vec3& normal, const Vec3& vt, double dt,
                                              bool update, double muS, double slipFactor, double elasticNormal,
                                              double overlap, double dampingCt, double meff) {
  TangentialForce r;
  const double dmax = muS * slipFactor * overlap;
  const double Fmax = muS * elasticNormal;
  if (!(dmax > 0.0) || !(Fmax > 0.0)) return r;  // frictionless or not pressed: no force, history reset

  Vec3 d = history;
  if (update) {
    const double before = norm(d);
    d = d - dot(d, normal) * normal;
    const double after = norm(d);
    if (after > 0.0) d = (before / after) * d;
    d = d + dt * vt;
  }
  double mag = norm(d);
  if (mag >= dmax) {
    d = (dmax / mag) * d;
    mag = dmax;
    r.sliding = true;
  }
  r.displacement = d;

  const double remaining = 1.0 - mag / dmax;  // 1 - min(|delta_t|, delta_t,max) / delta_t,max
  if (mag > 0.0) r.elastic = (-Fmax * (1.0 - remaining * std::sqrt(remaining)) / mag) * d;
  // C_t times the critical damping 2 sqrt(m* k_t) of the tangent stiffness k_t = dF_cs/d|delta_t|
  const double gamma = dampingCt * std::sqrt(6.0 * muS * meff * elasticNormal * std::sqrt(remaining) / dmax);
  r.force = r.elastic - gamma * vt;
  const double F = norm(r.force);
  if (F > Fmax) r.force = (Fmax / F) * r.force;
  return r;
}

// Elastic energy stored in a sticking contact at |delta_t| = d (the work of eq. 7 from 0 to d at a
// fixed overlap): mu_s |F_cn| (d - 2/5 delta_t,max (1 - (1 - d/delta_t,max)^2.5)).
inline double mindlinElasticEnergy(double d, double dmax, double Fmax) {
  if (!(dmax > 0.0)) return 0.0;
  const double s = std::min(d, dmax) / dmax;
  return Fmax * dmax * (s - 0.4 * (1.0 - std::pow(1.0 - s, 2.5)));
}

// Inverse moment of inertia of a body about the world direction dir (unit): dir_b^T diag(1/I) dir_b
// with dir_b = rotation^T dir (rotation: body -> world, principal moments in the body frame).
inline double inverseInertiaAboutBody(const Vec3& principal, const Vec3& bodyDir) {
  const Vec3& b = bodyDir;
  return b.x * b.x / principal.x + b.y * b.y / principal.y + b.z * b.z / principal.z;
}
inline double inverseInertiaAbout(const Mat3& rotation, const Vec3& principal, const Vec3& dir) {
  return inverseInertiaAboutBody(principal, transposeTimes(rotation, dir));
}

struct RollingTorque {
  Vec3 torqueI, torqueJ;  // to add to i and to j (j: zero for a wall)
  bool limited = false;   // the regularisation reduced the torque
};

// Eq. 9 for one contact: M_i = -mu_r R_i |F_n| e, M_j = +mu_r R_j |F_n| e, e = omegaRelative / |omegaRelative|,
// omegaRelative = omega_i - omega_j (R_i = R_j = R* conserves angular momentum). Regularisation: both torques are scaled by one factor
// <= 1 such that, applied for one step dt, they reduce the relative angular velocity along e at most
// to zero (invIi, invIj: the inverse moments of inertia about e, invIj = 0 for a wall). A relative
// rotation is thus stopped, never reversed, and a contact at rest gets no torque at all.
inline RollingTorque rollingTorque(const Vec3& omegaRelative, double muR, double Ri, double Rj, double normalForce,
                                   double invIi, double invIj, double dt) {
  RollingTorque r;
  const double omegaMagnitude = norm(omegaRelative);
  const double M = muR * std::fabs(normalForce);
  if (!(omegaMagnitude > 0.0) || !(M > 0.0)) return r;
  double scale = 1.0;
  const double stop = dt * M * (Ri * invIi + Rj * invIj);  // the change of |omega| one step of full torque causes
  if (stop > omegaMagnitude) {
    scale = omegaMagnitude / stop;
    r.limited = true;
  }
  const Vec3 e = (1.0 / omegaMagnitude) * omegaRelative;
  r.torqueI = (-scale * M * Ri) * e;
  r.torqueJ = (scale * M * Rj) * e;
  return r;
}

inline std::string validateSlidingFriction(double muS) {
  return invalidUnless(muS >= 0.0 && std::isfinite(muS), "sliding friction coefficient mu_s (coefficientFriction)",
                       "finite and >= 0", muS);
}
inline std::string validateTangentialDamping(double Ct) {
  return invalidUnless(Ct >= 0.0 && Ct <= 1.0, "tangential damping coefficient C_t (coefficientTangentialDamping)",
                       "in [0, 1]", Ct);
}
inline std::string validateRollingFriction(double muR) {
  return invalidUnless(muR >= 0.0 && std::isfinite(muR), "rolling friction coefficient mu_r (coefficientRollingFriction)",
                       "finite and >= 0", muR);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_FRICTION_H
