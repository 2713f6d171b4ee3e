// Particle against a plane and against the inside of a cylinder (drum wall).
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace sqtest;

namespace {

const Vec3 kAxisPoint{0.1, -0.2, 0.3};

// Drum of radius R about kAxisPoint + s axis; particle centre at radial distance d in direction radialDir.
Vec3 centreAt(const Vec3& radialDir, double d, const Vec3& axis, double along) {
  return kAxisPoint + d * radialDir + along * axis;
}

// Brute-force largest distance from the axis over a dense grid of surface points (independent check).
double sampledMaxAxisDistance(const Shape& s, const Pose& p, const Vec3& axis) {
  double best = 0.0;
  const int n = 400;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = kPi * i / n, ph = kPi * j / n;
      const Vec3 dir{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
      const double t = 1.0 / evaluateGaugeBody(s, dir, false).value;  // ray to the surface, H homogeneous
      const Vec3 X = toWorld(p, t * dir) - kAxisPoint;
      best = std::max(best, norm(X - dot(X, axis) * axis));
    }
  return best;
}

}  // namespace

TEST(Drum, SphereInsideCylinderOverlapIsRadiusPlusOffsetMinusDrumRadius) {
  const double R = 10.0, r = 0.4;
  const Shape ball = makeShape(r, r, r, 2, 2);
  const Vec3 axis = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};
  const Vec3 radial = (1.0 / std::sqrt(2.0)) * Vec3{1, -1, 0};
  Diagnostics diag;
  for (double overlap : {1e-6, 1e-3, 0.05}) {
    const double d = R - r + overlap;
    const WallContact w = contactInsideCylinder(ball, unrotated(centreAt(radial, d, axis, 3.0)), kAxisPoint, axis, R,
                                                SolverSettings{}, diag);
    ASSERT_EQ(w.status, ContactStatus::CONTACT);
    EXPECT_NEAR(w.overlap, r + d - R, 1e-13);
    EXPECT_NEAR(norm(w.normal - radial), 0.0, 1e-12);
    // Mean-curvature Hertz against the concave wall: 1/R* = 1/r - 1/(2R).
    EXPECT_NEAR(w.effectiveRadius, 1.0 / (1.0 / r - 0.5 / R), 1e-10);
  }
  const WallContact away = contactInsideCylinder(ball, unrotated(centreAt(radial, 5.0, axis, 0.0)), kAxisPoint, axis, R,
                                                 SolverSettings{}, diag);
  EXPECT_EQ(away.status, ContactStatus::NO_CONTACT);
  EXPECT_NEAR(away.overlap, r + 5.0 - R, 1e-13);
  EXPECT_EQ(diag.wallFallbacks, 0u);
}

TEST(Drum, SpheroidAlongTheAxisTouchesWithItsEquator) {
  const double R = 5.0, a = 0.2, c = 0.6, d = 4.85;
  const Shape rod = makeShape(a, a, c, 2, 2);
  const Vec3 axis{0, 0, 1};  // body z along the drum axis
  Diagnostics diag;
  const WallContact w = contactInsideCylinder(rod, unrotated(centreAt({1, 0, 0}, d, axis, 1.0)), kAxisPoint, axis, R,
                                              SolverSettings{}, diag);
  ASSERT_EQ(w.status, ContactStatus::CONTACT);
  EXPECT_NEAR(w.overlap, a + d - R, 1e-13);
  EXPECT_NEAR(w.curvature, 0.5 * (1.0 / a + a / (c * c)), 1e-10);
}

