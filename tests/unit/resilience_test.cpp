// Heartbeats, election, reconfiguration and scaling: each piece by hand, then the detector and the
// election in running simulations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/resilience/formation_group.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

TEST(Heartbeats, AliveMeansHeardOfWithinTheTimeout) {
  const double table[] = {10.0, 9.6, 9.4, 9.5};
  EXPECT_EQ(alive_members(table, 10.0, 0.5), 0b1011u);  // 9.4 is 0.6 s old
}

TEST(Election, LowestLiveMemberLeadsOnlyWhenTheReferenceIsLost) {
  EXPECT_EQ(acting_leader(0b1111, true), 0);
  EXPECT_EQ(acting_leader(0b1110, true), 1);
  EXPECT_EQ(acting_leader(0b1100, true), 2);
  EXPECT_EQ(acting_leader(0b1110, false), 0);  // no election: the lost reference stays
}

FormationGroup hexagon(ResilienceSpec& res) {
  FormationGroup g;
  g.members = {0, 1, 2, 3, 4, 5};
  g.original = {{0, 0, 0},  {-1, 1.7320508, 0},  {-3, 1.7320508, 0},
                {-4, 0, 0}, {-3, -1.7320508, 0}, {-1, -1.7320508, 0}};
  res.reconfigure = true;
  res.formations = {
      {{-4, 0, 0}}, {{-3, 1.7, 0}, {-3, -1.7, 0}}, {{-2, 2, 0}, {-4, 0, 0}, {-2, -2, 0}}};
  g.resilience = &res;
  return g;
}

TEST(Reconfiguration, ThreeLeftTakeTheThreeSlotsByLeastTravel) {
  ResilienceSpec res;
  const FormationGroup g = hexagon(res);
  std::vector<Vec3> slots;
  // The report's example: followers 2 and 4 fail, 1, 3 and 5 remain -> h_sub3.
  ASSERT_TRUE(assign_slots(g, 0b101011, 0, slots));
  EXPECT_EQ(slots[1], (Vec3{-2, 2, 0}));   // upper follower to the upper slot
  EXPECT_EQ(slots[3], (Vec3{-4, 0, 0}));   // the rear one stays at the rear
  EXPECT_EQ(slots[5], (Vec3{-2, -2, 0}));  // lower to lower: no crossing
  EXPECT_EQ(slots[2], (Vec3{0, 0, 0}));    // the failed hold nothing
  // Nobody lost: the configured slots.
  ASSERT_FALSE(assign_slots(g, 0b111111, 0, slots));
  EXPECT_EQ(slots[2], g.original[2]);
  // A new leader (member 1): slots relative to it.
  ASSERT_FALSE(assign_slots(g, 0b111110, 1, slots));
  EXPECT_EQ(slots[2], g.original[2] - g.original[1]);
}

TEST(Scaling, AcrossTheHeadingOnly) {
  // Heading +y: the across direction is -x; a factor 0.5 halves x and keeps y.
  const Vec3 h = scale_across({2, 3, 1}, 0.5, std::numbers::pi / 2);
  EXPECT_NEAR(h.x, 1.0, 1e-12);
  EXPECT_NEAR(h.y, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.z, 1.0);
  const Vec3 offsets[] = {{2, 0, 0}, {1, 1.5, 0}, {-1, -2, 0}};
  EXPECT_DOUBLE_EQ(half_width_across(offsets, 0.0), 2.0);
  EXPECT_NEAR(half_width_across(offsets, std::numbers::pi / 2), 2.0, 1e-12);
}

TEST(Scaling, TheCorridorScenarioShrinksToTheMeasuredFit) {
  // Walls 2.4 m apart: free 1.2 m a side, less radius 0.2, d_safe 0.1 and margin 0.15, over the
  // hexagon's half-width sqrt(3).
  const Model m = compile(load_scenario("scaling_corridor"));
  Simulation sim(m, {1});
  sim.run();
  EXPECT_NEAR(sim.record().min_scale, 0.75 / std::sqrt(3.0), 1e-6);
  EXPECT_EQ(sim.record().scale_events, 1);
  EXPECT_DOUBLE_EQ(sim.metrics().scale, 1.0);  // back to full size after the passage
  EXPECT_EQ(sim.record().safety.collisions.size(), 0u);
}

