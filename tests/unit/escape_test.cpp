// The local-minimum escape: the stall watch's timing, no stall while the agent gets somewhere,
// the boundary walk's direction, the exit, and the trap it is for.
#include "cohort/avoidance/escape.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

struct Fixture {
  ControlProfile profile;
  AgentParams self;
  std::vector<SensedObstacle> wall{{0, 0.5, {-1, 0, 0}, 0.0}};  // a wall ahead in +x
  Fixture() {
    profile.dt = 0.1;
    profile.apf.escape = true;
    profile.apf.stall_speed = 0.05;
    profile.apf.stall_time = 1.0;
    profile.apf.stall_pull = 0.5;
    profile.apf.escape_gain = 1.0;
    profile.radius = 0.2;
    self.profile = &profile;
  }
  Observation at(Vec3 p, Vec3 v = {}) const {
    Observation obs;
    obs.position = p;
    obs.velocity = v;
    obs.obstacles = wall;
    return obs;
  }
};

TEST(Escape, StallIsDetectedAfterStallTimeAndWalksAlongTheWall) {
  Fixture f;
  const Vec3 pull{3, 0, 0}, repulsion{-3, 0, 0};  // they cancel in front of the wall
  AgentMemory memory, next;
  int steps = 0;
  Vec3 term;
  for (; steps < 100; ++steps) {
    next = memory;
    term = escape_term(f.self, f.at({0, 0, 0}), pull, repulsion, memory, next);
    memory = next;
    if (memory.stall < 0.0F) break;
    EXPECT_EQ(term, Vec3{}) << "step " << steps;
  }
  // The window is stall_time / dt = 10 steps long: the escape starts on the tenth.
  EXPECT_EQ(steps, 9);
  EXPECT_FLOAT_EQ(memory.stall_pull, 3.0F);
  // The pull is replaced by |pull| (z x n - n) with n = -x: the command along +y... less the pull.
  const Vec3 command = pull + term;
  EXPECT_NEAR(command.x, 3.0, 1e-12);   // towards the wall (-n), held off by the repulsion
  EXPECT_NEAR(command.y, -3.0, 1e-12);  // z x (-x) = -y
  // It keeps walking while the pull has not shrunk, and stops once it has and points away.
  next = memory;
  EXPECT_NE(escape_term(f.self, f.at({0, -1, 0}), pull, repulsion, memory, next), Vec3{});
  EXPECT_LT(next.stall, 0.0F);
  next = memory;
  f.wall = {{0, 0.5, {0, 1, 0}, 0.0}};  // now beside a wall whose normal is +y
  EXPECT_EQ(escape_term(f.self, f.at({0, -1, 0}), Vec3{2, 0, 0}, Vec3{0, 0.1, 0}, memory, next),
            Vec3{});
  EXPECT_EQ(next.stall, 0.0F);
}

TEST(Escape, AnAgentThatGetsSomewhereIsNotStalled) {
  Fixture f;
  const Vec3 pull{3, 0, 0}, repulsion{-2.5, 0, 0};
  AgentMemory memory, next;
  for (int k = 0; k < 100; ++k) {
    next = memory;
    // 1 cm a step at dt 0.1 s: 0.1 m/s, twice the stall speed.
    const Vec3 term =
        escape_term(f.self, f.at({0.01 * k, 0, 0}, {0.1, 0, 0}), pull, repulsion, memory, next);
    EXPECT_EQ(term, Vec3{});
    memory = next;
    ASSERT_GE(memory.stall, 0.0F);
  }
}

TEST(Escape, ChatteringInPlaceCountsAsAStall) {
  // A stiff field at a coarse dt: the agent jumps back and forth but gets nowhere.
  Fixture f;
  AgentMemory memory, next;
  bool escaped = false;
  for (int k = 0; k < 30 && !escaped; ++k) {
    next = memory;
    const Vec3 p{k % 2 == 0 ? 0.0 : 0.06, 0, 0};
    const Vec3 v{k % 2 == 0 ? -0.6 : 0.6, 0, 0};  // the step that got it there
    escape_term(f.self, f.at(p, v), Vec3{3, 0, 0}, Vec3{-3.5, 0, 0}, memory, next);
    memory = next;
    escaped = memory.stall < 0.0F;
  }
  EXPECT_TRUE(escaped);
}

TEST(Escape, ThePlainFieldIsTrappedAndTheEscapeGetsThrough) {
  ScenarioSpec spec = load_scenario("concave_trap");
  spec.apf.escape = false;
  const Model trapped = compile(spec);
  Simulation plain(trapped);
  plain.run();
  EXPECT_FALSE(plain.goals_reached());
  EXPECT_LT(plain.state().position[0].x, 5.0);  // still in the cup
  spec.apf.escape = true;
  const Model freed = compile(spec);
  Simulation escaping(freed);
  escaping.run();
  EXPECT_TRUE(escaping.goals_reached());
  EXPECT_TRUE(escaping.record().safety.obstacle_violations.empty());
}

}  // namespace
}  // namespace cohort
