// Surface geometry of one superquadric for the midway kernels (header-only C++17, no LIGGGHTS
// includes): support points and the support function, the distance to the surface along a ray,
// mean curvature (Wang & Ji eq. 6) and its gradient, and the capped curvature radii of Hertz. Each
// formula has a world-frame closed form for ellipsoids with their quadric (withQuadric) and a
// body-frame form for every shape.
#ifndef SUPERQUADRIC_MIDWAY_SURFACE_H
#define SUPERQUADRIC_MIDWAY_SURFACE_H

#include "superquadric_midway_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sqmidway {

// ---------------------------------------------------------------- support points
// Point of the surface whose outward normal is `direction` (body frame, any length): the gradient
// of the dual norm, ||(||(a u, b v)||_q2, c w)||_q1 with 1/q + 1/n = 1, for the nested gauge.
inline Vec3 supportPointBody(const Shape& shape, const Vec3& direction) {
  const double axes[3] = {shape.a, shape.b, shape.c};
  double v[3] = {axes[0] * direction.x, axes[1] * direction.y, axes[2] * direction.z};
  double s[3];
  if (shape.path == ShapePath::GENERAL) {
    const double m = std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
    for (double& vk : v) vk /= m;
    const detail::PNorm2 inner = detail::pNorm2(v[0], v[1], shape.dualN2, false);
    const detail::PNorm2 outer = detail::pNorm2(inner.value, v[2], shape.dualN1, false);
    s[0] = outer.du * inner.du;
    s[1] = outer.du * inner.dv;
    s[2] = outer.dv;
  } else {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k) s[k] = v[k] / len;
  }
  return {axes[0] * s[0], axes[1] * s[1], axes[2] * s[2]};
}

// The same point for a world-frame direction (any length): with the quadric, centre + W n / sqrt(n^T W n).
inline Vec3 supportPoint(const Shape& shape, const Pose& pose, const Vec3& direction) {
  if (usesQuadric(shape, pose)) {
    const Vec3 Wn = pose.inverseQuadric * direction;
    return pose.centre + (1.0 / std::sqrt(dot(direction, Wn))) * Wn;
  }
  return toWorld(pose, supportPointBody(shape, transposeTimes(pose.rotation, direction)));
}

namespace detail {
// ||v||_q for the dual exponent q = n / (n - 1) of one blockiness n (Shape::dualN1), at v / max|v_k|: x^q and
// the root by cube and square roots for n = 3 (q = 3/2) and n = 4 (q = 4/3), else std::pow.
inline double dualFlatNorm(const double v[3], double n, double q) {
  const double m = std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
  if (!(m > 0.0)) return 0.0;
  const int whole = wholeExponent(n);
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double x = std::fabs(v[k]) / m;
    sum += whole == 4 ? x * std::cbrt(x) : (whole == 3 ? x * std::sqrt(x) : std::pow(x, q));
  }
  const double root = whole == 4 ? std::sqrt(sum * std::sqrt(sum))  // sum^(3/4)
                                  : (whole == 3 ? std::cbrt(sum * sum) : std::pow(sum, 1.0 / q));
  return m * root;
}
}  // namespace detail

// Support function h(n) = max over the particle of n . (X - centre), for a unit n. Two particles with
// h_i(n) + h_j(-n) < n . (c_j - c_i) are separated by a plane normal to n. One blockiness: the dual norm
// ||D R^T n||_q of the flat gauge ||D^-1 R^T (X - centre)||_n, D = diag(a, b, c), with no support point.
inline double supportFunction(const Shape& shape, const Pose& pose, const Vec3& direction) {
  if (usesQuadric(shape, pose)) return std::sqrt(quadraticForm(pose.inverseQuadric, direction));
  if (hasOneBlockiness(shape)) {
    const Vec3 u = transposeTimes(pose.rotation, direction);
    const double v[3] = {shape.a * u.x, shape.b * u.y, shape.c * u.z};
    return detail::dualFlatNorm(v, shape.n1, shape.dualN1);
  }
  return dot(direction, supportPoint(shape, pose, direction) - pose.centre);
}

