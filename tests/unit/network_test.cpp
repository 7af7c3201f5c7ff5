// Network faults: delay, loss and outages of the messages, and what the heartbeats make of them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

Model two_agents(const std::string& network) {
  return compile(load_scenario_text(R"(name: link
dt: 0.1
duration: 20
agents:
  - {id: L, role: leader, control: path, start: [0, 0], motion: {type: velocity, velocity: [0.1, 0]}}
  - {id: F, role: follower, control: formation, offset: [-1, 0], hears: [L], start: [-1, 0]}
network: )" + network + "\n",
                                    "t.yaml"));
}

Message heard(const Simulation& sim, int receiver, bool& any) {
  std::vector<Message> inbox;
  std::vector<SensedObstacle> obstacles;
  std::vector<SensedAgent> agents;
  const Observation obs = sim.observe_agent(receiver, inbox, obstacles, agents);
  any = !obs.inbox.empty();
  return any ? obs.inbox[0] : Message{};
}

TEST(Network, DelayedMessagesCarryTheStateFromThen) {
  const Model m = two_agents("{delay: 0.3}");
  Simulation sim(m, {1});
  bool any = true;
  heard(sim, 1, any);
  EXPECT_FALSE(any);  // nothing has arrived yet
  for (int k = 0; k < 10; ++k) sim.step();
  const Message msg = heard(sim, 1, any);
  ASSERT_TRUE(any);
  EXPECT_NEAR(msg.stamp, sim.state().t - 0.3, 1e-12);
  EXPECT_NEAR(msg.position.x, 0.1 * (sim.state().t - 0.3), 1e-9);
}

TEST(Network, LossLeavesTheLastMessageAndHitsTheGivenRate) {
  const Model m = two_agents("{drop: 0.3}");
  Simulation sim(m, {1});
  int fresh = 0, stale = 0;
  for (int k = 0; k < 2000 && !sim.finished(); ++k) {
    sim.step();
    bool any = false;
    const Message msg = heard(sim, 1, any);
    if (!any) continue;
    (std::abs(msg.stamp - sim.state().t) < 1e-12 ? fresh : stale) += 1;
    EXPECT_LE(msg.stamp, sim.state().t + 1e-12);
  }
  const double lost = static_cast<double>(stale) / (fresh + stale);
  EXPECT_NEAR(lost, 0.3, 0.05) << fresh << " fresh, " << stale << " stale";
}

TEST(Network, AnOutageSilencesTheLinkForItsWindow) {
  const Model m = two_agents("{outages: [{from: L, to: F, start: 2, end: 5}]}");
  Simulation sim(m, {1});
  while (sim.state().t < 4.0 - 1e-9) sim.step();
  bool any = false;
  Message msg = heard(sim, 1, any);
  ASSERT_TRUE(any);
  EXPECT_NEAR(msg.stamp, 1.9, 1e-9);  // the last one before the outage
  while (sim.state().t < 6.0 - 1e-9) sim.step();
  msg = heard(sim, 1, any);
  EXPECT_NEAR(msg.stamp, sim.state().t, 1e-12);
}

TEST(Network, LossIsTheSameForAnyThreadCount) {
  const Override sets[] = {
      {"generate.swarms", "500"}, {"network.drop", "0.2"}, {"network.delay", "0.1"}};
  const Model m = compile(load_scenario("scale_swarms", sets));
  Simulation one(m, {1});
  Simulation two(m, {2});
  for (int k = 0; k < 20; ++k) {
    one.step();
    two.step();
  }
  ASSERT_EQ(one.state().position.size(), two.state().position.size());
  EXPECT_EQ(std::memcmp(one.state().position.data(), two.state().position.data(),
                        one.state().position.size() * sizeof(Vec3)),
            0);
}

