// Stateless contact kernels for superquadric particles after Wang & Ji (2019), Acta Phys. Sin. 68:234501,
// section 2: midway-point contact detection (eqs. 2-3), overlap along the common normal, mean-curvature
// radii (eq. 6), Hertz normal force with damping (eqs. 4-5), and exact contacts with a plane and with the
// inside of a cylinder (drum wall). Header-only C++17, no LIGGGHTS includes; see doc/kernels.md.
//
// All shape functions here are the normalised G = H - 1 of superquadric_midway_shape.h, so the midway
// point is the point where both particles, scaled about their centres by the same factor
// t = H_i(X0) = H_j(X0), touch. Particles overlap iff t < 1.
#ifndef SUPERQUADRIC_MIDWAY_KERNELS_H
#define SUPERQUADRIC_MIDWAY_KERNELS_H

#include "superquadric_midway_shape.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

namespace sqmidway {

struct SolverSettings {
  double residualTolerance = 1e-10;   // on |grad G_i + mu^2 grad G_j| / |grad G_i| and on |G_i - G_j|
  double roundingFloorResidual = 1e-9;  // accepted when Newton's step has shrunk to round-off
  double flatPatchResidual = 1e-7;      // accepted where the Jacobian is singular (parallel flat faces)
  int maxNewtonIterations = 25;
  int maxDampedIterations = 80;
  int maxBisectionSteps = 64;
  int maxPolishIterations = 8;  // plain Newton after the bisection
  int coldStartRefinements = 1;  // support-point updates of the cold start's common normal (0: centre line)
  double curvatureCapFactor = 10.0;   // local radius R <= curvatureCapFactor * volume-equivalent radius
};

// Counters accumulated over calls; a wrapper keeps one per rank and reports it.
struct Diagnostics {
  std::uint64_t coldSolves = 0, warmSolves = 0;
  std::uint64_t coldIterations = 0, warmIterations = 0;  // Newton iterations of every stage
  std::uint64_t dampedFallbacks = 0;  // plain Newton failed, line-searched Newton from the cold start
  std::uint64_t robustFallbacks = 0;  // that failed too, bisection on the weight of the two gauges
  std::uint64_t wallFallbacks = 0;    // cylinder: the sampled maximum needed refinement
  std::uint64_t failures = 0;         // FAILED results (no force)
  std::uint64_t closedFormSolves = 0; // sphere-sphere pairs, no iteration
  std::uint64_t prescreened = 0;      // rejected by the bounding-box test, no iteration
  double meanColdIterations() const { return coldSolves ? double(coldIterations) / double(coldSolves) : 0.0; }
  double meanWarmIterations() const { return warmSolves ? double(warmIterations) / double(warmSolves) : 0.0; }
};

enum class ContactStatus : std::uint8_t { NO_CONTACT, CONTACT, FAILED };

// What a wrapper stores per pair to warm-start the next step. Relative to centre i, so it survives
// periodic images and translation of the pair.
struct MidwayPoint {
  Vec3 offsetFromCentreI;
  double mu = 1.0;
};

struct PairContact {
  ContactStatus status = ContactStatus::FAILED;  // FAILED: nothing below is meaningful, apply no force
  MidwayPoint midway;            // also set for NO_CONTACT, unusable (mu = 0) after a bounding-box rejection
  double scaleAtMidway = 0.0;    // t = H_i(X0) = H_j(X0)
  Vec3 normal;                   // unit, out of i towards j (LIGGGHTS sidata.en is -normal)
  Vec3 surfacePointI, surfacePointJ, contactPoint;
  double overlap = 0.0;          // |surfacePointI - surfacePointJ|
  double curvatureI = 0.0, curvatureJ = 0.0;  // mean curvature of i at surfacePointI, of j at surfacePointJ
  double radiusI = 0.0, radiusJ = 0.0, effectiveRadius = 0.0;  // capped local radii, R* = RiRj/(Ri+Rj)
  int iterations = 0;
  int fallbacks = 0;             // fallback stages this solve needed (line-searched restart, bisection)
};

struct WallContact {
  ContactStatus status = ContactStatus::FAILED;
  double overlap = 0.0;
  Vec3 normal;          // unit, out of the particle into the wall: the force on the particle is -F * normal
  Vec3 particlePoint;   // the particle's deepest point beyond the wall surface
  Vec3 contactPoint;    // halfway between particlePoint and the wall surface along normal
  double curvature = 0.0;  // particle mean curvature at particlePoint
  double particleRadius = 0.0, effectiveRadius = 0.0;
};

// ---------------------------------------------------------------- curvature radii
// 1/K capped at capRadius: flat faces (K -> 0) and round-off would otherwise give unbounded Hertz stiffness.
inline double cappedRadius(double meanCurvature, double capRadius) {
  return meanCurvature * capRadius > 1.0 ? 1.0 / meanCurvature : capRadius;
}
inline double effectiveRadius(double Ri, double Rj) { return Ri * Rj / (Ri + Rj); }

namespace detail {

// LU factors of an N x N matrix (N <= 4) with partial pivoting: one factorisation, any number of
// right-hand sides (contactGradient solves twelve with one Jacobian).
template <int N>
struct LuFactors {
  double lu[N][N];
  int row[N];  // row k of the factors is row row[k] of A

