// Each fast path of the kernels against the path it replaces: the ellipsoid's world-frame quadric against
// the body-frame formulas, and the pre-screens (support functions, the last separating axis first,
// touching pairs skipping the screens) against the plain solve, the extrapolated warm start, the
// quaternion path of the rolling model, the per-pass particle cache and the ellipsoid's farthest point
// inside a drum.
#include "superquadric_midway_particle_cache.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <string>

using namespace sqtest;

namespace {

Shape withPath(Shape s, ShapePath p) {
  s.path = p;
  return s;
}

double maxAbs(const Mat3& A) {
  double m = 0.0;
  for (const auto& row : A.m)
    for (double v : row) m = std::max(m, std::fabs(v));
  return m;
}

Pose randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return poseFromAxisAngle({spread * u(rng), spread * u(rng), spread * u(rng)}, {u(rng), u(rng), u(rng)}, 3.0 * u(rng));
}

Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  const Vec3 v{g(rng), g(rng), g(rng)};
  return (1.0 / norm(v)) * v;
}

}  // namespace

TEST(QuadricPath, ShapeFunctionAndSurfaceGeometryEqualTheBodyFrameFormulas) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> axis(0.05, 2.0), u(-1.5, 1.5);
  for (int k = 0; k < 300; ++k) {
    const Shape s = makeShape(axis(rng), axis(rng), axis(rng), 2, 2);
    const Pose body = randomPose(rng, 1.0), world = withQuadric(s, body);
    ASSERT_TRUE(usesQuadric(s, world));
    ASSERT_FALSE(usesQuadric(s, body));
    const double size = std::max({s.a, s.b, s.c});
    const Vec3 X = body.centre + size * Vec3{u(rng), u(rng), u(rng)};
    const FunctionEval slow = evaluateShapeFunction(s, body, X, true), fast = evaluateShapeFunction(s, world, X, true);
    EXPECT_NEAR(fast.value, slow.value, 1e-14 * (1.0 + std::fabs(slow.value)));
    EXPECT_NEAR(norm(fast.gradient - slow.gradient), 0.0, 1e-14 * norm(slow.gradient));
    Mat3 dH;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) dH.m[r][c] = fast.hessian.m[r][c] - slow.hessian.m[r][c];
    // (M - g g^T) / H cancels where the gradient is large: round-off relative to |M| / H
    EXPECT_LE(maxAbs(dH), 1e-14 * maxAbs(world.quadric) / (1.0 + slow.value));

    const Vec3 n = randomUnit(rng);
    const Vec3 supportSlow = supportPoint(s, body, n), supportFast = supportPoint(s, world, n);
    EXPECT_NEAR(norm(supportFast - supportSlow), 0.0, 1e-14 * size);
    EXPECT_NEAR(supportFunction(s, world, n), supportFunction(s, body, n), 1e-14 * size);
    // on the surface: curvature, its gradient, and the ray distance from inside
    const double K = meanCurvature(s, body, supportSlow);
    EXPECT_NEAR(meanCurvature(s, world, supportSlow), K, 1e-12 * K);
    const Vec3 dK = meanCurvatureGradient(s, body, supportSlow);
    EXPECT_NEAR(norm(meanCurvatureGradient(s, world, supportSlow) - dK), 0.0, 1e-12 * norm(dK) + 1e-14 * K / size);
    const SurfaceEval surface = surfaceAt(s, world, supportSlow);
    EXPECT_NEAR(surface.curvature, K, 1e-12 * K);
    EXPECT_NEAR(norm(surface.gradient - evaluateShapeFunction(s, body, supportSlow, false).gradient), 0.0,
                1e-13 * norm(surface.gradient));
    const Vec3 inside = body.centre + 0.3 * (supportSlow - body.centre);
    const double slowDistance = distanceToSurface(s, body, inside, n, size);
    EXPECT_NEAR(distanceToSurface(s, world, inside, n, size), slowDistance, 1e-13 * size);
  }
}

