// Conformance of the per-agent decision (28): every control law gives zero command at zero error,
// never exceeds u_max, does not depend on the order of its inputs, and avoids what it senses.
#include "cohort/agent.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "test_messages.hpp"

namespace cohort {
namespace {

// The gains every test agent points at; params() resets them to the tests' base values.
ControlProfile& profile() {
  static ControlProfile kProfile;
  return kProfile;
}

AgentParams params(ControlLaw law) {
  profile() = ControlProfile{};
  AgentParams p;
  p.profile = &profile();
  p.index = 0;
  p.role = law == ControlLaw::kContainment ? Role::kFollower : Role::kLeader;
  p.control = law;
  profile().u_max = 1.5;
  p.planar = false;
  profile().gains.k_f = 2;
  profile().gains.k_c = 2;
  profile().gains.gamma = 0.3;
  profile().gains.mu = 0.3;
  return p;
}

using test::msg;

Decision run(const AgentParams& p, const Vec3& at, std::span<const Message> inbox,
             std::span<const SensedObstacle> obstacles = {},
             std::span<const SensedAgent> agents = {}) {
  Observation obs;
  obs.position = at;
  obs.inbox = inbox;
  obs.obstacles = obstacles;
  obs.agents = agents;
  return decide(p, initial_memory(p), obs);
}

TEST(Decide, ZeroErrorGivesZeroCommandForEveryLaw) {
  AgentParams f = params(ControlLaw::kFormation);
  f.offset = {1, -2, 0.5};
  const Message ref[] = {msg(1, Role::kTarget, ControlLaw::kPath, {4, 4, 1})};
  EXPECT_EQ(run(f, Vec3{4, 4, 1} + f.offset, ref).u, (Vec3{0, 0, 0}));

  const AgentParams c = params(ControlLaw::kContainment);
  const Message leaders[] = {msg(1, Role::kLeader, ControlLaw::kNone, {0, 0, 0}),
                             msg(2, Role::kLeader, ControlLaw::kNone, {2, 0, 0})};
  EXPECT_EQ(run(c, {1, 0, 0}, leaders).u, (Vec3{0, 0, 0}));

  AgentParams g = params(ControlLaw::kGoal);
  const Vec3 goal{3, 3, 3};
  g.goal = &goal;
  EXPECT_EQ(run(g, {3, 3, 3}, {}).u, (Vec3{0, 0, 0}));

  EXPECT_EQ(run(params(ControlLaw::kNone), {1, 2, 3}, leaders).u, (Vec3{0, 0, 0}));
}

TEST(Decide, CommandNeverExceedsUmax) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-20, 20);
  for (ControlLaw law : {ControlLaw::kFormation, ControlLaw::kContainment, ControlLaw::kGoal}) {
    AgentParams p = params(law);
    const Vec3 goal{x(rng), x(rng), x(rng)};
    p.goal = &goal;
    for (int k = 0; k < 200; ++k) {
      const Message inbox[] = {
          msg(1, Role::kLeader, ControlLaw::kPath, {x(rng), x(rng), x(rng)}),
          msg(2, Role::kFollower, ControlLaw::kFormation, {x(rng), x(rng), x(rng)}, {1, 1, 0})};
      const SensedObstacle obstacle[] = {{0, 0.01 * k - 0.5, {0, 0, 1}}};
      const Vec3 at{x(rng), x(rng), x(rng)};
      const SensedAgent near[] = {{3, at + Vec3{0.3, 0, 0}, 0.2}};
      EXPECT_LE(norm(run(p, at, inbox, obstacle, near).u), p.u_max() * (1 + 1e-12));
    }
  }
}