// ---------------------------------------------------------------- ray distance
// Stable root alpha > 0 of inside + 2 pq alpha + qq alpha^2 = 0 with inside < 0 (a point inside an
// ellipsoid, a ray out of it); NaN otherwise.
inline double rayQuadricRoot(double inside, double pq, double qq) {
  if (!(inside < 0.0 && qq > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double root = std::sqrt(pq * pq - qq * inside);
  return pq >= 0.0 ? -inside / (pq + root) : (root - pq) / qq;
}

// Root alpha > 0 of G(X + alpha dir) for X inside (G(X) < 0). G is convex along the ray, so the root is
// unique. Spheres and ellipsoids: |p + alpha q| = 1 in the scaled body frame, a quadratic (its stable
// root. Otherwise safeguarded Newton, bisection whenever Newton leaves the bracket. NaN if none is found.
// `atX`, if given, is G already evaluated at X (its value and gradient: a converged midway iterate's), which
// saves Newton's first evaluation.
inline double distanceToSurface(const Shape& shape, const Pose& pose, const Vec3& X, const Vec3& dir, double length,
                                const FunctionEval* atX = nullptr) {
  if (usesQuadric(shape, pose)) {  // (y + alpha dir)^T M (y + alpha dir) = 1
    const Vec3 y = X - pose.centre, Md = pose.quadric * dir;
    return rayQuadricRoot(dot(y, pose.quadric * y) - 1.0, dot(y, Md), dot(dir, Md));
  }
  if (shape.path != ShapePath::GENERAL) {
    const Vec3 x = toBody(pose, X), d = transposeTimes(pose.rotation, dir);
    const Vec3 p{x.x / shape.a, x.y / shape.b, x.z / shape.c}, q{d.x / shape.a, d.y / shape.b, d.z / shape.c};
    return rayQuadricRoot(dot(p, p) - 1.0, dot(p, q), dot(q, q));
  }
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  double alpha = 0.0;
  FunctionEval e = atX != nullptr ? *atX : evaluateShapeFunction(shape, pose, X, false);
  if (!(e.value < 0.0)) return std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 100; ++k) {
    const double slope = dot(e.gradient, dir);
    double next = slope > 0.0 ? alpha - e.value / slope : std::numeric_limits<double>::quiet_NaN();
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : lo + 2.0 * length;
    // a step at round-off is the root: no evaluation there (its value would only confirm it)
    if (std::fabs(next - alpha) <= 4.0 * std::numeric_limits<double>::epsilon() * (length + next)) return next;
    alpha = next;
    e = evaluateShapeFunction(shape, pose, X + alpha * dir, false);
    if (!std::isfinite(e.value)) return std::numeric_limits<double>::quiet_NaN();
    if (e.value == 0.0) return alpha;
    (e.value < 0.0 ? lo : hi) = alpha;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// ---------------------------------------------------------------- mean curvature
// Mean curvature (Wang & Ji eq. 6, sign chosen positive for a convex surface) of the level set of
// a function, from its gradient and Hessian e; any function with the same level set gives the same value.
inline double levelSetMeanCurvature(const FunctionEval& e) {
  const double g2 = dot(e.gradient, e.gradient);
  return (g2 * trace(e.hessian) - dot(e.gradient, e.hessian * e.gradient)) / (2.0 * g2 * std::sqrt(g2));
}
// The gauge's, through the body point x.
inline double meanCurvatureBody(const Shape& shape, const Vec3& x) {
  return levelSetMeanCurvature(evaluateGaugeBody(shape, x, true));
}


namespace detail {
// Mean curvature of the level sets of x^T M x (an ellipsoid's) at u = M x: K = (tr M |u|^2 - u.Mu) / (2 |u|^3),
// and dK/du (the gradient in x is M dK/du).
inline double quadricMeanCurvature(double traceM, const Vec3& u, const Vec3& Mu) {
  const double u2 = dot(u, u);
  return (traceM * u2 - dot(u, Mu)) / (2.0 * u2 * std::sqrt(u2));
}
inline Vec3 quadricMeanCurvatureSlope(double traceM, const Vec3& u, const Vec3& Mu) {
  const double u2 = dot(u, u), len = std::sqrt(u2);
  return (1.0 / (len * u2)) * (traceM * u - Mu) - (1.5 * (traceM * u2 - dot(u, Mu)) / (u2 * u2 * len)) * u;
}
}  // namespace detail

// Mean curvature of the level set through the world point X.
inline double meanCurvature(const Shape& shape, const Pose& pose, const Vec3& X) {
  if (usesQuadric(shape, pose)) {
    const Vec3 u = pose.quadric * (X - pose.centre);
    return detail::quadricMeanCurvature(trace(pose.quadric), u, pose.quadric * u);
  }
  return meanCurvatureBody(shape, toBody(pose, X));
}

namespace detail {
// The body-frame gradient of the mean curvature by central differences of meanCurvatureBody, for any
// shape; the step (relativeStep r_vol) is far above round-off and far below the size.
inline Vec3 meanCurvatureGradientByDifferences(const Shape& shape, const Vec3& x, double relativeStep = 1e-5) {
  const double h = relativeStep * shape.volumeEquivalentRadius;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 e;
    e[k] = h;
    g[k] = (meanCurvatureBody(shape, x + e) - meanCurvatureBody(shape, x - e)) / (2.0 * h);
  }
  return g;
}

// The same in closed form for one blockiness n = n1 = n2 >= 2. The gauge's level sets are those of
// f = sum_k |x_k / a_k|^n, whose Hessian is diagonal and whose third derivatives are only d3f/dx_k^3.
// With g, h_k and t_k the first, second and third derivatives of f / n along x_k,
//   K = N / (2 |g|^3),  N = sum_k g_k^2 (tr h - h_k),
//   dK/dx_m = (2 g_m h_m (tr h - h_m) + t_m (|g|^2 - g_m^2) - 3 N g_m h_m / |g|^2) / (2 |g|^3).
// K is homogeneous of degree -1 in x and its gradient of degree -2, so it is evaluated at x / m,
// m = max_k |x_k / a_k| (no power under- or overflows), and divided by m^2. For n < 3, t_k ~ |x_k|^(n-3) is unbounded
// at x_k = 0 (so is the gradient), so the caller keeps n >= 3 (and n = 2, where t = 0).
inline Vec3 equalBlockinessCurvatureGradient(const Shape& shape, const Vec3& x) {
  const double n = shape.n1, axes[3] = {shape.a, shape.b, shape.c};
  const double s[3] = {x.x / axes[0], x.y / axes[1], x.z / axes[2]};
  const double m = std::max({std::fabs(s[0]), std::fabs(s[1]), std::fabs(s[2])});
  if (!(m > 0.0)) return Vec3{};
  double g[3], h[3], t[3];
  for (int k = 0; k < 3; ++k) {
    const double v = std::fabs(s[k]) / m, sign = s[k] > 0.0 ? 1.0 : (s[k] < 0.0 ? -1.0 : 0.0);
    const double third = n == 2.0 ? 0.0 : (n == 3.0 ? 1.0 : (n == 4.0 ? v : power(v, n - 3.0)));  // v^(n-3)
    const double second = n == 2.0 ? 1.0 : third * v, first = second * v;
    const double a = axes[k];
    g[k] = sign * first / a;
    h[k] = (n - 1.0) * second / (a * a);
    t[k] = (n - 1.0) * (n - 2.0) * sign * third / (a * a * a);
  }
  const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2], traceH = h[0] + h[1] + h[2];
  const double N = g[0] * g[0] * (traceH - h[0]) + g[1] * g[1] * (traceH - h[1]) + g[2] * g[2] * (traceH - h[2]);
  const double scale = 1.0 / (2.0 * g2 * std::sqrt(g2) * m * m);  // and degree -2 back to x
  Vec3 gradient;
  for (int k = 0; k < 3; ++k)
    gradient[k] = (2.0 * g[k] * h[k] * (traceH - h[k]) + t[k] * (g2 - g[k] * g[k]) - 3.0 * N * g[k] * h[k] / g2) * scale;
  return gradient;
}
// The same in closed form for two blockinesses, from the level sets of the shape function's
//   f = u^p + w,  u = |s_1|^n2 + |s_2|^n2,  p = n1 / n2,  w = |s_3|^n1   (s_k = x_k / a_k),
// with g, H and T its first, second and third derivatives in x (H and T are zero between the x-y block
// and z; within the block P = u^p has P_ijk = p(p-1)(p-2) u^(p-3) u_i u_j u_k + p(p-1) u^(p-2) (u_ij u_k +
// u_ik u_j + u_jk u_i) + p u^(p-1) u_ijk, u's own derivatives being diagonal):
//   K = N / (2 |g|^3),  N = |g|^2 tr H - g.Hg,
//   dK/dx_m = (2 (Hg)_m tr H + |g|^2 sum_i T_iim - 2 (H Hg)_m - sum_ij g_i g_j T_ijm - 3 N (Hg)_m / |g|^2) / (2 |g|^3).
// f is homogeneous of degree n1, so K is of degree -1 and its gradient of degree -2: it is evaluated at
// x / m, m = max_k |s_k|, and divided by m^2. Bounded where n1 >= 3 and n2 = 2 or n2 >= 3 (nestedClosedForm);
// off the z axis only (u > 0). Returns false where it does not apply or a value is not finite.
inline bool nestedClosedForm(double n1, double n2) { return n1 >= 3.0 && (n2 == 2.0 || n2 >= 3.0); }
inline bool nestedBlockinessCurvatureGradient(const Shape& shape, const Vec3& x, Vec3& gradient) {
  const double n1 = shape.n1, n2 = shape.n2, p = n1 / n2, axes[3] = {shape.a, shape.b, shape.c};
  const double s[3] = {x.x / axes[0], x.y / axes[1], x.z / axes[2]};
  const double m = std::max({std::fabs(s[0]), std::fabs(s[1]), std::fabs(s[2])});
  if (!(m > 0.0) || !nestedClosedForm(n1, n2)) return false;
  // d^j/dx^j of |x / a|^n at v = |x / a| (j = 1, 2, 3), with the sign of x on the odd ones
  const auto derivatives = [](double v, double sign, double n, double a, double out[3]) {
    const double third = n == 2.0 ? 0.0 : (n == 3.0 ? 1.0 : power(v, n - 3.0));  // v^(n-3)
    const double second = n == 2.0 ? 1.0 : third * v;
    out[0] = n * sign * second * v / a;
    out[1] = n * (n - 1.0) * second / (a * a);
    out[2] = n * (n - 1.0) * (n - 2.0) * sign * third / (a * a * a);
  };
  double du[2][3], dw[3];  // du[k]: derivatives of |s_k|^n2 along x_k; dw: of |s_3|^n1 along z
  double u = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double v = std::fabs(s[k]) / m, sign = s[k] > 0.0 ? 1.0 : (s[k] < 0.0 ? -1.0 : 0.0);
    derivatives(v, sign, n2, axes[k], du[k]);
    u += power(v, n2);
  }
  const double v3 = std::fabs(s[2]) / m;
  derivatives(v3, s[2] > 0.0 ? 1.0 : (s[2] < 0.0 ? -1.0 : 0.0), n1, axes[2], dw);
  if (!(u > 0.0)) return false;  // on the z axis u^(p-3) is unbounded, and its limit is left to the differences
  const double up1 = power(u, p - 1.0), up2 = up1 / u, up3 = up2 / u;  // u^(p-1), u^(p-2), u^(p-3)
  const double c1 = p * up1, c2 = p * (p - 1.0) * up2, c3 = p * (p - 1.0) * (p - 2.0) * up3;
  double g[3], H[3][3] = {}, T[3][3][3] = {};
  const double ui[2] = {du[0][0], du[1][0]};
  for (int i = 0; i < 2; ++i) {
    g[i] = c1 * ui[i];
    for (int j = 0; j < 2; ++j) {
      H[i][j] = c2 * ui[i] * ui[j] + (i == j ? c1 * du[i][1] : 0.0);
      for (int k = 0; k < 2; ++k) {
        const double uij = i == j ? du[i][1] : 0.0, uik = i == k ? du[i][1] : 0.0, ujk = j == k ? du[j][1] : 0.0;
        const double uijk = i == j && j == k ? du[i][2] : 0.0;
        T[i][j][k] = c3 * ui[i] * ui[j] * ui[k] + c2 * (uij * ui[k] + uik * ui[j] + ujk * ui[i]) + c1 * uijk;
      }
    }
  }
  g[2] = dw[0];
  H[2][2] = dw[1];
  T[2][2][2] = dw[2];
  double Hg[3], HHg[3], g2 = 0.0, traceH = 0.0, gHg = 0.0;
  for (int i = 0; i < 3; ++i) {
    Hg[i] = H[i][0] * g[0] + H[i][1] * g[1] + H[i][2] * g[2];
    g2 += g[i] * g[i];
    traceH += H[i][i];
  }
  for (int i = 0; i < 3; ++i) {
    HHg[i] = H[i][0] * Hg[0] + H[i][1] * Hg[1] + H[i][2] * Hg[2];
    gHg += g[i] * Hg[i];
  }
  const double N = g2 * traceH - gHg, scale = 1.0 / (2.0 * g2 * std::sqrt(g2) * m * m);
  for (int k = 0; k < 3; ++k) {
    double traceT = 0.0, gTg = 0.0;
    for (int i = 0; i < 3; ++i) {
      traceT += T[i][i][k];
      for (int j = 0; j < 3; ++j) gTg += g[i] * g[j] * T[i][j][k];
    }
    gradient[k] = (2.0 * Hg[k] * traceH + g2 * traceT - 2.0 * HHg[k] - gTg - 3.0 * N * Hg[k] / g2) * scale;
  }
  return isFinite(gradient);
}
}  // namespace detail

