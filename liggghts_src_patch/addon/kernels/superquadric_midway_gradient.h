// The energy-consistent contact gradient of the midway kernels (header-only C++17, no LIGGGHTS includes).
//
// The Hertz potential of hertz/curvature is U = 8/15 E* sqrt(R*) delta^2.5, so the force and torques
// that conserve energy are -grad U = -F_n grad Phi with Phi = delta + w R*, w = delta / (5 R*) held
// fixed. potentialGradient returns grad Phi with respect to rigid motions of the two particles:
// translations of the centres and infinitesimal rotations (rotation vectors) about them. delta and R*
// are invariant under rigid motions of the pair, so these forces also sum to zero and keep both momenta.
//
// How. delta and R* depend on the motion through the midway point (eqs. 2-3, differentiated
// implicitly: J (dX, dmu) = b(motion), J the midway Jacobian), the normal and the two surface-point
// equations. Phi' is linear in dX, so Phi' = p . dX + (explicit terms) = lambda . b + (explicit terms),
// with one adjoint solve J^T lambda = (p, 0) on the converged state of the solve (PairContact's
// midwayShapeI/J and surfaceGradientI/J). Each term of b is then a dot or a cross product with the
// motion. It equals differentiating delta and R* for each of the 12 unit motions (twelve forward
// solves), which tests/cpp/reference_contact_gradient.h does and test_overlap_gradient.cpp compares.
#ifndef SUPERQUADRIC_MIDWAY_GRADIENT_H
#define SUPERQUADRIC_MIDWAY_GRADIENT_H

#include "superquadric_midway_solver.h"
#include "superquadric_midway_surface.h"

#include <cmath>

