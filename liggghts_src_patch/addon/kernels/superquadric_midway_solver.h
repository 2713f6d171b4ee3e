// Midway-point contact detection for two superquadrics after Wang & Ji (2019), Acta Phys. Sin. 68:234501,
// eqs. 2-3 (header-only C++17, no LIGGGHTS includes; see doc/kernels.md): Newton on the midway system
// with its fallbacks, the overlap along the common normal with the mean-curvature radii (eq. 6) at the
// two surface points, and solvePairContact, which puts the pre-screens (superquadric_midway_prescreen.h)
// in front.
//
// All shape functions here are the normalised G = H - 1 of superquadric_midway_shape.h, so the midway
// point is the point where both particles, scaled about their centres by the same factor
// t = H_i(X0) = H_j(X0), touch. Particles overlap iff t < 1.
#ifndef SUPERQUADRIC_MIDWAY_SOLVER_H
#define SUPERQUADRIC_MIDWAY_SOLVER_H

#include "superquadric_midway_algebra.h"
#include "superquadric_midway_contact.h"
#include "superquadric_midway_prescreen.h"
#include "superquadric_midway_shape.h"
#include "superquadric_midway_surface.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

namespace sqmidway {

namespace detail {

// The X-X block of the midway Jacobian in (X, mu): H_i + mu^2 H_j (symmetric; positive definite for
// two ellipsoids).
inline Mat3 midwayHessianBlock(const FunctionEval& fi, const FunctionEval& fj, double mu) {
  Mat3 A;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) A.m[k][l] = fi.hessian.m[k][l] + mu * mu * fj.hessian.m[k][l];
  return A;
}

// Jacobian of eqs. 2-3 with respect to (X / L, mu), its rows scaled as MidwayIterate's residual
// r = (L (grad G_i + mu^2 grad G_j), G_i - G_j); L = 1 gives the plain derivatives in (X, mu).
inline void midwayJacobian(const FunctionEval& fi, const FunctionEval& fj, double mu, double L, double J[4][4]) {
  const Mat3 A = midwayHessianBlock(fi, fj, mu);
  for (int k = 0; k < 3; ++k) {
    for (int l = 0; l < 3; ++l) J[k][l] = L * L * A.m[k][l];
    J[k][3] = 2.0 * mu * L * fj.gradient[k];
    J[3][k] = L * (fi.gradient[k] - fj.gradient[k]);
  }
  J[3][3] = 0.0;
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
  double scale() const { return 1.0 + std::max(fi.value, fj.value); }  // max(H_i, H_j)
};

// The two particles of one solve. Ellipsoids get their world-frame quadrics here if the caller's poses
// lack them, so every evaluation below takes the closed world-frame path.
class MidwaySystem {
 public:
  MidwaySystem(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj)
      : si_(si), sj_(sj), pi_(withQuadricIfMissing(si, pi, ownI_)), pj_(withQuadricIfMissing(sj, pj, ownJ_)),
        length_(0.5 * (si.volumeEquivalentRadius + sj.volumeEquivalentRadius)),
        bothQuadrics_(usesQuadric(si_, pi_) && usesQuadric(sj_, pj_)) {}
  MidwaySystem(const MidwaySystem&) = delete;  // pi_ and pj_ may refer to its own copies

  double length() const { return length_; }
  const Shape& shapeI() const { return si_; }
  const Shape& shapeJ() const { return sj_; }
  const Pose& poseI() const { return pi_; }
  const Pose& poseJ() const { return pj_; }

  // Cold start: the point on the centre line where G_i = G_j, with its scale t_c = H_i = H_j (computed
  // on first use: a warm start never needs it). The midway scale is t* <= t_c. False for coincident centres.
  bool hasCentreLinePoint() const { return centreLineScale() > 0.0; }
  const Vec3& centreLinePoint() const { centreLineScale(); return centreLine_; }
  double centreLineScale() const {
    if (!centreLineFound_) findCentreLinePoint();
    return centreLineScale_;
  }

  FunctionEval evalI(const Vec3& X, bool hess) const { return evaluateShapeFunction(si_, pi_, X, hess); }
  FunctionEval evalJ(const Vec3& X, bool hess) const { return evaluateShapeFunction(sj_, pj_, X, hess); }

