// Normalised shape function, its derivatives, support points, curvature and volume.
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace sqtest;

namespace {

// Wang & Ji eq. 1 written out directly, the definition the gauge must reproduce.
double rawShapeFunction(const Shape& s, const Vec3& x) {
  return std::pow(std::pow(std::fabs(x.x / s.a), s.n2) + std::pow(std::fabs(x.y / s.b), s.n2), s.n1 / s.n2) +
         std::pow(std::fabs(x.z / s.c), s.n1) - 1.0;
}

Shape withPath(Shape s, ShapePath p) {
  s.path = p;
  return s;
}

// Central differences of the world-frame G: gradient from values, Hessian from gradients.
void expectDerivativesMatchFiniteDifferences(const Shape& s, const Pose& p, const Vec3& X, double tol) {
  const FunctionEval e = evaluateShapeFunction(s, p, X, true);
  const double h = 1e-6 * s.volumeEquivalentRadius;
  for (int k = 0; k < 3; ++k) {
    Vec3 dp = X, dm = X;
    dp[k] += h;
    dm[k] -= h;
    const FunctionEval ep = evaluateShapeFunction(s, p, dp, false), em = evaluateShapeFunction(s, p, dm, false);
    const double scale = norm(e.gradient);
    EXPECT_NEAR(e.gradient[k], (ep.value - em.value) / (2 * h), tol * scale) << "gradient " << k;
    for (int l = 0; l < 3; ++l)
      EXPECT_NEAR(e.hessian.m[l][k], (ep.gradient[l] - em.gradient[l]) / (2 * h), tol * scale / s.volumeEquivalentRadius)
          << "hessian " << l << k;
  }
}

}  // namespace

TEST(ShapeFunction, GaugePowerN1IsWangJiEquationOne) {
  // n1 (blockiness[0]) is the z and outer exponent, n2 (blockiness[1]) the x-y exponent, as in LIGGGHTS.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0), n(2.0, 10.0);
  for (int k = 0; k < 500; ++k) {
    const Shape s = makeShape(0.7, 1.3, 2.1, n(rng), n(rng));
    const Vec3 x{u(rng), u(rng), u(rng)};
    const double H = evaluateGaugeBody(s, x, false).value;
    EXPECT_NEAR(std::pow(H, s.n1) - 1.0, rawShapeFunction(s, x), 1e-12 * std::pow(H, s.n1));
  }
}

TEST(ShapeFunction, GaugeIsHomogeneousOfDegreeOne) {
  const Shape s = makeShape(1.0, 0.5, 2.0, 6.0, 3.5);
  const Vec3 x{0.3, -0.2, 0.9};
  const double H = evaluateGaugeBody(s, x, false).value;
  for (double lambda : {1e-6, 0.5, 3.0, 1e6}) EXPECT_NEAR(evaluateGaugeBody(s, lambda * x, false).value, lambda * H, 1e-13 * lambda * H);
}

TEST(ShapeFunction, DerivativesMatchFiniteDifferencesOnEveryPath) {
  const Pose p = poseFromAxisAngle({0.1, -0.2, 0.3}, {1.0, -2.0, 0.5}, 0.8);
  const Vec3 X{0.9, 0.4, -0.6};
  expectDerivativesMatchFiniteDifferences(makeShape(1.1, 1.1, 1.1, 2, 2), p, X, 1e-7);
  expectDerivativesMatchFiniteDifferences(makeShape(0.6, 1.1, 1.9, 2, 2), p, X, 1e-7);
  expectDerivativesMatchFiniteDifferences(makeShape(0.6, 1.1, 1.9, 2.5, 7.0), p, X, 1e-6);
  expectDerivativesMatchFiniteDifferences(makeShape(0.6, 1.1, 1.9, 10.0, 10.0), p, X, 1e-6);
}

TEST(ShapeFunction, BlockinessBetweenTwoAndThreeIsFiniteOnTheAxes) {
  // |x|^(n-2) terms with n in (2,3): the Hessian is finite (and continuous) where a coordinate vanishes.
  const Shape s = makeShape(1.0, 0.8, 1.5, 2.4, 2.7);
  for (const Vec3& x : {Vec3{0, 0, 1.2}, Vec3{0.7, 0, 0}, Vec3{0, 0.5, 0.3}, Vec3{0, 0, 0}}) {
    const FunctionEval e = evaluateGaugeBody(s, x, true);
    EXPECT_TRUE(std::isfinite(e.value) && isFinite(e.gradient));
    for (auto& row : e.hessian.m)
      for (double h : row) EXPECT_TRUE(std::isfinite(h));
  }
  // Off the axis, continuity towards the axis point: Hessian at x = 1e-9 close to the value at 0.
  const FunctionEval on = evaluateGaugeBody(s, {0.0, 0.2, 0.9}, true), near = evaluateGaugeBody(s, {1e-9, 0.2, 0.9}, true);
  EXPECT_NEAR(on.hessian.m[0][0], near.hessian.m[0][0], 1e-5);
}