TEST(QuadricPath, EllipsoidContactsEqualTheGeneralPath) {
  // The ellipsoid's solve (world quadric, closed-form distances and curvatures) against the nested-norm
  // GENERAL path of the same shapes: same contact, overlap and R* to solver precision.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> aspect(0.2, 4.0), overlap(-0.02, 0.05);
  int contacts = 0;
  for (int k = 0; k < 300; ++k) {
    const Shape si = makeShape(0.5, 0.5 * aspect(rng), 0.5 * aspect(rng), 2, 2);
    const Shape sj = makeShape(0.4, 0.4, 0.4 * aspect(rng), 2, 2);
    const Pose pi = randomPose(rng, 0.5);
    Pose pj = randomPose(rng, 0.0);
    const Vec3 d = randomUnit(rng);
    pj.centre = supportPoint(si, pi, d) - (supportPoint(sj, pj, -d) - pj.centre) - overlap(rng) * d;
    const PairContact fast = solve(si, pi, sj, pj);
    const PairContact slow = solve(withPath(si, ShapePath::GENERAL), pi, withPath(sj, ShapePath::GENERAL), pj);
    ASSERT_EQ(fast.status, slow.status) << "pair " << k;
    if (fast.status != ContactStatus::CONTACT) continue;
    ++contacts;
    EXPECT_NEAR(fast.overlap, slow.overlap, 1e-10 * 0.5) << "pair " << k;
    EXPECT_NEAR(norm(fast.normal - slow.normal), 0.0, 1e-9) << "pair " << k;
    EXPECT_NEAR(fast.effectiveRadius, slow.effectiveRadius, 1e-9 * slow.effectiveRadius) << "pair " << k;
  }
  EXPECT_GT(contacts, 150);
}

TEST(CylinderWall, EllipsoidFarthestPointEqualsTheSampledGeneralPath) {
  // Spheres and ellipsoids inside a drum take their farthest point from the projected ellipse
  // (detail::farthestDirectionOfEllipse, no sampling); the same shapes on the GENERAL path are sampled
  // (detail::farthestAngleSampled). Shapes from oblate to long prolate, any orientation, in two drum
  // sizes, from well inside to deep in the wall: the same contact, overlap, normal and R*. In the
  // smaller drum the longest shapes are partly sampled on both paths.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> depth(-0.6, 0.4), along(-3.0, 3.0), angle(-3.14159, 3.14159);
  const Vec3 axisPoint{0.1, -0.2, 0.3}, axis = (1.0 / std::sqrt(6.0)) * Vec3{1, 2, -1};
  const Vec3 e1 = (1.0 / norm(cross(axis, {1, 0, 0}))) * cross(axis, {1, 0, 0}), e2 = cross(axis, e1);
  int fast = 0, contacts = 0;
  for (double sigma : {0.25, 0.5, 1.0, 1.5, 3.0, 4.0}) {
    const double a = 1.0 / std::cbrt(sigma);  // r_eq = 1
    const Shape s = makeShape(a, a, sigma * a, 2, 2);
    for (double R : {12.5, 25.0}) {
      for (int k = 0; k < 60; ++k) {
        const double th = angle(rng), d = R - std::max(a, sigma * a) * (1.0 - depth(rng));
        Pose p = randomPose(rng, 0.0);
        p.centre = axisPoint + d * (std::cos(th) * e1 + std::sin(th) * e2) + along(rng) * axis;
        Diagnostics diag;
        const WallContact quick = contactInsideCylinder(s, withQuadric(s, p), axisPoint, axis, R, SolverSettings{}, diag);
        const WallContact sampled = contactInsideCylinder(withPath(s, ShapePath::GENERAL), p, axisPoint, axis, R,
                                                          SolverSettings{}, diag);
        const Vec3 offset = p.centre - axisPoint;
        const Mat3 W = withQuadric(s, p).inverseQuadric;
        double direction[2];
        const bool quickPath = detail::farthestDirectionOfEllipse(dot(e1, W * e1), dot(e1, W * e2), dot(e2, W * e2),
                                                                  dot(offset, e1), dot(offset, e2), direction);
        if (R == 25.0) fast += quickPath;
        ASSERT_EQ(quick.status, sampled.status) << "sigma " << sigma << " case " << k;
        EXPECT_NEAR(quick.overlap, sampled.overlap, 1e-12 * R) << "sigma " << sigma << " case " << k;
        EXPECT_NEAR(norm(quick.normal - sampled.normal), 0.0, 1e-9) << "sigma " << sigma << " case " << k;
        EXPECT_NEAR(norm(quick.particlePoint - sampled.particlePoint), 0.0, 1e-9) << "sigma " << sigma << " case " << k;
        if (quick.status != ContactStatus::CONTACT) continue;
        ++contacts;
        EXPECT_NEAR(quick.effectiveRadius, sampled.effectiveRadius, 1e-8 * sampled.effectiveRadius)
            << "sigma " << sigma << " case " << k;
      }
    }
  }
  EXPECT_EQ(fast, 6 * 60);  // in a drum 50 r_eq across (the repro's) every shape takes the fast path
  EXPECT_GT(contacts, 120);  // of 720 cases
}

