// Particle-particle contact against analytic cases.
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <random>

using namespace sqtest;

namespace {

Shape withPath(Shape s, ShapePath p) {
  s.path = p;
  return s;
}

void expectParallel(const Vec3& n, const Vec3& expected, double tol) {
  EXPECT_NEAR(norm(n - (1.0 / norm(expected)) * expected), 0.0, tol);
}

}  // namespace

TEST(SphereSphere, OverlapNormalAndRadiusAreExact) {
  const Shape si = makeShape(1.0, 1.0, 1.0, 2, 2), sj = makeShape(0.5, 0.5, 0.5, 2, 2);
  const Vec3 d = (1.0 / std::sqrt(14.0)) * Vec3{1, -2, 3};
  for (double overlap : {1e-6, 1e-3, 0.1, 0.6}) {
    const Pose pi = unrotated({3, 4, 5}), pj = unrotated(Vec3{3, 4, 5} + (1.5 - overlap) * d);
    const PairContact r = solve(si, pi, sj, pj);
    ASSERT_EQ(r.status, ContactStatus::CONTACT);
    EXPECT_NEAR(r.overlap, overlap, 1e-14);
    expectParallel(r.normal, d, 1e-14);
    EXPECT_NEAR(r.radiusI, 1.0, 1e-12);
    EXPECT_NEAR(r.radiusJ, 0.5, 1e-12);
    EXPECT_NEAR(r.effectiveRadius, 1.0 / 3.0, 1e-12);
    // Surface points on the centre line; contact point halfway between them.
    EXPECT_NEAR(norm(r.surfacePointI - (pi.centre + 1.0 * d)), 0.0, 1e-14);
    EXPECT_NEAR(norm(r.surfacePointJ - (pj.centre - 0.5 * d)), 0.0, 1e-14);
    EXPECT_NEAR(norm(r.contactPoint - 0.5 * (r.surfacePointI + r.surfacePointJ)), 0.0, 1e-15);
    // Midway point: both spheres scaled by the same t touch; t = distance / (ri + rj).
    EXPECT_NEAR(r.scaleAtMidway, (1.5 - overlap) / 1.5, 1e-14);
  }
}

TEST(SphereSphere, SeparatedSpheresAreNotInContact) {
  const Shape s = makeShape(1.0, 1.0, 1.0, 2, 2);
  const PairContact r = solve(s, unrotated({0, 0, 0}), s, unrotated({2.001, 0, 0}));
  EXPECT_EQ(r.status, ContactStatus::NO_CONTACT);
  EXPECT_NEAR(r.scaleAtMidway, 2.001 / 2.0, 1e-14);
}

TEST(Spheroid, TipToTipOverlapAndTipCurvatureAreAnalytic) {
  // Prolate spheroids (a = 0.5, c = 2) with their long axes on one line, turned to an arbitrary direction.
  const double a = 0.5, c = 2.0;
  const Shape s = makeShape(a, a, c, 2, 2);
  const Vec3 axis{0.3, -0.4, 0.866};
  const Vec3 unitAxis = (1.0 / norm(axis)) * axis;
  const Vec3 rotAxis = cross(Vec3{0, 0, 1}, unitAxis);
  const double angle = std::acos(unitAxis.z);
  for (double overlap : {1e-4, 1e-2, 0.2}) {
    const Pose pi = poseFromAxisAngle({1, 1, 1}, rotAxis, angle);
    const Pose pj = poseFromAxisAngle(Vec3{1, 1, 1} + (2 * c - overlap) * unitAxis, rotAxis, angle);
    const PairContact r = solve(s, pi, s, pj);
    ASSERT_EQ(r.status, ContactStatus::CONTACT);
    EXPECT_NEAR(r.overlap, overlap, 1e-13);
    expectParallel(r.normal, unitAxis, 1e-13);
    EXPECT_NEAR(r.curvatureI, c / (a * a), 1e-10);
    EXPECT_NEAR(r.radiusJ, a * a / c, 1e-11);
  }
}

