// Hertz normal force and damping (Wang & Ji eqs. 4-5) and parameter validation.
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace sqtest;

TEST(Hertz, ElasticForceMatchesTheAnalyticFormula) {
  const double Estar = effectiveYoungsModulus(1e9, 0.3, 2e9, 0.25);
  EXPECT_NEAR(Estar, 1.0 / ((1 - 0.09) / 1e9 + (1 - 0.0625) / 2e9), 1e-6);
  // Wang & Ji: E* = E / (2 (1 - nu^2)) for equal materials.
  EXPECT_NEAR(effectiveYoungsModulus(1e9, 0.3, 1e9, 0.3), 1e9 / (2 * (1 - 0.09)), 1e-6);
  const double Rstar = effectiveRadius(2e-3, 1e-3);
  EXPECT_NEAR(Rstar, 2e-3 / 3, 1e-18);
  const double delta = 1e-5;
  EXPECT_NEAR(hertzElasticForce(Estar, Rstar, delta), 4.0 / 3.0 * Estar * std::sqrt(Rstar) * std::pow(delta, 1.5), 1e-12);
  EXPECT_EQ(hertzElasticForce(Estar, Rstar, 0.0), 0.0);
  EXPECT_EQ(hertzElasticForce(Estar, Rstar, -1e-6), 0.0);
}

TEST(Hertz, DampingIsCnTimesCriticalDampingOfTheTangentStiffness) {
  const double Estar = 5e8, Rstar = 1e-3, mstar = effectiveMass(4e-5, 4e-5), delta = 2e-6, vn = -0.3;
  EXPECT_NEAR(mstar, 2e-5, 1e-20);
  // Tangent stiffness by finite differences, critical damping 2 sqrt(m k).
  const double h = 1e-12;
  const double k = (hertzElasticForce(Estar, Rstar, delta + h) - hertzElasticForce(Estar, Rstar, delta - h)) / (2 * h);
  const double critical = 2.0 * std::sqrt(mstar * k);
  for (double Cn : {0.0, 0.05, 0.5, 1.0})
    EXPECT_NEAR(hertzDampingForce(Cn, mstar, Estar, Rstar, delta, vn), -Cn * critical * vn, 1e-6 * critical * std::fabs(vn));
  // Approaching (vn < 0) adds to the repulsion, separating subtracts; linear in vn, sqrt in m*, delta^(1/4).
  const double base = hertzDampingForce(0.1, mstar, Estar, Rstar, delta, vn);
  EXPECT_GT(base, 0.0);
  EXPECT_NEAR(hertzDampingForce(0.1, mstar, Estar, Rstar, delta, -vn), -base, 1e-15);
  EXPECT_NEAR(hertzDampingForce(0.1, mstar, Estar, Rstar, delta, 2 * vn), 2 * base, 1e-12);
  EXPECT_NEAR(hertzDampingForce(0.1, 4 * mstar, Estar, Rstar, delta, vn), 2 * base, 1e-12);
  EXPECT_NEAR(hertzDampingForce(0.1, mstar, Estar, Rstar, 16 * delta, vn), 2 * base, 1e-12);
  EXPECT_EQ(hertzDampingForce(0.1, mstar, Estar, Rstar, 0.0, vn), 0.0);
}

TEST(Hertz, RadiusWeightIsTheRatioOfThePotentialsPartialDerivatives) {
  // U = 8/15 E* sqrt(R*) delta^2.5; w = (dU/dR*) / (dU/ddelta), both by central differences, to 1e-7 relative
  const double Estar = 5e8;
  const auto U = [&](double R, double d) { return 8.0 / 15.0 * Estar * std::sqrt(R) * std::pow(d, 2.5); };
  for (double Rstar : {1e-4, 1e-3, 2e-2})
    for (double delta : {1e-8, 3e-6, 1e-4}) {
      const double hR = 1e-6 * Rstar, hd = 1e-6 * delta;
      const double dUdR = (U(Rstar + hR, delta) - U(Rstar - hR, delta)) / (2 * hR);
      const double dUdd = (U(Rstar, delta + hd) - U(Rstar, delta - hd)) / (2 * hd);
      EXPECT_NEAR(hertzRadiusWeight(delta, Rstar), dUdR / dUdd, 1e-7 * dUdR / dUdd) << Rstar << " " << delta;
      // and dU/ddelta is the elastic force
      EXPECT_NEAR(dUdd, hertzElasticForce(Estar, Rstar, delta), 1e-7 * dUdd);
    }
}