TEST(CylinderWall, ALongParticleNearTheAxisIsSampled) {
  // Near the axis the reach can have two maxima (a centred rod: both tips); the ellipse bound does not
  // hold there, so the fast path declines and the sampled path decides.
  const double q11 = 1.0, q12 = 0.0, q22 = 0.04;  // a projected rod of semi-axes 1 and 0.2
  double direction[2] = {7.0, 7.0};
  EXPECT_FALSE(detail::farthestDirectionOfEllipse(q11, q12, q22, 0.0, 0.0, direction));
  EXPECT_FALSE(detail::farthestDirectionOfEllipse(q11, q12, q22, 0.0, 5.0, direction));  // needs rho > 0.8 + 5
  EXPECT_EQ(direction[0], 7.0);
  ASSERT_TRUE(detail::farthestDirectionOfEllipse(q11, q12, q22, 0.0, 6.0, direction));
  EXPECT_NEAR(direction[0], 0.0, 1e-15);  // by symmetry: straight out along p
  EXPECT_NEAR(direction[1], 1.0, 1e-15);
}

TEST(PreScreen, LastSeparatingAxisFirstGivesTheSameVerdict) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> axis(0.1, 1.5);
  std::uniform_int_distribution<int> hint(-1, 14);
  int separated = 0;
  for (int k = 0; k < 2000; ++k) {
    const Shape si = makeShape(axis(rng), axis(rng), axis(rng), 4, 3), sj = makeShape(axis(rng), axis(rng), axis(rng), 2, 5);
    const Pose pi = randomPose(rng, 1.5), pj = randomPose(rng, 1.5);
    const bool overlap = boundingBoxesOverlap(si, pi, sj, pj);
    const int axisFound = boundingBoxSeparatingAxis(si, pi, sj, pj, hint(rng));
    EXPECT_EQ(axisFound < 0, overlap) << "pair " << k;
    if (axisFound >= 0) {  // the axis it names does separate: asked first, it answers at once
      ++separated;
      EXPECT_EQ(boundingBoxSeparatingAxis(si, pi, sj, pj, axisFound), axisFound);
    }
  }
  EXPECT_GT(separated, 200);
  EXPECT_LT(separated, 1800);
}

TEST(PreScreen, NeverRejectsAPairInContactAndAgreesWithThePlainSolve) {
  // A pair followed over small steps through approach, contact and separation, solved as the add-on
  // does (warm start carried over, pre-screens on) and with the pre-screens forced off (a warm start
  // marked touching skips them). Every step must agree on contact or not, and on the overlap.
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> aspect(0.25, 4.0), u(-1.0, 1.0);
  int rejected = 0, contacts = 0;
  for (int k = 0; k < 60; ++k) {
    const bool blocky = k % 3 == 2;
    const Shape si = makeShape(0.5, 0.5, 0.5 * aspect(rng), blocky ? 4 : 2, blocky ? 3 : 2);
    const Shape sj = makeShape(0.5, 0.5 * aspect(rng), 0.5, 2, 2);
    const Pose pi = randomPose(rng, 0.0);
    Pose pj = randomPose(rng, 0.0);
    const Vec3 d = randomUnit(rng);
    const Vec3 touch = supportPoint(si, pi, d) - (supportPoint(sj, pj, -d) - pj.centre);
    const Vec3 spin = randomUnit(rng);
    MidwayPoint carried;
    bool haveCarried = false;
    for (int step = 0; step <= 80; ++step) {
      const double s = 0.15 - 0.2 * std::sin(3.14159265358979 * step / 80.0);  // out, in to 5 %, out again
      Pose q = poseFromAxisAngle({0, 0, 0}, spin, 0.004 * step);
      q.rotation = q.rotation * pj.rotation;
      q.centre = touch + s * d;
      Diagnostics diag;
      const PairContact screened = solve(si, pi, sj, q, &diag, haveCarried ? &carried : nullptr);
      rejected += static_cast<int>(diag.prescreened);
      MidwayPoint forceSolve;
      const PairContact cold = solve(si, pi, sj, q);
      if (isUsable(cold.midway)) {
        forceSolve = cold.midway;
        forceSolve.touching = true;
      }
      const PairContact plain = isUsable(cold.midway) ? solve(si, pi, sj, q, nullptr, &forceSolve) : cold;
      ASSERT_EQ(screened.status, plain.status) << "pair " << k << " step " << step;
      if (plain.status == ContactStatus::CONTACT) {
        ++contacts;
        EXPECT_NEAR(screened.overlap, plain.overlap, 1e-11) << "pair " << k << " step " << step;
      }
      carried = screened.midway;
      haveCarried = true;
    }
  }
  EXPECT_GT(rejected, 500);
  EXPECT_GT(contacts, 500);
}

