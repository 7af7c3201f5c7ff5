// The simulator: determinism, the containment centroid result of Sim 2, order independence,
// convergence of formation and formation-containment, and the stop condition.
#include "cohort/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"

namespace cohort {
namespace {

Model compile_text(const std::string& text) { return compile(load_scenario_text(text, "t.yaml")); }

bool same_bytes(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

TEST(Simulation, SameScenarioAndSeedGiveTheSameBits) {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    const Model m = compile(load_scenario(b.name));
    Simulation one(m);
    Simulation two(m);
    for (int k = 0; k < 500; ++k) {
      one.step();
      two.step();
    }
    EXPECT_TRUE(same_bytes(one.state().position, two.state().position)) << b.name;
    EXPECT_TRUE(same_bytes(one.state().velocity, two.state().velocity)) << b.name;
  }
}

TEST(Simulation, FollowerHearingThreeLeadersSettlesAtTheirCentroid) {
  // Sim 2: (14) with only leaders as neighbours has its equilibrium at their mean.
  const Model m = compile_text(R"(name: centroid
dt: 0.01
duration: 15
controller: {k_c: 1.0, mu: 0.02}
apf: {enabled: false}
agents:
  - {id: L1, role: leader, control: none, start: [0, 0]}
  - {id: L2, role: leader, control: none, start: [6, 0]}
  - {id: L3, role: leader, control: none, start: [0, 9]}
  - {id: F, role: follower, start: [-5, -5], hears: [L1, L2, L3]}
)");
  Simulation sim(m);
  sim.run();
  const Vec3 p = sim.state().position[3];
  EXPECT_NEAR(p.x, 2.0, 1e-3);
  EXPECT_NEAR(p.y, 3.0, 1e-3);
  const auto contained = measure_containment(m, sim.state(), sim.links());
  ASSERT_EQ(contained.size(), 1u);
  EXPECT_TRUE(contained[0].inside);
  EXPECT_EQ(contained[0].leaders, (std::vector<int>{0, 1, 2}));
  EXPECT_LT(contained[0].centroid_distance, 1e-3);
}

TEST(Simulation, AgentOrderInTheFileDoesNotChangeTrajectories) {
  // Decide-then-commit: listing the agents in another order gives each the same path (up to the
  // rounding of summing its inbox in another order).
  const std::string head = R"(name: order
duration: 8
controller: {k_f: 2, gamma: 0.2, k_c: 2, mu: 0.2}
agents:
)";
  const std::string a[] = {
      "  - {id: T, role: target, start: [0, 0], u_max: 1, motion: {type: velocity, velocity: [0.3, "
      "0.1]}}\n",
      "  - {id: L1, role: leader, start: [3, 3], offset: [1, 1], hears: [T, L2]}\n",
      "  - {id: L2, role: leader, start: [-3, 2], offset: [-1, 1], hears: [L1, T]}\n",
      "  - {id: L3, role: leader, start: [0, -4], offset: [0, -1.5], hears: [L2]}\n",
      "  - {id: F, role: follower, start: [5, -5], hears: [L1, L2, L3]}\n"};
  const Model forward = compile_text(head + a[0] + a[1] + a[2] + a[3] + a[4]);
  const Model backward = compile_text(head + a[4] + a[3] + a[2] + a[1] + a[0]);
  Simulation f(forward);
  Simulation b(backward);
  f.run();
  b.run();
  for (int i = 0; i < 5; ++i) {
    const Vec3 pf = f.state().position[static_cast<std::size_t>(i)];
    const Vec3 pb = b.state().position[static_cast<std::size_t>(4 - i)];
    EXPECT_NEAR(pf.x, pb.x, 1e-9) << i;
    EXPECT_NEAR(pf.y, pb.y, 1e-9) << i;
  }
}

TEST(Simulation, FormationContainmentConvergesAndFollowersStayInside) {
  const Model m = compile(load_scenario("formation_containment_sine"));
  Simulation sim(m);
  double worst_late_error = 0.0;
  int late_outside = 0;
  while (!sim.finished()) {
    sim.step();
    if (sim.state().t > 10.0) {
      worst_late_error = std::max(worst_late_error, sim.metrics().formation_error);
      late_outside += 2 - sim.metrics().followers_inside;
    }
  }
  EXPECT_LT(worst_late_error, 0.2);
  EXPECT_EQ(late_outside, 0);
  EXPECT_EQ(sim.record().safety.collisions.size(), 0u);
}

TEST(Simulation, StopsWhenGoalsAreReached) {
  const Model m = compile_text(R"(name: goal
duration: 100
stop: {goals_reached: true}
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [3, 4], goal_tolerance: 0.05}
)");
  Simulation sim(m);
  sim.run();
  EXPECT_TRUE(sim.goals_reached());
  EXPECT_LT(sim.state().t, 20.0);
  EXPECT_LE(norm(sim.state().position[0] - Vec3{3, 4, 0}), 0.05);
}