  MidwayIterate evaluate(const Vec3& X, double mu) const {
    MidwayIterate it;
    it.X = X;
    it.mu = mu;
    it.fi = evalI(X, true);
    it.fj = evalJ(X, true);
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
    if (regularisation == 0.0 && bothQuadrics_ && schurStep(it, dX, dmu)) return true;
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

  // Two ellipsoids: A = H_i + mu^2 H_j is positive definite, so the step follows from the symmetric 3x3
  // block and its Schur complement: A y1 = -(grad G_i + mu^2 grad G_j), A y2 = grad G_j,
  // dmu = ((grad G_i - grad G_j) . y1 + G_i - G_j) / (2 mu (grad G_i - grad G_j) . y2), dX = y1 - 2 mu dmu y2.
  // The same step as the 4x4 LU; false where A or the complement is singular (the LU then decides).
  bool schurStep(const MidwayIterate& it, Vec3& dX, double& dmu) const {
    const Mat3 A = midwayHessianBlock(it.fi, it.fj, it.mu);
    const Vec3 rhs[2] = {-1.0 * (it.fi.gradient + (it.mu * it.mu) * it.fj.gradient), it.fj.gradient};
    Vec3 y[2];
    if (!solveSymmetric3(A, rhs, y, 2)) return false;
    const Vec3 gap = it.fi.gradient - it.fj.gradient;
    const double complement = 2.0 * it.mu * dot(gap, y[1]);
    if (!(std::fabs(complement) > 1e-12 * norm(gap) * norm(y[1]) * it.mu)) return false;
    dmu = (dot(gap, y[0]) + it.fi.value - it.fj.value) / complement;
    dX = y[0] - (2.0 * it.mu * dmu) * y[1];
    return std::isfinite(dmu) && isFinite(dX);
  }

  // Cold start refined for tilted, elongated pairs, where the midway point lies far off the centre
  // line: the scaled particles touch at X0 = c_i + t s_i(n) = c_j + t s_j(-n), with s the support
  // points of the common normal n. Each refinement takes n from the gradients at the current point,
  // t by least squares, and X as the mean of the two support points (no Hessians, no linear solve).
  Vec3 refinedColdStart(int refinements) const {
    Vec3 X = centreLinePoint();
    const Vec3 d = pj_.centre - pi_.centre;
    for (int k = 0; k < refinements; ++k) {
      const Vec3 g = evalI(X, false).gradient - evalJ(X, false).gradient;
      const double len = norm(g);
      if (!(len > 0.0)) break;
      const Vec3 n = (1.0 / len) * g;
      const Vec3 si = supportPoint(si_, pi_, n) - pi_.centre;
      const Vec3 sj = supportPoint(sj_, pj_, -n) - pj_.centre;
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
    return std::sqrt(norm(evalI(X, false).gradient) / norm(evalJ(X, false).gradient));
  }

 private:
  // The caller's pose if it has its quadric (or needs none), else a copy with it.
  static const Pose& withQuadricIfMissing(const Shape& s, const Pose& p, std::optional<Pose>& own) {
    if (s.path == ShapePath::GENERAL || p.hasQuadric) return p;
    own = withQuadric(s, p);
    return *own;
  }
  const Shape& si_;
  const Shape& sj_;
  std::optional<Pose> ownI_, ownJ_;  // constructed only when a copy is needed
  const Pose& pi_;
  const Pose& pj_;
  double length_;
  bool bothQuadrics_;
  mutable Vec3 centreLine_;
  mutable double centreLineScale_ = 0.0;
  mutable bool centreLineFound_ = false;

  // H is homogeneous, so along X = c_i + s (c_j - c_i): H_i = s H_i(c_j), H_j = (1 - s) H_j(c_i).
  // Closed form, and exact for two spheres.
  void findCentreLinePoint() const {
    centreLineFound_ = true;
    const Vec3 d = pj_.centre - pi_.centre;
    if (!(norm(d) > 1e-12 * length_)) return;
    const double hi = evalI(pj_.centre, false).value + 1.0;
    const double hj = evalJ(pi_.centre, false).value + 1.0;
    const double s = hj / (hi + hj);
    const double scale = s * hi;
    if (!(std::isfinite(scale) && scale > 0.0)) return;
    centreLine_ = pi_.centre + s * d;
    centreLineScale_ = scale;
  }
};

// Newton on eqs. 2-3 from `it`, with limited steps and optionally an Armijo line search on |r|^2.
// `problemScale` is the scale t of the start (t_c for the centre-line point, max(H_i, H_j) for a warm
// start): X moves at most L/2, or t L/2 for deep overlaps, where the whole problem shrinks with t,
// and an iterate with max(H_i, H_j) > 1 + 2t has diverged.
// Stops (false) on a singular Jacobian away from a flat patch, a non-finite iterate, divergence, a
// failed line search or the iteration cap.
inline bool runNewton(const MidwaySystem& sys, MidwayIterate& it, double problemScale, int maxIterations,
                      bool lineSearch, const SolverSettings& settings, int& iterations) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double stepLimit = 0.5 * sys.length() * std::min(1.0, problemScale), scaleBound = 1.0 + 2.0 * problemScale;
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
    // Step limit: mu at most halves and X moves at most stepLimit per step. It stops the first steps
    // from a poor start overshooting, and keeps mu off 0, where |r|^2 has spurious stationary points.
    double lambda = 1.0;
    if (dmu < 0.0) lambda = std::min(lambda, -0.5 * it.mu / dmu);
    lambda = std::min(lambda, stepLimit / norm(dX));
    MidwayIterate next = sys.evaluate(it.X + lambda * dX, std::fabs(it.mu + lambda * dmu));
    while (lineSearch && !(next.finite && next.merit <= (1.0 - 1e-4 * lambda) * it.merit)) {
      lambda *= 0.5;
      if (lambda < 1e-8) return it.residualNorm <= settings.roundingFloorResidual;  // no descent left
      next = sys.evaluate(it.X + lambda * dX, std::fabs(it.mu + lambda * dmu));
    }
    ++iterations;
    if (!next.finite || next.scale() > scaleBound) return false;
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
  const double stepLimit = 0.5 * sys.length() * std::min(1.0, sys.centreLineScale());
  auto objective = [&](const Vec3& Y, FunctionEval& fi, FunctionEval& fj) {
    fi = sys.evalI(Y, true);
    fj = sys.evalJ(Y, true);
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
    if (norm(d) > 2.0 * stepLimit) d = (2.0 * stepLimit / norm(d)) * d;  // nearly flat: stay local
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
    const double diff = sys.evalI(X, false).value - sys.evalJ(X, false).value;
    if (!std::isfinite(diff)) return false;
    if (std::fabs(diff) <= settings.residualTolerance) break;
    (diff > 0.0 ? wLo : wHi) = w;
  }
  const double Hi = sys.evalI(X, false).value + 1.0, Hj = sys.evalJ(X, false).value + 1.0;
  MidwayIterate it = sys.evaluate(X, std::sqrt((1.0 - w) * Hj / (w * Hi)));
  if (!it.finite) return false;
  MidwayIterate polished = it;
  if (runNewton(sys, polished, sys.centreLineScale(), settings.maxPolishIterations, false, settings, iterations)) {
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
  r.midway.touching = true;
  r.status = ContactStatus::CONTACT;
  return r;
}

// Surface points, overlap and curvature radii from a converged midway point.
inline PairContact pairContactAt(const MidwaySystem& sys, const MidwayIterate& it, const SolverSettings& settings) {
  const Shape &si = sys.shapeI(), &sj = sys.shapeJ();
  const Pose &pi = sys.poseI(), &pj = sys.poseJ();
  PairContact r;
  r.midway.offsetFromCentreI = it.X - pi.centre;
  r.midway.mu = it.mu;
  r.scaleAtMidway = 1.0 + 0.5 * (it.fi.value + it.fj.value);
  if (!(it.fi.value < 0.0 && it.fj.value < 0.0)) {
    r.status = ContactStatus::NO_CONTACT;
    return r;
  }
  const Vec3 n = (1.0 / norm(it.fi.gradient)) * it.fi.gradient;
  const double alpha = distanceToSurface(si, pi, it.X, n, sys.length(), &it.fi);
  const double beta = distanceToSurface(sj, pj, it.X, -n, sys.length(), &it.fj);
  if (!std::isfinite(alpha) || !std::isfinite(beta)) return r;  // FAILED
  r.normal = n;
  r.surfacePointI = it.X + alpha * n;
  r.surfacePointJ = it.X - beta * n;
  r.contactPoint = 0.5 * (r.surfacePointI + r.surfacePointJ);
  r.overlap = alpha + beta;
  const SurfaceEval surfaceI = surfaceAt(si, pi, r.surfacePointI), surfaceJ = surfaceAt(sj, pj, r.surfacePointJ);
  r.curvatureI = surfaceI.curvature;
  r.curvatureJ = surfaceJ.curvature;
  r.radiusI = cappedRadius(r.curvatureI, settings.curvatureCapFactor * si.volumeEquivalentRadius);
  r.radiusJ = cappedRadius(r.curvatureJ, settings.curvatureCapFactor * sj.volumeEquivalentRadius);
  r.effectiveRadius = effectiveRadius(r.radiusI, r.radiusJ);
  r.midwayShapeI = it.fi;
  r.midwayShapeJ = it.fj;
  r.surfaceGradientI = surfaceI.gradient;
  r.surfaceGradientJ = surfaceJ.gradient;
  r.midway.touching = true;
  r.status = std::isfinite(r.effectiveRadius) ? ContactStatus::CONTACT : ContactStatus::FAILED;
  return r;
}

}  // namespace detail

// ---------------------------------------------------------------- pair contact
// The midway point (eqs. 2-3) of a pair that may touch: line-searched Newton from the warm start (if
// given and usable; moved on by its change over the last step) or the refined centre-line point; on
// failure line-searched Newton from the centre-line point, then bisection on the gauge weight. In
// contact iff G_i(X0) < 0 and G_j(X0) < 0. FAILED (counted) if all of it fails or centres coincide.
inline PairContact solveMidwayContact(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj,
                                      const MidwayPoint* warmStart, const SolverSettings& settings, Diagnostics& diag) {
  const detail::MidwaySystem sys(si, pi, sj, pj);
  const Pose& qi = sys.poseI();
  const bool warm = warmStart != nullptr && isUsable(*warmStart);
  ++(warm ? diag.warmSolves : diag.coldSolves);
  int iterations = 0, fallbacks = 0;
  PairContact result;  // FAILED unless a stage converges
  detail::MidwayIterate it;
  bool converged = false;
  if (warm) {
    const double mu = warmStart->mu + warmStart->muChange;
    it = sys.evaluate(qi.centre + warmStart->offsetFromCentreI + warmStart->offsetChange,
                      mu > 0.5 * warmStart->mu ? mu : warmStart->mu);
    converged = it.finite && detail::runNewton(sys, it, it.scale(), settings.maxNewtonIterations, true, settings, iterations);
  } else if (sys.hasCentreLinePoint()) {
    const Vec3 X = sys.refinedColdStart(settings.coldStartRefinements);
    it = sys.evaluate(X, sys.balancingMu(X));
    converged = it.finite && detail::runNewton(sys, it, sys.centreLineScale(), settings.maxNewtonIterations, true,
                                               settings, iterations);
  }
  if (!converged && sys.hasCentreLinePoint()) {
    ++fallbacks;
    it = sys.evaluate(sys.centreLinePoint(), sys.balancingMu(sys.centreLinePoint()));
    converged = it.finite && detail::runNewton(sys, it, sys.centreLineScale(), settings.maxDampedIterations, true,
                                               settings, iterations);
    if (!converged) {
      ++fallbacks;
      converged = detail::bisectWeightedGauges(sys, settings, it, iterations);
    }
  }
  if (converged) result = detail::pairContactAt(sys, it, settings);

  (warm ? diag.warmIterations : diag.coldIterations) += static_cast<std::uint64_t>(iterations);
  diag.dampedFallbacks += fallbacks > 0;
  diag.robustFallbacks += fallbacks > 1;
  result.iterations = iterations;
  result.fallbacks = fallbacks;
  if (result.status == ContactStatus::FAILED) ++diag.failures;
  if (warm && fallbacks == 0 && isUsable(result.midway)) {
    result.midway.offsetChange = result.midway.offsetFromCentreI - warmStart->offsetFromCentreI;
    result.midway.muChange = result.midway.mu - warmStart->mu;
  }
  return result;
}

// Two spheres: closed form. Otherwise prescreenPair, then solveMidwayContact.
inline PairContact solvePairContact(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj,
                                    const MidwayPoint* warmStart, const SolverSettings& settings, Diagnostics& diag) {
  if (si.path == ShapePath::SPHERE && sj.path == ShapePath::SPHERE) {
    ++diag.closedFormSolves;
    PairContact r = detail::sphereSphereContact(si, pi, sj, pj, settings);
    if (r.status == ContactStatus::FAILED) ++diag.failures;
    return r;
  }
  const int verdict = prescreenPair(si, pi, sj, pj, warmStart);
  if (verdict >= -1) {
    ++diag.prescreened;
    return prescreenedContact(warmStart, verdict);
  }
  return solveMidwayContact(si, pi, sj, pj, warmStart, settings, diag);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_SOLVER_H