TEST(WarmStart, ExtrapolationFromTheLastStepSavesIterationsAndChangesNoResult) {
  // A persistent contact of two ellipsoids, and of two blocky particles, under a smooth relative motion
  // (translation and rotation per step of a fast DEM flow): the warm start moved on by its last change
  // against the same warm start without it.
  std::mt19937 rng(15);
  int extrapolatedIterations = 0, plainIterations = 0;
  for (int k = 0; k < 20; ++k) {
    const bool blocky = k % 2 == 1;
    const Shape si = makeShape(0.5, 0.5, 1.2, blocky ? 4 : 2, blocky ? 3 : 2), sj = makeShape(0.6, 0.4, 0.4, 2, 2);
    const Pose pi = randomPose(rng, 0.0);
    const Pose start = randomPose(rng, 0.0);
    const Vec3 d = randomUnit(rng), spin = randomUnit(rng), drift = randomUnit(rng);
    const Vec3 touch = supportPoint(si, pi, d) - (supportPoint(sj, start, -d) - start.centre) - 0.01 * d;
    MidwayPoint extrapolated, plain;
    for (int step = 0; step < 40; ++step) {
      Pose q = poseFromAxisAngle({0, 0, 0}, spin, 2e-3 * step);
      q.rotation = q.rotation * start.rotation;
      q.centre = touch + (2e-4 * step) * drift;
      const bool first = step == 0;
      Diagnostics withChange, without;
      const PairContact a = solve(si, pi, sj, q, &withChange, first ? nullptr : &extrapolated);
      const PairContact b = solve(si, pi, sj, q, &without, first ? nullptr : &plain);
      ASSERT_EQ(a.status, ContactStatus::CONTACT);
      ASSERT_EQ(b.status, ContactStatus::CONTACT);
      EXPECT_NEAR(a.overlap, b.overlap, 1e-12) << "pair " << k << " step " << step;
      EXPECT_NEAR(norm(a.normal - b.normal), 0.0, 1e-10) << "pair " << k << " step " << step;
      if (!first) {
        extrapolatedIterations += a.iterations;
        plainIterations += b.iterations;
      }
      extrapolated = a.midway;
      plain = b.midway;
      plain.offsetChange = Vec3{};
      plain.muChange = 0.0;
    }
  }
  EXPECT_LT(extrapolatedIterations, 0.8 * plainIterations);
  RecordProperty("newton_iterations", std::to_string(extrapolatedIterations) + " extrapolated, " +
                                          std::to_string(plainIterations) + " plain, over 780 warm solves");
}

TEST(QuaternionPath, RotateToBodyEqualsTheTransposedRotationMatrix) {
  // The rolling model's body-frame direction from the unit quaternion, against makePose's matrix.
  std::mt19937 rng(16);
  std::normal_distribution<double> g;
  for (int k = 0; k < 1000; ++k) {
    double q[4], len = 0.0;
    for (double& c : q) {
      c = g(rng);
      len += c * c;
    }
    for (double& c : q) c /= std::sqrt(len);
    const Vec3 v{g(rng), g(rng), g(rng)};
    const Vec3 expected = transposeTimes(makePose({}, q[0], q[1], q[2], q[3]).rotation, v);
    EXPECT_NEAR(norm(rotateToBody(q[0], q[1], q[2], q[3], v) - expected), 0.0, 1e-14 * norm(v)) << k;
  }
}