// Gradient of the mean curvature in the body frame. Spheres and ellipsoids in closed form: their level
// sets are those of x^T M x, M = diag(a^-2, b^-2, c^-2), so grad K = M dK/du at u = M x. One blockiness
// n1 = n2 >= 3 in closed form too (detail::equalBlockinessCurvatureGradient), and two where
// detail::nestedClosedForm holds off the z axis (detail::nestedBlockinessCurvatureGradient); the other
// shapes (a blockiness in (2, 3), where the third derivatives are unbounded) and the z axis by central
// differences.
inline Vec3 meanCurvatureGradientBody(const Shape& shape, const Vec3& x) {
  if (shape.path != ShapePath::GENERAL) {
    const Vec3 m{1.0 / (shape.a * shape.a), 1.0 / (shape.b * shape.b), 1.0 / (shape.c * shape.c)};
    const Vec3 u{m.x * x.x, m.y * x.y, m.z * x.z}, mTimesU{m.x * u.x, m.y * u.y, m.z * u.z};
    const Vec3 dKdu = detail::quadricMeanCurvatureSlope(m.x + m.y + m.z, u, mTimesU);
    return {m.x * dKdu.x, m.y * dKdu.y, m.z * dKdu.z};
  }
  if (shape.n1 == shape.n2 && shape.n1 >= 3.0) return detail::equalBlockinessCurvatureGradient(shape, x);
  Vec3 closed;
  if (detail::nestedBlockinessCurvatureGradient(shape, x, closed)) return closed;
  return detail::meanCurvatureGradientByDifferences(shape, x);
}

