// Superquadric geometry for the midway-point contact kernels (header-only, no LIGGGHTS includes).
//
// Shape function. LIGGGHTS (superquadric.cpp) and Wang & Ji (2019) eq. 1 define, in the body frame,
//     F(x) = (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 - 1,
// with n1 = atom->blockiness[0] (z and outer exponent) and n2 = atom->blockiness[1] (x-y exponent).
// The kernels never use F directly. They use the normalised shape function
//     G(x) = H(x) - 1,   H(x) = (F(x) + 1)^(1/n1),
// where H is the gauge (Minkowski functional) of the particle: H is homogeneous of degree 1, so
// H(lambda x) = lambda H(x), |grad H| ~ 1/size everywhere and G grows linearly away from the surface
// instead of like |x|^n. That keeps Newton well conditioned for blockiness up to 10, and it has a
// geometric meaning: G(X) + 1 is the factor by which the particle must be scaled about its centre
// to pass through X. Written with s = (x/a, y/b, z/c), H is a nested p-norm:
//     H = || ( ||(s1, s2)||_n2 , s3 ) ||_n1,
// which is how the GENERAL path evaluates it (and its derivatives) without overflow for large n or
// 0/0 on the symmetry axes; with one blockiness n1 = n2 it is the flat norm ||s||_n1. G and F have the
// same zero level set and the same curvature there.
#ifndef SUPERQUADRIC_MIDWAY_SHAPE_H
#define SUPERQUADRIC_MIDWAY_SHAPE_H

#include "superquadric_midway_algebra.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

