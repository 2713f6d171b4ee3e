// The energy-consistent gradient of a wall contact (header-only C++17, no LIGGGHTS includes): the wall
// counterpart of superquadric_midway_gradient.h.
//
// With U = 8/15 E* sqrt(R*) delta^2.5 the force and torque that conserve energy are -F_n grad Phi,
// Phi = delta + w R*, w = delta / (5 R*) held fixed, the gradient taken over the particle's rigid motions
// (translation dc, rotation vector dw about its centre); the wall does not move.
//
// delta. The deepest point X* is the support point of the particle in the wall's outward normal u, so by
// the envelope theorem grad_c delta = u and grad_w delta = (X* - c) x u: the force along -u at X*.
// R*. 1/R* = K(X*) + K_wall, with K the particle's mean curvature at X*, so dR* = -R*^2 dK unless a radius
// is capped. K is a field fixed in the body; X* moves over the surface when the body turns against u
// (dX* = -S (dw x u), S the slope of the support point in its direction, see supportPointSlope) and, inside
// a cylinder, when u itself turns about the axis with the angle theta* of the farthest point. Then
//     dK = s . (dX* - rigid motion at X*),  s = S grad K.
// Plane: dK = (s x u) . dw. Cylinder: theta* maximises t . (X*(u(theta)) - A) = 0, t = e x u, whose
// implicit derivative gives dtheta* = (t . dc + dw . ((X* - c) x t - u x S t)) / (R + delta - t . S t),
// and dK gains (s . t) dtheta*.
#ifndef SUPERQUADRIC_MIDWAY_WALL_GRADIENT_H
#define SUPERQUADRIC_MIDWAY_WALL_GRADIENT_H

#include "superquadric_midway_walls.h"

#include <cmath>

namespace sqmidway {

struct WallGradient {
  Vec3 centre, rotation;  // grad Phi with respect to the particle's translation and rotation vector
};

// S v, where dX* = S dm is how the support point X* of a unit world direction m moves when m turns (S is
// symmetric and S m = 0). Ellipsoids: X* = c + W m / sqrt(m.Wm), so S = (W - Wm (Wm)^T / m.Wm) / sqrt(m.Wm).
// Other shapes: from the gauge's Hessian at X*, [Hess H, grad H; grad H^T, 0] (S v, l) = (|grad H| v, 0).
// False where the surface is flat to round-off at X* (the Hessian is singular along the surface).
inline bool supportPointSlope(const Shape& shape, const Pose& pose, const Vec3& m, const Vec3& X, const Vec3& v, Vec3& Sv) {
  if (usesQuadric(shape, pose)) {
    const Vec3 Wm = pose.inverseQuadric * m;
    const double mWm = dot(m, Wm);
    Sv = (1.0 / std::sqrt(mWm)) * (pose.inverseQuadric * v - (dot(Wm, v) / mWm) * Wm);
    return isFinite(Sv);
  }
  const FunctionEval e = evaluateShapeFunction(shape, pose, X, true);
  double A[4][4];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) A[i][j] = e.hessian.m[i][j];
    A[i][3] = A[3][i] = e.gradient[i];
  }
  A[3][3] = 0.0;
  detail::LuFactors<4> bordered;
  if (!bordered.factor(A)) return false;
  const double g = norm(e.gradient);
  double b[4] = {g * v.x, g * v.y, g * v.z, 0.0};
  bordered.solve(b);
  Sv = Vec3{b[0], b[1], b[2]};
  return isFinite(Sv);
}

// grad (delta + radiusWeight R*) of a CONTACT result w of contactWithPlane or contactInsideCylinder for
// (shape, pose). False on a flat point whose radius is not capped, or on non-finite data; the caller
// then applies the plain force at the contact point.
inline bool wallPotentialGradient(const Shape& shape, const Pose& pose, const WallContact& w, double radiusWeight,
                                  const SolverSettings& settings, WallGradient& gradient) {
  if (w.status != ContactStatus::CONTACT) return false;
  const Vec3& u = w.normal;
  const Vec3 arm = w.particlePoint - pose.centre;
  gradient.centre = u;
  gradient.rotation = cross(arm, u);
  const double capRadius = settings.curvatureCapFactor * shape.volumeEquivalentRadius;
  if (radiusIsCapped(w.curvature, capRadius) || radiusIsCapped(1.0 / w.particleRadius + w.wallCurvature, capRadius))
    return isFinite(gradient.rotation);  // R* does not change
  Vec3 s;
  if (!supportPointSlope(shape, pose, u, w.particlePoint, meanCurvatureGradient(shape, pose, w.particlePoint), s))
    return false;
  Vec3 curvatureByCentre, curvatureByRotation = cross(s, u);
  if (w.wallRadius > 0.0) {
    const Vec3 t = cross(w.wallAxis, u);
    Vec3 St;
    if (!supportPointSlope(shape, pose, u, w.particlePoint, t, St)) return false;
    const double reachCurvature = w.wallRadius + w.overlap - dot(t, St);  // -d2/dtheta2 of the reach, > 0 at its maximum
    if (!(reachCurvature > 0.0)) return false;
    const double st = dot(s, t) / reachCurvature;
    curvatureByCentre = st * t;
    curvatureByRotation = curvatureByRotation + st * (cross(arm, t) - cross(u, St));
  }
  const double radiusSlope = -radiusWeight * w.effectiveRadius * w.effectiveRadius;  // d(w R*)/dK
  gradient.centre = gradient.centre + radiusSlope * curvatureByCentre;
  gradient.rotation = gradient.rotation + radiusSlope * curvatureByRotation;
  return isFinite(gradient.centre) && isFinite(gradient.rotation);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_WALL_GRADIENT_H