  // False if A is singular to round-off relative to its largest entry.
  bool factor(const double A[N][N]) {
    double scale = 0.0;
    for (int i = 0; i < N; ++i) {
      row[i] = i;
      for (int j = 0; j < N; ++j) scale = std::max(scale, std::fabs(lu[i][j] = A[i][j]));
    }
    if (!(scale > 0.0) || !std::isfinite(scale)) return false;
    for (int col = 0; col < N; ++col) {
      int pivot = col;
      for (int r = col + 1; r < N; ++r)
        if (std::fabs(lu[r][col]) > std::fabs(lu[pivot][col])) pivot = r;
      if (!(std::fabs(lu[pivot][col]) > 1e-14 * scale)) return false;
      if (pivot != col) {
        for (int j = 0; j < N; ++j) std::swap(lu[col][j], lu[pivot][j]);
        std::swap(row[col], row[pivot]);
      }
      for (int r = col + 1; r < N; ++r) {
        const double f = lu[r][col] /= lu[col][col];
        for (int j = col + 1; j < N; ++j) lu[r][j] -= f * lu[col][j];
      }
    }
    return true;
  }

  // factor(A); if A is singular, factor(A shifted by shiftDiagonal(block, shift)).
  bool factorShifted(const double A[N][N], int block, double shift);

