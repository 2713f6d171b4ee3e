// Adversarial inputs: the kernels return CONTACT / NO_CONTACT with finite data, or FAILED, never NaN.
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <utility>

using namespace sqtest;

namespace {

void expectValid(const PairContact& r) {
  ASSERT_TRUE(r.status == ContactStatus::CONTACT || r.status == ContactStatus::NO_CONTACT ||
              r.status == ContactStatus::FAILED);
  if (r.status == ContactStatus::FAILED) return;
  EXPECT_TRUE(isFinite(r.midway.offsetFromCentreI) && std::isfinite(r.midway.mu));
  if (r.status == ContactStatus::CONTACT) {
    EXPECT_TRUE(allFinite(r));
    EXPECT_GT(r.overlap, 0.0);
    EXPECT_GT(r.effectiveRadius, 0.0);
    EXPECT_NEAR(norm(r.normal), 1.0, 1e-12);
  }
}

}  // namespace

TEST(Robustness, CoincidentCentresFailWithoutNaNAndAreCounted) {
  const Shape s = makeShape(1.0, 0.5, 0.7, 3.0, 2.0);
  Diagnostics diag;
  const PairContact r = solve(s, unrotated({1, 2, 3}), s, poseFromAxisAngle({1, 2, 3}, {0, 0, 1}, 0.5), &diag);
  EXPECT_EQ(r.status, ContactStatus::FAILED);
  EXPECT_EQ(r.overlap, 0.0);
  EXPECT_EQ(diag.failures, 1u);
}

TEST(Robustness, HugeOverlapsGiveValidContacts) {
  const Shape big = makeShape(1.0, 1.0, 1.0, 2, 2), small = makeShape(0.1, 0.2, 0.3, 4, 6);
  Diagnostics diag;
  for (double d : {1e-6, 1e-3, 0.2, 0.9}) {  // small particle's centre deep inside the big one
    const PairContact r = solve(big, unrotated({0, 0, 0}), small, poseFromAxisAngle({d, 0, 0}, {1, 1, 1}, 1.0), &diag);
    expectValid(r);
    EXPECT_EQ(r.status, ContactStatus::CONTACT) << d;
  }
  // Sphere-sphere with 99.9 % overlap is still exact.
  const PairContact r = solve(big, unrotated({0, 0, 0}), big, unrotated({0.002, 0, 0}), &diag);
  ASSERT_EQ(r.status, ContactStatus::CONTACT);
  EXPECT_NEAR(r.overlap, 1.998, 1e-12);
}

TEST(Robustness, FlatBlockinessTenFacesNearlyParallel) {
  const Shape cube = makeShape(1.0, 1.0, 1.0, 10.0, 10.0);
  Diagnostics diag;
  for (double tilt : {0.0, 1e-8, 1e-4, 0.01, 0.2})
    for (double offset : {0.0, 0.3, 0.9}) {
      const PairContact r = solve(cube, unrotated({0, 0, 0}), cube, poseFromAxisAngle({1.98, offset, -0.5 * offset}, {0.3, 1, 0.7}, tilt), &diag);
      expectValid(r);
      EXPECT_NE(r.status, ContactStatus::FAILED) << "tilt " << tilt << " offset " << offset;
    }
}

TEST(Robustness, GarbageWarmStartsGiveTheColdResult) {
  const Shape si = makeShape(0.5, 0.5, 1.5, 2, 2), sj = makeShape(0.4, 0.6, 0.9, 8.0, 3.0);
  const Pose pi = poseFromAxisAngle({0, 0, 0}, {1, 0, 0}, 0.3), pj = poseFromAxisAngle({0.8, 0.3, 0.6}, {0, 1, 0.2}, 0.7);
  const PairContact cold = solve(si, pi, sj, pj);
  ASSERT_EQ(cold.status, ContactStatus::CONTACT);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::pair<Vec3, double> garbage[] = {
      {{1e6, -1e6, 3e7}, 1.0}, {{nan, 0, 0}, 1.0}, {{0, 0, 0}, 1.0},  // at centre i: no gradient
      {{0.8, 0.3, 0.6}, 1.0},                                          // at centre j
      {{0.1, 0.1, 0.1}, -1.0}, {{0.1, 0.1, 0.1}, 0.0}, {{0.1, 0.1, 0.1}, nan}, {{0.1, 0.1, 0.1}, inf},
      {{0.1, 0.1, 0.1}, 1e-12}, {{0.1, 0.1, 0.1}, 1e12}, {{-3.0, 2.0, 1.0}, 1.0}};
  Diagnostics diag;
  for (const auto& [offset, mu] : garbage)
    for (bool touching : {false, true}) {  // touching: the pre-screens are skipped too
      const MidwayPoint warm = warmStartAt(offset, mu, touching);
      const PairContact r = solve(si, pi, sj, pj, &diag, &warm);
      expectValid(r);
      ASSERT_EQ(r.status, ContactStatus::CONTACT);
      EXPECT_NEAR(r.overlap, cold.overlap, 1e-12);
      EXPECT_NEAR(norm(r.normal - cold.normal), 0.0, 1e-10);
    }
  EXPECT_GT(diag.dampedFallbacks, 0u);
  EXPECT_EQ(diag.failures, 0u);
}