namespace sqmidway {

// ---------------------------------------------------------------- shape
// Evaluation path, chosen once per particle by makeShape. A more general path is always valid for a
// shape (tests force it to check that the paths agree); a less general one is not.
enum class ShapePath : std::uint8_t { SPHERE, ELLIPSOID, GENERAL };

struct Shape {
  double a = 1.0, b = 1.0, c = 1.0;  // semi-axes along body x, y, z
  double n1 = 2.0, n2 = 2.0;          // LIGGGHTS blockiness[0], blockiness[1]
  ShapePath path = ShapePath::SPHERE;
  double volumeEquivalentRadius = 1.0;
  double dualN1 = 2.0, dualN2 = 2.0;  // n / (n - 1): the exponents of the support function
};

// Volume of F <= 0: cross-sections are superellipses of exponent n2, scaled by (1-|z/c|^n1)^(1/n1).
inline double superquadricVolume(double a, double b, double c, double n1, double n2) {
  const double superellipseArea = 4.0 * std::pow(std::tgamma(1.0 + 1.0 / n2), 2) / std::tgamma(1.0 + 2.0 / n2);
  const double heightIntegral = std::tgamma(1.0 + 1.0 / n1) * std::tgamma(1.0 + 2.0 / n1) / std::tgamma(1.0 + 3.0 / n1);
  return 2.0 * a * b * c * superellipseArea * heightIntegral;
}

// Returns an empty string if the shape is usable, otherwise a message naming the bad value. Usable: the
// semi-axes are in [1e-150, 1e150] (so that the quadric's 1/a^2 and a^2 are finite and not denormal),
// the blockiness is in [2, 10] and the volume is finite and > 0 (LIGGGHTS derives mass and inertia from it).
inline std::string validateShape(double a, double b, double c, double n1, double n2) {
  std::ostringstream msg;
  const auto squarable = [](double x) { return x >= 1e-150 && x <= 1e150; };
  if (!(a > 0.0) || !(b > 0.0) || !(c > 0.0))
    msg << "superquadric semi-axes must be > 0 (got a=" << a << ", b=" << b << ", c=" << c << ")";
  else if (!squarable(a) || !squarable(b) || !squarable(c))
    msg << "superquadric semi-axes must be in [1e-150, 1e150] (got a=" << a << ", b=" << b << ", c=" << c << ")";
  else if (!(n1 >= 2.0 && n1 <= 10.0))
    msg << "blockiness n1 (blockiness[0]) must be in [2, 10] (got " << n1 << ")";
  else if (!(n2 >= 2.0 && n2 <= 10.0))
    msg << "blockiness n2 (blockiness[1]) must be in [2, 10] (got " << n2 << ")";
  else {
    const double volume = superquadricVolume(a, b, c, n1, n2);
    if (!(volume > 0.0 && std::isfinite(volume)))
      msg << "superquadric volume must be finite and > 0 (got " << volume << " for a=" << a << ", b=" << b
          << ", c=" << c << ")";
  }
  return msg.str();
}

// Blockiness within this of 2 is a quadric, axes within it (relative) are equal: exact comparisons up to
// round-off, so 1.999 stays GENERAL.
constexpr double SHAPE_TOLERANCE = 1e-12;
inline bool isQuadric(double n1, double n2) {
  return std::fabs(n1 - 2.0) <= SHAPE_TOLERANCE && std::fabs(n2 - 2.0) <= SHAPE_TOLERANCE;
}

inline Shape makeShape(double a, double b, double c, double n1, double n2) {
  Shape s;
  s.a = a; s.b = b; s.c = c; s.n1 = n1; s.n2 = n2;
  const double tol = SHAPE_TOLERANCE;
  const bool quadric = isQuadric(n1, n2);
  const bool equalAxes = std::fabs(a - b) <= tol * a && std::fabs(a - c) <= tol * a;
  s.path = quadric ? (equalAxes ? ShapePath::SPHERE : ShapePath::ELLIPSOID) : ShapePath::GENERAL;
  if (quadric) { s.n1 = 2.0; s.n2 = 2.0; }
  s.dualN1 = s.n1 / (s.n1 - 1.0);
  s.dualN2 = s.n2 / (s.n2 - 1.0);
  s.volumeEquivalentRadius = std::cbrt(3.0 * superquadricVolume(a, b, c, s.n1, s.n2) / (4.0 * 3.14159265358979323846));
  return s;
}

// One blockiness n1 = n2 off the quadric paths: the gauge is the flat norm ||s||_n1 (detail::flatNorm) and
// the support function its dual norm (supportFunction).
inline bool hasOneBlockiness(const Shape& shape) { return shape.path == ShapePath::GENERAL && shape.n1 == shape.n2; }

// ---------------------------------------------------------------- pose
// Ellipsoids (and spheres) also carry their world-frame quadric once withQuadric has run: the gauge is
// H(X) = sqrt(y^T M y), y = X - centre, with M = R diag(a^-2, b^-2, c^-2) R^T, and the support function
// is h(n) = sqrt(n^T W n) with W = M^-1 = R diag(a^2, b^2, c^2) R^T. Every ellipsoid formula then needs
// no round trip through the body frame. Without it the body-frame formulas are used (same values).
struct Pose {
  Vec3 centre;
  Mat3 rotation;  // body -> world: X = centre + rotation * x
  Mat3 quadric, inverseQuadric;  // M and W, valid only if hasQuadric
  bool hasQuadric = false;
};

// Quaternion (w, x, y, z) as LIGGGHTS stores it (atom->quaternion), s = w / |q| its normalised scalar part; the matrix is
// MathExtraLiggghtsNonspherical::quat_to_mat, applied to a normalised quaternion.
inline Pose makePose(const Vec3& centre, double qw, double qx, double qy, double qz) {
  const double q = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  const double s = qw / q, i = qx / q, j = qy / q, k = qz / q;
  Pose p;
  p.centre = centre;
  double (&R)[3][3] = p.rotation.m;
  R[0][0] = s * s + i * i - j * j - k * k; R[0][1] = 2 * (i * j - k * s);         R[0][2] = 2 * (j * s + i * k);
  R[1][0] = 2 * (i * j + k * s);         R[1][1] = s * s - i * i + j * j - k * k; R[1][2] = 2 * (j * k - i * s);
  R[2][0] = 2 * (i * k - j * s);         R[2][1] = 2 * (j * k + i * s);         R[2][2] = s * s - i * i - j * j + k * k;
  return p;
}
// R^T v for the rotation R of the unit quaternion (w, x, y, z), without building R:
// R^T v = v + 2 u x (u x v - w v) with u = (x, y, z).
inline Vec3 rotateToBody(double qw, double qx, double qy, double qz, const Vec3& v) {
  const Vec3 u{qx, qy, qz};
  const Vec3 t = cross(u, v) - qw * v;
  return v + 2.0 * cross(u, t);
}
inline Vec3 toBody(const Pose& p, const Vec3& X) { return transposeTimes(p.rotation, X - p.centre); }
inline Vec3 toWorld(const Pose& p, const Vec3& x) { return p.centre + p.rotation * x; }

// The pose with the world-frame quadric of `shape` attached (the pose itself for GENERAL shapes).
inline Pose withQuadric(const Shape& shape, Pose p) {
  if (shape.path == ShapePath::GENERAL || p.hasQuadric) return p;
  p.quadric = rotateDiagonal(p.rotation, {1.0 / (shape.a * shape.a), 1.0 / (shape.b * shape.b), 1.0 / (shape.c * shape.c)});
  p.inverseQuadric = rotateDiagonal(p.rotation, {shape.a * shape.a, shape.b * shape.b, shape.c * shape.c});
  p.hasQuadric = true;
  return p;
}
// True where the closed world-frame formulas of an ellipsoid apply.
inline bool usesQuadric(const Shape& shape, const Pose& p) { return p.hasQuadric && shape.path != ShapePath::GENERAL; }

// ---------------------------------------------------------------- gauge evaluation
// Value, gradient and Hessian of either the gauge H (body frame, from evaluateGaugeBody) or the
// normalised shape function G = H - 1 (world frame, from evaluateShapeFunction).
struct FunctionEval {
  double value = 0.0;
  Vec3 gradient;
  Mat3 hessian;
};

namespace detail {

// ||(u, v)||_p with its gradient and, optionally, N times its Hessian (bounded for p >= 2 even at
// u = 0 or v = 0, where the Hessian itself has |u|^(p-2)/N terms) and du/u = |u/N|^(p-2)/N, which
// a nested norm needs where its inner argument is zero. At u = v = 0 the direction is undefined;
// (1, 0) is used, which makes the nested ellipsoid Hessian exact on its axis.
// x^p and x^(1/p) for x >= 0: by multiplication and square roots where p is a whole number from 2 to
// 10 (blockiness 4, 6 and 8 are the usual ones), else std::pow. They agree with std::pow to a few ulp
// (tests/cpp/test_fast_paths.cpp) at a fraction of its cost.
inline int wholeExponent(double p) {
  const int whole = static_cast<int>(p);
  return whole == p && whole >= 2 && whole <= 10 ? whole : 0;
}
SQMIDWAY_INLINE double power(double x, double p) {
  const int whole = wholeExponent(p);
  if (!whole) return std::pow(x, p);
  const double x2 = x * x, x4 = x2 * x2;
  switch (whole) {
    case 2: return x2;
    case 3: return x2 * x;
    case 4: return x4;
    case 5: return x4 * x;
    case 6: return x4 * x2;
    case 7: return x4 * x2 * x;
    case 8: return x4 * x4;
    case 9: return x4 * x4 * x;
    default: return x4 * x4 * x2;
  }
}
SQMIDWAY_INLINE double root(double x, double p) {
  switch (wholeExponent(p)) {
    case 2: return std::sqrt(x);
    case 3: return std::cbrt(x);
    case 4: return std::sqrt(std::sqrt(x));
    case 6: return std::cbrt(std::sqrt(x));
    case 8: return std::sqrt(std::sqrt(std::sqrt(x)));
    default: return std::pow(x, 1.0 / p);
  }
}

struct PNorm2 {
  double value = 0.0, du = 0.0, dv = 0.0;
  double scaledHuu = 0.0, scaledHuv = 0.0, scaledHvv = 0.0;
  double duOverU = 0.0;
};
inline PNorm2 pNorm2(double u, double v, double p, bool withHessian) {
  PNorm2 r;
  const double au = std::fabs(u), av = std::fabs(v);
  const double m = std::max(au, av);
  double ru = 1.0, rv = 0.0;          // |u|/N, |v|/N
  double shareU = 1.0, shareV = 0.0;  // (|u|/N)^p, (|v|/N)^p, summing to 1: two powers per call in all (multiplications for whole p)
  if (m > 0.0) {
    const bool uLarger = au >= av;
    const double ratio = power((uLarger ? av : au) / m, p), sum = 1.0 + ratio;
    r.value = m * root(sum, p);
    ru = au / r.value;
    rv = av / r.value;
    shareU = (uLarger ? 1.0 : ratio) / sum;
    shareV = (uLarger ? ratio : 1.0) / sum;
  }
  const double su = u < 0.0 ? -1.0 : 1.0, sv = v < 0.0 ? -1.0 : 1.0;
  if (!withHessian) {  // also serves dual exponents p < 2, where |u/N|^(p-2) is unbounded
    r.du = ru > 0.0 ? su * shareU / ru : 0.0;  // |u/N|^(p-1)
    r.dv = rv > 0.0 ? sv * shareV / rv : 0.0;
  } else {
    // |u/N|^(p-2), which is 1 at u = 0 only for p = 2
    const double ruPow = ru > 0.0 ? shareU / (ru * ru) : (p == 2.0 ? 1.0 : 0.0);
    const double rvPow = rv > 0.0 ? shareV / (rv * rv) : (p == 2.0 ? 1.0 : 0.0);
    r.du = su * ruPow * ru;
    r.dv = sv * rvPow * rv;
    r.scaledHuu = (p - 1.0) * ruPow * rvPow * rv * rv;
    r.scaledHvv = (p - 1.0) * rvPow * ruPow * ru * ru;
    r.scaledHuv = -(p - 1.0) * su * sv * ruPow * ru * rvPow * rv;
    if (r.value > 0.0) r.duOverU = ruPow / r.value;
  }
  return r;
}

// Gauge in s = (x/a, y/b, z/c) space, then chain rule to x. `gauge` fills value, d/ds, d2/ds2.
struct ScaledGauge {
  double value = 0.0;
  double g[3] = {0.0, 0.0, 0.0};
  double h[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
};

// SPHERE and ELLIPSOID: H = |s|, closed forms.
inline ScaledGauge euclideanGauge(const double s[3], bool withHessian) {
  ScaledGauge out;
  out.value = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  if (out.value == 0.0) return out;  // centre: gradient undefined, left zero (callers treat as degenerate)
  const double inv = 1.0 / out.value;
  for (int k = 0; k < 3; ++k) out.g[k] = s[k] * inv;
  if (withHessian)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) out.h[k][l] = ((k == l ? 1.0 : 0.0) - out.g[k] * out.g[l]) * inv;
  return out;
}

// GENERAL: H = ||(rho, s3)||_n1, rho = ||(s1, s2)||_n2, evaluated at s / max|s_k| (H is homogeneous
// of degree 1, its gradient of degree 0, its Hessian of degree -1), so no power over- or underflows.
inline ScaledGauge nestedGauge(const double s[3], double n1, double n2, bool withHessian) {
  ScaledGauge out;
  const double m = std::max({std::fabs(s[0]), std::fabs(s[1]), std::fabs(s[2])});
  if (m == 0.0) return out;
  const double t[3] = {s[0] / m, s[1] / m, s[2] / m};
  const PNorm2 rho = pNorm2(t[0], t[1], n2, withHessian);
  const PNorm2 outer = pNorm2(rho.value, t[2], n1, withHessian);
  out.value = m * outer.value;
  const double dRho[2] = {rho.du, rho.dv};
  out.g[0] = outer.du * dRho[0];
  out.g[1] = outer.du * dRho[1];
  out.g[2] = outer.dv;
  if (withHessian) {
    const double invM = 1.0 / m, invH = 1.0 / outer.value;
    const double rhoScaledH[2][2] = {{rho.scaledHuu, rho.scaledHuv}, {rho.scaledHuv, rho.scaledHvv}};
    for (int k = 0; k < 2; ++k) {
      for (int l = 0; l < 2; ++l)  // d2H/drho2 grad(rho) grad(rho)^T + (dH/drho / rho) (rho Hess rho)
        out.h[k][l] = (outer.scaledHuu * invH * dRho[k] * dRho[l] + outer.duOverU * rhoScaledH[k][l]) * invM;
      out.h[k][2] = out.h[2][k] = outer.scaledHuv * invH * dRho[k] * invM;
    }
    out.h[2][2] = outer.scaledHvv * invH * invM;
  }
  return out;
}

// GENERAL with one blockiness n = n1 = n2: the nested norm is the flat one, H = ||s||_n, so three powers
// and one root (nestedGauge takes two of each, and composes two Hessians). With r_k = |s_k| / H,
//   dH/ds_k = g_k = sign(s_k) r_k^(n-1),   d2H/ds_k ds_l = (n - 1) (delta_kl r_k^(n-2) - g_k g_l) / H,
// evaluated, as nestedGauge does, at s / max|s_k|. FlatNorm holds H, g and r^(n-2) (H = 0 at s = 0).
struct FlatNorm {
  double value = 0.0;
  double g[3] = {0.0, 0.0, 0.0};
  double rPow[3] = {0.0, 0.0, 0.0};  // r_k^(n-2)
};
inline FlatNorm flatNorm(const double s[3], double n) {
  FlatNorm f;
  const double m = std::max({std::fabs(s[0]), std::fabs(s[1]), std::fabs(s[2])});
  if (m == 0.0) return f;
  const double invM = 1.0 / m;
  double share[3], sum = 0.0;  // (|s_k| / m)^n, then r_k^n = share_k / sum
  for (int k = 0; k < 3; ++k) sum += share[k] = power(std::fabs(s[k]) * invM, n);
  f.value = m * root(sum, n);  // root(sum) in [1, 3^(1/n)]
  const double invSum = 1.0 / sum, invH = 1.0 / f.value;
  const int whole = wholeExponent(n);  // r^(n-2) by multiplication (no division), else as share / r^2
  for (int k = 0; k < 3; ++k) {
    const double r = std::fabs(s[k]) * invH;
    if (whole)
      f.rPow[k] = whole == 2 ? 1.0 : (whole == 3 ? r : power(r, whole - 2));
    else
      f.rPow[k] = r > 0.0 ? share[k] * invSum / (r * r) : 0.0;  // n > 2 here
    f.g[k] = (s[k] < 0.0 ? -1.0 : 1.0) * f.rPow[k] * r;
  }
  return f;
}
inline ScaledGauge equalBlockinessGauge(const double s[3], double n, bool withHessian) {
  const FlatNorm f = flatNorm(s, n);
  ScaledGauge out;
  out.value = f.value;
  if (!(f.value > 0.0)) return out;
  for (int k = 0; k < 3; ++k) out.g[k] = f.g[k];
  if (withHessian) {
    const double scale = (n - 1.0) / f.value;
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) out.h[k][l] = scale * ((k == l ? f.rPow[k] : 0.0) - f.g[k] * f.g[l]);
  }
  return out;
}

inline ScaledGauge scaledGauge(const Shape& shape, const double s[3], bool withHessian) {
  if (shape.path != ShapePath::GENERAL) return euclideanGauge(s, withHessian);
  return hasOneBlockiness(shape) ? equalBlockinessGauge(s, shape.n1, withHessian)
                                 : nestedGauge(s, shape.n1, shape.n2, withHessian);
}

}  // namespace detail

