// APF (19)-(25): the force is the negative gradient of the potential (checked numerically), the
// singular cases stay finite and are flagged.
#include "cohort/avoidance/apf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cohort {
namespace {

ApfSpec spec() {
  ApfSpec a;
  a.k_rep = 0.3;
  a.d_safe = 0.1;
  a.d_max = 1.5;
  a.d_min = 0.02;
  return a;
}

TEST(Apf, EffectiveDistancesMatchEquations19And23) {
  // sphere of radius 0.5 at distance 2: surface 1.5 away; r_i = 0.2, d_safe = 0.1
  EXPECT_DOUBLE_EQ(obstacle_effective_distance(1.5, 0.2, 0.1), 2.0 - (0.2 + 0.5 + 0.1));
  EXPECT_DOUBLE_EQ(agent_effective_distance(2.0, 0.2, 0.3, 0.1), 2.0 - (0.2 + 0.3 + 0.2));
}

TEST(Apf, PotentialMatchesEquation20) {
  const ApfSpec a = spec();
  EXPECT_DOUBLE_EQ(apf_potential(0.5, a), 0.5 * 0.3 * std::pow(1 / 0.5 - 1 / 1.5, 2));
  EXPECT_DOUBLE_EQ(apf_potential(1.5, a), 0.0);
  EXPECT_DOUBLE_EQ(apf_potential(2.0, a), 0.0);
}

TEST(Apf, ForceIsTheNegativeNumericGradientOfThePotential) {
  // U(p) = apf_potential(d(p)) with d(p) = |p - c| - (r_i + r_o + d_safe), the sphere case.
  const ApfSpec a = spec();
  const Vec3 c{1, -2, 0.5};
  const double r_sum = 0.2 + 0.4 + a.d_safe;
  const auto d_of = [&](const Vec3& p) { return norm(p - c) - r_sum; };
  const auto u_of = [&](const Vec3& p) { return apf_potential(d_of(p), a); };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dir(-1, 1);
  std::uniform_real_distribution<double> dist(a.d_min * 2, a.d_max * 0.98);
  int checked = 0;
  for (int k = 0; k < 500; ++k) {
    Vec3 n{dir(rng), dir(rng), dir(rng)};
    if (norm(n) < 1e-3) continue;
    n = n / norm(n);
    const Vec3 p = c + n * (r_sum + dist(rng));
    const ApfForce f = apf_force(d_of(p), (p - c) / norm(p - c), a);
    const double h = 1e-6;
    const Vec3 grad{(u_of(p + Vec3{h, 0, 0}) - u_of(p - Vec3{h, 0, 0})) / (2 * h),
                    (u_of(p + Vec3{0, h, 0}) - u_of(p - Vec3{0, h, 0})) / (2 * h),
                    (u_of(p + Vec3{0, 0, h}) - u_of(p - Vec3{0, 0, h})) / (2 * h)};
    const double scale = std::max(1.0, norm(f.force));
    EXPECT_NEAR(f.force.x, -grad.x, 1e-5 * scale);
    EXPECT_NEAR(f.force.y, -grad.y, 1e-5 * scale);
    EXPECT_NEAR(f.force.z, -grad.z, 1e-5 * scale);
    EXPECT_FALSE(f.clamped);
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST(Apf, ReportsSquaredBracketIsNotTheGradient) {
  // (22) as printed, k (1/d - 1/dmax)^2 / d^2, differs from -dU/dd: the reason for the fix.
  const ApfSpec a = spec();
  const double d = 0.5;
  const double printed = a.k_rep * std::pow(1 / d - 1 / a.d_max, 2) / (d * d);
  const double ours = norm(apf_force(d, {1, 0, 0}, a).force);
  const double h = 1e-6;
  const double numeric = -(apf_potential(d + h, a) - apf_potential(d - h, a)) / (2 * h);
  EXPECT_NEAR(ours, numeric, 1e-6);
  EXPECT_GT(std::abs(printed - numeric), 0.1);
}

TEST(Apf, ZeroBeyondActivationDistance) {
  const ApfForce f = apf_force(1.5000001, {0, 1, 0}, spec());
  EXPECT_EQ(f.force, (Vec3{0, 0, 0}));
  EXPECT_FALSE(f.clamped);
}

TEST(Apf, SingularAndInsideBufferAreCappedNotInfinite) {
  const ApfSpec a = spec();
  const double cap = norm(apf_force(a.d_min, {0, 0, 1}, a).force);
  for (double d : {a.d_min, a.d_min / 2, 0.0, -0.05, -10.0}) {
    const ApfForce f = apf_force(d, {0, 0, 1}, a);
    EXPECT_TRUE(f.clamped) << d;
    EXPECT_TRUE(is_finite(f.force)) << d;
    EXPECT_DOUBLE_EQ(f.force.z, cap) << d;  // direction kept, magnitude capped
    EXPECT_TRUE(std::isfinite(apf_potential(d, a))) << d;
  }
  // The continued potential keeps -dU/dd equal to the cap below d_min.
  const double h = 1e-6;
  EXPECT_NEAR(-(apf_potential(-0.5 + h, a) - apf_potential(-0.5 - h, a)) / (2 * h), cap, 1e-5);
}

}  // namespace
}  // namespace cohort
