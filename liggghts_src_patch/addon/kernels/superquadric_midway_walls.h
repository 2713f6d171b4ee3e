// Exact contacts of one superquadric with a wall, for the midway kernels (header-only C++17, no LIGGGHTS
// includes): a plane (closed form), the inside of a cylinder (drum wall), and the barycentric weights
// with which a mesh face's velocity is interpolated. The deepest point is a support point, so the
// overlap is exact; R* is the mean-curvature radius of the particle there, combined with the wall's.
#ifndef SUPERQUADRIC_MIDWAY_WALLS_H
#define SUPERQUADRIC_MIDWAY_WALLS_H

#include "superquadric_midway_contact.h"
#include "superquadric_midway_surface.h"

#include <cmath>
#include <limits>

namespace sqmidway {

struct WallContact {
  ContactStatus status = ContactStatus::FAILED;
  double overlap = 0.0;
  Vec3 normal;          // unit, out of the particle into the wall: the force on the particle is -F * normal
  Vec3 particlePoint;   // the particle's deepest point beyond the wall surface
  Vec3 contactPoint;    // halfway between particlePoint and the wall surface along normal
  double curvature = 0.0;  // particle mean curvature at particlePoint
  double particleRadius = 0.0, effectiveRadius = 0.0;
  double wallCurvature = 0.0;  // the wall's mean curvature (< 0: concave), 1/R* = 1/particleRadius + wallCurvature
  double wallRadius = 0.0;     // a cylinder's radius and axis direction (unit); 0 for a plane
  Vec3 wallAxis;
};

namespace detail {

inline WallContact wallContactAt(const Shape& shape, const Pose& pose, const Vec3& deepest, const Vec3& outward,
                                 double overlap, double wallMeanCurvature, const SolverSettings& settings) {
  WallContact r;
  r.overlap = overlap;
  r.normal = outward;
  r.particlePoint = deepest;
  r.contactPoint = deepest - (0.5 * overlap) * outward;
  r.status = overlap > 0.0 ? ContactStatus::CONTACT : ContactStatus::NO_CONTACT;
  const double capRadius = settings.curvatureCapFactor * shape.volumeEquivalentRadius;
  r.curvature = meanCurvature(shape, pose, deepest);
  r.wallCurvature = wallMeanCurvature;
  r.particleRadius = cappedRadius(r.curvature, capRadius);
  // Mean-curvature Hertz: 1/R* = K_particle + K_wall, K_wall < 0 for a concave wall.
  r.effectiveRadius = cappedRadius(1.0 / r.particleRadius + wallMeanCurvature, capRadius);
  if (!(std::isfinite(overlap) && isFinite(deepest) && std::isfinite(r.effectiveRadius))) r.status = ContactStatus::FAILED;
  return r;
}

// Root of f on [lo, hi] with f(lo), f(hi) of opposite signs (Illinois variant of regula falsi).
template <class Fn>
double bracketedRoot(Fn f, double lo, double hi, double flo, double fhi, double tolerance) {
  int side = 0;
  double x = lo;
  for (int k = 0; k < 200 && hi - lo > tolerance; ++k) {
    x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx == 0.0) return x;
    if ((fx > 0.0) == (fhi > 0.0)) {
      hi = x; fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    } else {
      lo = x; flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    }
  }
  return x;
}

}  // namespace detail

// Half-space wall {(X - planePoint) . planeNormal < 0}; planeNormal (unit) points into the particles'
// side. The deepest point is the support point in -planeNormal: closed form, no iteration.
inline WallContact contactWithPlane(const Shape& shape, const Pose& pose, const Vec3& planePoint, const Vec3& planeNormal,
                                    const SolverSettings& settings) {
  const Vec3 deepest = supportPoint(shape, pose, -planeNormal);
  return detail::wallContactAt(shape, pose, deepest, -planeNormal, -dot(deepest - planePoint, planeNormal), 0.0, settings);
}