TEST(Robustness, EachFallbackStageAloneGivesTheSameContact) {
  // Disable the earlier stages to exercise the line-searched Newton and the bisection on their own.
  const Shape si = makeShape(0.3, 0.3, 1.2, 2, 2), sj = makeShape(0.5, 0.4, 0.2, 6.0, 9.0);
  const Pose pi = poseFromAxisAngle({0, 0, 0}, {1, 2, 3}, 0.8), pj = poseFromAxisAngle({0.5, 0.2, 0.5}, {3, 2, 1}, 1.9);
  const PairContact ref = solve(si, pi, sj, pj);
  ASSERT_EQ(ref.status, ContactStatus::CONTACT);
  SolverSettings dampedOnly, bisectionOnly;
  dampedOnly.maxNewtonIterations = 0;  // stage 1 off
  bisectionOnly.maxNewtonIterations = 0;
  bisectionOnly.maxDampedIterations = 0;
  Diagnostics d1, d2;
  const PairContact r1 = solve(si, pi, sj, pj, &d1, nullptr, dampedOnly);
  const PairContact r2 = solve(si, pi, sj, pj, &d2, nullptr, bisectionOnly);
  EXPECT_EQ(d1.dampedFallbacks, 1u);
  EXPECT_EQ(d1.robustFallbacks, 0u);
  EXPECT_EQ(d2.robustFallbacks, 1u);
  EXPECT_EQ(ref.fallbacks, 0);  // each result carries its own count of the stages it needed
  EXPECT_EQ(r1.fallbacks, 1);
  EXPECT_EQ(r2.fallbacks, 2);
  for (const PairContact& r : {r1, r2}) {
    ASSERT_EQ(r.status, ContactStatus::CONTACT);
    EXPECT_NEAR(r.overlap, ref.overlap, 1e-11);  // each stage stops at residualTolerance (1e-10)
    EXPECT_NEAR(norm(r.normal - ref.normal), 0.0, 1e-10);
  }
  // Bisection without its polishing Newton still lands on the midway point.
  bisectionOnly.maxPolishIterations = 0;
  const PairContact r3 = solve(si, pi, sj, pj, nullptr, nullptr, bisectionOnly);
  ASSERT_EQ(r3.status, ContactStatus::CONTACT);
  EXPECT_NEAR(r3.overlap, ref.overlap, 1e-8);
}

TEST(Robustness, RandomAdversarialPairsNeverProduceNaN) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  Diagnostics diag;
  int contacts = 0;
  for (int k = 0; k < 3000; ++k) {
    auto randomShape = [&] {
      const double a = std::exp(2.5 * u(rng)), b = a * std::exp(1.5 * u(rng)), c = a * std::exp(2.0 * u(rng));
      const double n1 = unit(rng) < 0.3 ? 10.0 : 2.0 + 8.0 * unit(rng), n2 = unit(rng) < 0.3 ? 2.0 : 2.0 + 8.0 * unit(rng);
      return makeShape(a, b, c, n1, n2);
    };
    const Shape si = randomShape(), sj = randomShape();
    const Pose pi = poseFromAxisAngle({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng) + 1e-3}, 4 * u(rng));
    const double reach = 1.2 * (std::max({si.a, si.b, si.c}) + std::max({sj.a, sj.b, sj.c}));
    const Pose pj = poseFromAxisAngle(pi.centre + (reach * std::pow(unit(rng), 2)) * Vec3{u(rng), u(rng), u(rng)},
                                      {u(rng), u(rng), 1.0}, 4 * u(rng));
    const MidwayPoint junk = warmStartAt({1e3 * u(rng), u(rng), 0.0}, std::exp(20 * u(rng)), k % 8 == 0);
    const PairContact r = solve(si, pi, sj, pj, &diag, k % 4 == 0 ? &junk : nullptr);
    expectValid(r);
    if (r.status == ContactStatus::CONTACT) ++contacts;
  }
  std::printf("adversarial: %d contacts of 3000, damped fallbacks %llu, bisection fallbacks %llu, failures %llu\n",
              contacts, (unsigned long long)diag.dampedFallbacks, (unsigned long long)diag.robustFallbacks,
              (unsigned long long)diag.failures);
  EXPECT_GT(contacts, 500);
  EXPECT_LE(diag.failures, 3u);  // reported above; FAILED is a legitimate, force-free outcome
}
