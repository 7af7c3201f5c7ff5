// The rescue mission's pieces: allocation, lanes, the radio that pairs with k leaders, the
// explorer's phases driven by hand-made observations, and how the explorer keeps the lost robots
// it carries clear (of obstacles, of each other, of the other swarm at home).
#include <gtest/gtest.h>

#include <algorithm>

#include "cohort/agent.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/mission/explorer.hpp"
#include "cohort/model.hpp"

namespace cohort {
namespace {

std::string mission_text(const std::string& allocation) {
  return R"(name: m
mission:
  explorers: [E1, E2]
  rescuers: [A, B, C, D]
  lost: [X]
  allocation: )" +
         allocation + R"(
  formation_radius: 2
  area: {min: [0, -10], max: [40, 10]}
  lane_spacing: 8
  safe_zone: [-10, 0]
graph: {allow: [leader_reachable, hull]}
agents:
  - {id: E1, role: target, control: mission, start: [0, 20], sensor_range: 6}
  - {id: E2, role: target, control: mission, start: [0, -20], sensor_range: 6}
  - {id: A, role: leader, start: [1, -19]}
  - {id: B, role: leader, start: [1, 19]}
  - {id: C, role: leader, start: [-1, -21]}
  - {id: D, role: leader, start: [-1, 21]}
  - {id: X, role: follower, start: [30, 0], comm_range: 3}
)";
}

TEST(Mission, AllocationByLeastDistanceOrByList) {
  const Model autom = compile(load_scenario_text(mission_text("auto"), "t.yaml"));
  ASSERT_EQ(autom.missions.size(), 2u);
  std::vector<int> e1 = autom.missions[0].rescuers, e2 = autom.missions[1].rescuers;
  std::sort(e1.begin(), e1.end());
  std::sort(e2.begin(), e2.end());
  EXPECT_EQ(e1, (std::vector<int>{3, 5}));  // B and D are near E1
  EXPECT_EQ(e2, (std::vector<int>{2, 4}));  // A and C near E2
  const Model fixed = compile(load_scenario_text(mission_text("fixed"), "t.yaml"));
  EXPECT_EQ(fixed.missions[0].rescuers, (std::vector<int>{2, 3}));  // A, B: the list's first half
  // Each rescuer holds a slot around its explorer and hears it.
  for (int r : autom.missions[0].rescuers) {
    EXPECT_DOUBLE_EQ(norm(autom.agents[static_cast<std::size_t>(r)].offset), 2.0);
    const auto in = autom.fixed_graph.in_neighbours(r);
    EXPECT_NE(std::find(in.begin(), in.end(), 0), in.end());
  }
}

TEST(Mission, LanesSweepEachExplorersStrip) {
  const Model m = compile(load_scenario_text(mission_text("auto"), "t.yaml"));
  // Strips of 20 m; lanes 8 m apart, starting half a spacing in, alternating direction.
  const std::vector<Vec3>& lanes = m.missions[0].lanes;
  ASSERT_EQ(lanes.size(), 4u);
  EXPECT_EQ(lanes[0], (Vec3{4, -10, 0}));
  EXPECT_EQ(lanes[1], (Vec3{4, 10, 0}));
  EXPECT_EQ(lanes[2], (Vec3{12, 10, 0}));
  EXPECT_EQ(lanes[3], (Vec3{12, -10, 0}));
  EXPECT_EQ(m.missions[1].lanes[0], (Vec3{24, -10, 0}));
}

TEST(Mission, RadioPairsWithTheNearestLeadersOnly) {
  const Model m = compile(load_scenario_text(R"(name: radio
graph: {allow: [hull]}
agents:
  - {id: A, role: leader, control: none, start: [1, 0]}
  - {id: B, role: leader, control: none, start: [0, 1.5]}
  - {id: C, role: leader, control: none, start: [-2, 0]}
  - {id: D, role: leader, control: none, start: [0, -2.5]}
  - {id: F, role: follower, control: none, start: [5, 5]}
  - {id: L, role: follower, start: [0, 0], comm_range: 3, comm_nearest_leaders: 3}
)",
                                             "t.yaml"));
  // F is a follower and far; of the leaders within 3 m the three nearest are A, B, C.
  std::vector<Vec3> at = m.start_positions();
  at[4] = {0.5, 0.5, 0};  // F close by: still not heard (not a leader)
  const Digraph g = communication_graph(m, at);
  const auto in = g.in_neighbours(5);
  EXPECT_EQ(std::vector<int>(in.begin(), in.end()), (std::vector<int>{0, 1, 2}));
}