TEST(ShapeFunction, SphereEllipsoidAndGeneralPathsAgree) {
  const Pose p = poseFromAxisAngle({1.0, 2.0, 3.0}, {0.3, 0.1, -1.0}, 2.2);
  const Shape sphere = makeShape(0.8, 0.8, 0.8, 2, 2), ellipsoid = makeShape(0.8, 1.2, 0.5, 2, 2);
  ASSERT_EQ(sphere.path, ShapePath::SPHERE);
  ASSERT_EQ(ellipsoid.path, ShapePath::ELLIPSOID);
  ASSERT_EQ(makeShape(0.8, 1.2, 0.5, 2, 2.000001).path, ShapePath::GENERAL);
  for (const Vec3& X : {Vec3{1.5, 2.1, 3.4}, Vec3{1.0, 2.0, 3.0 + 1e-3}, Vec3{0.2, 2.9, 2.6}}) {
    for (const Shape& base : {sphere, ellipsoid}) {
      const FunctionEval ref = evaluateShapeFunction(base, p, X, true);
      for (ShapePath path : {ShapePath::ELLIPSOID, ShapePath::GENERAL}) {
        const FunctionEval e = evaluateShapeFunction(withPath(base, path), p, X, true);
        EXPECT_NEAR(e.value, ref.value, 1e-14);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(e.gradient[k], ref.gradient[k], 1e-13 * norm(ref.gradient));
          for (int l = 0; l < 3; ++l) EXPECT_NEAR(e.hessian.m[k][l], ref.hessian.m[k][l], 1e-11 * norm(ref.gradient) / 0.5);
        }
      }
    }
  }
}

TEST(ShapeFunction, SupportPointLiesOnSurfaceWithRequestedNormal) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> n(2.0, 10.0);
  for (int k = 0; k < 300; ++k) {
    const Shape s = k % 3 == 0 ? makeShape(0.5, 1.0, 2.0, 2, 2) : makeShape(0.5, 1.0, 2.0, n(rng), n(rng));
    Vec3 u{g(rng), g(rng), g(rng)};
    if (k == 1) u = {0.0, 0.0, 1.0};  // on the axis, where the inner norm is 0
    u = (1.0 / norm(u)) * u;
    const Vec3 x = supportPointBody(s, u);
    const FunctionEval e = evaluateGaugeBody(s, x, false);
    EXPECT_NEAR(e.value, 1.0, 1e-13);
    const Vec3 normal = (1.0 / norm(e.gradient)) * e.gradient;
    EXPECT_NEAR(norm(cross(normal, u)), 0.0, 1e-10) << "n1=" << s.n1 << " n2=" << s.n2;
    EXPECT_GT(dot(normal, u), 0.0);
  }
}

TEST(MeanCurvature, SpheroidPolesAndEquatorMatchAnalyticValues) {
  // Spheroid with equatorial semi-axis a and polar semi-axis c: at the pole both principal
  // curvatures are c/a^2; at the equator they are 1/a and a/c^2.
  for (double c : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    const double a = 1.0;
    const Shape s = makeShape(a, a, c, 2, 2);
    EXPECT_NEAR(meanCurvatureBody(s, {0, 0, c}), c / (a * a), 1e-13) << "pole, c=" << c;
    EXPECT_NEAR(meanCurvatureBody(s, {0, 0, -c}), c / (a * a), 1e-13);
    EXPECT_NEAR(meanCurvatureBody(s, {a, 0, 0}), 0.5 * (1.0 / a + a / (c * c)), 1e-13) << "equator, c=" << c;
    EXPECT_NEAR(meanCurvatureBody(s, {0, -a, 0}), 0.5 * (1.0 / a + a / (c * c)), 1e-13);
    Shape general = s;
    general.path = ShapePath::GENERAL;
    EXPECT_NEAR(meanCurvatureBody(general, {0, 0, c}), c / (a * a), 1e-12);
    EXPECT_NEAR(meanCurvatureBody(general, {a, 0, 0}), 0.5 * (1.0 / a + a / (c * c)), 1e-12);
  }
  EXPECT_NEAR(meanCurvatureBody(makeShape(0.3, 0.3, 0.3, 2, 2), {0.1, 0.2, 0.2}), 1.0 / 0.3, 1e-12);
}