  // b <- A^-1 b.
  void solve(double b[N]) const {
    double y[N];
    for (int r = 0; r < N; ++r) {
      y[r] = b[row[r]];
      for (int c = 0; c < r; ++c) y[r] -= lu[r][c] * y[c];
    }
    for (int r = N - 1; r >= 0; --r) {
      for (int c = r + 1; c < N; ++c) y[r] -= lu[r][c] * y[c];
      y[r] /= lu[r][r];
    }
    std::copy(y, y + N, b);
  }
};

// Solves A x = b in place (b <- x); false if A is singular (see LuFactors::factor).
template <int N>
bool solveLinear(const double A[N][N], double b[N]) {
  LuFactors<N> f;
  if (!f.factor(A)) return false;
  f.solve(b);
  return true;
}

// Adds `shift` times the largest |entry| of A to its first `block` diagonal entries: a
// Levenberg-Marquardt-like shift that keeps a solve finite where flat faces leave the Hessians
// without tangential curvature.
template <int N>
void shiftDiagonal(double A[N][N], int block, double shift) {
  double scale = 0.0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) scale = std::max(scale, std::fabs(A[i][j]));
  for (int k = 0; k < block; ++k) A[k][k] += shift * scale;
}

template <int N>
bool LuFactors<N>::factorShifted(const double A[N][N], int block, double shift) {
  if (factor(A)) return true;
  double shifted[N][N];
  std::copy(&A[0][0], &A[0][0] + N * N, &shifted[0][0]);
  shiftDiagonal<N>(shifted, block, shift);
  return factor(shifted);
}

// solveLinear, with the shift of LuFactors::factorShifted if A is singular.
template <int N>
bool solveLinearShifted(const double A[N][N], double b[N], int block, double shift) {
  LuFactors<N> f;
  if (!f.factorShifted(A, block, shift)) return false;
  f.solve(b);
  return true;
}

// Jacobian of eqs. 2-3 with respect to (X / L, mu), its rows scaled as MidwayIterate's residual
// r = (L (grad G_i + mu^2 grad G_j), G_i - G_j); L = 1 gives the plain derivatives in (X, mu).
inline void midwayJacobian(const FunctionEval& fi, const FunctionEval& fj, double mu, double L, double J[4][4]) {
  for (int k = 0; k < 3; ++k) {
    for (int l = 0; l < 3; ++l) J[k][l] = L * L * (fi.hessian.m[k][l] + mu * mu * fj.hessian.m[k][l]);
    J[k][3] = 2.0 * mu * L * fj.gradient[k];
    J[3][k] = L * (fi.gradient[k] - fj.gradient[k]);
  }
  J[3][3] = 0.0;
}

// Root alpha > 0 of G(X + alpha dir) for X inside (G(X) < 0). G is convex along the ray, so the root is
// unique. Spheres and ellipsoids: |p + alpha q| = 1 in the scaled body frame, a quadratic (its stable
// root). Otherwise safeguarded Newton, bisection whenever Newton leaves the bracket. NaN if none is found.
inline double distanceToSurface(const Shape& shape, const Pose& pose, const Vec3& X, const Vec3& dir, double length) {
  if (shape.path != ShapePath::GENERAL) {
    const Vec3 x = toBody(pose, X), d = transposeTimes(pose.rotation, dir);
    const Vec3 p{x.x / shape.a, x.y / shape.b, x.z / shape.c}, q{d.x / shape.a, d.y / shape.b, d.z / shape.c};
    const double qq = dot(q, q), pq = dot(p, q), inside = dot(p, p) - 1.0;
    if (!(inside < 0.0 && qq > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double root = std::sqrt(pq * pq - qq * inside);
    return pq >= 0.0 ? -inside / (pq + root) : (root - pq) / qq;
  }
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  double alpha = 0.0;
  FunctionEval e = evaluateShapeFunction(shape, pose, X, false);
  if (!(e.value < 0.0)) return std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 100; ++k) {
    const double slope = dot(e.gradient, dir);
    double next = slope > 0.0 ? alpha - e.value / slope : std::numeric_limits<double>::quiet_NaN();
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : lo + 2.0 * length;
    const bool settled = std::fabs(next - alpha) <= 4.0 * std::numeric_limits<double>::epsilon() * (length + next);
    alpha = next;
    e = evaluateShapeFunction(shape, pose, X + alpha * dir, false);
    if (!std::isfinite(e.value)) return std::numeric_limits<double>::quiet_NaN();
    if (settled || e.value == 0.0) return alpha;
    (e.value < 0.0 ? lo : hi) = alpha;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// One state of Newton on eqs. 2-3. Residuals are made dimensionless with the length scale L:
// r = (L (grad G_i + mu^2 grad G_j), G_i - G_j); the unknowns are (X / L, mu).
struct MidwayIterate {
  Vec3 X;
  double mu = 1.0;
  FunctionEval fi, fj;
  double residual[4] = {0.0, 0.0, 0.0, 0.0};
  double residualNorm = 0.0;  // max(|grad G_i + mu^2 grad G_j| / |grad G_i|, |G_i - G_j|)
  double merit = 0.0;         // |r|^2, for the line search
  bool finite = false;
};

class MidwaySystem {
 public:
  MidwaySystem(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj)
      : si_(si), pi_(pi), sj_(sj), pj_(pj),
        length_(0.5 * (si.volumeEquivalentRadius + sj.volumeEquivalentRadius)) {
    findCentreLinePoint();
  }

  double length() const { return length_; }
  const Pose& poseI() const { return pi_; }

  // Cold start: the point on the centre line where G_i = G_j, with its scale t_c = H_i = H_j. The
  // midway scale is t* <= t_c (t* minimises max(H_i, H_j)). False for coincident centres.
  bool hasCentreLinePoint() const { return centreLineScale_ > 0.0; }
  const Vec3& centreLinePoint() const { return centreLine_; }
  // Largest Newton step: L/2, or t_c L/2 for deep overlaps, where the whole problem shrinks with t_c.
  double stepLimit() const { return 0.5 * length_ * std::min(1.0, centreLineScale_); }
  // An iterate with max(H_i, H_j) above this has diverged.
  double scaleBound() const { return 1.0 + 2.0 * centreLineScale_; }

  FunctionEval shapeI(const Vec3& X, bool hess) const { return evaluateShapeFunction(si_, pi_, X, hess); }
  FunctionEval shapeJ(const Vec3& X, bool hess) const { return evaluateShapeFunction(sj_, pj_, X, hess); }

  MidwayIterate evaluate(const Vec3& X, double mu) const {
    MidwayIterate it;
    it.X = X;
    it.mu = mu;
    it.fi = shapeI(X, true);
    it.fj = shapeJ(X, true);
    const Vec3 stationarity = it.fi.gradient + (mu * mu) * it.fj.gradient;
    for (int k = 0; k < 3; ++k) it.residual[k] = length_ * stationarity[k];
    it.residual[3] = it.fi.value - it.fj.value;
    const double gradI = norm(it.fi.gradient);
    it.residualNorm = std::max(norm(stationarity) / gradI, std::fabs(it.residual[3]));
    it.merit = 0.0;
    for (double r : it.residual) it.merit += r * r;
    it.finite = std::isfinite(it.merit) && std::isfinite(it.residualNorm) && gradI > 0.0 &&
                norm(it.fj.gradient) > 0.0 && std::isfinite(mu);
    return it;
  }

  // Newton step of eq. 3 in the scaled unknowns; false if the Jacobian is singular. `regularisation`
  // > 0 shifts the X-X block (shiftDiagonal) where flat faces make it singular.
  bool newtonStep(const MidwayIterate& it, double regularisation, Vec3& dX, double& dmu) const {
    const double L = length_;
    double J[4][4], rhs[4];
    midwayJacobian(it.fi, it.fj, it.mu, L, J);
    if (regularisation > 0.0) shiftDiagonal<4>(J, 3, regularisation);
    for (int k = 0; k < 4; ++k) rhs[k] = -it.residual[k];
    if (!solveLinear<4>(J, rhs)) return false;
    dX = L * Vec3{rhs[0], rhs[1], rhs[2]};
    dmu = rhs[3];
    return std::isfinite(dmu) && isFinite(dX);
  }

  // Cold start refined for tilted, elongated pairs, where the midway point lies far off the centre
  // line: the scaled particles touch at X0 = c_i + t s_i(n) = c_j + t s_j(-n), with s the support
  // points of the common normal n. Each refinement takes n from the gradients at the current point,
  // t by least squares, and X as the mean of the two support points (no Hessians, no linear solve).
  Vec3 refinedColdStart(int refinements) const {
    Vec3 X = centreLine_;
    const Vec3 d = pj_.centre - pi_.centre;
    for (int k = 0; k < refinements; ++k) {
      const Vec3 g = shapeI(X, false).gradient - shapeJ(X, false).gradient;
      const double len = norm(g);
      if (!(len > 0.0)) break;
      const Vec3 n = (1.0 / len) * g;
      const Vec3 si = pi_.rotation * supportPointBody(si_, transposeTimes(pi_.rotation, n));
      const Vec3 sj = pj_.rotation * supportPointBody(sj_, transposeTimes(pj_.rotation, -n));
      const Vec3 w = si - sj;
      const double t = dot(d, w) / dot(w, w);
      const Vec3 next = 0.5 * (pi_.centre + pj_.centre + t * (si + sj));
      if (!(t > 0.0) || !isFinite(next)) break;
      X = next;
    }
    return X;
  }

  // mu that best balances the two gradients at X (exact when they are antiparallel).
  double balancingMu(const Vec3& X) const {
    return std::sqrt(norm(shapeI(X, false).gradient) / norm(shapeJ(X, false).gradient));
  }

 private:
  const Shape& si_;
  const Pose& pi_;
  const Shape& sj_;
  const Pose& pj_;
  double length_;
  Vec3 centreLine_;
  double centreLineScale_ = 0.0;

  // H is homogeneous, so along X = c_i + s (c_j - c_i): H_i = s H_i(c_j), H_j = (1 - s) H_j(c_i).
  // Closed form, and exact for two spheres.
  void findCentreLinePoint() {
    const Vec3 d = pj_.centre - pi_.centre;
    if (!(norm(d) > 1e-12 * length_)) return;
    const double hi = shapeI(pj_.centre, false).value + 1.0;
    const double hj = shapeJ(pi_.centre, false).value + 1.0;
    const double s = hj / (hi + hj);
    const double scale = s * hi;
    if (!(std::isfinite(scale) && scale > 0.0)) return;
    centreLine_ = pi_.centre + s * d;
    centreLineScale_ = scale;
  }
};

// Newton on eqs. 2-3 from `it`, with limited steps and optionally an Armijo line search on |r|^2.
// Stops (false) on a singular Jacobian away from a flat patch, a non-finite iterate, an iterate beyond
// sys.scaleBound() (divergence), a failed line search or the iteration cap.
inline bool runNewton(const MidwaySystem& sys, MidwayIterate& it, int maxIterations, bool lineSearch,
                      const SolverSettings& settings, int& iterations) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (int k = 0; k < maxIterations; ++k) {
    if (it.residualNorm <= settings.residualTolerance) return true;
    Vec3 dX;
    double dmu;
    if (!sys.newtonStep(it, 0.0, dX, dmu)) {
      // Singular: parallel flat faces, where the midway point is not locally unique. Once the normals
      // agree to flatPatchResidual, any point of the patch gives the same normal and overlap.
      if (it.residualNorm <= settings.flatPatchResidual) return true;
      if (!sys.newtonStep(it, 1e-6, dX, dmu)) return false;
    }
    // Step limit: mu at most halves and X moves at most sys.stepLimit() per step. It stops the first
    // steps from a poor start overshooting, and keeps mu off 0, where |r|^2 has spurious stationary points.
    double lambda = 1.0;
    if (dmu < 0.0) lambda = std::min(lambda, -0.5 * it.mu / dmu);
    lambda = std::min(lambda, sys.stepLimit() / norm(dX));
    MidwayIterate next = sys.evaluate(it.X + lambda * dX, std::fabs(it.mu + lambda * dmu));
    while (lineSearch && !(next.finite && next.merit <= (1.0 - 1e-4 * lambda) * it.merit)) {
      lambda *= 0.5;
      if (lambda < 1e-8) return it.residualNorm <= settings.roundingFloorResidual;  // no descent left
      next = sys.evaluate(it.X + lambda * dX, std::fabs(it.mu + lambda * dmu));
    }
    ++iterations;
    if (!next.finite || std::max(next.fi.value, next.fj.value) + 1.0 > sys.scaleBound()) return false;
    const bool roundOffStep = lambda * norm(dX) <= 8.0 * eps * (sys.length() + norm(it.X - sys.poseI().centre)) &&
                              lambda * std::fabs(dmu) <= 8.0 * eps * it.mu;
    it = next;
    if (roundOffStep) return it.residualNorm <= settings.roundingFloorResidual;
  }
  return it.residualNorm <= settings.residualTolerance;
}

// argmin over X of w H_i^2 + (1 - w) H_j^2 (strictly convex and smooth): Newton with an Armijo
// backtracking from X, until the Newton step is at round-off level.
// At its minimiser w H_i grad H_i + (1 - w) H_j grad H_j = 0, i.e. eq. 2 with mu^2 = (1-w) H_j / (w H_i).
inline void minimiseWeightedGauges(const MidwaySystem& sys, double w, Vec3& X, int& iterations) {
  const double eps = std::numeric_limits<double>::epsilon();
  auto objective = [&](const Vec3& Y, FunctionEval& fi, FunctionEval& fj) {
    fi = sys.shapeI(Y, true);
    fj = sys.shapeJ(Y, true);
    return w * (fi.value + 1.0) * (fi.value + 1.0) + (1.0 - w) * (fj.value + 1.0) * (fj.value + 1.0);
  };
  FunctionEval fi, fj;
  double psi = objective(X, fi, fj);
  for (int k = 0; k < 60; ++k) {
    const double Hi = fi.value + 1.0, Hj = fj.value + 1.0;
    const Vec3 grad = (2.0 * w * Hi) * fi.gradient + (2.0 * (1.0 - w) * Hj) * fj.gradient;
    double A[3][3], step[3];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        A[r][c] = 2.0 * w * (fi.gradient[r] * fi.gradient[c] + Hi * fi.hessian.m[r][c]) +
                  2.0 * (1.0 - w) * (fj.gradient[r] * fj.gradient[c] + Hj * fj.hessian.m[r][c]);
      step[r] = -grad[r];
    }
    if (!solveLinearShifted<3>(A, step, 3, 1e-6)) return;  // shifted where flat faces make A singular
    Vec3 d{step[0], step[1], step[2]};
    if (!(dot(grad, d) < 0.0)) return;
    if (norm(d) > 2.0 * sys.stepLimit()) d = (2.0 * sys.stepLimit() / norm(d)) * d;  // nearly flat: stay local
    if (!(norm(d) > 8.0 * eps * (sys.length() + norm(X - sys.poseI().centre)))) return;
    double lambda = 1.0;
    FunctionEval ti, tj;
    double trial = objective(X + d, ti, tj);
    // Armijo, with round-off slack so that the last quadratically convergent steps are taken.
    while (!(trial <= psi + 1e-4 * lambda * dot(grad, d) + 8.0 * eps * psi)) {
      lambda *= 0.5;
      if (lambda < 1e-10) return;
      trial = objective(X + lambda * d, ti, tj);
    }
    ++iterations;
    X = X + lambda * d;
    fi = ti;
    fj = tj;
    psi = trial;
  }
}

// Robust last resort: H_i - H_j at the weighted minimiser falls monotonically from > 0 (w -> 0,
// X -> c_j) to < 0 (w -> 1, X -> c_i), so bisection on w brackets the midway point; Newton then polishes.
inline bool bisectWeightedGauges(const MidwaySystem& sys, const SolverSettings& settings, MidwayIterate& result,
                                 int& iterations) {
  double wLo = 0.0, wHi = 1.0, w = 0.5;
  Vec3 X = sys.centreLinePoint();
  for (int k = 0; k < settings.maxBisectionSteps && wHi - wLo > 1e-15; ++k) {
    w = 0.5 * (wLo + wHi);
    minimiseWeightedGauges(sys, w, X, iterations);
    const double diff = sys.shapeI(X, false).value - sys.shapeJ(X, false).value;
    if (!std::isfinite(diff)) return false;
    if (std::fabs(diff) <= settings.residualTolerance) break;
    (diff > 0.0 ? wLo : wHi) = w;
  }
  const double Hi = sys.shapeI(X, false).value + 1.0, Hj = sys.shapeJ(X, false).value + 1.0;
  MidwayIterate it = sys.evaluate(X, std::sqrt((1.0 - w) * Hj / (w * Hi)));
  if (!it.finite) return false;
  MidwayIterate polished = it;
  if (runNewton(sys, polished, settings.maxPolishIterations, false, settings, iterations)) {
    result = polished;
    return true;
  }
  result = it;
  return it.residualNorm <= settings.roundingFloorResidual;
}

// Two spheres in closed form: the midway point divides the centre line in the ratio of the radii.
inline PairContact sphereSphereContact(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj,
                                       const SolverSettings& settings) {
  PairContact r;
  const Vec3 d = pj.centre - pi.centre;
  const double distance = norm(d), sumRadii = si.a + sj.a;
  if (!(distance > 1e-12 * sumRadii)) return r;  // FAILED: coincident centres
  r.normal = (1.0 / distance) * d;
  r.midway.offsetFromCentreI = (si.a / sumRadii) * d;
  r.midway.mu = std::sqrt(sj.a / si.a);  // grad G_i = n / a_i, grad G_j = -n / a_j
  r.scaleAtMidway = distance / sumRadii;
  if (!(distance < sumRadii)) {
    r.status = ContactStatus::NO_CONTACT;
    return r;
  }
  r.surfacePointI = pi.centre + si.a * r.normal;
  r.surfacePointJ = pj.centre - sj.a * r.normal;
  r.contactPoint = 0.5 * (r.surfacePointI + r.surfacePointJ);
  r.overlap = sumRadii - distance;
  r.curvatureI = 1.0 / si.a;
  r.curvatureJ = 1.0 / sj.a;
  r.radiusI = cappedRadius(r.curvatureI, settings.curvatureCapFactor * si.a);
  r.radiusJ = cappedRadius(r.curvatureJ, settings.curvatureCapFactor * sj.a);
  r.effectiveRadius = effectiveRadius(r.radiusI, r.radiusJ);
  r.status = ContactStatus::CONTACT;
  return r;
}

}  // namespace detail

// A warm start the next step can use (NO_CONTACT results carry one too, bounding-box rejections not).
inline bool isUsable(const MidwayPoint& p) {
  return isFinite(p.offsetFromCentreI) && std::isfinite(p.mu) && p.mu > 0.0;
}

// Separating-axis test of the boxes |x| <= a, |y| <= b, |z| <= c that contain the particles (15 axes,
// Gottschalk et al. 1996). False only if the particles certainly do not touch: the cheap pre-screen
// for pairs whose bounding spheres overlap, which for elongated particles are most of them.
inline bool boundingBoxesOverlap(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const double A[3] = {si.a, si.b, si.c}, B[3] = {sj.a, sj.b, sj.c};
  const Mat3 R = transpose(pi.rotation) * pj.rotation;  // j's axes in i's frame
  const Vec3 t = transposeTimes(pi.rotation, pj.centre - pi.centre);
  const double slack = 1e-12 * (A[0] + A[1] + A[2] + B[0] + B[1] + B[2]);
  double absR[3][3];
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) absR[k][l] = std::fabs(R.m[k][l]) + 1e-12;  // parallel edges: no zero axis
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(t[k]) > A[k] + B[0] * absR[k][0] + B[1] * absR[k][1] + B[2] * absR[k][2] + slack) return false;
    const double tk = t[0] * R.m[0][k] + t[1] * R.m[1][k] + t[2] * R.m[2][k];
    if (std::fabs(tk) > B[k] + A[0] * absR[0][k] + A[1] * absR[1][k] + A[2] * absR[2][k] + slack) return false;
  }
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    for (int l = 0; l < 3; ++l) {
      const int l1 = (l + 1) % 3, l2 = (l + 2) % 3;
      const double ra = A[k1] * absR[k2][l] + A[k2] * absR[k1][l];
      const double rb = B[l1] * absR[k][l2] + B[l2] * absR[k][l1];
      if (std::fabs(t[k2] * R.m[k1][l] - t[k1] * R.m[k2][l]) > ra + rb + slack) return false;
    }
  }
  return true;
}