TEST(Mission, ExplorerGoesThroughItsPhases) {
  MissionPlan plan;
  plan.rescuers = {2, 3, 4};
  plan.lost = {9};
  plan.lost_known = {{0, 0, 0}};
  plan.lanes = {{10, 0, 0}, {10, 10, 0}};
  plan.safe_zone = {-5, 0, 0};
  plan.safe_radius = 4;
  plan.settle_error = 0.5;
  plan.rescued_hold = 0.1;
  ControlProfile profile;
  profile.dt = 0.05;
  AgentParams self;
  self.role = Role::kTarget;
  self.control = ControlLaw::kMission;
  self.mission = &plan;
  self.profile = &profile;
  AgentMemory mem = initial_memory(self);
  AgentMemory next;
  Observation obs;

  // Formation: the rescuers report slot errors of 1 m, then of 0.1 m.
  std::vector<Message> inbox(3);
  for (int k = 0; k < 3; ++k) {
    inbox[k].sender = 2 + k;
    inbox[k].offset = {1, 0, 0};
    inbox[k].position = {2, 0, 0};
  }
  obs.inbox = inbox;
  explorer_goal(self, mem, obs, next);
  EXPECT_EQ(next.phase, MissionPhase::kFormation);
  for (Message& m : inbox) m.position = {1.1, 0, 0};
  explorer_goal(self, mem, obs, next);
  EXPECT_EQ(next.phase, MissionPhase::kSearch);

  // Search: heads for the first lane point; a lost robot in view starts a rescue.
  mem = next;
  obs.inbox = {};
  EXPECT_EQ(explorer_goal(self, mem, obs, next), (Vec3{10, 0, 0}));
  const SensedAgent seen[] = {{9, {3, 3, 0}, 0.2}};
  obs.agents = seen;
  EXPECT_EQ(explorer_goal(self, mem, obs, next), (Vec3{3, 3, 0}));
  EXPECT_EQ(next.phase, MissionPhase::kRescue);

  // Rescue: inside the hull of the rescuers it sees for rescued_hold -> brought in, search again.
  mem = next;
  const SensedAgent around[] = {
      {2, {1, 1, 0}, 0.2}, {3, {5, 1, 0}, 0.2}, {4, {3, 6, 0}, 0.2}, {9, {3, 3, 0}, 0.2}};
  obs.agents = around;
  for (int k = 0; k < 3; ++k) {
    explorer_goal(self, mem, obs, next);
    mem = next;
  }
  EXPECT_EQ(mem.phase, MissionPhase::kSearch);
  EXPECT_EQ(mem.rescued, 1u);

  // The rescued robot does not start another rescue; the lanes run out; home.
  obs.position = {10, 0, 0};
  explorer_goal(self, mem, obs, next);
  EXPECT_EQ(next.lane, 1);
  mem = next;
  obs.position = {10, 10, 0};
  explorer_goal(self, mem, obs, next);
  mem = next;
  explorer_goal(self, mem, obs, next);
  EXPECT_EQ(next.phase, MissionPhase::kReturn);
  mem = next;
  obs.position = {-5, 1, 0};
  explorer_goal(self, mem, obs, next);
  EXPECT_EQ(next.phase, MissionPhase::kDone);
}

TEST(Mission, HomesFarEnoughApartThatALostRobotHearsOnlyItsSwarm) {
  // formation_radius 2, the lost robot's radio 3 m: max(2 * 2 + 2, 2 + 3 + 1) = 6 m apart; with
  // a 5 m radio max(6, 2 + 5 + 1) = 8 m. Homes side by side across safe_zone [-10, 0].
  const Model short_radio = compile(load_scenario_text(mission_text("auto"), "t.yaml"));
  EXPECT_EQ(short_radio.missions[0].safe_zone, (Vec3{-10, -3, 0}));
  EXPECT_EQ(short_radio.missions[1].safe_zone, (Vec3{-10, 3, 0}));
  std::string text = mission_text("auto");
  text.replace(text.find("comm_range: 3"), 13, "comm_range: 5");
  const Model long_radio = compile(load_scenario_text(text, "t.yaml"));
  EXPECT_EQ(long_radio.missions[0].safe_zone, (Vec3{-10, -4, 0}));
  EXPECT_EQ(long_radio.missions[1].safe_zone, (Vec3{-10, 4, 0}));
  EXPECT_DOUBLE_EQ(long_radio.missions[0].standoff, 1.0);  // half the formation radius
}