namespace sqmidway {

struct RigidGradient {
  Vec3 centreI, rotationI, centreJ, rotationJ;
};

namespace detail {

// lambda <- J^-T lambda for the midway Jacobian J of eqs. 2-3 in (X, mu) at the converged state. Two
// ellipsoids: A = H_i + mu^2 H_j is positive definite and symmetric, so with the right-hand side (p, q),
// A l + (grad G_i - grad G_j) m = p, 2 mu grad G_j . l = q give m = (grad G_j . A^-1 p - q / (2 mu)) /
// (grad G_j . A^-1 (grad G_i - grad G_j)), l = A^-1 p - m A^-1 (grad G_i - grad G_j). Otherwise, and
// where that is singular, the LU factors of J; on touching flat patches X0 slides freely along them and
// delta does not, so a tiny shift of the X-X block picks the least-motion X0.
inline bool solveMidwayAdjoint(const FunctionEval& fi, const FunctionEval& fj, double mu, bool ellipsoids, double lambda[4]) {
  if (ellipsoids) {
    const Mat3 A = midwayHessianBlock(fi, fj, mu);
    const Vec3 rhs[2] = {{lambda[0], lambda[1], lambda[2]}, fi.gradient - fj.gradient};
    Vec3 y[2];
    const double complement = solveSymmetric3(A, rhs, y, 2) ? dot(fj.gradient, y[1]) : 0.0;
    if (std::fabs(complement) > 1e-12 * norm(fj.gradient) * norm(y[1])) {
      const double m = (dot(fj.gradient, y[0]) - lambda[3] / (2.0 * mu)) / complement;
      const Vec3 l = y[0] - m * y[1];
      lambda[0] = l.x;
      lambda[1] = l.y;
      lambda[2] = l.z;
      lambda[3] = m;
      return isFinite(l) && std::isfinite(m);
    }
  }
  double J[4][4];
  midwayJacobian(fi, fj, mu, 1.0, J);
  LuFactors<4> jacobian;
  if (!jacobian.factorShifted(J, 3, 1e-9)) return false;
  jacobian.solveTransposed(lambda);
  return true;
}

}  // namespace detail

// grad (delta + radiusWeight R*) of a CONTACT result c of solvePairContact(si, pi, sj, pj). False where
// the midway point is not locally unique and no shift makes it so, or on non-finite data.
inline bool potentialGradient(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, const PairContact& c,
                              double radiusWeight, const SolverSettings& settings, RigidGradient& gradient) {
  if (c.status != ContactStatus::CONTACT) return false;
  if (si.path == ShapePath::SPHERE && sj.path == ShapePath::SPHERE) {  // delta = a_i + a_j - |c_j - c_i|, R* fixed
    gradient = RigidGradient{};
    gradient.centreI = c.normal;
    gradient.centreJ = -c.normal;
    return true;
  }
  const Vec3 X0 = pi.centre + c.midway.offsetFromCentreI, n = c.normal;
  const double mu = c.midway.mu;
  const FunctionEval &fi = c.midwayShapeI, &fj = c.midwayShapeJ;
  const Vec3 &gi = c.surfaceGradientI, &gj = c.surfaceGradientJ;
  const double alpha = dot(c.surfacePointI - X0, n), beta = dot(X0 - c.surfacePointJ, n);
  const double giN = dot(gi, n), gjN = dot(gj, n), gradINorm = norm(fi.gradient);
  if (!(std::fabs(giN) > 0.0 && std::fabs(gjN) > 0.0 && gradINorm > 0.0)) return false;

  // R* = R_i R_j / (R_i + R_j), R = 1/K: dR* = -R*^2 (dK_i + dK_j); a capped radius does not change.
  auto radiusSlope = [&](const Shape& s, const Pose& p, double curvature, const Vec3& point) {
    if (radiusIsCapped(curvature, settings.curvatureCapFactor * s.volumeEquivalentRadius)) return Vec3{};
    return (-radiusWeight * c.effectiveRadius * c.effectiveRadius) * meanCurvatureGradient(s, p, point);
  };
  const Vec3 vI = radiusSlope(si, pi, c.curvatureI, c.surfacePointI);  // Phi' term vI . (motion of surface point I)
  const Vec3 vJ = radiusSlope(sj, pj, c.curvatureJ, c.surfacePointJ);

  // Phi' = cA dAlpha + cB dBeta + (vI + vJ) . dX + (alpha vI - beta vJ) . dn - vI . u_iS - vJ . u_jS, with
  // dAlpha = (-gi . dX - alpha gi . dn + gi . u_iS) / giN, dBeta = (gj . dX - beta gj . dn - gj . u_jS) / gjN,
  // u_iS, u_jS the rigid displacements of the particles at their surface points.
  const double cA = 1.0 + dot(vI, n), cB = 1.0 - dot(vJ, n);
  const Vec3 ai = (cA / giN) * gi, bj = (cB / gjN) * gj;
  const Vec3 slopeX = -1.0 * ai + bj + vI + vJ;
  const Vec3 slopeN = -alpha * ai - beta * bj + alpha * vI - beta * vJ;
  const Vec3 slopeSurfaceI = ai - vI, slopeSurfaceJ = -1.0 * bj - vJ;
  // dn = (1 - n n^T) dGrad / |grad G_i|, dGrad = H_i dX + dGrad_i: Q . dGrad with
  const Vec3 Q = (1.0 / gradINorm) * (slopeN - dot(slopeN, n) * n);
  const Vec3 p = slopeX + fi.hessian * Q;

  double lambda[4] = {p.x, p.y, p.z, 0.0};
  if (!detail::solveMidwayAdjoint(fi, fj, mu, usesQuadric(si, pi) && usesQuadric(sj, pj), lambda)) return false;
  const Vec3 l3{lambda[0], lambda[1], lambda[2]};

  // b = (-(dGrad_i + mu^2 dGrad_j), grad G_i . u_i0 - grad G_j . u_j0), dGrad = dw x grad G - H u_0, u_0 the
  // rigid displacement at X0. Collected per particle into d/dc and d/dw.
  const Vec3 qi = Q - l3, ej = (-mu * mu) * l3;
  const Vec3 aI = -1.0 * (fi.hessian * qi) + lambda[3] * fi.gradient;
  const Vec3 aJ = -1.0 * (fj.hessian * ej) - lambda[3] * fj.gradient;
  gradient.centreI = aI + slopeSurfaceI;
  gradient.rotationI = cross(fi.gradient, qi) + cross(X0 - pi.centre, aI) + cross(c.surfacePointI - pi.centre, slopeSurfaceI);
  gradient.centreJ = aJ + slopeSurfaceJ;
  gradient.rotationJ = cross(fj.gradient, ej) + cross(X0 - pj.centre, aJ) + cross(c.surfacePointJ - pj.centre, slopeSurfaceJ);
  return isFinite(gradient.centreI) && isFinite(gradient.rotationI) && isFinite(gradient.centreJ) &&
         isFinite(gradient.rotationJ);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_GRADIENT_H