TEST(Hertz, ParameterValidationNamesTheBadValue) {
  EXPECT_EQ(validateYoungsModulus(1e9), "");
  EXPECT_EQ(validatePoissonsRatio(0.5), "");
  EXPECT_EQ(validatePoissonsRatio(-0.99), "");
  EXPECT_EQ(validateNormalDamping(0.0), "");
  EXPECT_EQ(validateNormalDamping(1.0), "");
  EXPECT_EQ(validateYoungsModulus(-2.0), "Young's modulus E (youngsModulus) must be finite and > 0 (got -2)");
  EXPECT_NE(validateYoungsModulus(0.0).find("(got 0)"), std::string::npos);
  EXPECT_NE(validateYoungsModulus(std::nan("")).find("(got nan)"), std::string::npos);
  EXPECT_NE(validateYoungsModulus(HUGE_VAL).find("(got inf)"), std::string::npos);
  EXPECT_EQ(validatePoissonsRatio(0.6), "Poisson ratio nu (poissonsRatio) must be in (-1, 0.5] (got 0.6)");
  EXPECT_NE(validatePoissonsRatio(-1.0).find("(got -1)"), std::string::npos);
  EXPECT_EQ(validateNormalDamping(1.5),
            "normal damping coefficient C_n (coefficientNormalDamping) must be in [0, 1] (got 1.5)");
  EXPECT_NE(validateNormalDamping(-0.1).find("(got -0.1)"), std::string::npos);
  EXPECT_NE(validateCurvatureCapFactor(0.0).find("curvature cap factor"), std::string::npos);
  EXPECT_EQ(validateCurvatureCapFactor(10.0), "");
}

TEST(ShapeValidation, MessagesNameTheBadValue) {
  EXPECT_EQ(validateShape(1, 2, 3, 2, 10), "");
  EXPECT_EQ(validateShape(1e-150, 1, 1e150, 2, 2), "");
  EXPECT_NE(validateShape(1, -2, 3, 2, 2).find("b=-2"), std::string::npos);
  EXPECT_NE(validateShape(1, 2, 3, 1.5, 2).find("n1 (blockiness[0])"), std::string::npos);
  EXPECT_NE(validateShape(1, 2, 3, 2, 12).find("n2 (blockiness[1])"), std::string::npos);
  EXPECT_NE(validateShape(1, 2, 3, std::nan(""), 2).find("(got nan)"), std::string::npos);
  // a^2 (and 1/a^2) of the ellipsoid quadric would overflow (underflow)
  EXPECT_NE(validateShape(1e151, 1, 1, 2, 2).find("must be in [1e-150, 1e150] (got a=1e+151"), std::string::npos);
  EXPECT_NE(validateShape(1, 1, 1e-151, 2, 2).find("c=1e-151)"), std::string::npos);
  EXPECT_NE(validateShape(1, 1, HUGE_VAL, 2, 2).find("c=inf)"), std::string::npos);
  // each semi-axis usable, their product (the volume) not
  EXPECT_NE(validateShape(1e120, 1e120, 1e120, 2, 2).find("superquadric volume must be finite and > 0 (got inf"),
            std::string::npos);
  EXPECT_NE(validateShape(1e-120, 1e-120, 1e-120, 2, 2).find("superquadric volume must be finite and > 0 (got 0"),
            std::string::npos);
}