// An explorer at the origin that has brought in lost robot 0 (agent 9) and sees lost robot 1
// (agent 10) in search.
struct Carrier {
  MissionPlan plan;
  ControlProfile profile;
  AgentParams self;
  Carrier() {
    plan.rescuers = {2, 3, 4};
    plan.lost = {9, 10};
    plan.lanes = {{10, 0, 0}};
    plan.standoff = 1.25;
    profile.dt = 0.05;
    profile.apf.enabled = true;
    profile.apf.k_rep = 0.05;
    profile.apf.d_safe = 0.1;
    profile.apf.d_max = 0.8;
    self.role = Role::kTarget;
    self.control = ControlLaw::kMission;
    self.mission = &plan;
    self.profile = &profile;
  }
};

TEST(Mission, SecondRobotIsTakenInOnTheSideAwayFromTheCarriedOne) {
  Carrier c;
  AgentMemory mem = initial_memory(c.self);
  mem.phase = MissionPhase::kSearch;
  mem.rescued = 1;  // robot 0 is carried
  AgentMemory next;
  Observation obs;
  // The carried robot 1 m ahead (+x), the new one at (5, 0): the centre goes 1.25 m beyond it,
  // so the new robot enters at -1.25 m, opposite the carried one.
  const SensedAgent ahead[] = {{9, {1, 0, 0}, 0.2}, {10, {5, 0, 0}, 0.2}};
  obs.agents = ahead;
  next = mem;
  EXPECT_EQ(explorer_goal(c.self, mem, obs, next), (Vec3{6.25, 0, 0}));
  EXPECT_EQ(next.phase, MissionPhase::kRescue);
  EXPECT_EQ(next.chasing, 1);
  // Still in rescue, the robot moved to (5, 2): the point follows it, away from the carried one.
  mem = next;
  const SensedAgent moved[] = {{9, {1, 0, 0}, 0.2}, {10, {5, 2, 0}, 0.2}};
  obs.agents = moved;
  next = mem;
  EXPECT_EQ(explorer_goal(c.self, mem, obs, next), (Vec3{6.25, 2, 0}));
  // A carried robot at the centre: the new one enters 1.25 m in along the approach.
  mem.phase = MissionPhase::kSearch;
  mem.chasing = -1;
  const SensedAgent centre[] = {{9, {0.1, 0, 0}, 0.2}, {10, {0, 5, 0}, 0.2}};
  obs.agents = centre;
  next = mem;
  EXPECT_EQ(explorer_goal(c.self, mem, obs, next), (Vec3{0, 3.75, 0}));
  // Carrying nobody: straight for the robot, as before.
  mem.rescued = 0;
  const SensedAgent alone[] = {{10, {0, 5, 0}, 0.2}};
  obs.agents = alone;
  next = mem;
  EXPECT_EQ(explorer_goal(c.self, mem, obs, next), (Vec3{0, 5, 0}));
}

TEST(Mission, CarriedRobotIsKeptClearOfTheObstaclesTheExplorerSees) {
  Carrier c;
  AgentMemory mem = initial_memory(c.self);
  mem.rescued = 1;
  Observation obs;
  // An obstacle 3 m from the explorer on its -x side (normal +x); the carried robot 2.1 m towards
  // it: its distance is at least 3 - 2.1 = 0.9 m, (19) d = 0.9 - 0.2 - 0.1 = 0.6 <= d_max, and
  // the push along +x is k_rep (1/d - 1/d_max) / d^2 = 0.05 (1/0.6 - 1/0.8) / 0.36.
  const SensedObstacle wall[] = {{0, 3.0, {1, 0, 0}, 0.0}};
  obs.obstacles = wall;
  const SensedAgent near[] = {{9, {-2.1, 0, 0}, 0.2}, {10, {-2.1, 0.5, 0}, 0.2}};
  obs.agents = near;
  const Vec3 push = carried_clearance(c.self, mem, obs);
  EXPECT_NEAR(push.x, 0.05 * (1 / 0.6 - 1 / 0.8) / 0.36, 1e-12);  // robot 10 is not carried
  EXPECT_EQ(push.y, 0.0);
  // On the far side the bound is 5.1 m: nothing; not carried: nothing; APF off: nothing.
  const SensedAgent far[] = {{9, {2.1, 0, 0}, 0.2}};
  obs.agents = far;
  EXPECT_EQ(carried_clearance(c.self, mem, obs), Vec3{});
  obs.agents = near;
  mem.rescued = 0;
  EXPECT_EQ(carried_clearance(c.self, mem, obs), Vec3{});
  // The robot it goes for counts once it is inside the hull (hold > 0).
  mem.chasing = 1;
  mem.rescue.hold = 0.05;
  EXPECT_GT(carried_clearance(c.self, mem, obs).x, 0.0);
  mem.rescued = 1;
  c.profile.apf.enabled = false;
  EXPECT_EQ(carried_clearance(c.self, mem, obs), Vec3{});
}

}  // namespace
}  // namespace cohort
