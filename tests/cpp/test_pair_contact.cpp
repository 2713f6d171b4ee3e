// Particle-particle contact against analytic cases.
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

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
    EXPECT_NEAR(warm.overlap, cold.overlap, 1e-11);  // both converge to residualTolerance (1e-10)
    EXPECT_LE(warm.iterations, cold.iterations);
    previous = warm;
  }
  EXPECT_LT(diag.meanWarmIterations(), diag.meanColdIterations());
  EXPECT_LE(diag.meanWarmIterations(), 3.0);
  EXPECT_EQ(diag.failures, 0u);
}

TEST(BoundingBox, SeparatingAxisCasesAreExact) {
  const Shape box = makeShape(1.0, 0.5, 0.25, 6, 6);
  // Face axes: along x the boxes touch at a gap of exactly 0 and separate beyond it.
  EXPECT_TRUE(boundingBoxesOverlap(box, unrotated({0, 0, 0}), box, unrotated({1.999, 0, 0})));
  EXPECT_FALSE(boundingBoxesOverlap(box, unrotated({0, 0, 0}), box, unrotated({2.001, 0, 0})));
  // Random poses, including edge-edge cases that only a cross-product axis separates.
  const Pose pi = unrotated({0, 0, 0});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int separated = 0, overlapping = 0;
  for (int k = 0; k < 2000; ++k) {
    const Pose pj = poseFromAxisAngle({1.6 * u(rng), 1.0 * u(rng), 0.8 * u(rng)}, {u(rng), u(rng), u(rng)}, 3 * u(rng));
    // Independent reference: boxes are disjoint iff some axis from the 15 candidates separates their
    // vertex sets; projecting all 8 + 8 vertices needs no closed-form radii.
    auto vertices = [](const Shape& s, const Pose& p) {
      std::vector<Vec3> v;
      for (int sx : {-1, 1})
        for (int sy : {-1, 1})
          for (int sz : {-1, 1}) v.push_back(toWorld(p, {sx * s.a, sy * s.b, sz * s.c}));
      return v;
    };
    const std::vector<Vec3> vi = vertices(box, pi), vj = vertices(box, pj);
    std::vector<Vec3> axes;
    for (int a = 0; a < 3; ++a) {
      const Vec3 ea{pi.rotation.m[0][a], pi.rotation.m[1][a], pi.rotation.m[2][a]};
      const Vec3 eb{pj.rotation.m[0][a], pj.rotation.m[1][a], pj.rotation.m[2][a]};
      axes.push_back(ea);
      axes.push_back(eb);
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const Vec3 c = cross(axes[2 * a], axes[2 * b + 1]);
        if (norm(c) > 1e-9) axes.push_back(c);
      }
    bool disjoint = false;
    for (const Vec3& axis : axes) {
      double loI = 1e300, hiI = -1e300, loJ = 1e300, hiJ = -1e300;
      for (const Vec3& v : vi) { loI = std::min(loI, dot(v, axis)); hiI = std::max(hiI, dot(v, axis)); }
      for (const Vec3& v : vj) { loJ = std::min(loJ, dot(v, axis)); hiJ = std::max(hiJ, dot(v, axis)); }
      if (hiI < loJ || hiJ < loI) disjoint = true;
    }
    EXPECT_EQ(boundingBoxesOverlap(box, pi, box, pj), !disjoint) << "pair " << k;
    (disjoint ? separated : overlapping) += 1;
  }
  EXPECT_GT(separated, 200);
  EXPECT_GT(overlapping, 200);
}

TEST(BoundingBox, PreScreenNeverRejectsATouchingPair) {
  // Pairs placed in contact by construction (support points overlapping by a small depth), the
  // regime where the pre-screen must not cut: all are found in contact.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0), blockiness(2.0, 8.0);
  Diagnostics diag;
  for (int k = 0; k < 500; ++k) {
    const Shape si = makeShape(0.5, 0.4, 1.5, blockiness(rng), blockiness(rng));
    const Shape sj = makeShape(0.3, 0.9, 0.6, blockiness(rng), blockiness(rng));
    const Pose pi = poseFromAxisAngle({0, 0, 0}, {u(rng), u(rng), u(rng)}, 3 * u(rng));
    Pose pj = poseFromAxisAngle({0, 0, 0}, {u(rng), u(rng), u(rng)}, 3 * u(rng));
    const Vec3 dir{u(rng), u(rng), u(rng)};
    const Vec3 d = (1.0 / norm(dir)) * dir;
    const Vec3 supportI = toWorld(pi, supportPointBody(si, transposeTimes(pi.rotation, d)));
    const Vec3 supportJ = toWorld(pj, supportPointBody(sj, transposeTimes(pj.rotation, -d)));
    pj.centre = supportI - supportJ - 1e-4 * d;  // j's extreme point 1e-4 inside i's along d
    EXPECT_TRUE(boundingBoxesOverlap(si, pi, sj, pj));
    EXPECT_EQ(solve(si, pi, sj, pj, &diag).status, ContactStatus::CONTACT);
  }
  EXPECT_EQ(diag.prescreened, 0u);
}

TEST(SphereSphere, ClosedFormNeedsNoIterationAndMatchesTheGeneralPath) {
  const Shape si = makeShape(0.7, 0.7, 0.7, 2, 2), sj = makeShape(0.3, 0.3, 0.3, 2, 2);
  const Pose pi = unrotated({0.1, 0.2, 0.3}), pj = unrotated({0.1 + 0.6, 0.2 + 0.5, 0.3 - 0.2});
  Diagnostics diag;
  const PairContact exact = solve(si, pi, sj, pj, &diag);
  const PairContact newton = solve(withPath(si, ShapePath::GENERAL), pi, withPath(sj, ShapePath::GENERAL), pj);
  ASSERT_EQ(exact.status, ContactStatus::CONTACT);
  EXPECT_EQ(exact.iterations, 0);
  EXPECT_EQ(diag.closedFormSolves, 1u);
  EXPECT_NEAR(norm(exact.midway.offsetFromCentreI - newton.midway.offsetFromCentreI), 0.0, 1e-12);
  EXPECT_NEAR(exact.midway.mu, newton.midway.mu, 1e-12);
  EXPECT_NEAR(exact.overlap, newton.overlap, 1e-13);
}
