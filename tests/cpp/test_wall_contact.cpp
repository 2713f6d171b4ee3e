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