namespace detail {

// Surface points, overlap and curvature radii from a converged midway point.
inline PairContact pairContactAt(const MidwaySystem& sys, const MidwayIterate& it, const Shape& si, const Pose& pi,
                                 const Shape& sj, const Pose& pj, const SolverSettings& settings) {
  PairContact r;
  r.midway.offsetFromCentreI = it.X - pi.centre;
  r.midway.mu = it.mu;
  r.scaleAtMidway = 1.0 + 0.5 * (it.fi.value + it.fj.value);
  if (!(it.fi.value < 0.0 && it.fj.value < 0.0)) {
    r.status = ContactStatus::NO_CONTACT;
    return r;
  }
  const Vec3 n = (1.0 / norm(it.fi.gradient)) * it.fi.gradient;
  const double alpha = distanceToSurface(si, pi, it.X, n, sys.length());
  const double beta = distanceToSurface(sj, pj, it.X, -n, sys.length());
  if (!std::isfinite(alpha) || !std::isfinite(beta)) return r;  // FAILED
  r.normal = n;
  r.surfacePointI = it.X + alpha * n;
  r.surfacePointJ = it.X - beta * n;
  r.contactPoint = 0.5 * (r.surfacePointI + r.surfacePointJ);
  r.overlap = alpha + beta;
  r.curvatureI = meanCurvatureBody(si, toBody(pi, r.surfacePointI));
  r.curvatureJ = meanCurvatureBody(sj, toBody(pj, r.surfacePointJ));
  r.radiusI = cappedRadius(r.curvatureI, settings.curvatureCapFactor * si.volumeEquivalentRadius);
  r.radiusJ = cappedRadius(r.curvatureJ, settings.curvatureCapFactor * sj.volumeEquivalentRadius);
  r.effectiveRadius = effectiveRadius(r.radiusI, r.radiusJ);
  r.status = std::isfinite(r.effectiveRadius) ? ContactStatus::CONTACT : ContactStatus::FAILED;
  return r;
}

}  // namespace detail