// Gauge H in the body frame.
inline FunctionEval evaluateGaugeBody(const Shape& shape, const Vec3& x, bool withHessian) {
  const double axes[3] = {shape.a, shape.b, shape.c};
  const double s[3] = {x.x / axes[0], x.y / axes[1], x.z / axes[2]};
  const detail::ScaledGauge sg = detail::scaledGauge(shape, s, withHessian);
  FunctionEval e;
  e.value = sg.value;
  for (int k = 0; k < 3; ++k) {
    e.gradient[k] = sg.g[k] / axes[k];
    if (withHessian)
      for (int l = 0; l < 3; ++l) e.hessian.m[k][l] = sg.h[k][l] / (axes[k] * axes[l]);
  }
  return e;
}

// G = H - 1 of one blockiness n at a world point, without rotating a Hessian: with the body-frame D = diag(a, b, c),
// grad G = R D^-1 g and Hess G = ((n - 1) / H) (R diag(r^(n-2) / a_k^2) R^T - grad G grad G^T) (detail::flatNorm).
// Its value and gradient are evaluateGaugeBody's to the bit.
inline FunctionEval evaluateEqualBlockiness(const Shape& shape, const Pose& pose, const Vec3& X, bool withHessian) {
  const double axes[3] = {shape.a, shape.b, shape.c};
  const Vec3 x = toBody(pose, X);
  const double s[3] = {x.x / axes[0], x.y / axes[1], x.z / axes[2]};
  const detail::FlatNorm f = detail::flatNorm(s, shape.n1);
  FunctionEval e;
  e.value = f.value - 1.0;
  if (!(f.value > 0.0)) return e;  // centre: gradient undefined, left zero (callers treat as degenerate)
  e.gradient = pose.rotation * Vec3{f.g[0] / axes[0], f.g[1] / axes[1], f.g[2] / axes[2]};
  if (withHessian) {
    const double scale = (shape.n1 - 1.0) / f.value;
    e.hessian = rotateDiagonal(pose.rotation, {scale * f.rPow[0] / (axes[0] * axes[0]),
                                               scale * f.rPow[1] / (axes[1] * axes[1]),
                                               scale * f.rPow[2] / (axes[2] * axes[2])});
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) e.hessian.m[k][l] -= scale * e.gradient[k] * e.gradient[l];
  }
  return e;
}