TEST(Network, HeartbeatsRideOutDelaysShorterThanTheTimeout) {
  // Delay 0.2 s, timeout 0.5 s: no live member is ever taken for failed; a silent one is seen
  // within timeout + delay.
  const Model m = compile(load_scenario_text(R"(name: hb
dt: 0.02
duration: 20
network: {delay: 0.2, drop: 0.1}
resilience: {heartbeat_timeout: 0.5, reconfigure: false}
faults: [{agent: B, at: 8}]
agents:
  - {id: L, role: leader, control: path, start: [0, 0], hears: [A, B, C], motion: {type: velocity, velocity: [0.1, 0]}}
  - {id: A, role: follower, control: formation, offset: [-1, 1], hears: [L, B, C], start: [-1, 1]}
  - {id: B, role: follower, control: formation, offset: [-1, -1], hears: [L, A, C], start: [-1, -1]}
  - {id: C, role: follower, control: formation, offset: [-2, 0], hears: [L, A, B], start: [-2, 0]}
)",
                                             "t.yaml"));
  Simulation sim(m, {1});
  sim.run();
  EXPECT_EQ(sim.record().false_alarms, 0);
  const double seen = sim.record().detected_at[2];
  ASSERT_GT(seen, 0.0);
  EXPECT_LE(seen - 8.0, 0.5 + 0.2 + 0.1);
}

TEST(Network, ObservingIsPureAndFreshMessagesCarryTheirTable) {
  // observe_agent only reads: asking twice at the same step gives the same inbox, and asking
  // does not change what the step itself delivers later (the run's bits).
  const Model m = compile(load_scenario_text(R"(name: hb
dt: 0.1
duration: 3
network: {drop: 0.5}
resilience: {heartbeat_timeout: 0.5, elect_leader: true}
agents:
  - {id: L, role: leader, control: path, start: [0, 0], hears: [A], motion: {type: velocity, velocity: [0.1, 0]}}
  - {id: A, role: follower, control: formation, offset: [-1, 0], hears: [L], start: [-1, 0]}
)",
                                             "t.yaml"));
  Simulation asked(m, {1});
  Simulation left(m, {1});
  int fresh = 0, stale = 0;
  while (!asked.finished()) {
    bool any = false;
    const Message first = heard(asked, 1, any);
    const Message again = heard(asked, 1, any);
    EXPECT_EQ(first.stamp, again.stamp);
    EXPECT_EQ(first.heartbeats.size(), again.heartbeats.size());
    if (any) {
      // A message that got through this step carries L's table (2 members); a stale one none.
      const bool is_fresh = first.stamp == asked.state().t;
      EXPECT_EQ(first.heartbeats.size(), is_fresh ? 2U : 0U) << asked.state().t;
      (is_fresh ? fresh : stale) += 1;
    }
    asked.step();
    left.step();
  }
  EXPECT_GT(fresh, 0);
  EXPECT_GT(stale, 0);
  EXPECT_EQ(std::memcmp(asked.state().position.data(), left.state().position.data(),
                        asked.state().position.size() * sizeof(Vec3)),
            0);
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

TEST(Network, BadValuesAreLocatedErrors) {
  const auto error_of = [](const std::string& network) {
    try {
      load_scenario_text(
          "name: n\nagents:\n  - {id: A, role: leader, control: none, start: [0, 0]}\n"
          "network:\n" +
              network,
          "n.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("  drop: 1\n").find("n.yaml:5:3: network.drop: expected a number in [0, 1)"),
            std::string::npos)
      << error_of("  drop: 1\n");
  EXPECT_NE(error_of("  delay: -0.1\n").find("network.delay"), std::string::npos);
  EXPECT_NE(
      error_of("  outages: [{from: A, to: Z, start: 1, end: 2}]\n").find("unknown agent id 'Z'"),
      std::string::npos);
  EXPECT_NE(error_of("  outages: [{from: A, to: A, start: 3, end: 2}]\n").find("end > start"),
            std::string::npos);
}

}  // namespace
}  // namespace cohort