// ---------------------------------------------------------------- pair contact
// Two spheres: closed form. Otherwise, after the bounding-box pre-screen, the midway point (eqs. 2-3)
// by line-searched Newton from the warm start (if given and usable) or the refined centre-line point;
// on failure line-searched Newton from the centre-line point, then bisection on the gauge weight.
// In contact iff G_i(X0) < 0 and G_j(X0) < 0. FAILED (counted) if all of it fails or centres coincide.
inline PairContact solvePairContact(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj,
                                    const MidwayPoint* warmStart, const SolverSettings& settings, Diagnostics& diag) {
  if (si.path == ShapePath::SPHERE && sj.path == ShapePath::SPHERE) {
    ++diag.closedFormSolves;
    PairContact r = detail::sphereSphereContact(si, pi, sj, pj, settings);
    if (r.status == ContactStatus::FAILED) ++diag.failures;
    return r;
  }
  if (!boundingBoxesOverlap(si, pi, sj, pj)) {
    ++diag.prescreened;
    PairContact r;
    r.status = ContactStatus::NO_CONTACT;
    r.midway.mu = 0.0;  // no warm start: the pair may be far apart
    return r;
  }
  const detail::MidwaySystem sys(si, pi, sj, pj);
  const bool warm = warmStart != nullptr && isUsable(*warmStart);
  ++(warm ? diag.warmSolves : diag.coldSolves);
  int iterations = 0, fallbacks = 0;
  auto finish = [&](PairContact r) {
    (warm ? diag.warmIterations : diag.coldIterations) += static_cast<std::uint64_t>(iterations);
    diag.dampedFallbacks += fallbacks > 0;
    diag.robustFallbacks += fallbacks > 1;
    r.iterations = iterations;
    r.fallbacks = fallbacks;
    if (r.status == ContactStatus::FAILED) ++diag.failures;
    return r;
  };

  if (!sys.hasCentreLinePoint()) return finish(PairContact{});
  auto coldIterate = [&] { return sys.evaluate(sys.centreLinePoint(), sys.balancingMu(sys.centreLinePoint())); };
  auto firstIterate = [&] {
    if (warm) return sys.evaluate(pi.centre + warmStart->offsetFromCentreI, warmStart->mu);
    const Vec3 X = sys.refinedColdStart(settings.coldStartRefinements);
    return sys.evaluate(X, sys.balancingMu(X));
  };

  detail::MidwayIterate it = firstIterate();
  bool converged = it.finite && detail::runNewton(sys, it, settings.maxNewtonIterations, true, settings, iterations);
  if (!converged) {
    ++fallbacks;
    it = coldIterate();
    converged = it.finite && detail::runNewton(sys, it, settings.maxDampedIterations, true, settings, iterations);
  }
  if (!converged) {
    ++fallbacks;
    converged = detail::bisectWeightedGauges(sys, settings, it, iterations);
  }
  if (!converged) return finish(PairContact{});
  return finish(detail::pairContactAt(sys, it, si, pi, sj, pj, settings));
}