TEST(Simulation, NonFiniteStateStopsTheRunWithAMessage) {
  // A gain so large that the explicit step overflows: the run must stop, not write NaN. The
  // loader refuses such values (every number has a finite range), so they are set in the spec.
  ScenarioSpec spec = load_scenario_text(R"(name: blowup
dt: 1
duration: 2000
controller: {mu: 0}
graph: {allow: [hull]}
agents:
  - {id: A, role: leader, control: none, start: [0, 0]}
  - {id: F, role: follower, start: [1e6, 0], hears: [A, G]}
  - {id: G, role: follower, start: [-1, 0], hears: [F]}
)",
                                         "t.yaml");
  spec.controller.k_c = spec.controller.k_max = 1e300;
  spec.agents[1].start = Vec3{1e10, 0.0, 0.0};
  spec.agents[1].u_max = spec.agents[2].u_max = 1e308;
  const Model m = compile(spec);
  Simulation sim(m);
  sim.run();
  EXPECT_TRUE(sim.failed());
  EXPECT_NE(sim.error().find("non-finite"), std::string::npos);
  for (const Vec3& p : sim.state().position) EXPECT_TRUE(is_finite(p));
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// Sign changes of a follower's x-velocity over the last `window` steps of a run.
int velocity_sign_flips(const std::string& switching) {
  const Model m = compile(load_scenario_text(R"(name: chatter
dt: 0.01
duration: 10
controller: {k_c: 1.0, mu: 0.3, switching: )" + switching +
                                                 R"(, boundary_layer: 0.05}
apf: {enabled: false}
agents:
  - {id: L1, role: leader, control: none, start: [0, 0]}
  - {id: L2, role: leader, control: none, start: [4, 0]}
  - {id: F, role: follower, start: [1, 3], hears: [L1, L2]}
)",
                                             "t.yaml"));
  Simulation sim(m);
  int flips = 0;
  double last = 0.0;
  while (!sim.finished()) {
    sim.step();
    const double vx = sim.state().velocity[2].x;
    if (sim.state().t > 8.0 && vx * last < 0.0) ++flips;
    if (vx != 0.0) last = vx;
  }
  return flips;
}

TEST(Switching, SignChattersAndTheBoundaryLayerDoesNot) {
  // The report's sgn term flips every step once the error is inside mu*dt; sat and tanh settle.
  EXPECT_GT(velocity_sign_flips("sign"), 100);
  EXPECT_EQ(velocity_sign_flips("saturation"), 0);
  EXPECT_EQ(velocity_sign_flips("tanh"), 0);
}

