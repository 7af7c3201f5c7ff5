// compile(): the report's assumption checks on graphs that pass and graphs that fail, the
// formation references, and the start draws.
#include "cohort/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

Model compile_text(const std::string& text) { return compile(load_scenario_text(text, "t.yaml")); }

const AssumptionCheck& check(const Model& m, const std::string& name) {
  for (const AssumptionCheck& c : m.assumptions) {
    if (c.name == name) return c;
  }
  throw std::logic_error("no check " + name);
}

std::string error_of(const std::string& text) {
  try {
    compile_text(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kChain = R"(name: chain
agents:
  - {id: T, role: target, start: [0, 0]}
  - {id: L1, role: leader, start: [1, 0], offset: [1, 0], hears: [T]}
  - {id: L2, role: leader, start: [0, 1], offset: [0, 1], hears: [L1]}
  - {id: L3, role: leader, start: [-1, 0], offset: [-1, 0], hears: [L2]}
  - {id: F1, role: follower, start: [3, 3], hears: [L1, L2]}
  - {id: F2, role: follower, start: [4, 4], hears: [F1]}
)";

TEST(Assumptions, HoldOnADistributedChain) {
  const Model m = compile_text(kChain);
  EXPECT_TRUE(check(m, "spanning_tree").holds);
  EXPECT_TRUE(check(m, "leader_reachable").holds);
  EXPECT_TRUE(check(m, "hull").holds);  // F2 reaches L1 and L2 through F1
  // Every leader forms around T, found upstream through the chain.
  EXPECT_EQ(m.reference[1], 0);
  EXPECT_EQ(m.reference[3], 0);
  EXPECT_EQ(m.reference[4], -1);  // followers hold no formation slot
}

TEST(Assumptions, SpanningTreeFailsWhenALeaderHearsNobody) {
  std::string text = kChain;
  text.replace(text.find("hears: [L2]"), 11, "hears: []");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("Assumption 2"), std::string::npos) << e;
  EXPECT_NE(e.find("L3"), std::string::npos) << e;
  // A containment follower cannot relay the target to a leader: (15) ignores followers.
  text.replace(text.find("hears: []"), 9, "hears: [F1]");
  EXPECT_NE(error_of(text).find("Assumption 2"), std::string::npos);
}

TEST(Assumptions, LeaderReachableFailsForAnIsolatedFollower) {
  std::string text = kChain;
  text.replace(text.find("hears: [F1]"), 11, "hears: []");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("Assumption 4"), std::string::npos) << e;
  EXPECT_NE(e.find("F2"), std::string::npos) << e;
}

TEST(Assumptions, HullNeedsTwoLeaders) {
  std::string text = kChain;
  text.replace(text.find("hears: [L1, L2]"), 15, "hears: [L1]");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("Assumption 3"), std::string::npos) << e;
  // ... unless the scenario says so.
  const Model m = compile_text(text + "graph: {allow: [hull]}\n");
  EXPECT_FALSE(check(m, "hull").holds);
  EXPECT_TRUE(check(m, "hull").allowed);
}

TEST(Assumptions, RangeLinksCountAtTheStart) {
  // F hears nobody by `hears`, but both leaders are within its comm range at t = 0.
  const Model m = compile_text(R"(name: range
agents:
  - {id: A, role: leader, control: none, start: [0, 0]}
  - {id: B, role: leader, control: none, start: [2, 0]}
  - {id: F, role: follower, start: [1, 1], comm_range: 3}
)");
  EXPECT_TRUE(m.has_range_links);
  EXPECT_TRUE(check(m, "hull").holds);
  const Digraph g = communication_graph(m, {{0, 0, 0}, {2, 0, 0}, {1, 10, 0}});
  EXPECT_EQ(g.in_neighbours(2).size(), 0u);  // out of range later: no link
}

TEST(Compile, PathFasterThanUmaxIsAnError) {
  const std::string e = error_of(R"(name: fast
agents:
  - {id: T, role: target, start: [0, 0], u_max: 1,
     motion: {type: sinusoid, speed: 1, amplitude: 1, frequency: 1}}
)");
  EXPECT_NE(e.find("u_max"), std::string::npos) << e;
  EXPECT_NE(e.find("t.yaml:3"), std::string::npos) << e;
}