TEST(MeanCurvature, EllipsoidCurvatureGradientMatchesFiniteDifferences) {
  // The closed form of the sphere and ellipsoid paths against central differences of meanCurvatureBody
  // (h = 1e-5, truncation ~1e-10 here), at surface points and off the surface (scaled level sets).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> axis(0.2, 2.0), u(-1.0, 1.0), scale(0.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Shape s = k % 10 == 0 ? makeShape(0.7, 0.7, 0.7, 2, 2) : makeShape(axis(rng), axis(rng), axis(rng), 2, 2);
    const Vec3 dir{u(rng), u(rng), u(rng)};
    const Vec3 x = scale(rng) * supportPointBody(s, dir);
    const Vec3 analytic = meanCurvatureGradientBody(s, x);
    const double h = 1e-5;
    for (int d = 0; d < 3; ++d) {
      Vec3 e;
      e[d] = h;
      const double fd = (meanCurvatureBody(s, x + e) - meanCurvatureBody(s, x - e)) / (2 * h);
      EXPECT_NEAR(analytic[d], fd, 1e-6 * (1.0 + std::fabs(fd))) << "shape " << k << " component " << d;
    }
  }
}

TEST(MeanCurvature, BlockyCurvatureGradientInClosedFormEqualsCentralDifferences) {
  // One blockiness n = n1 = n2 >= 3: the closed form (detail::equalBlockinessCurvatureGradient) against
  // the central differences it replaces, at surface points (some near edges and corners, where K varies
  // fastest) and off the surface (scaled level sets). The differences' own error (truncation h^2 K''',
  // round-off eps K / h) sets the tolerance; the largest difference is printed.
  // Richardson's extrapolation of differences at steps h and h / 10 cancels the h^2 term; that checks
  // the closed form two orders tighter than the differences themselves can.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> axis(0.2, 2.0), u(-1.0, 1.0), scale(0.5, 1.5);
  const double blockiness[] = {3.0, 4.0, 5.5, 6.0, 8.0, 10.0};
  double worst = 0.0, worstExtrapolated = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double n = blockiness[k % 6];
    const Shape s = makeShape(axis(rng), axis(rng), axis(rng), n, n);
    ASSERT_EQ(s.path, ShapePath::GENERAL);
    const Vec3 dir{u(rng), u(rng), u(rng)};
    const Vec3 x = (k % 3 == 0 ? 1.0 : scale(rng)) * supportPointBody(s, dir);
    const Vec3 closed = meanCurvatureGradientBody(s, x);
    const Vec3 differences = detail::meanCurvatureGradientByDifferences(s, x);
    const double typical = norm(differences) + std::fabs(meanCurvatureBody(s, x)) / s.volumeEquivalentRadius;
    ASSERT_TRUE(isFinite(closed)) << "n " << n << " shape " << k;
    EXPECT_NEAR(norm(closed - differences), 0.0, 1e-5 * typical) << "n " << n << " shape " << k;
    worst = std::max(worst, norm(closed - differences) / typical);
    const Vec3 extrapolated = (1.0 / 99.0) * (100.0 * differences - detail::meanCurvatureGradientByDifferences(s, x, 1e-4));
    EXPECT_NEAR(norm(closed - extrapolated), 0.0, 1e-9 * typical) << "n " << n << " shape " << k;
    worstExtrapolated = std::max(worstExtrapolated, norm(closed - extrapolated) / typical);
  }
  std::printf("blocky curvature gradient: closed form vs central differences, largest relative difference %.2e"
              " (%.2e against their Richardson extrapolation)\n",
              worst, worstExtrapolated);
  // A face centre, an edge and a corner direction of a cube n = 4, and points on its symmetry planes.
  const Shape cube = makeShape(1.0, 1.0, 1.0, 4.0, 4.0);
  for (const Vec3& dir : {Vec3{0, 0, 1}, Vec3{1, 1, 0}, Vec3{1, 1, 1}, Vec3{1, 0.3, 0}}) {
    const Vec3 x = supportPointBody(cube, dir);
    const Vec3 closed = meanCurvatureGradientBody(cube, x);
    EXPECT_NEAR(norm(closed - detail::meanCurvatureGradientByDifferences(cube, x)), 0.0, 1e-6);
  }
}

