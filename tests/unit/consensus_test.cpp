// (7)/(15), (13)/(16), (9)/(14) against hand-computed values.
#include "cohort/control/consensus.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cohort/control/switching.hpp"
#include "test_messages.hpp"

namespace cohort {
namespace {

using test::msg;

TEST(FormationError, MatchesEquation7ByHand) {
  // xi = ((p_i - h_i) - (p_j - h_j)) + ((p_i - h_i) - p_k)
  //    = ((0.5, 2) - (1, 0)) + ((0.5, 2) - (3, 1)) = (-3, 3)
  const Message inbox[] = {
      msg(1, Role::kFollower, ControlLaw::kFormation, {0, 0, 0}, {-1, 0, 0}),
      msg(2, Role::kLeader, ControlLaw::kPath, {3, 1, 0}),
  };
  const Vec3 xi = formation_error({1, 2, 0}, {0.5, 0, 0}, inbox);
  EXPECT_DOUBLE_EQ(xi.x, -3.0);
  EXPECT_DOUBLE_EQ(xi.y, 3.0);
  EXPECT_DOUBLE_EQ(xi.z, 0.0);
}

TEST(FormationError, IgnoresContainmentNeighbours) {
  // (15) sums over leaders and the target only.
  const Message inbox[] = {msg(1, Role::kFollower, ControlLaw::kContainment, {9, 9, 9}),
                           msg(2, Role::kTarget, ControlLaw::kPath, {1, 1, 0})};
  const Vec3 xi = formation_error({3, 1, 0}, {2, 0, 0}, inbox);
  EXPECT_EQ(xi, (Vec3{0, 0, 0}));
}

TEST(FormationControl, MatchesEquation9ByHand) {
  // u = -k_f xi - gamma sgn(xi) with xi = (-3, 3, 0), k_f = 2, gamma = 0.1
  const Vec3 u = consensus_control({-3, 3, 0}, 2.0, 0.1, Switching::kSign, 0.05);
  EXPECT_DOUBLE_EQ(u.x, 6.1);
  EXPECT_DOUBLE_EQ(u.y, -6.1);
  EXPECT_DOUBLE_EQ(u.z, 0.0);  // sgn(0) = 0
}

TEST(ContainmentError, MatchesEquation16ByHand) {
  // zeta = (p - p1) + (p - p2) = (-1, 0) + (0, -2) = (-1, -2); the target is ignored.
  const Message inbox[] = {msg(1, Role::kLeader, ControlLaw::kFormation, {1, 0, 0}),
                           msg(2, Role::kFollower, ControlLaw::kContainment, {0, 2, 0}),
                           msg(3, Role::kTarget, ControlLaw::kPath, {100, 100, 0})};
  const Vec3 zeta = containment_error({0, 0, 0}, inbox);
  EXPECT_EQ(zeta, (Vec3{-1, -2, 0}));
  // (14) with k_c = 1.5, mu = 0.2
  const Vec3 u = consensus_control(zeta, 1.5, 0.2, Switching::kSign, 0.05);
  EXPECT_DOUBLE_EQ(u.x, 1.7);
  EXPECT_DOUBLE_EQ(u.y, 3.2);
}

TEST(ContainmentError, ZeroAtTheCentroidOfThreeLeaders) {
  const Message inbox[] = {msg(1, Role::kLeader, ControlLaw::kNone, {0, 0, 0}),
                           msg(2, Role::kLeader, ControlLaw::kNone, {3, 0, 0}),
                           msg(3, Role::kLeader, ControlLaw::kNone, {0, 3, 0})};
  EXPECT_EQ(containment_error({1, 1, 0}, inbox), (Vec3{0, 0, 0}));
}

TEST(Switching, SignSaturationAndTanh) {
  EXPECT_EQ(sign({-2, 0, 3}), (Vec3{-1, 0, 1}));
  const Vec3 sat = switching_term({0.01, -0.2, 0}, Switching::kSaturation, 0.05);
  EXPECT_DOUBLE_EQ(sat.x, 0.2);
  EXPECT_DOUBLE_EQ(sat.y, -1.0);
  EXPECT_DOUBLE_EQ(sat.z, 0.0);
  const Vec3 th = switching_term({0.05, 0, 0}, Switching::kTanh, 0.05);
  EXPECT_DOUBLE_EQ(th.x, std::tanh(1.0));
}

}  // namespace
}  // namespace cohort
