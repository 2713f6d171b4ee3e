// Time-coherent culling (superquadric_midway_culling.h) against the solve it skips: the gaps a
// certificate records are lower bounds of the gap between densely sampled surfaces (an independent
// reference), any motion inside the bound leaves the pair apart, and a pair followed through approach,
// contact and separation is culled only at steps where the unscreened solve finds no contact.
#include "superquadric_midway_culling.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

using namespace sqtest;

namespace {

using Quaternion = std::array<double, 4>;

Quaternion axisAngle(Vec3 axis, double angle) {
  axis = (1.0 / norm(axis)) * axis;
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z};
}
// a * b (the rotation b, then a)
Quaternion multiply(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Pose poseOf(const Vec3& centre, const Quaternion& q) { return makePose(centre, q[0], q[1], q[2], q[3]); }

Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  const Vec3 v{g(rng), g(rng), g(rng)};
  return (1.0 / norm(v)) * v;
}
Quaternion randomOrientation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return axisAngle(randomUnit(rng), u(rng));
}
Shape randomShape(std::mt19937& rng, bool blocky) {
  std::uniform_real_distribution<double> axis(0.2, 0.8), n(2.5, 8.0);
  return makeShape(axis(rng), axis(rng), axis(rng), blocky ? n(rng) : 2.0, blocky ? n(rng) : 2.0);
}

// Surface points from the superquadric's parametric form (LIGGGHTS's exponents: n2 in the xy-plane, n1
// along z), in the world frame.
std::vector<Vec3> sampledSurface(const Shape& s, const Pose& p, int count) {
  auto power = [](double c, double e) { return (c < 0.0 ? -1.0 : 1.0) * std::pow(std::fabs(c), e); };
  std::vector<Vec3> points;
  for (int i = 0; i <= count; ++i) {
    const double eta = -0.5 * kPi + kPi * i / count;
    for (int k = 0; k < 2 * count; ++k) {
      const double omega = kPi * k / count;
      const double r = power(std::cos(eta), 2.0 / s.n1);
      const Vec3 x{s.a * r * power(std::cos(omega), 2.0 / s.n2), s.b * r * power(std::sin(omega), 2.0 / s.n2),
                   s.c * power(std::sin(eta), 2.0 / s.n1)};
      points.push_back(toWorld(p, x));
    }
  }
  return points;
}
// The gap between the sampled surfaces along unit n (i's points below, j's above).
double sampledGap(const std::vector<Vec3>& pointsI, const std::vector<Vec3>& pointsJ, const Vec3& n) {
  double highestI = -1e300, lowestJ = 1e300;
  for (const Vec3& x : pointsI) highestI = std::max(highestI, dot(n, x));
  for (const Vec3& x : pointsJ) lowestJ = std::min(lowestJ, dot(n, x));
  return lowestJ - highestI;
}
// The world direction of box axis `axis` (0-14) of boundingBoxSeparatingAxis, unit, pointing from i to j.
Vec3 boxAxis(const Pose& pi, const Pose& pj, int axis) {
  auto column = [](const Mat3& R, int k) { return Vec3{R.m[0][k], R.m[1][k], R.m[2][k]}; };
  Vec3 n = axis < 3 ? column(pi.rotation, axis)
         : axis < 6 ? column(pj.rotation, axis - 3)
                    : cross(column(pi.rotation, (axis - 6) / 3), column(pj.rotation, (axis - 6) % 3));
  n = (1.0 / norm(n)) * n;
  return dot(n, pj.centre - pi.centre) < 0.0 ? -n : n;
}

// Solved with the pre-screens forced off (a warm start marked touching skips them), as the plain path.
PairContact unscreened(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const PairContact cold = solve(si, pi, sj, pj);
  if (!isUsable(cold.midway)) return cold;
  MidwayPoint forced = cold.midway;
  forced.touching = true;
  return solve(si, pi, sj, pj, nullptr, &forced);
}

}  // namespace