TEST(MeanCurvature, BlockyClosedFormAtBlockinessTwoIsTheEllipsoids) {
  // Independent of the differences: at n = 2 the closed form of one blockiness must give the quadric's
  // gradient, M dK/du (the ELLIPSOID path's formula), for the same semi-axes.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> axis(0.2, 2.0), u(-1.0, 1.0), scale(0.5, 1.5);
  for (int k = 0; k < 100; ++k) {
    const Shape ellipsoid = makeShape(axis(rng), axis(rng), axis(rng), 2, 2);
    const Vec3 x = scale(rng) * supportPointBody(ellipsoid, {u(rng), u(rng), u(rng)});
    const Vec3 quadric = meanCurvatureGradientBody(ellipsoid, x);
    const Vec3 closed = detail::equalBlockinessCurvatureGradient(withPath(ellipsoid, ShapePath::GENERAL), x);
    EXPECT_NEAR(norm(closed - quadric), 0.0, 1e-12 * norm(quadric)) << "shape " << k;
  }
}

TEST(MeanCurvature, TwoBlockinessCurvatureGradientInClosedFormEqualsCentralDifferences) {
  // n1 != n2 with n1 >= 3 and n2 = 2 or >= 3 (cylinders, rounded cylinders, plates with round edges): the
  // closed form (detail::nestedBlockinessCurvatureGradient) against the central differences it replaces,
  // and their Richardson extrapolation, as for one blockiness above.
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> axis(0.2, 2.0), u(-1.0, 1.0), scale(0.5, 1.5);
  const double blockiness[][2] = {{4, 2}, {8, 2}, {3, 2}, {6, 3}, {3, 6}, {4, 8}, {10, 4}, {5.5, 3.5}};
  double worst = 0.0, worstExtrapolated = 0.0;
  for (int k = 0; k < 800; ++k) {
    const double n1 = blockiness[k % 8][0], n2 = blockiness[k % 8][1];
    const Shape s = makeShape(axis(rng), axis(rng), axis(rng), n1, n2);
    const Vec3 x = (k % 3 == 0 ? 1.0 : scale(rng)) * supportPointBody(s, {u(rng), u(rng), u(rng)});
    Vec3 closed;
    ASSERT_TRUE(detail::nestedBlockinessCurvatureGradient(s, x, closed)) << n1 << " " << n2 << " shape " << k;
    EXPECT_EQ(meanCurvatureGradientBody(s, x).x, closed.x);  // the dispatch takes it
    const Vec3 differences = detail::meanCurvatureGradientByDifferences(s, x);
    const double typical = norm(differences) + std::fabs(meanCurvatureBody(s, x)) / s.volumeEquivalentRadius;
    EXPECT_NEAR(norm(closed - differences), 0.0, 1e-5 * typical) << n1 << " " << n2 << " shape " << k;
    worst = std::max(worst, norm(closed - differences) / typical);
    const Vec3 extrapolated = (1.0 / 99.0) * (100.0 * differences - detail::meanCurvatureGradientByDifferences(s, x, 1e-4));
    EXPECT_NEAR(norm(closed - extrapolated), 0.0, 1e-9 * typical) << n1 << " " << n2 << " shape " << k;
    worstExtrapolated = std::max(worstExtrapolated, norm(closed - extrapolated) / typical);
  }
  std::printf("two-blockiness curvature gradient: closed form vs central differences, largest relative difference"
              " %.2e (%.2e against their Richardson extrapolation)\n",
              worst, worstExtrapolated);
}

TEST(MeanCurvature, TwoBlockinessClosedFormAtOneBlockinessIsTheFlatNormsOwn) {
  // Independent of the differences: with n1 = n2 the nested closed form must give the one-blockiness
  // closed form (a different formula, from the flat norm's diagonal Hessian).
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> axis(0.2, 2.0), u(-1.0, 1.0), scale(0.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const double n = 3.0 + k % 6;
    const Shape s = makeShape(axis(rng), axis(rng), axis(rng), n, n);
    const Vec3 x = scale(rng) * supportPointBody(s, {u(rng), u(rng), u(rng)});
    Vec3 nested;
    ASSERT_TRUE(detail::nestedBlockinessCurvatureGradient(s, x, nested));
    const Vec3 flat = detail::equalBlockinessCurvatureGradient(s, x);
    EXPECT_NEAR(norm(nested - flat), 0.0, 1e-11 * norm(flat)) << "n " << n << " shape " << k;
  }
}