TEST(Drum, SpheroidAcrossTheAxisTouchesWithItsTip) {
  const double R = 5.0, a = 0.2, c = 0.6, d = 4.45;
  const Shape rod = makeShape(a, a, c, 2, 2);
  const Vec3 axis{0, 0, 1};
  const Vec3 radial = (1.0 / std::sqrt(2.0)) * Vec3{1, 1, 0};
  // Body z turned onto the radial direction.
  const Pose p = poseFromAxisAngle(centreAt(radial, d, axis, 0.0), cross({0, 0, 1}, radial), kPi / 2);
  Diagnostics diag;
  const WallContact w = contactInsideCylinder(rod, p, kAxisPoint, axis, R, SolverSettings{}, diag);
  ASSERT_EQ(w.status, ContactStatus::CONTACT);
  EXPECT_NEAR(w.overlap, c + d - R, 1e-13);
  EXPECT_NEAR(norm(w.normal - radial), 0.0, 1e-10);
  EXPECT_NEAR(w.curvature, c / (a * a), 1e-8);
  EXPECT_NEAR(w.effectiveRadius, 1.0 / (c / (a * a) - 0.5 / R), 1e-8);
}

TEST(Drum, TiltedSuperquadricMatchesDenseSurfaceSampling) {
  // The farthest point of a tilted body is not on the radial line through its centre; compare the
  // kernel's maximum with a dense sampling of the surface (which can only underestimate it).
  const double R = 2.0;
  const Vec3 axis = (1.0 / std::sqrt(6.0)) * Vec3{1, 2, -1};
  const Vec3 radial = (1.0 / norm(cross(axis, {0, 0, 1}))) * cross(axis, {0, 0, 1});
  Diagnostics diag;
  for (const Shape& s : {makeShape(0.2, 0.3, 0.7, 2, 2), makeShape(0.2, 0.3, 0.7, 4.0, 7.0), makeShape(0.5, 0.5, 0.5, 10, 10)}) {
    const Pose p = poseFromAxisAngle(centreAt(radial, 1.5, axis, 0.5), {0.3, 1.0, 0.2}, 0.9);
    const WallContact w = contactInsideCylinder(s, p, kAxisPoint, axis, R, SolverSettings{}, diag);
    const double sampled = sampledMaxAxisDistance(s, p, axis);
    EXPECT_GE(w.overlap + R, sampled - 1e-12);
    EXPECT_NEAR(w.overlap + R, sampled, 2e-4);
    // The contact normal is the radial direction of the farthest point and the surface normal there.
    const Vec3 rel = w.particlePoint - kAxisPoint;
    const Vec3 radialOfPoint = rel - dot(rel, axis) * axis;
    EXPECT_NEAR(norm(w.normal - (1.0 / norm(radialOfPoint)) * radialOfPoint), 0.0, 1e-9);
    const Vec3 g = evaluateShapeFunction(s, p, w.particlePoint, false).gradient;
    EXPECT_NEAR(norm(cross(w.normal, (1.0 / norm(g)) * g)), 0.0, 1e-9);
  }
}

TEST(Drum, ParticleOnTheAxisWithTwoEqualMaximaIsHandled) {
  // A centred spheroid has two farthest points (both tips); either is a valid contact.
  const Shape rod = makeShape(0.2, 0.2, 1.0, 2, 2);
  const Pose p = poseFromAxisAngle(kAxisPoint, {0, 1, 0}, kPi / 2);  // long axis along x, drum axis z
  Diagnostics diag;
  const WallContact w = contactInsideCylinder(rod, p, kAxisPoint, {0, 0, 1}, 0.9, SolverSettings{}, diag);
  ASSERT_EQ(w.status, ContactStatus::CONTACT);
  EXPECT_NEAR(w.overlap, 0.1, 1e-12);
  EXPECT_NEAR(std::fabs(w.normal.x), 1.0, 1e-10);
}

TEST(Plane, EllipsoidOnAPlaneUsesItsSupportFunction) {
  // Ellipsoid support in unit direction u (body frame): sqrt(a^2 u1^2 + b^2 u2^2 + c^2 u3^2).
  const Shape s = makeShape(0.3, 0.5, 0.9, 2, 2);
  const Pose p = poseFromAxisAngle({0, 0, 0.7}, {1, 1, 0}, 0.6);
  const Vec3 m{0, 0, 1};
  const Vec3 u = transposeTimes(p.rotation, -m);
  const double support = std::sqrt(0.09 * u.x * u.x + 0.25 * u.y * u.y + 0.81 * u.z * u.z);
  const WallContact w = contactWithPlane(s, p, {0, 0, 0}, m, SolverSettings{});
  ASSERT_EQ(w.status, support > 0.7 ? ContactStatus::CONTACT : ContactStatus::NO_CONTACT);
  EXPECT_NEAR(w.overlap, support - 0.7, 1e-14);
  EXPECT_NEAR(norm(w.normal + m), 0.0, 1e-15);
  EXPECT_NEAR(w.particlePoint.z, -w.overlap, 1e-14);
  EXPECT_NEAR(w.contactPoint.z, -0.5 * w.overlap, 1e-14);
}