TEST(ParticleCache, APassPreparesEachParticleOnceAndANewPassChecksAgain) {
  // The pair loop's prepared entries against the checked accessors: the same shape and pose (with the
  // quadric) within a pass, and a moved particle rebuilt in the next pass.
  ParticleCache cache;
  cache.reserve(4);
  const double axes[3] = {0.5, 0.7, 1.4}, blockiness[2] = {2.0, 2.0};
  double x[3] = {0.1, -0.2, 0.3}, q[4] = {std::cos(0.4), std::sin(0.4), 0.0, 0.0};
  cache.beginPass();
  EXPECT_FALSE(cache.isPrepared(2));
  std::string bad;
  const Shape& shape = cache.shape(2, axes, blockiness, bad);
  ASSERT_TRUE(bad.empty());
  const Pose checked = cache.pose(2, x, q, shape);
  cache.markPrepared(2);
  EXPECT_TRUE(cache.isPrepared(2));
  EXPECT_FALSE(cache.isPrepared(3));
  const Pose& prepared = cache.preparedPose(2);
  ASSERT_TRUE(prepared.hasQuadric);
  EXPECT_EQ(norm(prepared.centre - checked.centre), 0.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(prepared.quadric.m[r][c], withQuadric(shape, makePose(prepared.centre, q[0], q[1], q[2], q[3])).quadric.m[r][c]);
  EXPECT_EQ(cache.preparedShape(2).c, 1.4);
  cache.beginPass();  // next step: the particle moved, and the pass must check it again
  EXPECT_FALSE(cache.isPrepared(2));
  x[0] = 0.25;
  const Pose moved = cache.pose(2, x, q, cache.shape(2, axes, blockiness, bad));
  EXPECT_EQ(moved.centre.x, 0.25);
  EXPECT_EQ(cache.preparedPose(2).centre.x, 0.25);
}

TEST(WholeBlockiness, PowersAndRootsByMultiplicationAgreeWithStdPow) {
  // blockiness 2-10 in whole numbers takes multiplications and square / cube roots instead of std::pow;
  // other exponents (and the support functions' dual exponents n/(n-1)) keep std::pow
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worstPower = 0.0, worstRoot = 0.0;
  for (int p = 2; p <= 10; ++p) {
    for (int k = 0; k < 2000; ++k) {
      const double x = k == 0 ? 0.0 : (k % 2 ? unit(rng) : 1.0 + unit(rng));  // the ranges pNorm2 uses
      const double fast = detail::power(x, p), slow = std::pow(x, static_cast<double>(p));
      worstPower = std::max(worstPower, std::fabs(fast - slow) / std::max(slow, 1e-300));
      const double y = 1.0 + unit(rng);
      worstRoot = std::max(worstRoot, std::fabs(detail::root(y, p) - std::pow(y, 1.0 / p)) / std::pow(y, 1.0 / p));
    }
  }
  EXPECT_LT(worstPower, 1e-15);
  EXPECT_LT(worstRoot, 1e-15);
  EXPECT_EQ(detail::wholeExponent(4.0), 4);
  EXPECT_EQ(detail::wholeExponent(4.5), 0);
  EXPECT_EQ(detail::wholeExponent(4.0 / 3.0), 0);
  EXPECT_EQ(detail::power(1.7, 4.5), std::pow(1.7, 4.5));
}

TEST(WholeBlockiness, TheGaugeOfABlockyShapeMatchesThePowPathToRoundOff) {
  // the nested p-norm of n = 4, 6, 8 against n + 1e-13 (which takes std::pow): the same value, gradient and
  // Hessian to 1e-11 relative (the exponent itself differs by 1e-13)
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const double n : {4.0, 6.0, 8.0}) {
    const Shape fast = makeShape(0.4, 0.5, 0.7, n, n), slow = makeShape(0.4, 0.5, 0.7, n + 1e-13, n + 1e-13);
    for (int k = 0; k < 500; ++k) {
      const Vec3 x{u(rng) * 0.4, u(rng) * 0.5, u(rng) * 0.7};
      const FunctionEval a = evaluateGaugeBody(fast, x, true), b = evaluateGaugeBody(slow, x, true);
      ASSERT_NEAR(a.value, b.value, 1e-11 * std::fabs(b.value)) << "n " << n;
      for (int i = 0; i < 3; ++i) {
        ASSERT_NEAR(a.gradient[i], b.gradient[i], 1e-11 * norm(b.gradient)) << "n " << n;
        for (int j = 0; j < 3; ++j) ASSERT_NEAR(a.hessian.m[i][j], b.hessian.m[i][j], 1e-9 * maxAbs(b.hessian) + 1e-12);
      }
    }
  }
}

