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

TEST(Hertz, ParameterValidationNamesTheBadValue) {
  EXPECT_EQ(validateHertzParameters(1e9, 0.3, 0.05), "");
  EXPECT_EQ(validateHertzParameters(1e9, 0.5, 1.0), "");
  EXPECT_EQ(validateHertzParameters(1e9, -0.99, 0.0), "");
  const std::string badE = validateHertzParameters(-2.0, 0.3, 0.05);
  EXPECT_NE(badE.find("Young's modulus E"), std::string::npos) << badE;
  EXPECT_NE(badE.find("-2"), std::string::npos) << badE;
  EXPECT_NE(validateHertzParameters(0.0, 0.3, 0.05).find("Young's modulus E"), std::string::npos);
  EXPECT_NE(validateHertzParameters(std::nan(""), 0.3, 0.05).find("Young's modulus E"), std::string::npos);
  const std::string badNu = validateHertzParameters(1e9, 0.6, 0.05);
  EXPECT_NE(badNu.find("Poisson ratio nu"), std::string::npos) << badNu;
  EXPECT_NE(badNu.find("0.6"), std::string::npos) << badNu;
  EXPECT_NE(validateHertzParameters(1e9, -1.0, 0.05).find("Poisson ratio nu"), std::string::npos);
  const std::string badCn = validateHertzParameters(1e9, 0.3, 1.5);
  EXPECT_NE(badCn.find("C_n"), std::string::npos) << badCn;
  EXPECT_NE(badCn.find("1.5"), std::string::npos) << badCn;
  EXPECT_NE(validateHertzParameters(1e9, 0.3, -0.1).find("C_n"), std::string::npos);
  EXPECT_NE(validateCurvatureCapFactor(0.0).find("curvature cap factor"), std::string::npos);
  EXPECT_EQ(validateCurvatureCapFactor(10.0), "");
}

TEST(ShapeValidation, MessagesNameTheBadValue) {
  EXPECT_EQ(validateShape(1, 2, 3, 2, 10), "");
  EXPECT_NE(validateShape(1, -2, 3, 2, 2).find("b=-2"), std::string::npos);
  EXPECT_NE(validateShape(1, 2, 3, 1.5, 2).find("n1 (blockiness[0])"), std::string::npos);
  EXPECT_NE(validateShape(1, 2, 3, 2, 12).find("n2 (blockiness[1])"), std::string::npos);
}