TEST(Compile, StartsAreDrawnInsideTheirRegionsAndApart) {
  std::string text = "name: starts\nseed: 5\nagents:\n";
  for (int i = 0; i < 20; ++i) {
    text += "  - {id: A" + std::to_string(i) +
            ", role: leader, control: none, radius: 0.3, start_region: {min: [0, 0], max: [4, "
            "4]}}\n";
  }
  const Model m = compile_text(text);
  for (int i = 0; i < 20; ++i) {
    const Vec3& p = m.start(i);
    EXPECT_GE(p.x, 0.0);
    EXPECT_LE(p.x, 4.0);
    EXPECT_EQ(p.z, 0.0);
    for (int j = 0; j < i; ++j) {
      EXPECT_GE(norm(p - m.start(j)), 0.6 + 2 * 0.1);
    }
  }
  // The same seed draws the same starts; another seed others.
  EXPECT_EQ(compile_text(text).start_positions(), m.start_positions());
  std::string other = text;
  other.replace(other.find("seed: 5"), 7, "seed: 6");
  EXPECT_NE(compile_text(other).start_positions(), m.start_positions());
}

TEST(Compile, RegionWithoutRoomIsAnError) {
  std::string text = "name: crowded\nagents:\n";
  for (int i = 0; i < 5; ++i) {
    text += "  - {id: A" + std::to_string(i) +
            ", role: leader, control: none, start_region: {min: [0, 0], max: [0.5, 0.5]}}\n";
  }
  EXPECT_NE(error_of(text).find("start_region"), std::string::npos);
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

TEST(Compile, AMovedModelRunsAsTheOriginal) {
  // Everything agents and formations point at lives in tables that survive a move.
  for (const char* name : {"reconfiguration", "scaling_corridor", "rescue_mission"}) {
    const Model original = compile(load_scenario(name));
    Model source = compile(load_scenario(name));
    const Model moved(std::move(source));
    Simulation a(original), b(moved);
    for (int k = 0; k < 400; ++k) {
      a.step();
      b.step();
    }
    ASSERT_EQ(a.state().position.size(), b.state().position.size());
    EXPECT_EQ(std::memcmp(a.state().position.data(), b.state().position.data(),
                          a.state().position.size() * sizeof(Vec3)),
              0)
        << name;
  }
}

// --- Bodies that overlap at t = 0 ---

constexpr const char* kPair = R"(name: pair
agents:
  - {id: A, role: leader, control: none, start: [0, 0], radius: 0.5}
  - {id: B, role: leader, control: none, start: [1.01, 0], radius: 0.5}
)";

TEST(InitialOverlap, BodiesJustApartPassAndJustOverlappingFail) {
  EXPECT_NO_THROW(compile_text(kPair));  // 1.01 m apart, radii sum to 1.0 m
  const std::string text = std::string(kPair) + "obstacles: []\n";
  ScenarioSpec spec = load_scenario_text(text, "t.yaml");
  spec.agents[1].start = Vec3{0.99, 0.0, 0.0};
  try {
    compile(spec);
    ADD_FAILURE() << "overlapping bodies compiled";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::strstr(e.what(), "'A' overlaps the body of 'B'"), nullptr) << e.what();
    EXPECT_EQ(e.where().key, spec.agents[0].where.key + ".start");
  }
  spec.allow_initial_overlap = true;
  EXPECT_NO_THROW(compile(spec));
}

TEST(InitialOverlap, AStartInsideAnObstacleFailsWhateverItsHeight) {
  // A cylinder of unbounded height overlaps a body 50 m above its centre; a sphere does not.
  const std::string base = std::string(kPair);
  EXPECT_NE(error_of(base + "obstacles:\n  - {id: C, shape: cylinder, center: [3, 0, -50], "
                            "radius: 2.1}\n")
                .find("'B' overlaps obstacle 'C'"),
            std::string::npos);
  EXPECT_EQ(error_of(base + "obstacles:\n  - {id: S, shape: sphere, center: [3, 0, -50], "
                            "radius: 2.1}\n"),
            "");
  // A yawed box: the body at (1.01, 0) is inside a box along the diagonal through it.
  EXPECT_NE(error_of(base + "obstacles:\n  - {id: W, shape: box, center: [2, 1], "
                            "half_extents: [1.5, 0.1, 1], yaw: 0.7854}\n")
                .find("overlaps obstacle 'W'"),
            std::string::npos);
  // Targets have no body: one on top of an obstacle is fine.
  EXPECT_EQ(error_of("name: t\nagents:\n  - {id: T, role: target, start: [0, 0]}\n"
                     "obstacles:\n  - {shape: sphere, center: [0, 0], radius: 1}\n"),
            "");
}