TEST(SeparationCertificate, BoxAndSupportGapsAreLowerBoundsOfTheGapBetweenSampledSurfaces) {
  // The sampled extremes along a direction lie inside the true ones, so the sampled gap exceeds the true
  // gap by the sampling error only (below 1e-3 of a size at 80 x 160 points): the support gap must match
  // it to 2e-3 of a size, the box gap (a looser bound) must not exceed it.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> distance(0.9, 2.2);
  int boxGaps = 0, supportGaps = 0;
  for (int k = 0; k < 400; ++k) {
    const bool blocky = k % 2 == 1;
    const Shape si = randomShape(rng, blocky), sj = randomShape(rng, k % 4 == 1);
    const Pose pi = withQuadric(si, poseOf({0, 0, 0}, randomOrientation(rng)));
    const Pose pj = withQuadric(sj, poseOf(distance(rng) * randomUnit(rng), randomOrientation(rng)));
    const int axis = boundingBoxSeparatingAxis(si, pi, sj, pj);
    const std::vector<Vec3> pointsI = sampledSurface(si, pi, 80), pointsJ = sampledSurface(sj, pj, 80);
    const double boxGap = axis >= 0 ? boundingBoxGap(si, pi, sj, pj, axis) : 0.0;
    if (boxGap > 0.0) {
      ASSERT_GE(sampledGap(pointsI, pointsJ, boxAxis(pi, pj, axis)), boxGap) << "pair " << k << " axis " << axis;
      ++boxGaps;
    }
    const double supportGap = separationGap(si, pi, sj, pj, -1, nullptr);  // along the centre line
    const Vec3 line = (1.0 / norm(pj.centre - pi.centre)) * (pj.centre - pi.centre);
    if (supportGap > 0.0) {
      EXPECT_NEAR(sampledGap(pointsI, pointsJ, line), supportGap, 2e-3 * (si.a + sj.a)) << "pair " << k;
      ++supportGaps;
    }
    EXPECT_EQ(separationGap(si, pi, sj, pj, axis, nullptr), std::max(boxGap, supportGap)) << "the larger bound";
  }
  EXPECT_GT(boxGaps, 40);
  EXPECT_GT(supportGaps, 40);
}