// A hexagon of followers with the leader; every member hears every other, so whoever fails, the
// live ones stay connected (a partitioned formation elects one leader per part). Faults as given.
std::string ring_scenario(const std::string& faults, bool elect) {
  std::string s = R"(name: ring
dt: 0.02
duration: 30
resilience:
  heartbeat_timeout: 0.4
  reconfigure: true
  elect_leader: )" +
                  std::string(elect ? "true" : "false") + R"(
  formations:
    - [[-4, 0]]
    - [[-3, 1.7], [-3, -1.7]]
    - [[-2, 2], [-4, 0], [-2, -2]]
    - [[-1.4, 1.9], [-3.6, 1.2], [-3.6, -1.2], [-1.4, -1.9]]
    - [[-1, 1.73], [-3, 1.73], [-4, 0], [-3, -1.73], [-1, -1.73]]
agents:
  - {id: L, role: leader, control: path, start: [0, 0], hears: [F1, F2, F3, F4, F5], motion: {type: waypoints, speed: 0.2, waypoints: [[4, 0]]}}
  - {id: F1, role: follower, control: formation, offset: [-1, 1.73], hears: [L, F2, F3, F4, F5], start: [-1, 1.73]}
  - {id: F2, role: follower, control: formation, offset: [-3, 1.73], hears: [L, F1, F3, F4, F5], start: [-3, 1.73]}
  - {id: F3, role: follower, control: formation, offset: [-4, 0], hears: [L, F1, F2, F4, F5], start: [-4, 0]}
  - {id: F4, role: follower, control: formation, offset: [-3, -1.73], hears: [L, F1, F2, F3, F5], start: [-3, -1.73]}
  - {id: F5, role: follower, control: formation, offset: [-1, -1.73], hears: [L, F1, F2, F3, F4], start: [-1, -1.73]}
)";
  if (!faults.empty()) s += "faults:\n" + faults;
  return s;
}

TEST(Heartbeats, SilentAgentDetectedWithinTheTimeoutAndNoLiveOneFlagged) {
  const Model m =
      compile(load_scenario_text(ring_scenario("  - {agent: F3, at: 7.3}\n", false), "t.yaml"));
  Simulation sim(m, {1});
  sim.run();
  const double detected = sim.record().detected_at[3];
  ASSERT_GT(detected, 0.0);
  // Detected once its newest heartbeat anyone holds is older than the timeout: the timeout, plus
  // at most a step of rounding.
  EXPECT_GE(detected - 7.3, 0.4 - 1e-9);
  EXPECT_LE(detected - 7.3, 0.4 + 2 * m.spec.dt + 1e-9);
  EXPECT_EQ(sim.record().false_alarms, 0);
  EXPECT_LT(sim.metrics().formation_error, 0.05);  // the four left re-formed
}

TEST(Heartbeats, NoFaultNoAlarm) {
  const Model m = compile(load_scenario_text(ring_scenario("", true), "t.yaml"));
  Simulation sim(m, {1});
  sim.run();
  EXPECT_EQ(sim.record().false_alarms, 0);
  EXPECT_TRUE(sim.record().reconfigurations.empty());
}

TEST(Election, NeverTwoLeadersOnceSettled) {
  // Random sets of failures, the leader among them: after the views settle, every live member
  // names the same leader and exactly one live member acts as leader.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> when(2.0, 12.0);
  for (int trial = 0; trial < 24; ++trial) {
    std::string faults = "  - {agent: L, at: " + std::to_string(when(rng)) + "}\n";
    double last = 0;
    for (int f = 1; f <= 5; ++f) {
      if (rng() % 3 == 0 && f != 5) {
        const double at = when(rng);
        last = std::max(last, at);
        faults += "  - {agent: F" + std::to_string(f) + ", at: " + std::to_string(at) + "}\n";
      }
    }
    const Model m = compile(load_scenario_text(ring_scenario(faults, true), "t.yaml"));
    Simulation sim(m, {1});
    while (!sim.finished()) {
      sim.step();
      if (sim.state().t < 12.0 + 3 * 0.4 + 1.0) continue;
      std::set<int> named;
      int acting = 0;
      const FormationGroup& g = m.groups.front();
      for (std::size_t k = 0; k < g.members.size(); ++k) {
        const auto i = static_cast<std::size_t>(g.members[k]);
        if (sim.state().failed[i] != 0) continue;
        const AgentMemory& view = sim.next_memory()[i];
        named.insert(view.leader);
        acting += view.leader == static_cast<int>(k) ? 1 : 0;
      }
      ASSERT_EQ(named.size(), 1u) << "trial " << trial << " t " << sim.state().t;
      ASSERT_EQ(acting, 1) << "trial " << trial << " t " << sim.state().t;
    }
    EXPECT_EQ(sim.record().false_alarms, 0) << trial;
  }
}

}  // namespace
}  // namespace cohort