TEST(Decide, InboxOrderDoesNotChangeTheCommand) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-5, 5);
  for (ControlLaw law : {ControlLaw::kFormation, ControlLaw::kContainment}) {
    AgentParams p = params(law);
    profile().u_max = 1e9;  // look at the law itself, not the saturation
    std::vector<Message> inbox;
    for (int j = 1; j <= 6; ++j) {
      inbox.push_back(msg(j, j % 2 ? Role::kLeader : Role::kFollower,
                          j % 3 ? ControlLaw::kFormation : ControlLaw::kPath,
                          {x(rng), x(rng), x(rng)}, {x(rng), x(rng), 0}));
    }
    const Vec3 at{x(rng), x(rng), x(rng)};
    const Vec3 u0 = run(p, at, inbox).u;
    for (int k = 0; k < 20; ++k) {
      std::shuffle(inbox.begin(), inbox.end(), rng);
      const Vec3 u = run(p, at, inbox).u;
      EXPECT_NEAR(u.x, u0.x, 1e-12);
      EXPECT_NEAR(u.y, u0.y, 1e-12);
      EXPECT_NEAR(u.z, u0.z, 1e-12);
    }
  }
}

TEST(Decide, RepelledByWhatItSensesOnly) {
  AgentParams p = params(ControlLaw::kGoal);
  const Vec3 goal{10, 0, 0};
  p.goal = &goal;
  profile().radius = 0.2;
  profile().apf.d_safe = 0.1;
  profile().apf.d_max = 1.0;
  profile().apf.k_rep = 0.5;
  // An obstacle surface 0.6 ahead: effective distance 0.3, pushes back along -x.
  const SensedObstacle ahead[] = {{0, 0.6, {-1, 0, 0}}};
  const Decision with = run(p, {0, 0, 0}, {}, ahead);
  const Decision without = run(p, {0, 0, 0}, {});
  EXPECT_LT(with.avoidance.x, 0.0);
  EXPECT_LT(with.u.x, without.u.x);
  EXPECT_EQ(without.avoidance, (Vec3{0, 0, 0}));
  // Two agents at the same point are pushed apart in opposite directions, finitely.
  const SensedAgent same[] = {{5, {0, 0, 0}, 0.2}};
  AgentParams q = params(ControlLaw::kNone);
  q.control = ControlLaw::kContainment;
  const Decision a = run(q, {0, 0, 0}, {}, {}, same);
  EXPECT_TRUE(is_finite(a.u));
  EXPECT_EQ(a.apf_clamped, 1);
  EXPECT_LT(a.avoidance.x, 0.0);  // index 0 < 5 goes to -x; agent 5 would go to +x
}

TEST(Decide, PathAgentLandsOnItsPath) {
  AgentParams p = params(ControlLaw::kPath);
  PathSpec motion;
  motion.type = PathType::kVelocity;
  motion.velocity = {0.5, 0.25, 0};
  p.motion = &motion;
  p.origin = {1, 1, 0};
  profile().dt = 0.1;
  Observation obs;
  obs.t = 2.0;
  obs.position = {2, 1.5, 0};  // exactly on the path at t = 2
  const Decision d = decide(p, initial_memory(p), obs);
  EXPECT_NEAR(d.u.x, 0.5, 1e-12);
  EXPECT_NEAR(d.u.y, 0.25, 1e-12);
}

TEST(Decide, AdaptiveGainGrowsWithErrorAndStaysBounded) {
  AgentParams p = params(ControlLaw::kFormation);
  profile().gains.adaptive = true;
  profile().gains.adaptation_rate = 10;
  profile().gains.k_max = 3;
  profile().dt = 0.1;
  const Message ref[] = {msg(1, Role::kTarget, ControlLaw::kPath, {0, 0, 0})};
  Observation obs;
  obs.position = {1, 0, 0};
  obs.inbox = ref;
  AgentMemory mem = initial_memory(p);
  const Decision first = decide(p, mem, obs);
  EXPECT_DOUBLE_EQ(first.memory.k_f, 2 + 10 * 1.0 * 0.1);  // k' = rate |xi|^2
  for (int k = 0; k < 10; ++k) mem = decide(p, mem, obs).memory;
  EXPECT_DOUBLE_EQ(mem.k_f, 3.0);
}

}  // namespace
}  // namespace cohort