TEST(SeparationCertificate, AnyMotionInsideTheBoundLeavesThePairApart) {
  // Certificates of pre-screened pairs; then j moved towards i along the plane's normal, i and j
  // rotated about random axes, in random shares, so that the bound reaches 95 % of the margin.
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> distance(0.9, 1.8), share(0.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 600; ++k) {
    const Shape si = randomShape(rng, k % 3 == 0), sj = randomShape(rng, k % 5 == 0);
    const Quaternion qi = randomOrientation(rng), qj = randomOrientation(rng);
    const Vec3 ci{0, 0, 0}, cj = distance(rng) * randomUnit(rng);
    const Pose pi = withQuadric(si, poseOf(ci, qi)), pj = withQuadric(sj, poseOf(cj, qj));
    const int verdict = prescreenPair(si, pi, sj, pj, nullptr);
    if (verdict < -1) continue;
    const SeparationCertificate c = issueCertificate(si, pi, qi.data(), sj, pj, qj.data(), verdict, nullptr);
    if (!(c.margin > 0.0)) continue;
    const double budget = 0.95 * c.margin, ei = largestExtent(si), ej = largestExtent(sj);
    const double wT = share(rng), wI = share(rng), wJ = share(rng), total = wT + wI + wJ;
    // a chord 2 sin(theta/2) of wI budget / ei for i, of wJ budget / ej for j (the bound is 4 sin(theta/4) >= it)
    const double angleI = 2.0 * std::asin(std::min(1.0, 0.5 * wI / total * budget / ei));
    const double angleJ = 2.0 * std::asin(std::min(1.0, 0.5 * wJ / total * budget / ej));
    const Quaternion qi2 = multiply(axisAngle(randomUnit(rng), 0.999 * angleI), qi);
    const Quaternion qj2 = multiply(axisAngle(randomUnit(rng), 0.999 * angleJ), qj);
    const Vec3 towards = (-1.0 / norm(cj - ci)) * (cj - ci);
    const Vec3 cj2 = cj + (wT / total * budget * 0.999) * towards;
    const UnitQuaternion ui = unitQuaternion(qi2.data()), uj = unitQuaternion(qj2.data());
    if (!stillSeparated(c, cj2 - ci, ui, uj, ei, ej)) continue;  // the bound 4 sin(theta/4) may exceed the chord
    const PairContact r = unscreened(si, withQuadric(si, poseOf(ci, qi2)), sj, withQuadric(sj, poseOf(cj2, qj2)));
    ASSERT_EQ(r.status, ContactStatus::NO_CONTACT) << "pair " << k << " margin " << c.margin;
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(SeparationCertificate, TheBoundCoversTheMotionAndExpiresWhenItIsUsedUp) {
  const Shape s = makeShape(0.3, 0.3, 0.6, 2, 2);
  const Quaternion q = axisAngle({0, 1, 0}, 0.3);
  const Pose p = poseOf({0, 0, 0}, q), far = poseOf({2.0, 0, 0}, q);
  const SeparationCertificate c = issueCertificate(s, withQuadric(s, p), q.data(), s, withQuadric(s, far), q.data(), -1, nullptr);
  ASSERT_GT(c.margin, 0.5);
  const UnitQuaternion u = unitQuaternion(q.data());
  const double e = largestExtent(s);
  EXPECT_DOUBLE_EQ(e, 0.6);
  EXPECT_TRUE(stillSeparated(c, {2.0 - 0.9 * c.margin, 0, 0}, u, u, e, e));
  EXPECT_FALSE(stillSeparated(c, {2.0 - 1.01 * c.margin, 0, 0}, u, u, e, e));
  // a rotation of i by theta costs 2 |q - q0| e = 4 sin(theta/4) e
  const double theta = 0.2;
  const UnitQuaternion turned = unitQuaternion(multiply(axisAngle({1, 0, 0}, theta), q).data());
  EXPECT_NEAR(motionSince(c, {2.0, 0, 0}, turned, u, e, e), 4.0 * std::sin(0.25 * theta) * e, 1e-14);
  // q and -q are the same rotation
  UnitQuaternion negated = u;
  for (double& v : negated.q) v = -v;
  EXPECT_NEAR(motionSince(c, {2.0, 0, 0}, negated, negated, e, e), 0.0, 1e-15);
  // blocky shapes: bounded by the corner of the box
  EXPECT_DOUBLE_EQ(largestExtent(makeShape(0.3, 0.4, 1.2, 4, 4)), 1.3);
  // no certificate, and one that round-trips through a history
  EXPECT_FALSE(stillSeparated(SeparationCertificate{}, {2.0, 0, 0}, u, u, e, e));
  double stored[CERTIFICATE_VALUES];
  storeCertificate(c, stored);
  const SeparationCertificate back = loadCertificate(stored);
  EXPECT_EQ(back.margin, c.margin);
  EXPECT_EQ(motionSince(back, {1.7, 0.1, 0}, turned, u, e, e), motionSince(c, {1.7, 0.1, 0}, turned, u, e, e));
}

TEST(Culling, AgreesWithTheUnscreenedSolveAtEveryStepOfApproachContactAndSeparation) {
  // Pairs followed over small steps (translation and rotation of both) out, in to contact and out again,
  // as the add-on runs them: a pair apart with a valid certificate is skipped; otherwise the pre-screens
  // and the solve run, and a pre-screened pair gets a new certificate. At every step the outcome must be
  // the unscreened solve's.
  std::mt19937 rng(23);
  int culled = 0, evaluated = 0, contacts = 0;
  for (int k = 0; k < 60; ++k) {
    const Shape si = randomShape(rng, k % 3 == 2), sj = randomShape(rng, k % 4 == 3);
    const Quaternion qi0 = randomOrientation(rng), qj0 = randomOrientation(rng);
    const Vec3 d = randomUnit(rng), spinI = randomUnit(rng), spinJ = randomUnit(rng);
    const Pose start = poseOf({0, 0, 0}, qj0);
    const Vec3 touch = supportPoint(si, poseOf({0, 0, 0}, qi0), d) - (supportPoint(sj, start, -d) - start.centre);
    MidwayPoint carried;
    bool haveCarried = false, apart = false;
    SeparationCertificate certificate;
    for (int step = 0; step <= 400; ++step) {
      const double s = 0.3 - 0.36 * std::sin(kPi * step / 400.0);  // out, in to 6 % of a size, out again
      const Quaternion qi = multiply(axisAngle(spinI, 0.002 * step), qi0), qj = multiply(axisAngle(spinJ, 0.003 * step), qj0);
      const Vec3 ci{0, 0, 0}, cj = touch + s * d;
      const Pose pi = withQuadric(si, poseOf(ci, qi)), pj = withQuadric(sj, poseOf(cj, qj));
      const PairContact plain = unscreened(si, pi, sj, pj);
      if (apart && stillSeparated(certificate, cj - ci, unitQuaternion(qi.data()), unitQuaternion(qj.data()),
                                  largestExtent(si), largestExtent(sj))) {
        ++culled;
        ASSERT_EQ(plain.status, ContactStatus::NO_CONTACT) << "pair " << k << " step " << step;
        continue;
      }
      ++evaluated;
      Diagnostics diag;
      const PairContact screened = solve(si, pi, sj, pj, &diag, haveCarried ? &carried : nullptr);
      ASSERT_EQ(screened.status, plain.status) << "pair " << k << " step " << step;
      contacts += plain.status == ContactStatus::CONTACT;
      apart = screened.status == ContactStatus::NO_CONTACT;
      ASSERT_EQ(screened.prescreened, diag.prescreened > 0) << "pair " << k << " step " << step;
      certificate = certificateFor(si, pi, qi.data(), sj, pj, qj.data(), screened);  // as the add-on
      carried = screened.midway;
      haveCarried = true;
    }
  }
  EXPECT_GT(culled, 5000) << "most steps apart are culled";
  EXPECT_GT(contacts, 2000);
  EXPECT_GT(evaluated, contacts);
}