TEST(Plane, FlatFaceOnAPlaneHasTheCappedRadius) {
  const Shape cube = makeShape(0.5, 0.5, 0.5, 10, 10);
  const WallContact w = contactWithPlane(cube, unrotated({0, 0, 0.49}), {0, 0, 0}, {0, 0, 1}, SolverSettings{});
  ASSERT_EQ(w.status, ContactStatus::CONTACT);
  EXPECT_NEAR(w.overlap, 0.01, 1e-14);
  EXPECT_NEAR(w.effectiveRadius, 10.0 * cube.volumeEquivalentRadius, 1e-12);
}

TEST(Mesh, BarycentricWeightsInterpolateARigidVelocityExactly) {
  // A triangle of a rotating drum: node velocities omega x r; the interpolated velocity at any point of
  // the triangle's plane, inside or outside the triangle, is omega x r there.
  const Vec3 omega{0.3, -0.2, 1.5}, origin{0.01, 0.02, -0.03};
  const Vec3 a{0.05, 0.0, 0.0}, b{0.049, 0.003, 0.0}, c{0.05, 0.0, 0.02};
  auto velocity = [&](const Vec3& r) { return cross(omega, r - origin); };
  const Vec3 n = (1.0 / norm(cross(b - a, c - a))) * cross(b - a, c - a);
  for (const Vec3& inPlane : {(1.0 / 3.0) * (a + b + c), 0.2 * a + 0.7 * b + 0.1 * c, 1.4 * b - 0.4 * c}) {
    const Vec3 p = inPlane + 3e-6 * n;  // off the plane: weights of the projection
    const Vec3 w = barycentricWeights(p, a, b, c);
    EXPECT_NEAR(w.x + w.y + w.z, 1.0, 1e-14);
    EXPECT_NEAR(norm(w.x * a + w.y * b + w.z * c - inPlane), 0.0, 1e-15);
    const Vec3 v = w.x * velocity(a) + w.y * velocity(b) + w.z * velocity(c);
    EXPECT_NEAR(norm(v - velocity(inPlane)), 0.0, 1e-15);
  }
  EXPECT_TRUE(std::isnan(barycentricWeights(a, a, b, a + 2.0 * (b - a)).x));  // degenerate (collinear)
}