TEST(Spheroid, SideBySideOverlapAndEquatorCurvatureAreAnalytic) {
  const double a = 0.5, c = 2.0;
  const Shape s = makeShape(a, a, c, 2, 2);
  const double equatorRadius = 2.0 / (1.0 / a + a / (c * c));
  for (double overlap : {1e-4, 1e-2, 0.2}) {
    // Parallel long axes (z), centres apart along y.
    const PairContact r = solve(s, unrotated({0, 0, 0}), s, unrotated({0, 2 * a - overlap, 0}));
    ASSERT_EQ(r.status, ContactStatus::CONTACT);
    EXPECT_NEAR(r.overlap, overlap, 1e-14);
    expectParallel(r.normal, {0, 1, 0}, 1e-14);
    EXPECT_NEAR(r.radiusI, equatorRadius, 1e-12);
    EXPECT_NEAR(r.effectiveRadius, 0.5 * equatorRadius, 1e-12);
    // Crossed long axes (z and x), centres apart along y: same overlap, same equator points.
    const PairContact crossed = solve(s, unrotated({0, 0, 0}), s, poseFromAxisAngle({0, 2 * a - overlap, 0}, {0, 1, 0}, kPi / 2));
    ASSERT_EQ(crossed.status, ContactStatus::CONTACT);
    EXPECT_NEAR(crossed.overlap, overlap, 1e-14);
  }
}

TEST(Spheroid, SphereOnOblatePoleIsAnalytic) {
  // Oblate spheroid (a = 1, c = 0.25) with a sphere (r = 0.3) over its pole, and a different j size.
  const Shape oblate = makeShape(1.0, 1.0, 0.25, 2, 2), sphere = makeShape(0.3, 0.3, 0.3, 2, 2);
  const double overlap = 0.01;
  const PairContact r = solve(oblate, unrotated({0, 0, 0}), sphere, unrotated({0, 0, 0.55 - overlap}));
  ASSERT_EQ(r.status, ContactStatus::CONTACT);
  EXPECT_NEAR(r.overlap, overlap, 1e-14);
  EXPECT_NEAR(r.radiusI, 1.0 / 0.25, 1e-10);  // pole radius a^2/c
  EXPECT_NEAR(r.radiusJ, 0.3, 1e-12);
}

TEST(Superquadric, BlockinessN2ShapesTheXYCrossSection) {
  // n2 (blockiness[1]) squares the x-y section: along the diagonal (1,1,0) the surface reaches
  // a 2^(1/2 - 1/n2) from the centre. A sphere approaching along that diagonal has an analytic overlap.
  const double a = 1.0, n2 = 8.0, r = 0.4, overlap = 0.02;
  const Shape block = makeShape(a, a, 1.5, 2.0, n2), ball = makeShape(r, r, r, 2, 2);
  const double reach = a * std::pow(2.0, 0.5 - 1.0 / n2);
  const Vec3 diag = (1.0 / std::sqrt(2.0)) * Vec3{1, 1, 0};
  const PairContact c = solve(block, unrotated({0, 0, 0}), ball, unrotated((reach + r - overlap) * diag));
  ASSERT_EQ(c.status, ContactStatus::CONTACT);
  EXPECT_NEAR(c.overlap, overlap, 1e-12);
  expectParallel(c.normal, diag, 1e-12);
}

TEST(Superquadric, FlatFacesFaceToFaceOverlapIsExact) {
  const Shape cube = makeShape(1.0, 1.0, 1.0, 10.0, 10.0);
  const PairContact r = solve(cube, unrotated({0, 0, 0}), cube, unrotated({1.95, 0, 0}));
  ASSERT_EQ(r.status, ContactStatus::CONTACT);
  EXPECT_NEAR(r.overlap, 0.05, 1e-12);
  // Flat faces: radii capped.
  EXPECT_NEAR(r.radiusI, 10.0 * cube.volumeEquivalentRadius, 1e-9);
}