// Normalised shape function G = H - 1 at a world point, with world-frame gradient and Hessian.
// A sphere's gauge does not depend on the orientation, so the SPHERE path skips both rotations.
// With the world-frame quadric M (withQuadric): u = M y, H = sqrt(y.u), grad H = u / H, Hess H = (M - grad H grad H^T) / H.
inline FunctionEval evaluateShapeFunction(const Shape& shape, const Pose& pose, const Vec3& X, bool withHessian) {
  if (usesQuadric(shape, pose)) {
    const Vec3 y = X - pose.centre, u = pose.quadric * y;
    FunctionEval e;
    const double H = std::sqrt(dot(y, u));
    e.value = H - 1.0;
    if (!(H > 0.0)) return e;  // centre: gradient undefined, left zero (callers treat as degenerate)
    const double inv = 1.0 / H;
    e.gradient = inv * u;
    if (withHessian)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) e.hessian.m[k][l] = (pose.quadric.m[k][l] - e.gradient[k] * e.gradient[l]) * inv;
    return e;
  }
  if (hasOneBlockiness(shape)) return evaluateEqualBlockiness(shape, pose, X, withHessian);
  const bool sphere = shape.path == ShapePath::SPHERE;
  FunctionEval e = evaluateGaugeBody(shape, sphere ? X - pose.centre : toBody(pose, X), withHessian);
  e.value -= 1.0;
  if (!sphere) {
    e.gradient = pose.rotation * e.gradient;
    if (withHessian) e.hessian = rotateTensor(pose.rotation, e.hessian);
  }
  return e;
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_SHAPE_H
