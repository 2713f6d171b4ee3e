// The gradients of the overlap and of R* against central finite differences of re-solved contacts,
// and the invariances that make forces derived from them conserve momentum and angular momentum.
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <random>

using namespace sqtest;

namespace {

struct OverlapAndRadius { double overlap, radius; };
OverlapAndRadius solved(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  const PairContact r = solve(si, pi, sj, pj);
  EXPECT_EQ(r.status, ContactStatus::CONTACT);
  return {r.overlap, r.effectiveRadius};
}

Pose moved(Pose p, const Vec3& translation, const Vec3& rotationVector) {
  p.centre = p.centre + translation;
  const double angle = norm(rotationVector);
  if (angle > 0.0) p.rotation = poseFromAxisAngle({0, 0, 0}, rotationVector, angle).rotation * p.rotation;
  return p;
}

}  // namespace

TEST(ContactGradient, OverlapAndRadiusGradientsMatchFiniteDifferences) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0), blockiness(2.0, 6.0), aspect(0.5, 2.5);
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    const bool blocky = k % 2 == 1;
    const Shape si = makeShape(0.5, 0.5, 0.5 * aspect(rng), blocky ? blockiness(rng) : 2, blocky ? blockiness(rng) : 2);
    const Shape sj = makeShape(0.4, 0.6, 0.5 * aspect(rng), blocky ? blockiness(rng) : 2, blocky ? blockiness(rng) : 2);
    const Pose pi = poseFromAxisAngle({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 3 * u(rng));
    Pose pj = poseFromAxisAngle({0, 0, 0}, {u(rng), u(rng), u(rng)}, 3 * u(rng));
    const Vec3 dir{u(rng), u(rng), u(rng)};
    const Vec3 d = (1.0 / norm(dir)) * dir;
    const Vec3 supportI = toWorld(pi, supportPointBody(si, transposeTimes(pi.rotation, d)));
    const Vec3 supportJ = toWorld(pj, supportPointBody(sj, transposeTimes(pj.rotation, -d)));
    pj.centre = supportI - supportJ - 0.02 * d;  // a 4 % overlap along d
    const PairContact c = solve(si, pi, sj, pj);
    ASSERT_EQ(c.status, ContactStatus::CONTACT);
    ContactGradient g;
    ASSERT_TRUE(contactGradient(si, pi, sj, pj, c, SolverSettings{}, g));
    const double h = 1e-6;
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 e;
      e[axis] = h;
      const OverlapAndRadius plus[4] = {solved(si, moved(pi, e, {}), sj, pj), solved(si, moved(pi, {}, e), sj, pj),
                                        solved(si, pi, sj, moved(pj, e, {})), solved(si, pi, sj, moved(pj, {}, e))};
      const OverlapAndRadius minus[4] = {solved(si, moved(pi, -e, {}), sj, pj), solved(si, moved(pi, {}, -e), sj, pj),
                                         solved(si, pi, sj, moved(pj, -e, {})), solved(si, pi, sj, moved(pj, {}, -e))};
      for (int q = 0; q < 4; ++q) {
        const RigidGradient* grads[2] = {&g.overlap, &g.effectiveRadius};
        const double analytic[2][4] = {
            {grads[0]->centreI[axis], grads[0]->rotationI[axis], grads[0]->centreJ[axis], grads[0]->rotationJ[axis]},
            {grads[1]->centreI[axis], grads[1]->rotationI[axis], grads[1]->centreJ[axis], grads[1]->rotationJ[axis]}};
        EXPECT_NEAR(analytic[0][q], (plus[q].overlap - minus[q].overlap) / (2 * h), 2e-6)
            << "overlap, pair " << k << " axis " << axis << " q " << q;
        EXPECT_NEAR(analytic[1][q], (plus[q].radius - minus[q].radius) / (2 * h), 1e-4)
            << "R*, pair " << k << " axis " << axis << " q " << q;
      }
    }
    // Invariance under translation and rotation of the whole pair: zero net force and torque.
    for (const RigidGradient* r : {&g.overlap, &g.effectiveRadius}) {
      EXPECT_NEAR(norm(r->centreI + r->centreJ), 0.0, 1e-7);
      EXPECT_NEAR(norm(r->rotationI + r->rotationJ + cross(pi.centre, r->centreI) + cross(pj.centre, r->centreJ)), 0.0, 1e-7);
    }
    // Close to the midway normal (the plain force direction), but not equal to it.
    EXPECT_GT(dot(g.overlap.centreJ, -1.0 * c.normal), 0.95 * norm(g.overlap.centreJ));
    ++checked;
  }
  EXPECT_EQ(checked, 40);
}

TEST(ContactGradient, TwoSpheresGiveTheCentreLineGradient) {
  // delta = a_i + a_j - |c_j - c_i| and R* = a_i a_j / (a_i + a_j): d delta / d c_i = n, no rotation terms.
  const Shape si = makeShape(0.5, 0.5, 0.5, 2, 2), sj = makeShape(0.3, 0.3, 0.3, 2, 2);
  const Pose pi = poseFromAxisAngle({0.1, -0.2, 0.3}, {1, 2, 3}, 0.7);
  const Pose pj = poseFromAxisAngle({0.1 + 0.45, -0.2 + 0.4, 0.3 + 0.3}, {3, 1, 2}, 1.1);
  const PairContact c = solve(si, pi, sj, pj);
  ASSERT_EQ(c.status, ContactStatus::CONTACT);
  ContactGradient g;
  ASSERT_TRUE(contactGradient(si, pi, sj, pj, c, SolverSettings{}, g));
  const Vec3 n = (1.0 / norm(pj.centre - pi.centre)) * (pj.centre - pi.centre);
  EXPECT_NEAR(norm(g.overlap.centreI - n), 0.0, 1e-15);
  EXPECT_NEAR(norm(g.overlap.centreJ + n), 0.0, 1e-15);
  for (const Vec3& zero : {g.overlap.rotationI, g.overlap.rotationJ, g.effectiveRadius.centreI,
                           g.effectiveRadius.rotationI, g.effectiveRadius.centreJ, g.effectiveRadius.rotationJ})
    EXPECT_EQ(norm(zero), 0.0);
}