namespace detail {

// The radial direction in which an ellipsoid reaches farthest from the axis, without sampling or
// trigonometry. In the plane normal to the axis the particle projects onto the ellipse of support
// function h(u) = sqrt(u^T Q u), Q = (q11, q12, q22) the inverse quadric W restricted to the plane's basis
// (e1, e2), semi-axes alpha >= beta; its centre is p = (p1, p2) from the axis, rho = |p|. The reach is
// f(theta) = p . u(theta) + h(u(theta)), theta measured from p's direction.
//   - Where the maximum lies: f(theta) <= rho cos(theta) + alpha and f(0) >= rho + beta, so
//     cos(theta*) >= 1 - (alpha - beta) / rho = cos(halfWidth).
//   - Why it is the only one there: f'' = -p . u + r_c - h, r_c <= alpha^2 / beta the ellipse's radius of
//     curvature, so f'' < 0 on |theta| <= halfWidth when rho cos(halfWidth) > alpha^2 / beta, that is
//     rho > alpha - beta + alpha^2 / beta. Then f' falls through zero once there.
// The root of f' is found in phi = tan(theta), u = (p/rho + phi t) / sqrt(1 + phi^2) with t = p/rho turned
// by 90 degrees (no sin or cos), by Newton safeguarded by bisection, to 1e-15 rad as the sampled path.
// Returns false, and leaves `direction`, when the bound does not hold (a particle near the axis, or long
// for its distance from it): the caller samples.
inline bool farthestDirectionOfEllipse(double q11, double q12, double q22, double p1, double p2, double (&direction)[2]) {
  const double rho = std::sqrt(p1 * p1 + p2 * p2);
  const double major2 = 0.5 * (q11 + q22) + std::sqrt(0.25 * (q11 - q22) * (q11 - q22) + q12 * q12);
  const double minor2 = (q11 * q22 - q12 * q12) / major2;  // det / major2: no cancellation
  if (!(major2 > 0.0 && minor2 > 0.0)) return false;
  const double alpha = std::sqrt(major2), beta = std::sqrt(minor2);
  if (!(rho > alpha - beta + major2 / beta)) return false;  // also false for a NaN
  const double cosHalfWidth = 1.0 - (alpha - beta) / rho;
  const double r1 = p1 / rho, r2 = p2 / rho, t1 = -r2, t2 = r1;  // radial and tangential at theta = 0
  double hi = std::sqrt(1.0 - cosHalfWidth * cosHalfWidth) / cosHalfWidth, lo = -hi, phi = 0.0;
  double c = r1, s = r2;  // u(phi)
  for (int k = 0; k < 100; ++k) {
    const double inv = 1.0 / std::sqrt(1.0 + phi * phi);
    c = (r1 + phi * t1) * inv;
    s = (r2 + phi * t2) * inv;
    const double Qu1 = q11 * c + q12 * s, Qu2 = q12 * c + q22 * s;
    const double uQu = c * Qu1 + s * Qu2, tQu = c * Qu2 - s * Qu1, tQt = q11 * s * s - 2.0 * q12 * s * c + q22 * c * c;
    const double h = std::sqrt(uQu);
    const double slope = c * p2 - s * p1 + tQu / h;  // df/dtheta
    const double bend = -(c * p1 + s * p2) + (tQt - uQu) / h - tQu * tQu / (h * h * h);  // d2f/dtheta2 < 0
    const double step = -slope / (bend * inv * inv);  // Newton on the slope, d(slope)/dphi = bend dtheta/dphi < 0
    if (std::fabs(step) * inv * inv <= 1e-15) break;  // converged to 1e-15 rad
    (slope > 0.0 ? lo : hi) = phi;
    phi = phi + step > lo && phi + step < hi ? phi + step : 0.5 * (lo + hi);
    if ((hi - lo) * inv * inv <= 1e-15) break;
  }
  direction[0] = c;
  direction[1] = s;
  return true;
}

// The angle of that direction for any convex shape: the best of 16 samples of f over the circle, then the root of f'
// in the bracket around it; a bracket without a sign change (two maxima within one sample interval)
// is sampled finer, up to 4 times, each counted in diag.wallFallbacks.
template <class Reach, class Slope>
double farthestAngleSampled(Reach reach, Slope reachSlope, double start, Diagnostics& diag) {
  double best = start;
  double window = 3.14159265358979323846;  // half-width of the sampled interval
  const int samples = 16;
  for (int refinement = 0; refinement < 4; ++refinement) {
    const double spacing = 2.0 * window / samples;
    double bestReach = -std::numeric_limits<double>::infinity(), centre = best;
    for (int k = 0; k < samples; ++k) {
      const double th = centre - window + k * spacing;
      const double f = reach(th);
      if (f > bestReach) { bestReach = f; best = th; }
    }
    const double lo = best - spacing, hi = best + spacing;
    const double slopeLo = reachSlope(lo), slopeHi = reachSlope(hi);
    if (slopeLo >= 0.0 && slopeHi <= 0.0) return bracketedRoot(reachSlope, lo, hi, slopeLo, slopeHi, 1e-15);
    ++diag.wallFallbacks;
    window = spacing;
  }
  return best;
}

}  // namespace detail