// Gradient of the mean curvature at the world point X, in the world frame.
inline Vec3 meanCurvatureGradient(const Shape& shape, const Pose& pose, const Vec3& X) {
  if (usesQuadric(shape, pose)) {
    const Mat3& M = pose.quadric;
    const Vec3 u = M * (X - pose.centre);
    return M * detail::quadricMeanCurvatureSlope(trace(M), u, M * u);
  }
  return pose.rotation * meanCurvatureGradientBody(shape, toBody(pose, X));
}

// The shape function's world gradient and the mean curvature at a surface point, from one evaluation.
struct SurfaceEval {
  Vec3 gradient;
  double curvature = 0.0;
};
inline SurfaceEval surfaceAt(const Shape& shape, const Pose& pose, const Vec3& X) {
  SurfaceEval r;
  if (usesQuadric(shape, pose)) {
    const Vec3 y = X - pose.centre, u = pose.quadric * y;
    r.gradient = (1.0 / std::sqrt(dot(y, u))) * u;
    r.curvature = detail::quadricMeanCurvature(trace(pose.quadric), u, pose.quadric * u);
    return r;
  }
  const FunctionEval e = evaluateGaugeBody(shape, toBody(pose, X), true);
  r.gradient = pose.rotation * e.gradient;
  r.curvature = levelSetMeanCurvature(e);
  return r;
}

// ---------------------------------------------------------------- curvature radii
// 1/K capped at capRadius: flat faces (K -> 0) and round-off would otherwise give unbounded Hertz stiffness.
inline bool radiusIsCapped(double meanCurvature, double capRadius) { return !(meanCurvature * capRadius > 1.0); }
inline double cappedRadius(double meanCurvature, double capRadius) {
  return radiusIsCapped(meanCurvature, capRadius) ? capRadius : 1.0 / meanCurvature;
}
inline double effectiveRadius(double Ri, double Rj) { return Ri * Rj / (Ri + Rj); }

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_SURFACE_H
