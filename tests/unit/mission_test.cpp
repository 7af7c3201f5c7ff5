// The rescue mission's pieces: allocation, lanes, the radio that pairs with k leaders, and the
// explorer's phases driven by hand-made observations.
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
  std::vector<Vec3> at = m.start_position;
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

}  // namespace
}  // namespace cohort