TEST(EqualBlockiness, TheFlatGaugeMatchesTheNestedOneToRoundOff) {
  // one blockiness n1 = n2 = n takes the flat norm ||s||_n (detail::equalBlockinessGauge) instead of the nested
  // ||(||(s1, s2)||_n, s3)||_n it equals: the same value, gradient and Hessian, on the symmetry planes and axes too
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worstValue = 0.0, worstGradient = 0.0, worstHessian = 0.0;
  for (const double n : {2.0, 2.5, 3.0, 4.0, 5.5, 6.0, 8.0, 10.0}) {
    for (int k = 0; k < 2000; ++k) {
      double s[3] = {u(rng), u(rng), u(rng)};
      if (k % 4 == 1) s[k % 3] = 0.0;          // a symmetry plane
      if (k % 8 == 3) s[k % 3] = s[(k + 1) % 3] = 0.0;  // an axis
      if (k % 16 == 5) s[0] = s[1] = s[2];      // a corner direction
      for (const bool hessian : {false, true}) {
        const detail::ScaledGauge flat = detail::equalBlockinessGauge(s, n, hessian);
        const detail::ScaledGauge nested = detail::nestedGauge(s, n, n, hessian);
        worstValue = std::max(worstValue, std::fabs(flat.value - nested.value) / nested.value);
        const double hScale = (n - 1.0) / nested.value;  // the Hessian's size (it is 0 on an axis)
        for (int i = 0; i < 3; ++i) {
          worstGradient = std::max(worstGradient, std::fabs(flat.g[i] - nested.g[i]));  // |g| is about 1
          if (hessian)
            for (int j = 0; j < 3; ++j)
              worstHessian = std::max(worstHessian, std::fabs(flat.h[i][j] - nested.h[i][j]) / hScale);
        }
      }
    }
  }
  EXPECT_LT(worstValue, 1e-14);  // 7.6e-16 measured
  EXPECT_LT(worstGradient, 1e-14);  // 1.0e-15
  EXPECT_LT(worstHessian, 1e-14);  // 1.1e-15 of (n - 1) / H
  // the shape's own evaluation takes the flat path for n1 = n2 and the nested one otherwise
  const double x[3] = {0.3, -0.2, 0.45};
  const Shape equal = makeShape(0.4, 0.5, 0.7, 4, 4), unequal = makeShape(0.4, 0.5, 0.7, 4, 6);
  EXPECT_EQ(detail::scaledGauge(equal, x, true).value, detail::equalBlockinessGauge(x, 4, true).value);
  EXPECT_EQ(detail::scaledGauge(unequal, x, true).value, detail::nestedGauge(x, 4, 6, true).value);
}