// ---------------------------------------------------------------- contact gradient
// Derivatives of the overlap delta and of the curvature radius R* of a CONTACT result with respect to
// rigid motions of the two particles: translations of the centres and infinitesimal rotations
// (rotation vectors) about them. They come from differentiating eqs. 2-3 and the two surface-point
// equations implicitly; the curvature gradient in the body frame by central differences. Forces and
// torques that are minus the gradient of a potential U(delta, R*) are conservative, and sum to zero
// (delta and R* are invariant under rigid motions of the pair), so energy and both momenta are kept.
struct RigidGradient {
  Vec3 centreI, rotationI, centreJ, rotationJ;
};
struct ContactGradient {
  RigidGradient overlap, effectiveRadius;
};

namespace detail {

// Gradient of the mean curvature in the body frame. Spheres and ellipsoids in closed form: their level
// sets are those of x^T M x, M = diag(a^-2, b^-2, c^-2), so with u = M x
// K = (tr M |u|^2 - u.Mu) / (2 |u|^3) and grad K = M dK/du. General shapes by central differences (they
// need third derivatives of the gauge otherwise); the step is far above round-off and far below the size.
inline Vec3 meanCurvatureGradientBody(const Shape& shape, const Vec3& x) {
  if (shape.path != ShapePath::GENERAL) {
    const Vec3 m{1.0 / (shape.a * shape.a), 1.0 / (shape.b * shape.b), 1.0 / (shape.c * shape.c)};
    const Vec3 u{m.x * x.x, m.y * x.y, m.z * x.z}, mTimesU{m.x * u.x, m.y * u.y, m.z * u.z};
    const double traceM = m.x + m.y + m.z, u2 = dot(u, u), len = std::sqrt(u2);
    const Vec3 dKdu = (1.0 / (len * u2)) * (traceM * u - mTimesU) -
                      (1.5 * (traceM * u2 - dot(u, mTimesU)) / (u2 * u2 * len)) * u;
    return {m.x * dKdu.x, m.y * dKdu.y, m.z * dKdu.z};
  }
  const double h = 1e-5 * shape.volumeEquivalentRadius;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 e;
    e[k] = h;
    g[k] = (meanCurvatureBody(shape, x + e) - meanCurvatureBody(shape, x - e)) / (2.0 * h);
  }
  return g;
}

}  // namespace detail