TEST(MeanCurvature, BlockinessBelowThreeAndTheZAxisKeepTheCentralDifferences) {
  // a blockiness in (2, 3) has unbounded third derivatives; on the z axis u^(p-3) is 0/0 in the closed form
  const Shape rounded = makeShape(0.5, 0.7, 0.9, 4.0, 6.0);
  const Vec3 onAxis = supportPointBody(rounded, {0.0, 0.0, 1.0});
  Vec3 unused;
  EXPECT_FALSE(detail::nestedBlockinessCurvatureGradient(rounded, onAxis, unused));
  const Vec3 x = supportPointBody(rounded, {0.3, -0.5, 0.8});
  const std::pair<Shape, Vec3> cases[] = {{makeShape(0.5, 0.7, 0.9, 2.5, 2.5), x}, {makeShape(0.5, 0.7, 0.9, 4.0, 2.5), x},
                                          {makeShape(0.5, 0.7, 0.9, 2.5, 4.0), x}, {rounded, onAxis}};
  for (const auto& [s, at] : cases) {
    const Vec3 expected = detail::meanCurvatureGradientByDifferences(s, at), got = meanCurvatureGradientBody(s, at);
    EXPECT_EQ(got.x, expected.x);
    EXPECT_EQ(got.y, expected.y);
    EXPECT_EQ(got.z, expected.z);
  }
}

TEST(MeanCurvature, FlatFaceCurvatureVanishesAndIsCapped) {
  const Shape cube = makeShape(1.0, 1.0, 1.0, 10.0, 10.0);
  const double K = meanCurvatureBody(cube, {0, 0, 1});  // centre of a face: locally flat
  EXPECT_NEAR(K, 0.0, 1e-12);
  const double cap = 10.0 * cube.volumeEquivalentRadius;
  EXPECT_DOUBLE_EQ(cappedRadius(K, cap), cap);
  EXPECT_DOUBLE_EQ(cappedRadius(2.0, cap), 0.5);
}

TEST(Volume, SuperquadricVolumeMatchesClosedFormsAndSampling) {
  EXPECT_NEAR(makeShape(0.7, 0.7, 0.7, 2, 2).volumeEquivalentRadius, 0.7, 1e-14);
  EXPECT_NEAR(makeShape(1.0, 2.0, 4.0, 2, 2).volumeEquivalentRadius, 2.0, 1e-14);
  // n1 = 2, n2 = 2 is the ellipsoid; a large n tends to the box 8abc; n2 = 2 with large n1 to a cylinder.
  EXPECT_NEAR(superquadricVolume(1, 1, 1, 400, 400), 8.0, 0.05);
  EXPECT_NEAR(superquadricVolume(1, 1, 1, 400, 2), 2 * kPi, 0.03);
  // Sampling check for a general shape.
  const Shape s = makeShape(1.0, 0.6, 1.4, 3.3, 6.5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0;
  const int samples = 400000;
  for (int k = 0; k < samples; ++k)
    if (evaluateGaugeBody(s, {u(rng) * s.a, u(rng) * s.b, u(rng) * s.c}, false).value < 1.0) ++inside;
  const double sampled = 8.0 * s.a * s.b * s.c * inside / samples;
  EXPECT_NEAR(superquadricVolume(s.a, s.b, s.c, s.n1, s.n2), sampled, 0.01 * sampled);
}

TEST(Pose, QuaternionMatchesLiggghtsQuatToMat) {
  // 90 degrees about z maps body x to world y (LIGGGHTS quat_to_mat, body -> world).
  const Pose p = poseFromAxisAngle({1, 2, 3}, {0, 0, 1}, kPi / 2);
  const Vec3 X = toWorld(p, {1, 0, 0});
  EXPECT_NEAR(X.x, 1.0, 1e-15);
  EXPECT_NEAR(X.y, 3.0, 1e-15);
  EXPECT_NEAR(X.z, 3.0, 1e-15);
  const Vec3 back = toBody(p, X);
  EXPECT_NEAR(back.x, 1.0, 1e-15);
  EXPECT_NEAR(back.y, 0.0, 1e-15);
  // A non-normalised quaternion is normalised.
  const Pose q = makePose({0, 0, 0}, 2.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(q.rotation.m[0][0], 1.0, 1e-15);
}