TEST(InitialOverlap, NoBuiltinScenarioOverlapsAndGeneratedFieldsAreClear) {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    SCOPED_TRACE(b.name);
    EXPECT_NO_THROW(compile(load_scenario(std::string(b.name))));
  }
  // A generated field far larger than the built-in one: still no overlap found.
  const std::vector<Override> more = {{"generate.swarms", "400"}};
  EXPECT_NO_THROW(compile(load_scenario("scale_swarms", more)));
}

TEST(Compile, StepCountIs64BitAndChecked) {
  ScenarioSpec spec = load_scenario_text(kPair, "t.yaml");
  spec.duration = 1e6;
  spec.dt = 0.01;
  EXPECT_EQ(compile(spec).steps, 100'000'000);
  // A spec built in code meets the same limits as a file: compile refuses it too.
  spec.dt = 1e-300;
  EXPECT_THROW(compile(spec), ScenarioError);
  spec.dt = 0.01;
  spec.duration = 0.001;
  EXPECT_THROW(compile(spec), ScenarioError);
  spec.duration = 1.0;
  spec.generate.swarms = 2'000'000;  // 2e7 agents, before any of them is allocated
  EXPECT_THROW(compile(spec), ScenarioError);
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// The listed agents' own values, one shared value past them: reads as the vector it replaces.
TEST(AgentColumn, ReadsLikeTheVectorItReplaces) {
  AgentColumn<double> c;
  c.push_back(1.5);
  c.push_back(-2.0);
  c.resize(5, 0.25);  // three more agents, sharing 0.25
  c.set(3, 7.0);      // one of them gets its own
  const std::vector<double> expected{1.5, -2.0, 0.25, 7.0, 0.25};
  ASSERT_EQ(c.size(), expected.size());
  std::vector<double> read;
  for (double v : c) read.push_back(v);
  EXPECT_EQ(read, expected);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(c[i], expected[i]);
  c.assign(3, -1.0);  // everyone shares again
  EXPECT_EQ(c.size(), 3U);
  EXPECT_EQ(c[0], -1.0);
  EXPECT_EQ(c[2], -1.0);
}

// A generated field: every generated agent reads the values the generator gives them, and its
// start is its record's origin.
TEST(AgentColumn, GeneratedAgentsShareTheirColdValues) {
  ScenarioSpec spec = load_scenario_text(find_builtin("scale_swarms")->text, "scale_swarms.yaml");
  spec.generate.swarms = 4;
  const Model m = compile(spec);
  ASSERT_EQ(m.agent_count, m.listed_count + 40);
  ASSERT_EQ(m.start_positions().size(), 40U + static_cast<std::size_t>(m.listed_count));
  for (int i = m.listed_count; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    EXPECT_EQ(m.start_heading[ui], 0.0);
    EXPECT_EQ(m.goal_tolerance[ui], 0.1);
    EXPECT_EQ(m.comm_range[ui], 0.0);
    EXPECT_EQ(m.nearest_leaders[ui], 0);
    EXPECT_FALSE(std::isfinite(m.fault_at[ui]));
    EXPECT_EQ(m.start_positions()[ui], m.agents[ui].origin);
  }
  EXPECT_EQ(m.obstacle_motion.size(), m.obstacle_geometry.size());
  for (const PathSpec& p : m.obstacle_motion) EXPECT_EQ(p.type, PathType::kStatic);
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// A generated agent's id is made from its place: swarm, role, index in the role, as the
// generator named them when it stored them (the target, then the leaders, then the followers).
TEST(IdColumn, GeneratedIdsFollowTheLattice) {
  ScenarioSpec spec = load_scenario_text(find_builtin("scale_swarms")->text, "scale_swarms.yaml");
  spec.generate.swarms = 3;
  spec.generate.leaders = 4;
  spec.generate.followers = 5;
  const Model m = compile(spec);
  ASSERT_EQ(m.ids.size(), static_cast<std::size_t>(m.agent_count));
  std::vector<std::string> expected;
  for (int s = 0; s < 3; ++s) {
    const std::string prefix = "s" + std::to_string(s) + ".";
    expected.push_back(prefix + "T");
    for (int k = 0; k < 4; ++k) expected.push_back(prefix + "L" + std::to_string(k));
    for (int k = 0; k < 5; ++k) expected.push_back(prefix + "F" + std::to_string(k));
  }
  const auto listed = static_cast<std::size_t>(m.listed_count);
  ASSERT_EQ(m.ids.size(), listed + expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(m.ids[listed + k], expected[k]);
    // The id names the role the record has.
    const Role role = m.agents[listed + k].role;
    const char tag = expected[k][expected[k].find('.') + 1];
    EXPECT_EQ(tag, role == Role::kTarget ? 'T' : role == Role::kLeader ? 'L' : 'F');
  }
  const std::vector<std::string> all = m.ids.to_vector();
  ASSERT_EQ(all.size(), m.ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], m.ids[i]);
  EXPECT_EQ(m.ids.find("s2.F4"), m.agent_count - 1);
  EXPECT_EQ(m.ids.find("s1.L0"), m.listed_count + 10 + 1);
  EXPECT_EQ(m.ids.find("s3.T"), -1);
}

// Listed ids come back as written, before any generated one.
TEST(IdColumn, ListedIdsAsWritten) {
  const Model m = compile_text(kChain);
  const std::vector<std::string> expected{"T", "L1", "L2", "L3", "F1", "F2"};
  EXPECT_EQ(m.ids.to_vector(), expected);
  EXPECT_EQ(m.ids.find("F1"), 4);
  EXPECT_EQ(m.ids.find("F3"), -1);
}

// A given goal is the record's pointer into the Model's table; no goal is null.
TEST(Compile, GoalsPointIntoTheModel) {
  const Model m = compile_text(R"(name: goals
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [3, 4]}
  - {id: B, role: leader, control: none, start: [5, 5]}
  - {id: C, role: leader, control: goal, start: [-5, 0], goal: [-1, 2, 0]}
)");
  ASSERT_NE(m.agents[0].goal, nullptr);
  EXPECT_EQ(*m.agents[0].goal, (Vec3{3, 4, 0}));
  EXPECT_EQ(m.agents[1].goal, nullptr);
  ASSERT_NE(m.agents[2].goal, nullptr);
  EXPECT_EQ(*m.agents[2].goal, (Vec3{-1, 2, 0}));
  EXPECT_EQ(m.goals.size(), 2U);
}

