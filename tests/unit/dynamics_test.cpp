// The dynamics behind the controller output, and the prescribed paths (18).
#include "cohort/dynamics/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cohort/control/path.hpp"

namespace cohort {
namespace {

TEST(SingleIntegrator, MovesByUAndSaturatesAtUmax) {
  DynamicsSpec d;
  const BodyState b = integrate(d, 1.0, false, {{1, 2, 3}, {}, 0}, {0.3, 0.4, 0}, 0.1);
  EXPECT_DOUBLE_EQ(b.position.x, 1.03);
  EXPECT_DOUBLE_EQ(b.position.y, 2.04);
  const BodyState fast = integrate(d, 1.0, false, {{0, 0, 0}, {}, 0}, {3, 4, 0}, 1.0);
  EXPECT_NEAR(norm(fast.velocity), 1.0, 1e-15);  // (1): |u| <= u_max
  EXPECT_NEAR(fast.position.x, 0.6, 1e-15);
}

TEST(SingleIntegrator, PlanarKeepsZ) {
  DynamicsSpec d;
  const BodyState b = integrate(d, 5.0, true, {{0, 0, 1.5}, {}, 0}, {1, 1, 1}, 0.1);
  EXPECT_DOUBLE_EQ(b.position.z, 1.5);
  EXPECT_DOUBLE_EQ(b.velocity.z, 0.0);
}

TEST(DoubleIntegrator, ConvergesToTheCommandedVelocityWithinAccelBound) {
  DynamicsSpec d;
  d.type = DynamicsType::kDoubleIntegrator;
  d.accel_max = 2.0;
  d.velocity_gain = 5.0;
  BodyState b;
  const double dt = 0.01;
  double max_accel = 0;
  for (int k = 0; k < 500; ++k) {
    const BodyState next = integrate(d, 3.0, false, b, {1, 0, 0}, dt);
    max_accel = std::max(max_accel, norm(next.velocity - b.velocity) / dt);
    b = next;
  }
  EXPECT_NEAR(b.velocity.x, 1.0, 1e-6);
  EXPECT_LE(max_accel, 2.0 + 1e-9);
}

TEST(Unicycle, ControlledPointFollowsUToFirstOrder) {
  // Feedback linearisation: the point ahead of the axle moves by u dt up to O(dt^2).
  DynamicsSpec d;
  d.type = DynamicsType::kUnicycle;
  d.lookahead = 0.2;
  d.omega_max = 100;
  const BodyState start{{1, 1, 0}, {}, 0.7};
  const Vec3 u{0.2, -0.3, 0};
  for (double dt : {1e-2, 1e-3}) {
    const BodyState b = integrate(d, 10.0, true, start, u, dt);
    EXPECT_NEAR(b.position.x - start.position.x, u.x * dt, 5 * dt * dt);
    EXPECT_NEAR(b.position.y - start.position.y, u.y * dt, 5 * dt * dt);
  }
}

TEST(Unicycle, ReachesAGoalBehindIt) {
  // A robot facing +x drives to a point behind it, turning around on the way.
  DynamicsSpec d;
  d.type = DynamicsType::kUnicycle;
  BodyState b{{0, 0, 0}, {}, 0.0};
  const Vec3 goal{-2, 1, 0};
  for (int k = 0; k < 3000; ++k) b = integrate(d, 1.0, true, b, (goal - b.position) * 1.0, 0.01);
  EXPECT_LT(norm(b.position - goal), 1e-3);
}

TEST(Path, SinusoidMatchesEquation18) {
  PathSpec p;
  p.type = PathType::kSinusoid;
  p.speed = 0.5;
  p.amplitude = 2;
  p.frequency = 0.1;
  const Vec3 at = path_position(p, {1, 2, 0}, 2.5);
  EXPECT_DOUBLE_EQ(at.x, 1 + 0.5 * 2.5);
  EXPECT_DOUBLE_EQ(at.y, 2 + 2 * std::sin(2 * std::numbers::pi * 0.1 * 2.5));
  EXPECT_NEAR(path_max_speed(p), std::hypot(0.5, 2 * std::numbers::pi * 0.1 * 2), 1e-15);
}

TEST(Path, WaypointsAtConstantSpeedAndLoop) {
  PathSpec p;
  p.type = PathType::kWaypoints;
  p.speed = 1.0;
  p.waypoints = {{3, 0, 0}, {3, 4, 0}};
  EXPECT_EQ(path_position(p, {0, 0, 0}, 1.5), (Vec3{1.5, 0, 0}));
  EXPECT_EQ(path_position(p, {0, 0, 0}, 5.0), (Vec3{3, 2, 0}));
  EXPECT_EQ(path_position(p, {0, 0, 0}, 50.0), (Vec3{3, 4, 0}));  // stops at the last
  p.loop = true;  // closed polygon (3,0) -> (3,4) -> (3,0): perimeter 8 after a lead-in of 3
  EXPECT_EQ(path_position(p, {0, 0, 0}, 3.0 + 8.0 + 1.0), (Vec3{3, 1, 0}));
  EXPECT_EQ(path_position(p, {0, 0, 0}, 3.0 + 6.0), (Vec3{3, 2, 0}));
}

}  // namespace
}  // namespace cohort