TEST(Simulation, UnicycleAndDoubleIntegratorFollowersHoldTheFormation) {
  // Other dynamics behind the same velocity command: the formation still forms.
  for (const char* dynamics : {"unicycle", "double_integrator"}) {
    const Model m = compile(load_scenario_text(std::string(R"(name: dyn
duration: 25
controller: {k_f: 1.5, gamma: 0.3, switching: tanh, boundary_layer: 0.05}
kinds:
  car: {radius: 0.2, u_max: 1.5, dynamics: {type: )") +
                                                   dynamics + R"(}}
agents:
  - {id: L, role: leader, control: path, start: [0, 0], motion: {type: velocity, velocity: [0.2, 0]}}
  - {id: F1, role: follower, kind: car, control: formation, offset: [-1, 1], hears: [L], start: [-3, 2], heading: 1.0}
  - {id: F2, role: follower, kind: car, control: formation, offset: [-1, -1], hears: [F1], start: [-2, -3]}
)",
                                               "t.yaml"));
    Simulation sim(m);
    sim.run();
    EXPECT_LT(sim.metrics().formation_error, 0.1) << dynamics;
    EXPECT_EQ(sim.record().safety.collisions.size(), 0u) << dynamics;
  }
}

TEST(Simulation, MovingObstacleFollowsItsPath) {
  const Model m = compile(load_scenario_text(R"(name: moving
dt: 0.1
duration: 3
agents:
  - {id: A, role: leader, control: none, start: [0, 10]}
obstacles:
  - {id: O, shape: sphere, center: [1, 2, 0], radius: 0.5, motion: {type: velocity, velocity: [1, -1, 0]}}
)",
                                             "t.yaml"));
  Simulation sim(m);
  sim.run();
  EXPECT_NEAR(sim.state().obstacle_center[0].x, 4.0, 1e-12);
  EXPECT_NEAR(sim.state().obstacle_center[0].y, -1.0, 1e-12);
  // (5) measured against where the obstacle is now: |(0,10) - (4,-1)| - 0.5 - 0.2 - 0.1
  EXPECT_NEAR(*sim.metrics().min_obstacle_margin, std::hypot(4.0, 11.0) - 0.8, 1e-9);
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// The run's safety record is a set kept flat: sorted, each pair once, and exactly the pairs a
// brute-force check of (6) and of body overlap finds at some measured moment. Twelve agents with
// no avoidance head for one point, so many pairs break (6) and collide, entering over many steps
// (at 1 and 2 threads, all pairs and the grid).
TEST(Simulation, SafetyRecordHoldsEveryUnsafePairOnceInOrder) {
  std::string text = R"(name: crowd
dt: 0.05
duration: 6
apf: {enabled: false, d_safe: 0.1}
controller: {k_att: 0.6}
kinds:
  robot: {radius: 0.25, u_max: 1.0, sensor_range: 1.0}
agents:
)";
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * 3.141592653589793 * k / 12.0;
    text += "  - {id: A" + std::to_string(k) +
            ", role: leader, kind: robot, control: goal, start: [" +
            std::to_string(4.0 * std::cos(a)) + ", " + std::to_string(4.0 * std::sin(a)) +
            "], goal: [0, 0]}\n";
  }
  const Model m = compile_text(text);
  for (const SimulationOptions options :
       {SimulationOptions{1, NeighbourSearch::kAuto}, SimulationOptions{2, NeighbourSearch::kAuto},
        SimulationOptions{1, NeighbourSearch::kGrid}}) {
    const int threads = options.threads;
    Simulation sim(m, options);
    std::set<std::pair<int, int>> violations, collisions;
    const double d_safe = m.spec.apf.d_safe;
    auto check = [&] {
      const auto& p = sim.state().position;
      for (int i = 0; i < m.agent_count; ++i) {
        for (int j = i + 1; j < m.agent_count; ++j) {
          const double r = m.body_radius[static_cast<std::size_t>(i)] +
                           m.body_radius[static_cast<std::size_t>(j)];
          const double dist = norm(p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]);
          if (dist - (r + 2.0 * d_safe) < 0.0) violations.emplace(i, j);
          if (dist < r) collisions.emplace(i, j);
        }
      }
    };
    check();
    while (!sim.finished()) {
      sim.step();
      check();
    }
    const SafetyRecord& rec = sim.record().safety;
    using Pairs = std::vector<std::pair<int, int>>;
    EXPECT_GT(violations.size(), 20u);  // the test has something to check
    EXPECT_EQ(rec.agent_violations, Pairs(violations.begin(), violations.end()))
        << threads << " threads";
    EXPECT_EQ(rec.collisions, Pairs(collisions.begin(), collisions.end())) << threads << " threads";
  }
}