// Inside of a cylinder (drum) of radius R about the line axisPoint + s axisDirection (unit). The
// particle point farthest from the axis maximises, over radial unit vectors u(theta),
//     f(theta) = u . (c - axisPoint) + support_u = u . (X*(theta) - axisPoint),
// X*(theta) the support point in u; overlap = max f - R, normal = u. By the envelope theorem
// f'(theta) = u'(theta) . (X*(theta) - axisPoint). Spheres and ellipsoids take the maximum from their
// projected ellipse where it is provably the only one near the centre's direction
// (detail::farthestDirectionOfEllipse), other shapes and the remaining cases by sampling. The wall's mean
// curvature is -1/(2R) (principal curvatures 1/R and 0, concave).
inline WallContact contactInsideCylinder(const Shape& shape, const Pose& pose, const Vec3& axisPoint,
                                         const Vec3& axisDirection, double radius, const SolverSettings& settings,
                                         Diagnostics& diag) {
  const Vec3& e = axisDirection;
  const Vec3 helper = std::fabs(e.x) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 e1 = (1.0 / norm(cross(e, helper))) * cross(e, helper);
  const Vec3 e2 = cross(e, e1);
  auto radial = [&](double th) { return std::cos(th) * e1 + std::sin(th) * e2; };
  auto tangential = [&](double th) { return -std::sin(th) * e1 + std::cos(th) * e2; };
  auto supportAt = [&](double th) { return supportPoint(shape, pose, radial(th)); };
  auto reach = [&](double th) { return dot(radial(th), supportAt(th) - axisPoint); };
  auto reachSlope = [&](double th) { return dot(tangential(th), supportAt(th) - axisPoint); };

  const Vec3 offset = pose.centre - axisPoint;
  const double p1 = dot(offset, e1), p2 = dot(offset, e2);
  double inPlane[2];
  bool found = false;
  if (shape.path != ShapePath::GENERAL) {
    const Mat3 W = usesQuadric(shape, pose) ? pose.inverseQuadric : withQuadric(shape, pose).inverseQuadric;
    const Vec3 We1 = W * e1, We2 = W * e2;
    found = detail::farthestDirectionOfEllipse(dot(e1, We1), dot(e1, We2), dot(e2, We2), p1, p2, inPlane);
  }
  if (!found) {
    const double best = detail::farthestAngleSampled(reach, reachSlope, std::atan2(p2, p1), diag);
    inPlane[0] = std::cos(best);
    inPlane[1] = std::sin(best);
  }
  const Vec3 u = inPlane[0] * e1 + inPlane[1] * e2;
  const Vec3 deepest = supportPoint(shape, pose, u);
  WallContact r = detail::wallContactAt(shape, pose, deepest, u, dot(u, deepest - axisPoint) - radius, -0.5 / radius, settings);
  r.wallRadius = radius;
  r.wallAxis = e;
  return r;
}

// Barycentric weights (w0, w1, w2), summing to 1, of the orthogonal projection of p onto the plane of the
// triangle (a, b, c). Outside the triangle some weights are negative; a field linear over the plane, such
// as the velocity of a rigidly moving triangle, is interpolated exactly either way. NaN for a degenerate triangle.
inline Vec3 barycentricWeights(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, d = p - a;
  const double d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), dp1 = dot(d, e1), dp2 = dot(d, e2);
  const double det = d11 * d22 - d12 * d12;
  if (!(det > 1e-14 * d11 * d22)) return Vec3{std::nan(""), std::nan(""), std::nan("")};
  const double w1 = (d22 * dp1 - d12 * dp2) / det, w2 = (d11 * dp2 - d12 * dp1) / det;
  return Vec3{1.0 - w1 - w2, w1, w2};
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_WALLS_H