namespace {

// Least G over 20001 points of the segment p q (independent of the solve).
double sampledLeastG(const Shape& s, const Pose& pose, const Vec3& p, const Vec3& q) {
  double best = 1e300;
  for (int k = 0; k <= 20000; ++k)
    best = std::min(best, evaluateShapeFunction(s, pose, p + (k / 20000.0) * (q - p), false).value);
  return best;
}

// A triangle in the plane z = 0 with a corner at the origin and edges along x and y.
const Vec3 kTriangle[3] = {{0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {0.0, 2.0, 0.0}};
const Vec3 kUp{0.0, 0.0, 1.0};

}  // namespace

TEST(Mesh, DeepestPointOfAnEdgeMatchesDenseSampling) {
  // Ellipsoids by the quadric's vertex and (pose without the quadric) by safeguarded Newton, blocky and
  // unequal-blockiness shapes by Newton; segments crossing the particle, grazing it and missing it.
  const Shape shapes[] = {makeShape(0.3, 0.5, 0.9, 2, 2), makeShape(0.4, 0.4, 0.4, 4, 4), makeShape(0.2, 0.5, 0.3, 8, 8),
                          makeShape(0.5, 0.3, 0.6, 3, 6)};
  const Vec3 ends[][2] = {{{-1.0, 0.1, 0.2}, {1.0, -0.1, 0.1}}, {{-0.8, 0.45, 0.0}, {0.9, 0.5, 0.3}},
                          {{0.3, -1.0, 0.7}, {0.2, 1.2, -0.4}}, {{0.05, 0.02, 0.1}, {0.6, 0.6, 0.6}},
                          {{0.5, 0.5, -2.0}, {0.5, 0.5, 2.0}}};
  for (const Shape& s : shapes)
    for (const bool quadric : {false, true}) {
      const Pose bare = poseFromAxisAngle({0.01, -0.02, 0.03}, {1, 2, -1}, 0.8);
      const Pose pose = quadric ? withQuadric(s, bare) : bare;
      for (const auto& e : ends) {
        const SegmentPoint r = deepestPointOfSegment(s, pose, e[0], e[1]);
        const double sampled = sampledLeastG(s, pose, e[0], e[1]);
        EXPECT_LE(r.value, sampled + 1e-12);  // at least as deep as the best sample (round-off of the sqrt)
        EXPECT_NEAR(r.value, sampled, 1e-6);   // and no deeper than sampling's resolution allows
        EXPECT_NEAR(r.value, evaluateShapeFunction(s, pose, r.point, false).value, 1e-15);
        EXPECT_GE(r.t, 0.0);
        EXPECT_LE(r.t, 1.0);
      }
    }
}

TEST(Mesh, SphereOverATriangleEdgeTouchesTheEdgeWithRadiusMinusDistance) {
  // Centre beyond the edge along x (y < 0), below the plane's reach: the foot of the deepest point lies
  // outside the triangle, and the edge line at distance h from the centre cuts R - h into the sphere.
  const double R = 0.5;
  const Shape sphere = makeShape(R, R, R, 2, 2);
  const Vec3 centre{1.0, -0.3, 0.2};
  const double h = std::sqrt(0.3 * 0.3 + 0.2 * 0.2);
  for (const bool quadric : {false, true}) {
    const Pose pose = quadric ? withQuadric(sphere, unrotated(centre)) : unrotated(centre);
    const TriangleContact c = contactWithTriangle(sphere, pose, kTriangle, kUp, SolverSettings{});
    ASSERT_EQ(c.feature, TriangleFeature::EDGE);
    EXPECT_EQ(c.index, 0);
    ASSERT_EQ(c.wall.status, ContactStatus::CONTACT);
    EXPECT_NEAR(c.wall.overlap, R - h, 1e-12);
    const Vec3 towardsEdge = (1.0 / h) * Vec3{0.0, 0.3, -0.2};
    EXPECT_NEAR(norm(c.wall.normal - towardsEdge), 0.0, 1e-12);
  }
}

TEST(Mesh, SphereOverATriangleCornerTouchesTheCornerWithRadiusMinusDistance) {
  const double R = 0.5;
  const Shape sphere = makeShape(R, R, R, 2, 2);
  const Vec3 centre{-0.2, -0.25, 0.15};
  const TriangleContact c = contactWithTriangle(sphere, withQuadric(sphere, unrotated(centre)), kTriangle, kUp,
                                                SolverSettings{});
  ASSERT_EQ(c.feature, TriangleFeature::CORNER);
  EXPECT_EQ(c.index, 0);
  EXPECT_NEAR(c.wall.overlap, R - norm(centre), 1e-12);
  EXPECT_NEAR(norm(c.wall.normal + (1.0 / norm(centre)) * centre), 0.0, 1e-12);
}

TEST(Mesh, ParticleCrossingThePlaneBesideTheTriangleDoesNotTouchIt) {
  // Centre 0.45 beyond the x edge at height 0.1: the sphere crosses the plane but no edge point is inside it.
  const Shape sphere = makeShape(0.3, 0.3, 0.3, 2, 2);
  const TriangleContact c = contactWithTriangle(sphere, unrotated({1.0, -0.45, 0.1}), kTriangle, kUp, SolverSettings{});
  EXPECT_EQ(c.feature, TriangleFeature::NONE);
  EXPECT_EQ(c.wall.status, ContactStatus::NO_CONTACT);
  EXPECT_EQ(c.wall.overlap, 0.0);
}

TEST(Mesh, TiltedSpheroidOverTheFaceHasThePlaneContact) {
  const Shape s = makeShape(0.2, 0.2, 0.4, 2, 2);
  const Pose pose = withQuadric(s, poseFromAxisAngle({0.5, 0.6, 0.3}, {1, 1, 0}, 0.6));
  const TriangleContact c = contactWithTriangle(s, pose, kTriangle, kUp, SolverSettings{});
  const WallContact plane = contactWithPlane(s, pose, kTriangle[0], kUp, SolverSettings{});
  ASSERT_EQ(c.feature, TriangleFeature::FACE);
  EXPECT_EQ(c.wall.overlap, plane.overlap);
  EXPECT_GT(c.wall.overlap, 0.0);
}

TEST(Mesh, BlockyParticleOverAnEdgeIsPushedAwayFromTheEdgeLine) {
  // A rounded cube astride the x edge: the contact plane holds the edge (its normal is normal to it), and
  // the overlap is the cube's reach beyond that plane, checked against dense surface sampling.
  const Shape cube = makeShape(0.3, 0.3, 0.3, 6, 6);
  const Pose pose = poseFromAxisAngle({1.0, -0.2, 0.22}, {1, 0.2, 0.4}, 0.5);
  const TriangleContact c = contactWithTriangle(cube, pose, kTriangle, kUp, SolverSettings{});
  ASSERT_EQ(c.feature, TriangleFeature::EDGE);
  EXPECT_NEAR(c.wall.normal.x, 0.0, 1e-12);
  double reach = -1e300;  // largest (X - edge point) . normal over the surface
  const int n = 300;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = kPi * i / n, ph = kPi * j / n;
      const Vec3 dir{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
      const Vec3 X = toWorld(pose, (1.0 / evaluateGaugeBody(cube, dir, false).value) * dir);
      reach = std::max(reach, dot(X - c.wall.particlePoint, c.wall.normal));
    }
  EXPECT_NEAR(reach, 0.0, 2e-4);  // the deepest point is the support point: nothing reaches beyond it
  const Vec3 foot = c.wall.particlePoint - c.wall.overlap * c.wall.normal;  // on the contact plane
  EXPECT_NEAR(dot(foot - kTriangle[0], c.wall.normal), 0.0, 1e-12);  // which holds the edge line y = z = 0
  EXPECT_GT(c.wall.overlap, 0.0);
}

TEST(Mesh, FaceContactGoesOnAcrossAnInactiveEdge) {
  // The sphere of the edge test with that edge shared by a coplanar or concave neighbour (inactive): the
  // contact is the face's, R - height below the plane, not the edge's.
  const double R = 0.5;
  const Shape sphere = makeShape(R, R, R, 2, 2);
  TriangleFeatures active;
  active.edge[0] = false;
  const TriangleContact c = contactWithTriangle(sphere, withQuadric(sphere, unrotated({1.0, -0.3, 0.2})), kTriangle, kUp,
                                                SolverSettings{}, active);
  ASSERT_EQ(c.feature, TriangleFeature::FACE);
  EXPECT_NEAR(c.wall.overlap, R - 0.2, 1e-14);
  EXPECT_NEAR(norm(c.wall.normal + kUp), 0.0, 1e-15);
}

TEST(Mesh, ShallowContactStraddlingAnEdgeIsTheFaces) {
  // 1e-4 below the plane (less than 1e-3 of a), the centre beyond the x edge by 0.005: the edge cuts into the
  // sphere, and the contact is the face's, as LIGGGHTS's own detection has it (a crease of a fine shell).
  const double R = 0.5;
  const Shape sphere = makeShape(R, R, R, 2, 2);
  const TriangleContact c =
      contactWithTriangle(sphere, withQuadric(sphere, unrotated({1.0, -0.005, R - 1e-4})), kTriangle, kUp, SolverSettings{});
  ASSERT_EQ(c.feature, TriangleFeature::FACE);
  EXPECT_NEAR(c.wall.overlap, 1e-4, 1e-14);
}