TEST(RayDistance, TheMidwayIteratesEvaluationAndNoConfirmingEvaluationChangeNoDistance) {
  // distanceToSurface of a blocky shape from a point inside, given G at that point (as pairContactAt passes the
  // converged midway iterate's) and without it, against the unoptimised loop that evaluates G there and again at
  // the root; one blockiness (the flat gauge: the same value and gradient with or without the Hessian) to the bit
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> depth(1e-4, 0.9999);  // from near the centre to the surface
  auto unoptimised = [](const Shape& s, const Pose& p, const Vec3& X, const Vec3& dir, double length) {
    double lo = 0.0, hi = std::numeric_limits<double>::infinity(), alpha = 0.0;
    FunctionEval e = evaluateShapeFunction(s, p, X, false);
    if (!(e.value < 0.0)) return std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 100; ++k) {
      const double slope = dot(e.gradient, dir);
      double next = slope > 0.0 ? alpha - e.value / slope : std::numeric_limits<double>::quiet_NaN();
      if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : lo + 2.0 * length;
      const bool settled = std::fabs(next - alpha) <= 4.0 * std::numeric_limits<double>::epsilon() * (length + next);
      alpha = next;
      e = evaluateShapeFunction(s, p, X + alpha * dir, false);
      if (!std::isfinite(e.value)) return std::numeric_limits<double>::quiet_NaN();
      if (settled || e.value == 0.0) return alpha;
      (e.value < 0.0 ? lo : hi) = alpha;
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  int rays = 0;
  for (const double n : {3.0, 4.0, 6.0, 8.0, 10.0}) {
    const Shape s = makeShape(0.4, 0.7, 1.1, n, n);
    for (int k = 0; k < 400; ++k) {
      const Pose p = randomPose(rng, 1.0);
      const Vec3 dir = randomUnit(rng);
      const Vec3 X = p.centre + depth(rng) * (supportPoint(s, p, randomUnit(rng)) - p.centre);  // inside
      const double reference = unoptimised(s, p, X, dir, s.volumeEquivalentRadius);
      const FunctionEval atX = evaluateShapeFunction(s, p, X, true);
      ASSERT_TRUE(std::isfinite(reference));
      ASSERT_EQ(distanceToSurface(s, p, X, dir, s.volumeEquivalentRadius), reference) << "n " << n;
      ASSERT_EQ(distanceToSurface(s, p, X, dir, s.volumeEquivalentRadius, &atX), reference) << "n " << n;
      ++rays;
    }
  }
  EXPECT_EQ(rays, 2000);
  // two blockinesses (the nested gauge, whose gradient with the Hessian differs at round-off): to 1e-14
  const Shape nested = makeShape(0.4, 0.7, 1.1, 4, 6);
  for (int k = 0; k < 400; ++k) {
    const Pose p = randomPose(rng, 1.0);
    const Vec3 dir = randomUnit(rng);
    const Vec3 X = p.centre + depth(rng) * (supportPoint(nested, p, randomUnit(rng)) - p.centre);
    const FunctionEval atX = evaluateShapeFunction(nested, p, X, true);
    const double reference = unoptimised(nested, p, X, dir, nested.volumeEquivalentRadius);
    ASSERT_NEAR(distanceToSurface(nested, p, X, dir, nested.volumeEquivalentRadius, &atX), reference, 1e-14 * 1.1);
  }
}

TEST(EqualBlockiness, TheWorldFrameEvaluationMatchesTheRotatedBodyFrameOne) {
  // G of one blockiness at world points (evaluateShapeFunction's path for n1 = n2) against the body-frame gauge
  // rotated, R D^-1 H_s D^-1 R^T: the value and gradient to the bit, the Hessian to round-off
  std::mt19937 rng(35);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worstHessian = 0.0;
  for (const double n : {2.5, 3.0, 4.0, 8.0}) {
    const Shape s = makeShape(0.4, 0.7, 1.1, n, n);
    for (int k = 0; k < 500; ++k) {
      const Pose p = randomPose(rng, 1.0);
      const Vec3 X = p.centre + Vec3{0.4 * u(rng), 0.7 * u(rng), 1.1 * u(rng)};
      const FunctionEval world = evaluateShapeFunction(s, p, X, true);
      const FunctionEval body = evaluateGaugeBody(s, toBody(p, X), true);
      ASSERT_EQ(world.value, body.value - 1.0);
      const Vec3 gradient = p.rotation * body.gradient;
      for (int i = 0; i < 3; ++i) ASSERT_EQ(world.gradient[i], gradient[i]);
      const Mat3 hessian = rotateTensor(p.rotation, body.hessian);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          worstHessian = std::max(worstHessian, std::fabs(world.hessian.m[i][j] - hessian.m[i][j]) * 0.4 * 0.4 *
                                                    body.value / (n - 1.0));  // relative to (n - 1) / (H a_min^2)
    }
  }
  EXPECT_LT(worstHessian, 1e-14);
}

TEST(EqualBlockiness, TheSupportFunctionAsADualNormMatchesTheSupportPoint) {
  // h(n) of one blockiness as the dual norm ||D R^T n||_q (no support point) against n . (support point - centre),
  // the nested path's; and h(n) >= n . (X - centre) for surface points X (the support function is a maximum)
  std::mt19937 rng(36);
  double worst = 0.0;
  for (const double n : {2.5, 3.0, 4.0, 5.5, 6.0, 8.0, 10.0}) {
    const Shape s = makeShape(0.4, 0.7, 1.1, n, n);
    for (int k = 0; k < 500; ++k) {
      const Pose p = randomPose(rng, 1.0);
      const Vec3 d = randomUnit(rng);
      const double h = supportFunction(s, p, d);
      const double viaPoint = dot(d, supportPoint(s, p, d) - p.centre);
      worst = std::max(worst, std::fabs(h - viaPoint) / viaPoint);
      const Vec3 X = supportPoint(s, p, randomUnit(rng));
      ASSERT_GE(h * (1.0 + 1e-14), dot(d, X - p.centre)) << "n " << n;
    }
  }
  EXPECT_LT(worst, 1e-14);
}