TEST(Paths, SpherePathEqualsEllipsoidPathEqualsGeneralPath) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Shape spheres[2] = {makeShape(0.7, 0.7, 0.7, 2, 2), makeShape(0.4, 0.4, 0.4, 2, 2)};
  const Shape ellipsoids[2] = {makeShape(0.7, 0.3, 1.1, 2, 2), makeShape(0.4, 0.9, 0.5, 2, 2)};
  for (const Shape* pair : {spheres, ellipsoids}) {
    for (int k = 0; k < 50; ++k) {
      const Pose pi = poseFromAxisAngle({u(rng), u(rng), u(rng)}, {u(rng), u(rng), 1.0}, 3 * u(rng));
      const Vec3 dir = Vec3{u(rng), u(rng), u(rng)};
      const Pose pj = poseFromAxisAngle(pi.centre + (0.7 / norm(dir)) * dir, {1.0, u(rng), u(rng)}, 3 * u(rng));
      const PairContact ref = solve(pair[0], pi, pair[1], pj);
      if (ref.status != ContactStatus::CONTACT) continue;
      const ShapePath first = pair[0].path;
      for (ShapePath path : {ShapePath::SPHERE, ShapePath::ELLIPSOID, ShapePath::GENERAL}) {
        if (path < first) continue;  // a less general path than the shape needs is not valid
        const PairContact r = solve(withPath(pair[0], path), pi, withPath(pair[1], path), pj);
        ASSERT_EQ(r.status, ContactStatus::CONTACT);
        EXPECT_NEAR(r.overlap, ref.overlap, 1e-12 * (1.0 + ref.overlap));
        EXPECT_NEAR(norm(r.normal - ref.normal), 0.0, 1e-11);
        EXPECT_NEAR(norm(r.contactPoint - ref.contactPoint), 0.0, 1e-12);
        EXPECT_NEAR(r.effectiveRadius, ref.effectiveRadius, 1e-9 * ref.effectiveRadius);
      }
    }
  }
}

TEST(Midway, ResultIsInvariantUnderRigidMotionOfThePair) {
  const Shape si = makeShape(0.5, 0.8, 1.6, 3.0, 5.0), sj = makeShape(0.9, 0.9, 0.3, 2.0, 4.0);
  const Pose pi = poseFromAxisAngle({0, 0, 0}, {1, 2, 0}, 0.4), pj = poseFromAxisAngle({0.9, 0.6, 0.5}, {0, 1, 1}, 1.1);
  const PairContact ref = solve(si, pi, sj, pj);
  ASSERT_EQ(ref.status, ContactStatus::CONTACT);
  const Pose motion = poseFromAxisAngle({100.0, -20.0, 5.0}, {0.2, -1.0, 0.7}, 2.5);
  auto moved = [&](const Pose& p) {
    Pose q;
    q.centre = toWorld(motion, p.centre);
    q.rotation = motion.rotation * p.rotation;
    return q;
  };
  const PairContact r = solve(si, moved(pi), sj, moved(pj));
  ASSERT_EQ(r.status, ContactStatus::CONTACT);
  EXPECT_NEAR(r.overlap, ref.overlap, 1e-12);
  EXPECT_NEAR(norm(r.normal - motion.rotation * ref.normal), 0.0, 1e-11);
  EXPECT_NEAR(r.effectiveRadius, ref.effectiveRadius, 1e-10);
}

TEST(Midway, WarmStartReproducesColdResultInFewerIterations) {
  const Shape si = makeShape(0.5, 0.5, 1.5, 2, 2), sj = makeShape(0.4, 0.6, 0.9, 4.0, 3.0);
  Pose pi = poseFromAxisAngle({0, 0, 0}, {1, 0, 0}, 0.3), pj = poseFromAxisAngle({0.8, 0.3, 0.6}, {0, 1, 0.2}, 0.7);
  Diagnostics diag;
  PairContact previous = solve(si, pi, sj, pj, &diag);
  ASSERT_EQ(previous.status, ContactStatus::CONTACT);
  for (int step = 1; step <= 20; ++step) {  // a persistent, spinning contact
    pj = poseFromAxisAngle({0.8 - 0.002 * step, 0.3, 0.6}, {0, 1, 0.2}, 0.7 + 0.01 * step);
    const PairContact warm = solve(si, pi, sj, pj, &diag, &previous.midway);
    const PairContact cold = solve(si, pi, sj, pj, &diag);
    ASSERT_EQ(warm.status, ContactStatus::CONTACT);
    EXPECT_NEAR(warm.overlap, cold.overlap, 1e-13);
    EXPECT_LE(warm.iterations, cold.iterations);
    previous = warm;
  }
  EXPECT_LT(diag.meanWarmIterations(), diag.meanColdIterations());
  EXPECT_LE(diag.meanWarmIterations(), 3.0);
  EXPECT_EQ(diag.failures, 0u);
}
