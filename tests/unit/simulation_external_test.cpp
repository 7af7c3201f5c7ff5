// Decisions taken outside the simulator (SimulationOptions::external_decisions, what the DDS
// runtime's world runs): with each agent deciding from observe_agent, its own memory and its own
// heartbeat table, as an agent process does, the run is the simulator's to the bit.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

bool same_bytes(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// The agents of a distributed run, in one process: each keeps its own memory and heartbeat
// table; what it hears of the others is their messages, with their own tables.
struct Agents {
  const Model& model;
  std::vector<AgentMemory> memory, next;
  std::vector<std::vector<double>> table, table_next;

  explicit Agents(const Model& m) : model(m) {
    for (const AgentParams& a : m.agents) {
      memory.push_back(initial_memory(a));
      const bool gossips = m.heartbeat_width > 0 && a.group != nullptr && a.group->heartbeats;
      table.emplace_back(gossips ? a.group->members.size() : 0, 0.0);
    }
    next = memory;
    table_next = table;
  }

  void decide(Simulation& sim) {
    std::vector<Message> inbox;
    std::vector<SensedObstacle> obstacles;
    std::vector<SensedAgent> sensed;
    for (int i = 0; i < model.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (sim.state().failed[ui] != 0) continue;
      Observation obs = sim.observe_agent(i, inbox, obstacles, sensed);
      // The world knows positions and who is in range; the rest is the agents' own.
      std::vector<Message> heard(obs.inbox.begin(), obs.inbox.end());
      for (Message& m : heard) {
        const auto j = static_cast<std::size_t>(m.sender);
        m.control = memory[j].acting;
        m.offset = memory[j].acting == ControlLaw::kFormation ? memory[j].offset : Vec3{};
        m.scale = memory[j].scale;
        m.scale_heading = memory[j].scale_heading;
        m.scale_stamp = memory[j].scale_stamp;
        m.heartbeats = table[j];
      }
      obs.inbox = heard;
      obs.heartbeats = table[ui];
      const Command c = decide_into(model.agents[ui], memory[ui], obs, next[ui],
                                    std::span<double>(table_next[ui]));
      sim.supply(i, {c.u, norm_squared(c.xi), norm_squared(c.zeta), c.apf_clamped}, next[ui]);
    }
    sim.commit_supplied();
    for (int i = 0; i < model.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (sim.state().failed[ui] != 0) continue;
      memory[ui] = next[ui];
      table[ui].swap(table_next[ui]);
    }
  }
};

TEST(SimulationExternal, DecisionsSuppliedFromOutsideGiveTheSameRun) {
  for (const char* name : {"formation_containment_sine", "reconfiguration", "rescue_mission",
                           "scaling_corridor", "leader_failure"}) {
    const Model m = compile(load_scenario(name));
    Simulation one(m);
    SimulationOptions external;
    external.external_decisions = true;
    Simulation two(m, external);
    Agents agents(m);
    agents.decide(two);
    for (int k = 0; k < 1000 && !one.finished(); ++k) {
      one.step();
      two.step();
      agents.decide(two);
      ASSERT_TRUE(same_bytes(one.state().position, two.state().position)) << name << " step " << k;
      ASSERT_EQ(one.metrics().formation_error, two.metrics().formation_error) << name;
      ASSERT_EQ(one.metrics().containment_error, two.metrics().containment_error) << name;
    }
    EXPECT_EQ(one.record().reconfigurations, two.record().reconfigurations) << name;
    EXPECT_EQ(one.record().false_alarms, two.record().false_alarms) << name;
  }
}

TEST(SimulationExternal, FailStopsTheAgentAndSilencesIt) {
  const Model m = compile(load_scenario("reconfiguration"));
  SimulationOptions external;
  external.external_decisions = true;
  Simulation sim(m, external);
  Agents agents(m);
  agents.decide(sim);
  for (int k = 0; k < 100; ++k) {
    sim.step();
    agents.decide(sim);
  }
  sim.fail(2);
  EXPECT_EQ(sim.state().failed[2], 1);
  const Vec3 at = sim.state().position[2];
  std::vector<Message> inbox;
  std::vector<SensedObstacle> obstacles;
  std::vector<SensedAgent> sensed;
  for (int k = 0; k < 50; ++k) {
    sim.step();
    agents.decide(sim);
    const Observation obs = sim.observe_agent(1, inbox, obstacles, sensed);
    for (const Message& msg : obs.inbox) EXPECT_NE(msg.sender, 2);
  }
  EXPECT_EQ(sim.state().position[2].x, at.x);
  EXPECT_EQ(sim.state().position[2].y, at.y);
  // Its formation noticed, from the heartbeats only.
  EXPECT_GE(sim.record().detected_at[2], 0.0);
}

}  // namespace
}  // namespace cohort