// A body's bounds live in its profile: agents alike share one entry, the others get their own,
// and every agent reads back the values it was given.
TEST(Compile, AgentsOfOneBodyShareAProfile) {
  const Model m = compile_text(R"(name: bodies
kinds:
  ugv: {radius: 0.3, u_max: 1.5, sensor_range: 2.5, dynamics: {type: double_integrator}}
agents:
  - {id: A, role: leader, control: none, start: [-40, 0], radius: 0.25, u_max: 2.0}
  - {id: B, role: leader, control: none, start: [-40, 5], radius: 0.25, u_max: 2.0}
  - {id: C, role: leader, control: none, start: [-40, 10], radius: 0.25, u_max: 2.5}
  - {id: D, role: leader, control: none, start: [-40, 15], kind: ugv}
generate: {swarms: 3, leaders: 4, followers: 5, kind: ugv, obstacle_radius: 0}
)");
  const auto& a = m.agents;
  EXPECT_EQ(a[0].profile, a[1].profile);  // the same body
  EXPECT_NE(a[0].profile, a[2].profile);  // another speed bound
  EXPECT_EQ(a[0].u_max(), 2.0);
  EXPECT_EQ(a[2].u_max(), 2.5);
  EXPECT_EQ(a[2].radius(), 0.25);
  EXPECT_EQ(a[3].radius(), 0.3);
  EXPECT_EQ(a[3].sensor_range(), 2.5);
  ASSERT_NE(a[3].dynamics(), nullptr);
  EXPECT_EQ(a[3].dynamics()->type, DynamicsType::kDoubleIntegrator);
  // Generated: every leader and follower shares one profile, every target another.
  const ControlProfile* body = nullptr;
  const ControlProfile* target = nullptr;
  for (int i = m.listed_count; i < m.agent_count; ++i) {
    const AgentParams& g = a[static_cast<std::size_t>(i)];
    const ControlProfile*& shared = g.role == Role::kTarget ? target : body;
    if (shared == nullptr) shared = g.profile;
    EXPECT_EQ(g.profile, shared) << i;
  }
  ASSERT_NE(body, nullptr);
  ASSERT_NE(target, nullptr);
  EXPECT_NE(body, target);
  EXPECT_EQ(body->u_max, 1.5);
  EXPECT_EQ(body->radius, 0.3);
  ASSERT_NE(body->dynamics, nullptr);
  EXPECT_EQ(body->dynamics->type, DynamicsType::kDoubleIntegrator);
  EXPECT_EQ(target->radius, 0.1);
  EXPECT_EQ(target->dynamics, nullptr);
  EXPECT_EQ(a[3].profile, body);  // listed of the kind: the generated bodies' very body
  // Each profile is the scenario's gains and field with a body: after profiles[0], one for A and
  // B, one for C, one for D and the generated bodies, one for the targets.
  EXPECT_EQ(m.profiles.size(), 5U);
  for (const ControlProfile& p : m.profiles) {
    EXPECT_EQ(p.dt, m.spec.dt);
    EXPECT_EQ(p.apf.d_safe, m.spec.apf.d_safe);
  }
}