// False where the midway point is not locally unique and no shift makes it so, or on non-finite data.
inline bool contactGradient(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, const PairContact& c,
                            const SolverSettings& settings, ContactGradient& gradient) {
  if (c.status != ContactStatus::CONTACT) return false;
  if (si.path == ShapePath::SPHERE && sj.path == ShapePath::SPHERE) {  // delta = a_i + a_j - |c_j - c_i|, R* fixed
    gradient = ContactGradient{};
    gradient.overlap.centreI = c.normal;
    gradient.overlap.centreJ = -c.normal;
    return true;
  }
  const Vec3 X0 = pi.centre + c.midway.offsetFromCentreI, n = c.normal;
  const double mu = c.midway.mu;
  const FunctionEval fi = evaluateShapeFunction(si, pi, X0, true), fj = evaluateShapeFunction(sj, pj, X0, true);
  const Vec3 gi = evaluateShapeFunction(si, pi, c.surfacePointI, false).gradient;
  const Vec3 gj = evaluateShapeFunction(sj, pj, c.surfacePointJ, false).gradient;
  const double alpha = dot(c.surfacePointI - X0, n), beta = dot(X0 - c.surfacePointJ, n);
  const double giN = dot(gi, n), gjN = dot(gj, n), gradINorm = norm(fi.gradient);
  if (!(std::fabs(giN) > 0.0 && std::fabs(gjN) > 0.0 && gradINorm > 0.0)) return false;
  // dR*/dR_i = (R*/R_i)^2; a capped radius does not change.
  const bool cappedI = !(c.curvatureI * settings.curvatureCapFactor * si.volumeEquivalentRadius > 1.0);
  const bool cappedJ = !(c.curvatureJ * settings.curvatureCapFactor * sj.volumeEquivalentRadius > 1.0);
  const Vec3 curvatureGradI = cappedI ? Vec3{} : detail::meanCurvatureGradientBody(si, toBody(pi, c.surfacePointI));
  const Vec3 curvatureGradJ = cappedJ ? Vec3{} : detail::meanCurvatureGradientBody(sj, toBody(pj, c.surfacePointJ));
  const double weightI = std::pow(c.effectiveRadius / c.radiusI, 2), weightJ = std::pow(c.effectiveRadius / c.radiusJ, 2);

  // A rigid motion (dc, dw) of a particle moves its shape function by dG(X) = -grad G . u(X) and its
  // gradient by -H u(X) + dw x grad G, with u(X) = dc + dw x (X - centre).
  struct Motion { Vec3 dc, dw; };
  auto displacement = [](const Motion& m, const Vec3& centre, const Vec3& X) { return m.dc + cross(m.dw, X - centre); };
  double A[4][4];
  detail::midwayJacobian(fi, fj, mu, 1.0, A);
  detail::LuFactors<4> jacobian;
  // Touching flat patches: X0 slides freely along them, delta does not; a tiny shift of the X-X
  // block picks the least-motion X0.
  if (!jacobian.factorShifted(A, 3, 1e-9)) return false;
  auto change = [&](const Motion& mi, const Motion& mj, double& dOverlap, double& dRadius) {
    const Vec3 ui0 = displacement(mi, pi.centre, X0), uj0 = displacement(mj, pj.centre, X0);
    const Vec3 dGradI = cross(mi.dw, fi.gradient) - fi.hessian * ui0;
    const Vec3 dGradJ = cross(mj.dw, fj.gradient) - fj.hessian * uj0;
    double b[4];
    for (int k = 0; k < 3; ++k) b[k] = -(dGradI[k] + mu * mu * dGradJ[k]);
    b[3] = dot(fi.gradient, ui0) - dot(fj.gradient, uj0);
    jacobian.solve(b);
    const Vec3 dX{b[0], b[1], b[2]};
    const Vec3 dGrad = fi.hessian * dX + dGradI;
    const Vec3 dn = (1.0 / gradINorm) * (dGrad - dot(dGrad, n) * n);
    const Vec3 uiSurface = displacement(mi, pi.centre, c.surfacePointI);
    const Vec3 ujSurface = displacement(mj, pj.centre, c.surfacePointJ);
    const double dAlpha = -(dot(gi, dX + alpha * dn) - dot(gi, uiSurface)) / giN;
    const double dBeta = (dot(gj, dX - beta * dn) - dot(gj, ujSurface)) / gjN;
    dOverlap = dAlpha + dBeta;
    // The surface points move in the world; in each body frame by that minus the body's own motion.
    const Vec3 dxI = transposeTimes(pi.rotation, dX + dAlpha * n + alpha * dn - uiSurface);
    const Vec3 dxJ = transposeTimes(pj.rotation, dX - dBeta * n - beta * dn - ujSurface);
    dRadius = weightI * (-dot(curvatureGradI, dxI) * c.radiusI * c.radiusI) +
              weightJ * (-dot(curvatureGradJ, dxJ) * c.radiusJ * c.radiusJ);
  };
  const Motion still{};
  RigidGradient& o = gradient.overlap;
  RigidGradient& r = gradient.effectiveRadius;
  for (int k = 0; k < 3; ++k) {
    Vec3 e;
    e[k] = 1.0;
    change(Motion{e, Vec3{}}, still, o.centreI[k], r.centreI[k]);
    change(Motion{Vec3{}, e}, still, o.rotationI[k], r.rotationI[k]);
    change(still, Motion{e, Vec3{}}, o.centreJ[k], r.centreJ[k]);
    change(still, Motion{Vec3{}, e}, o.rotationJ[k], r.rotationJ[k]);
  }
  bool ok = true;
  for (const RigidGradient* g : {&o, &r})
    ok = ok && isFinite(g->centreI) && isFinite(g->rotationI) && isFinite(g->centreJ) && isFinite(g->rotationJ);
  return ok;
}