TEST(Simulation, SmallSceneInboxesHoldTheSendersStateAtT) {
  // A small scene builds each message once a step and copies it into the inboxes: every live
  // in-neighbour's, in ascending order, with the sender's state at t; a failed one is silent,
  // also when it fails between steps (after the messages were built).
  const Model m = compile(load_scenario("rescue_mission"));
  Simulation sim(m);
  for (int k = 0; k < 40; ++k) sim.step();
  const auto check = [&](int failed) {
    std::vector<Message> inbox;
    std::vector<SensedObstacle> obstacles;
    std::vector<SensedAgent> agents;
    for (int i = 0; i < m.agent_count; ++i) {
      const Observation obs = sim.observe_agent(i, inbox, obstacles, agents);
      std::vector<int> expected;
      for (int j : sim.links().in_neighbours(i)) {
        if (j != failed) expected.push_back(j);
      }
      ASSERT_EQ(obs.inbox.size(), expected.size()) << "agent " << i;
      for (std::size_t k = 0; k < expected.size(); ++k) {
        const Message& msg = obs.inbox[k];
        const auto j = static_cast<std::size_t>(expected[k]);
        EXPECT_EQ(msg.sender, expected[k]);
        EXPECT_EQ(msg.stamp, sim.state().t);
        EXPECT_EQ(std::memcmp(&msg.position, &sim.state().position[j], sizeof(Vec3)), 0);
        EXPECT_EQ(std::memcmp(&msg.velocity, &sim.state().velocity[j], sizeof(Vec3)), 0);
        EXPECT_EQ(msg.role, m.agents[j].role);
      }
    }
  };
  check(-1);
  // R1 (index 4) hears and is heard by its swarm; after it fails nobody hears it.
  bool heard = false;
  for (int i = 0; i < m.agent_count; ++i) {
    for (int j : sim.links().in_neighbours(i)) heard = heard || j == 4;
  }
  ASSERT_TRUE(heard);
  sim.fail(4);
  check(4);
}

TEST(Simulation, DecideOntoIsDecideIntoWithoutTheFirstCopy) {
  // The step decides with decide_onto over a next memory that already holds the memory; a
  // caller's decide_into copies it first. Same command, same next memory, for every agent of
  // the mission at a few points of it.
  const Model m = compile(load_scenario("rescue_mission"));
  Simulation sim(m);
  std::vector<Message> inbox;
  std::vector<SensedObstacle> obstacles;
  std::vector<SensedAgent> agents;
  const auto same = [](const Vec3& a, const Vec3& b) {
    return std::memcmp(&a, &b, sizeof(Vec3)) == 0;
  };
  for (int round = 0; round < 4; ++round) {
    for (int k = 0; k < 400; ++k) sim.step();
    for (int i = 0; i < m.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const Observation obs = sim.observe_agent(i, inbox, obstacles, agents);
      const AgentMemory memory = sim.state().memory[ui];
      std::vector<double> table_a(obs.heartbeats.size()), table_b(obs.heartbeats.size());
      AgentMemory into;
      const Command a = decide_into(m.agents[ui], memory, obs, into, table_a);
      AgentMemory onto = memory;
      const Command b = decide_onto(m.agents[ui], memory, obs, onto, table_b);
      EXPECT_TRUE(same(a.u, b.u) && same(a.xi, b.xi) && same(a.zeta, b.zeta) &&
                  same(a.avoidance, b.avoidance))
          << "agent " << i;
      EXPECT_EQ(a.apf_clamped, b.apf_clamped);
      EXPECT_EQ(a.filter, b.filter);
      EXPECT_EQ(std::memcmp(&into, &onto, sizeof(AgentMemory)), 0) << "agent " << i;
      EXPECT_EQ(table_a, table_b);
    }
  }
}

TEST(Simulation, SmallSceneProfileCountsEveryPhase) {
  // A small scene times one step in eight and counts it eight times: after 24 steps every
  // phase has been timed (three sampled steps), and the steps are all counted.
  const Model m = compile(load_scenario("formation_hexagon"));
  Simulation sim(m);
  for (int k = 0; k < 24; ++k) sim.step();
  const StepProfile& p = sim.profile();
  EXPECT_EQ(p.steps, 24);
  EXPECT_GT(p.act, 0.0);
  EXPECT_GT(p.index, 0.0);
  EXPECT_GT(p.decide, 0.0);
  EXPECT_GT(p.measure, 0.0);
}

}  // namespace
}  // namespace cohort