// A spec built in code may carry a NaN past the loader's ranges: that body is nobody else's.
TEST(Compile, ABodyWithANaNSharesNoProfile) {
  ScenarioSpec spec = load_scenario_text(R"(name: nan
agents:
  - {id: A, role: leader, control: none, start: [0, 0], u_max: 2.0}
  - {id: B, role: leader, control: none, start: [0, 5], u_max: 2.0}
  - {id: C, role: leader, control: none, start: [0, 10], u_max: 2.0}
)",
                                         "t.yaml");
  spec.agents[0].radius = std::nan("");
  spec.agents[1].radius = std::nan("");
  const Model m = compile(std::move(spec));
  EXPECT_NE(m.agents[0].profile, m.agents[1].profile);
  EXPECT_NE(m.agents[1].profile, m.agents[2].profile);
  EXPECT_TRUE(std::isnan(m.agents[1].radius()));
  EXPECT_EQ(m.agents[2].radius(), 0.2);
}

// The mission's hold and target share the law's 32 bytes: both read zero at t = 0 and a write
// to one is seen through the other (they are one union).
TEST(AgentMemory, RescueAndLawShareTheirBytes) {
  const AgentMemory m;
  EXPECT_EQ(m.rescue.hold, 0.0);
  EXPECT_EQ(m.rescue.target, (Vec3{}));
  for (double v : m.law) EXPECT_EQ(v, 0.0);
  AgentMemory w;
  w.rescue.hold = 1.5;
  w.rescue.target = {2.0, -3.0, 4.0};
  EXPECT_EQ(w.law[0], 1.5);
  EXPECT_EQ(w.law[3], 4.0);
  EXPECT_EQ(offsetof(AgentMemory, law) + sizeof(w.law), sizeof(AgentMemory));
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// hears_only_listed: the listed agents are heard only while within comm range (the gated graph);
// a scenario with no such agent keeps no gated graph, and its links are the fixed edges.
TEST(Compile, GatedLinksOnlyWithinRangeAndNoGraphWithoutThem) {
  const Model m = compile_text(R"(name: gated
agents:
  - {id: L1, role: leader, control: none, start: [0, 0]}
  - {id: L2, role: leader, control: none, start: [10, 0]}
  - {id: G, role: leader, control: none, start: [2, 0], comm_range: 3, hears: [L1, L2],
     hears_only_listed: true}
)");
  EXPECT_EQ(m.gated_graph.edge_count(), 2);
  std::vector<Vec3> at = m.start_positions();
  EXPECT_EQ(communication_graph(m, at).in_neighbours(2).size(), 1U);  // L1 only (L2 is 8 m off)
  EXPECT_EQ(communication_graph(m, at).in_neighbours(2)[0], 0);
  at[1] = {4.5, 0, 0};  // 2.5 m from G: within range
  const Digraph both = communication_graph(m, at);
  ASSERT_EQ(both.in_neighbours(2).size(), 2U);
  EXPECT_EQ(both.in_neighbours(2)[1], 1);
  EXPECT_TRUE(both.in_neighbours(0).empty());

  const Model fixed = compile_text(kChain);
  EXPECT_TRUE(fixed.gated_graph.offsets.empty());
  const Digraph links = communication_graph(fixed, fixed.start_positions());
  EXPECT_EQ(links.offsets, fixed.fixed_graph.offsets);
  EXPECT_EQ(links.sources, fixed.fixed_graph.sources);
}

}  // namespace
}  // namespace cohort