// ---------------------------------------------------------------- walls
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
  r.curvature = meanCurvatureBody(shape, toBody(pose, deepest));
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
  const Vec3 deepest = toWorld(pose, supportPointBody(shape, transposeTimes(pose.rotation, -planeNormal)));
  return detail::wallContactAt(shape, pose, deepest, -planeNormal, -dot(deepest - planePoint, planeNormal), 0.0, settings);
}

// Inside of a cylinder (drum) of radius R about the line axisPoint + s axisDirection (unit). The
// particle point farthest from the axis maximises, over radial unit vectors u(theta),
//     f(theta) = u . (c - axisPoint) + support_u = u . (X*(theta) - axisPoint),
// X*(theta) the support point in u; overlap = max f - R, normal = u. By the envelope theorem
// f'(theta) = u'(theta) . (X*(theta) - axisPoint), whose root is found in a bracket around the best
// of 16 samples. The wall's mean curvature is -1/(2R) (principal curvatures 1/R and 0, concave).
inline WallContact contactInsideCylinder(const Shape& shape, const Pose& pose, const Vec3& axisPoint,
                                         const Vec3& axisDirection, double radius, const SolverSettings& settings,
                                         Diagnostics& diag) {
  const Vec3& e = axisDirection;
  const Vec3 helper = std::fabs(e.x) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 e1 = (1.0 / norm(cross(e, helper))) * cross(e, helper);
  const Vec3 e2 = cross(e, e1);
  auto radial = [&](double th) { return std::cos(th) * e1 + std::sin(th) * e2; };
  auto tangential = [&](double th) { return -std::sin(th) * e1 + std::cos(th) * e2; };
  auto supportAt = [&](double th) {
    return toWorld(pose, supportPointBody(shape, transposeTimes(pose.rotation, radial(th))));
  };
  auto reach = [&](double th) { return dot(radial(th), supportAt(th) - axisPoint); };
  auto reachSlope = [&](double th) { return dot(tangential(th), supportAt(th) - axisPoint); };

  const Vec3 offset = pose.centre - axisPoint;
  double best = std::atan2(dot(offset, e2), dot(offset, e1));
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
    if (slopeLo >= 0.0 && slopeHi <= 0.0) {
      best = detail::bracketedRoot(reachSlope, lo, hi, slopeLo, slopeHi, 1e-15);
      break;
    }
    ++diag.wallFallbacks;  // two maxima in one sample interval: sample that interval finer
    window = spacing;
  }
  const Vec3 u = radial(best);
  const Vec3 deepest = supportAt(best);
  return detail::wallContactAt(shape, pose, deepest, u, dot(u, deepest - axisPoint) - radius, -0.5 / radius, settings);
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

// ---------------------------------------------------------------- Hertz normal force (eqs. 4-5)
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

inline std::string validateCurvatureCapFactor(double factor) {
  std::ostringstream msg;
  if (!(factor > 0.0 && std::isfinite(factor))) msg << "curvature cap factor must be finite and > 0 (got " << factor << ")";
  return msg.str();
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_KERNELS_H
