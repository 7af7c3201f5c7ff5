#include "cohort/io/scenario_loader.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/model.hpp"

namespace cohort {
namespace {

constexpr const char* kSource = "test.yaml";

// 1-based line of the first line of `text` that contains `marker`; 0 when none does. Tests use it
// so the expected line follows the YAML text instead of being counted by hand.
int line_of(const std::string& text, const std::string& marker) {
  int line = 1;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = text.find('\n', begin);
    const std::string row = text.substr(begin, end == std::string::npos ? end : end - begin);
    if (row.find(marker) != std::string::npos) return line;
    if (end == std::string::npos) break;
    begin = end + 1;
    ++line;
  }
  return 0;
}

ScenarioSpec load(const std::string& text, const std::vector<Override>& overrides = {}) {
  return load_scenario_text(text, kSource, overrides);
}

ScenarioError load_error(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    load(text, overrides);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ScenarioError for:\n" << text;
  return ScenarioError({}, "");
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// The error is at the line of `marker` in `text`, names `key`, and its message contains `part`.
void expect_error_at(const std::string& text, const std::string& marker, const std::string& key,
                     const std::string& part) {
  SCOPED_TRACE(text);
  const ScenarioError e = load_error(text);
  EXPECT_EQ(e.where().file, kSource);
  EXPECT_EQ(e.where().line, line_of(text, marker)) << e.what();
  EXPECT_GT(e.where().line, 0);
  EXPECT_EQ(e.where().key, key) << e.what();
  EXPECT_TRUE(contains(e.message(), part)) << e.what();
  EXPECT_TRUE(contains(e.what(), key)) << e.what();
}

const std::string kMinimal =
    "name: mini\n"
    "agents:\n"
    "  - id: L1\n"
    "    role: leader\n"
    "    start: [1, 2]\n";

// A leader and a follower F1 whose keys after its id are `lines`.
std::string with_follower(const std::string& lines) {
  return "name: t\n"
         "agents:\n"
         "  - id: L1\n"
         "    role: leader\n"
         "    start: [0, 0, 0]\n"
         "  - id: F1\n" +
         lines + "\n";
}

// The same with F1 complete (role, start) and `line` added after it.
std::string with_agent_line(const std::string& line) {
  return with_follower("    role: follower\n    start: [1, 0]\n" + line);
}

TEST(ScenarioLoader, MinimalScenarioHasDocumentedDefaults) {
  const ScenarioSpec spec = load(kMinimal);
  EXPECT_EQ(spec.name, "mini");
  EXPECT_EQ(spec.description, "");
  EXPECT_EQ(spec.source, kSource);
  EXPECT_EQ(spec.seed, 1u);
  EXPECT_EQ(spec.dt, 0.01);
  EXPECT_EQ(spec.duration, 10.0);
  EXPECT_FALSE(spec.stop.goals_reached);
  EXPECT_EQ(spec.controller.k_f, 1.0);
  EXPECT_EQ(spec.controller.gamma, 0.1);
  EXPECT_EQ(spec.controller.switching, Switching::kSign);
  EXPECT_EQ(spec.controller.k_max, 10.0);
  EXPECT_FALSE(spec.controller.adaptive);
  EXPECT_TRUE(spec.apf.enabled);
  EXPECT_EQ(spec.apf.k_rep, 0.05);
  EXPECT_EQ(spec.apf.d_max, 1.0);
  EXPECT_EQ(spec.apf.d_min, 0.01);
  EXPECT_TRUE(spec.kinds.empty());
  EXPECT_TRUE(spec.obstacles.empty());
  EXPECT_TRUE(spec.expect.empty());
  EXPECT_EQ(spec.metrics.settling_tolerance, 0.1);
  EXPECT_EQ(spec.output.trajectory_every, 1);
  EXPECT_TRUE(spec.output.replay);
  EXPECT_EQ(spec.output.replay_samples, 600000);
  ASSERT_EQ(spec.agents.size(), 1u);
  const AgentSpec& a = spec.agents[0];
  EXPECT_EQ(a.id, "L1");
  EXPECT_EQ(a.role, Role::kLeader);
  EXPECT_EQ(a.control, ControlLaw::kFormation);
  EXPECT_EQ(a.kind, "");
  EXPECT_EQ(a.radius, 0.2);
  EXPECT_EQ(a.u_max, 1.0);
  EXPECT_EQ(a.sensor_range, 2.0);
  EXPECT_EQ(a.comm_range, 0.0);
  EXPECT_TRUE(a.planar);
  EXPECT_EQ(a.dynamics.type, DynamicsType::kSingleIntegrator);
  EXPECT_EQ(a.dynamics.omega_max, 6.0);
  ASSERT_TRUE(a.start.has_value());
  EXPECT_EQ(*a.start, (Vec3{1, 2, 0}));
  EXPECT_FALSE(a.start_region.has_value());
  EXPECT_FALSE(a.goal.has_value());
  EXPECT_EQ(a.goal_tolerance, 0.1);
  EXPECT_EQ(a.motion.type, PathType::kStatic);
  EXPECT_TRUE(a.hears.empty());
  EXPECT_EQ(a.where.file, kSource);
  EXPECT_EQ(a.where.line, 3);
  EXPECT_EQ(a.where.column, 5);
  EXPECT_EQ(a.where.key, "agents[0] (id L1)");
}

TEST(ScenarioLoader, ControlDefaultsByRole) {
  const ScenarioSpec spec = load(
      "name: roles\n"
      "agents:\n"
      "  - {id: T, role: target, start: [0, 0]}\n"
      "  - {id: L, role: leader, start: [0, 0]}\n"
      "  - {id: F, role: follower, start: [0, 0]}\n"
      "  - {id: G, role: follower, control: goal, goal: [5, 5, 1], start: [0, 0]}\n"
      "  - {id: N, role: leader, control: none, start: [0, 0]}\n");
  ASSERT_EQ(spec.agents.size(), 5u);
  EXPECT_EQ(spec.agents[0].control, ControlLaw::kPath);
  EXPECT_EQ(spec.agents[1].control, ControlLaw::kFormation);
  EXPECT_EQ(spec.agents[2].control, ControlLaw::kContainment);
  EXPECT_EQ(spec.agents[3].control, ControlLaw::kGoal);
  EXPECT_EQ(*spec.agents[3].goal, (Vec3{5, 5, 1}));
  EXPECT_EQ(spec.agents[4].control, ControlLaw::kNone);
}

TEST(ScenarioLoader, AgentOverridesKindWhichOverridesDefaults) {
  const ScenarioSpec spec = load(
      "name: kinds\n"
      "kinds:\n"
      "  ugv:\n"
      "    radius: 0.3\n"
      "    u_max: 0.5\n"
      "    senses_agents: false\n"
      "    dynamics: {type: unicycle, omega_max: 3}\n"
      "  uav: {radius: 0.1, planar: false}\n"
      "agents:\n"
      "  - id: A\n"
      "    role: leader\n"
      "    kind: ugv\n"
      "    radius: 0.4\n"
      "    dynamics: {lookahead: 0.2}\n"
      "    start: [0, 0]\n"
      "  - {id: B, role: follower, kind: uav, start: [1, 1, 1]}\n"
      "  - {id: C, role: follower, start: [2, 2]}\n");
  ASSERT_EQ(spec.kinds.size(), 2u);
  EXPECT_EQ(spec.kinds[0].name, "ugv");  // file order, not sorted
  EXPECT_EQ(spec.kinds[1].name, "uav");
  EXPECT_EQ(spec.kinds[0].dynamics.type, DynamicsType::kUnicycle);
  EXPECT_EQ(spec.kinds[0].sensor_range, 2.0);

  const AgentSpec& a = spec.agents[0];
  EXPECT_EQ(a.kind, "ugv");
  EXPECT_EQ(a.radius, 0.4);                             // agent
  EXPECT_EQ(a.u_max, 0.5);                              // kind
  EXPECT_EQ(a.sensor_range, 2.0);                       // built-in default
  EXPECT_FALSE(a.senses_agents);                        // kind
  EXPECT_EQ(a.dynamics.type, DynamicsType::kUnicycle);  // kind, kept field by field
  EXPECT_EQ(a.dynamics.omega_max, 3.0);                 // kind
  EXPECT_EQ(a.dynamics.lookahead, 0.2);                 // agent
  EXPECT_EQ(a.dynamics.accel_max, 4.0);                 // default

  EXPECT_EQ(spec.agents[1].radius, 0.1);
  EXPECT_FALSE(spec.agents[1].planar);
  EXPECT_EQ(spec.agents[1].u_max, 1.0);
  EXPECT_EQ(spec.agents[2].radius, 0.2);
  EXPECT_TRUE(spec.agents[2].senses_agents);
}

TEST(ScenarioLoader, ReadsEverySection) {
  const ScenarioSpec spec = load(
      "name: full-1\n"
      "description: \"a: full scenario\"\n"
      "seed: 42\n"
      "dt: 0.02\n"
      "duration: 5\n"
      "stop: {goals_reached: true}\n"
      "controller: {k_f: 2, switching: tanh, adaptive: true, k_max: 20}\n"
      "apf: {enabled: false, d_max: 2, d_min: 0.5}\n"
      "agents:\n"
      "  - id: T\n"
      "    role: target\n"
      "    start: [0, 0]\n"
      "    motion: {type: sinusoid, speed: 0.5, amplitude: 1, frequency: 0.1}\n"
      "  - id: L1\n"
      "    role: leader\n"
      "    start_region: {min: [-1, -1], max: [1, 1]}\n"
      "    offset: [1, 0]\n"
      "    reference: T\n"
      "    hears: [T]\n"
      "obstacles:\n"
      "  - {shape: sphere, center: [3, 0, 0], radius: 0.5}\n"
      "  - {id: pole, shape: cylinder, center: [4, 1], radius: 0.2, height: 2}\n"
      "  - {id: wall, shape: box, center: [5, 0], half_extents: [0.1, 2, 1], yaw: 0.5,\n"
      "     motion: {type: velocity, velocity: [0, 0.1]}}\n"
      "graph: {allow: [hull, spanning_tree]}\n"
      "metrics: {settling_tolerance: 0.2}\n"
      "output: {trajectory_every: 10, replay: false, replay_samples: 5000}\n"
      "expect:\n"
      "  formation.final_error: {max: 0.1}\n"
      "  safety.collisions: {equals: 0}\n"
      "  containment.followers_inside: {min: 1, max: 2}\n");
  EXPECT_EQ(spec.description, "a: full scenario");
  EXPECT_EQ(spec.seed, 42u);
  EXPECT_EQ(spec.dt, 0.02);
  EXPECT_TRUE(spec.stop.goals_reached);
  EXPECT_EQ(spec.controller.switching, Switching::kTanh);
  EXPECT_EQ(spec.controller.k_f, 2.0);
  EXPECT_FALSE(spec.apf.enabled);
  EXPECT_EQ(spec.agents[0].motion.type, PathType::kSinusoid);
  EXPECT_EQ(spec.agents[0].motion.speed, 0.5);
  ASSERT_TRUE(spec.agents[1].start_region.has_value());
  EXPECT_EQ(spec.agents[1].start_region->min, (Vec3{-1, -1, 0}));
  EXPECT_EQ(spec.agents[1].reference, "T");
  EXPECT_EQ(spec.agents[1].hears, std::vector<std::string>{"T"});
  ASSERT_EQ(spec.obstacles.size(), 3u);
  EXPECT_EQ(spec.obstacles[0].id, "obstacle0");
  EXPECT_EQ(spec.obstacles[1].shape, ObstacleShape::kCylinder);
  EXPECT_EQ(spec.obstacles[1].height, 2.0);
  EXPECT_EQ(spec.obstacles[2].half_extents, (Vec3{0.1, 2, 1}));
  EXPECT_EQ(spec.obstacles[2].motion.velocity, (Vec3{0, 0.1, 0}));
  EXPECT_EQ(spec.obstacles[2].where.key, "obstacles[2] (id wall)");
  EXPECT_EQ(spec.graph.allow, (std::vector<std::string>{"hull", "spanning_tree"}));
  EXPECT_EQ(spec.metrics.settling_tolerance, 0.2);
  EXPECT_EQ(spec.output.trajectory_every, 10);
  EXPECT_FALSE(spec.output.replay);
  EXPECT_EQ(spec.output.replay_samples, 5000);
  ASSERT_EQ(spec.expect.size(), 3u);
  EXPECT_EQ(spec.expect[0].path, "formation.final_error");
  EXPECT_EQ(spec.expect[0].max, 0.1);
  EXPECT_FALSE(spec.expect[0].min.has_value());
  EXPECT_EQ(spec.expect[1].path, "safety.collisions");
  EXPECT_EQ(spec.expect[1].equals, "0");
  EXPECT_EQ(spec.expect[2].min, 1.0);
  EXPECT_EQ(spec.expect[2].where.line, 31);
  EXPECT_EQ(spec.expect[2].where.key, "expect.containment.followers_inside");
}

TEST(ScenarioLoaderErrors, SyntaxErrorHasFileAndLine) {
  const std::string text = with_agent_line("    radius: 0.3: 4");
  const ScenarioError e = load_error(text);
  EXPECT_EQ(e.where().file, kSource);
  EXPECT_EQ(e.where().line, line_of(text, "radius: 0.3: 4"));
  EXPECT_TRUE(contains(e.message(), "syntax")) << e.what();
  EXPECT_TRUE(contains(e.what(), "test.yaml:9:")) << e.what();
}

TEST(ScenarioLoaderErrors, WrongTypes) {
  expect_error_at("name: t\ndt: fast\nagents: []\n", "dt:", "dt", "expected a number in (0, 1]");
  expect_error_at("name: t\nagents:\n  a: 1\n", "agents:", "agents", "expected a list of agents");
  expect_error_at(with_agent_line("    radius: \"0.3\""), "radius:", "agents[1].radius",
                  "the string '0.3'");
  expect_error_at(with_follower("    role: follower\n    start_region: [0, 1]"), "start_region",
                  "agents[1].start_region", "expected a region");
  expect_error_at(with_agent_line("    planar: yes please"), "planar", "agents[1].planar",
                  "expected true or false");
  expect_error_at("name: t\ncontroller: [1, 2]\nagents: []\n", "controller", "controller",
                  "expected a controller map");
  expect_error_at(with_agent_line("    offset: [1, 2, 3, 4]"), "offset", "agents[1].offset",
                  "[x, y] or [x, y, z]");
  expect_error_at(with_follower("    role: boss\n    start: [0, 0]"), "role: boss",
                  "agents[1].role", "expected one of target|leader|follower");
  expect_error_at("name: t\nseed: -3\nagents: []\n", "seed", "seed", "non-negative integer");
  expect_error_at("name: t\nseed: 1.5\nagents: []\n", "seed", "seed", "non-negative integer");
  expect_error_at(with_agent_line("output: {trajectory_every: 0}"), "output",
                  "output.trajectory_every", "expected an integer in [1, 1000000000], got 0");
  expect_error_at(with_agent_line("output: {replay_samples: 0}"), "output", "output.replay_samples",
                  "expected an integer in [1, 10000000], got 0");
}

TEST(ScenarioLoaderErrors, UnknownKeySuggestsNearest) {
  const std::string text =
      "name: t\n"
      "controller:\n"
      "  k_f: 1\n"
      "  k_ff: 2\n"
      "agents: []\n";
  expect_error_at(text, "k_ff", "controller.k_ff", "unknown key 'k_ff'; did you mean 'k_f'?");
  const ScenarioError e = load_error(text);
  EXPECT_TRUE(contains(e.message(), "valid keys: k_f, gamma")) << e.what();
  expect_error_at(with_agent_line("    raduis: 1"), "raduis", "agents[1].raduis",
                  "did you mean 'radius'?");
  expect_error_at("name: t\nagentz: []\n", "agentz", "agentz", "did you mean 'agents'?");
  // Far from every key: no suggestion, but the list of valid keys.
  const ScenarioError far = load_error("name: t\nzzzzzzzz: 1\n");
  EXPECT_FALSE(contains(far.message(), "did you mean")) << far.what();
  EXPECT_TRUE(contains(far.message(), "valid keys: name, description")) << far.what();
}

TEST(ScenarioLoaderErrors, NonFiniteAndOutOfRangeNumbers) {
  expect_error_at("name: t\ndt: .nan\nagents: []\n", "dt", "dt", "finite");
  expect_error_at("name: t\nduration: .inf\nagents: []\n", "duration", "duration", "finite");
  expect_error_at(with_follower("    role: follower\n    start: [0, -.inf]"), "start: [0, -.inf]",
                  "agents[1].start[1]", "finite");
  expect_error_at(with_agent_line("    radius: -1"), "radius", "agents[1].radius",
                  "expected a number in (0, 1000], got -1");
  expect_error_at("name: t\ndt: 0\nagents: []\n", "dt", "dt", "expected a number in (0, 1], got 0");
  expect_error_at("name: t\ndt: -0.01\nagents: []\n", "dt", "dt", "in (0, 1]");
  expect_error_at("name: t\ndt: 1.5\nagents: []\n", "dt", "dt", "in (0, 1]");
  expect_error_at("name: t\napf:\n  d_max: 0\nagents: []\n", "d_max", "apf.d_max",
                  "expected a number in (0, 1e+06], got 0");
  expect_error_at("name: t\nkinds:\n  ugv:\n    u_max: 0\nagents: []\n", "u_max", "kinds.ugv.u_max",
                  "in (0, 10000]");
  expect_error_at(with_agent_line("    u_max: -2"), "u_max", "agents[1].u_max", "in (0, 10000]");
  expect_error_at(with_agent_line("    sensor_range: 0"), "sensor_range", "agents[1].sensor_range",
                  "expected a number in (0, 1e+06], got 0");
  expect_error_at(with_agent_line("    comm_range: -1"), "comm_range", "agents[1].comm_range",
                  "in [0, 1e+06]");
  expect_error_at("name: t\ncontroller:\n  gamma: -0.1\nagents: []\n", "gamma", "controller.gamma",
                  "in [0, 10000]");
}

TEST(ScenarioLoaderErrors, CrossFieldChecks) {
  expect_error_at("name: t\napf:\n  d_max: 0.5\n  d_min: 0.5\nagents: []\n", "d_min", "apf.d_min",
                  "d_min in (0, d_max)");
  expect_error_at("name: t\ncontroller:\n  k_f: 3\n  k_max: 2\nagents: []\n", "k_max",
                  "controller.k_max", "k_max >= k_f");
  expect_error_at("name: t\nagents: []\n", "agents", "agents", "non-empty list of agents");
  expect_error_at("name: my scenario\nagents: []\n", "name", "name", "letters, digits");
  expect_error_at("description: x\n", "description", "", "missing key 'name'");
  expect_error_at(with_follower("    role: follower\n    start_region: {min: [0, 2], max: [1, 1]}"),
                  "start_region", "agents[1].start_region.max", "max >= min");
  expect_error_at(with_agent_line("    motion: {type: waypoints, speed: 1}"), "motion",
                  "agents[1].motion.type", "non-empty list 'waypoints");
  expect_error_at(with_agent_line("    motion: {type: static, speed: 1}"), "motion",
                  "agents[1].motion.speed", "does not apply to motion type static");
  expect_error_at(with_agent_line("    control: goal"), "control", "agents[1].control",
                  "goal: [x, y, z]");
  expect_error_at(with_agent_line("    kind: ugv"), "kind", "agents[1].kind", "unknown kind 'ugv'");
  expect_error_at(with_agent_line("    reference: L9"), "reference", "agents[1].reference",
                  "unknown agent id 'L9'");
  expect_error_at(with_agent_line("    reference: F1"), "reference", "agents[1].reference",
                  "cannot reference itself");
  expect_error_at(with_agent_line("    radius: 1\n    radius: 2"), "radius: 2", "agents[1].radius",
                  "duplicate key 'radius'");
}

TEST(ScenarioLoaderErrors, DuplicateIds) {
  const std::string agents =
      "name: t\n"
      "agents:\n"
      "  - {id: A, role: leader, start: [0, 0]}\n"
      "  - id: B\n"
      "    role: follower\n"
      "    start: [0, 0]\n"
      "  - role: follower\n"
      "    id: A\n"
      "    start: [0, 0]\n";
  expect_error_at(agents, "    id: A", "agents[2].id", "duplicate agent id 'A' (also agents[0])");
  const std::string obstacles = with_agent_line(
      "obstacles:\n"
      "  - {shape: sphere, center: [0, 0], radius: 1}\n"
      "  - {id: obstacle0, shape: sphere, center: [0, 0], radius: 1}");
  expect_error_at(obstacles, "id: obstacle0", "obstacles[1].id", "duplicate obstacle id");
}

TEST(ScenarioLoaderErrors, HearsMustNameOtherAgents) {
  expect_error_at(with_agent_line("    hears: [L1, L2]"), "hears", "agents[1].hears[1]",
                  "unknown agent id 'L2'; did you mean 'L1'?");
  expect_error_at(with_agent_line("    hears: [F1]"), "hears", "agents[1].hears[0]",
                  "cannot hear itself");
  expect_error_at(with_agent_line("    hears: [L1, L1]"), "hears", "agents[1].hears[1]",
                  "listed twice");
}

TEST(ScenarioLoaderErrors, StartAndStartRegion) {
  expect_error_at(with_agent_line("    start_region: {min: [0, 0], max: [1, 1]}"), "start_region",
                  "agents[1].start_region", "either 'start' or 'start_region', not both");
  const std::string neither =
      "name: t\n"
      "agents:\n"
      "  - id: L1\n"
      "    role: leader\n";
  expect_error_at(neither, "id: L1", "agents[0]", "give 'start: [x, y, z]' or 'start_region");
}

TEST(ScenarioLoaderErrors, ObstacleKeysMustFitTheShape) {
  expect_error_at(
      with_agent_line("obstacles:\n  - shape: sphere\n    center: [0, 0]\n    radius: 1\n"
                      "    half_extents: [1, 1, 1]"),
      "half_extents", "obstacles[0].half_extents", "does not apply to shape sphere");
  expect_error_at(with_agent_line("obstacles:\n  - {shape: box, center: [0, 0]}"), "shape: box",
                  "obstacles[0]", "missing key 'half_extents'");
  expect_error_at(
      with_agent_line("obstacles:\n  - {shape: box, center: [0, 0], half_extents: [1, 0, 1]}"),
      "shape: box", "obstacles[0].half_extents[1]", "in (0, 1e+06]");
  expect_error_at(with_agent_line("obstacles:\n  - {shape: cone, center: [0, 0]}"), "cone",
                  "obstacles[0].shape", "sphere|cylinder|box");
  expect_error_at(with_agent_line("obstacles:\n  - {shape: sphere, center: [0, 0], radius: -1}"),
                  "radius", "obstacles[0].radius", "in (0, 1e+06]");
}

TEST(ScenarioLoaderErrors, ExpectEntries) {
  expect_error_at(with_agent_line("expect:\n  formation.final_error: {}"), "final_error",
                  "expect.formation.final_error", "at least one of min, max, equals");
  expect_error_at(with_agent_line("expect:\n  formation.final_error: {max: .nan}"), "final_error",
                  "expect.formation.final_error.max", "finite");
  expect_error_at(with_agent_line("expect:\n  safety.collisions: {equals: [1]}"), "collisions",
                  "expect.safety.collisions.equals", "single value");
  expect_error_at(with_agent_line("expect:\n  safety.collisions: {maximum: 1}"), "collisions",
                  "expect.safety.collisions.maximum", "did you mean 'max'?");
}

TEST(ScenarioOverrides, ParseSplitsAtFirstEquals) {
  const Override o = parse_override("expect.x.equals=a=b");
  EXPECT_EQ(o.path, "expect.x.equals");
  EXPECT_EQ(o.value, "a=b");
  EXPECT_THROW(parse_override("controller.k_f"), ScenarioError);
  EXPECT_THROW(parse_override("=2"), ScenarioError);
  try {
    parse_override("nothing");
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.where().file, "--set");
    EXPECT_TRUE(contains(e.message(), "KEY=VALUE"));
  }
}

TEST(ScenarioOverrides, SetScalarsAndListElements) {
  const std::string text = with_agent_line("    radius: 0.3");
  const ScenarioSpec spec =
      load(text, {parse_override("controller.k_f=2.5"), parse_override("seed=7"),
                  parse_override("agents.L1.start=[4, 5]"), parse_override("agents.1.radius=0.5"),
                  parse_override("metrics.settling_tolerance=0.3"),
                  parse_override("controller.switching=saturation")});
  EXPECT_EQ(spec.controller.k_f, 2.5);
  EXPECT_EQ(spec.controller.switching, Switching::kSaturation);
  EXPECT_EQ(spec.seed, 7u);
  EXPECT_EQ(*spec.agents[0].start, (Vec3{4, 5, 0}));
  EXPECT_EQ(spec.agents[1].radius, 0.5);
  EXPECT_EQ(spec.metrics.settling_tolerance, 0.3);  // section created by the override
  // Untouched values stay as written.
  EXPECT_EQ(*spec.agents[1].start, (Vec3{1, 0, 0}));
  EXPECT_EQ(spec.controller.k_c, 1.0);
}

TEST(ScenarioOverrides, ReplaceWholeElementAndDottedExpectKey) {
  const std::string text = with_agent_line("expect:\n  formation.final_error: {max: 0.1}");
  const ScenarioSpec spec =
      load(text, {parse_override("agents.F1={id: F2, role: follower, start: [3, 3]}"),
                  parse_override("expect.formation.final_error.max=0.5")});
  EXPECT_EQ(spec.agents[1].id, "F2");
  EXPECT_EQ(*spec.agents[1].start, (Vec3{3, 3, 0}));
  ASSERT_EQ(spec.expect.size(), 1u);
  EXPECT_EQ(spec.expect[0].path, "formation.final_error");
  EXPECT_EQ(spec.expect[0].max, 0.5);
}

TEST(ScenarioOverrides, ErrorsNameTheOverride) {
  const std::string text = with_agent_line("");
  {
    const ScenarioError e = load_error(text, {parse_override("controller.k_ff=2")});
    EXPECT_EQ(e.where().file, "--set controller.k_ff=2");
    EXPECT_EQ(e.where().line, 0);
    EXPECT_EQ(e.where().key, "controller.k_ff");
    EXPECT_TRUE(contains(e.message(), "did you mean 'k_f'?")) << e.what();
  }
  {
    const ScenarioError e = load_error(text, {parse_override("agents.F1.radius=-1")});
    EXPECT_EQ(e.where().file, "--set agents.F1.radius=-1");
    EXPECT_EQ(e.where().key, "agents[1].radius");
    EXPECT_TRUE(contains(e.message(), "expected a number in (0, 1000], got -1")) << e.what();
  }
  {
    // An element replaced by an override: errors inside it name the override too.
    const ScenarioError e = load_error(text, {parse_override("agents.0={id: L1, start: [0, 0]}")});
    EXPECT_EQ(e.where().file, "--set agents.0={id: L1, start: [0, 0]}");
    EXPECT_TRUE(contains(e.message(), "missing key 'role'")) << e.what();
  }
  {
    // Errors elsewhere still point into the file.
    const std::string bad = with_agent_line("    radius: 0");
    const ScenarioError e = load_error(bad, {parse_override("agents.L1.radius=0.5")});
    EXPECT_EQ(e.where().file, kSource);
    EXPECT_EQ(e.where().line, line_of(bad, "radius: 0"));
  }
  {
    // Walking through a scalar is an error of the --set itself.
    const ScenarioError e = load_error("seed: 3\n" + text, {parse_override("seed.x=1")});
    EXPECT_EQ(e.where().file, "--set seed.x=1");
    EXPECT_TRUE(contains(e.message(), "single value")) << e.what();
  }
  {
    // A key the override had to create is the override's: here `seed` became a map.
    const ScenarioError e = load_error(text, {parse_override("seed.x=1")});
    EXPECT_EQ(e.where().file, "--set seed.x=1");
    EXPECT_EQ(e.where().key, "seed");
    EXPECT_TRUE(contains(e.message(), "non-negative integer")) << e.what();
  }
  EXPECT_EQ(load_error(text, {parse_override("agents.5.radius=1")}).where().file,
            "--set agents.5.radius=1");
  const ScenarioError by_id = load_error(text, {parse_override("agents.F9.radius=1")});
  EXPECT_EQ(by_id.where().file, "--set agents.F9.radius=1");
  EXPECT_TRUE(contains(by_id.message(), "L1, F1")) << by_id.what();
  EXPECT_EQ(load_error(text, {parse_override("dt=[1, 2")}).where().file, "--set dt=[1, 2");
}

TEST(ScenarioResolvedYaml, RoundTripsExactly) {
  const std::string text =
      "name: round\n"
      "description: \"quotes \\\" and: colons, # not a comment\"\n"
      "seed: 18446744073709551615\n"
      "dt: 0.005\n"
      "duration: 12.5\n"
      "controller: {k_f: 0.30000000000000004, switching: saturation, boundary_layer: 1e-7}\n"
      "apf: {d_safe: 0, d_max: 1.5}\n"
      "kinds:\n"
      "  zeta: {radius: 0.3, dynamics: {type: double_integrator, accel_max: 2}}\n"
      "  alpha: {comm_range: 3}\n"
      "agents:\n"
      "  - id: T\n"
      "    role: target\n"
      "    start: [0, 0, 1]\n"
      "    motion: {type: waypoints, speed: 0.5, waypoints: [[1, 1], [2, 0, 1]], loop: true}\n"
      "  - id: L1\n"
      "    role: leader\n"
      "    kind: zeta\n"
      "    u_max: 0.7\n"
      "    start_region: {min: [-1, -1], max: [1, 1]}\n"
      "    offset: [1, -0.1]\n"
      "    reference: T\n"
      "    hears: [T]\n"
      "  - id: G\n"
      "    role: follower\n"
      "    kind: alpha\n"
      "    control: goal\n"
      "    goal: [9, 9]\n"
      "    start: [0, 0]\n"
      "    heading: 1.25\n"
      "    hears: [L1]\n"
      "    hears_only_listed: true\n"
      "obstacles:\n"
      "  - {shape: sphere, center: [3, 0], radius: 0.5, motion: {type: sinusoid, amplitude: 1}}\n"
      "  - {id: c, shape: cylinder, center: [4, 1], radius: 0.2}\n"
      "  - {id: w, shape: box, center: [5, 0], half_extents: [0.1, 2, 1], yaw: -0.5}\n"
      "scaling: {enabled: true, look_ahead: 2.5, stations: 3, margin: 0, min_factor: 1,\n"
      "          rate: 0.30000000000000004}\n"
      "faults:\n"
      "  - {agent: L1, at: 2.5, mode: drift, drift_velocity: [0.1, -0.2]}\n"
      "  - {agent: G, at: 0}\n"
      "resilience:\n"
      "  heartbeat_timeout: 0.25\n"
      "  reconfigure: true\n"
      "  elect_leader: true\n"
      "  formations:\n"
      "    - [[0, 0]]\n"
      "    - [[-0.5, 0], [0.5, 0, 1e-9]]\n"
      "graph: {allow: [leader_reachable]}\n"
      "expect:\n"
      "  formation.final_error: {min: 0, max: 0.1}\n"
      "  scenario: {equals: round}\n";
  const ScenarioSpec first = load(text);
  const std::string yaml = to_resolved_yaml(first);
  const ScenarioSpec second = load_scenario_text(yaml, "resolved.yaml");
  EXPECT_EQ(to_resolved_yaml(second), yaml);

  EXPECT_EQ(second.description, first.description);
  EXPECT_EQ(second.seed, 18446744073709551615u);
  EXPECT_EQ(second.controller.k_f, 0.1 + 0.2);  // exact, not 0.3
  EXPECT_EQ(second.controller.boundary_layer, 1e-7);
  EXPECT_EQ(second.kinds.size(), 2u);
  EXPECT_EQ(second.kinds[0].name, "zeta");
  EXPECT_EQ(second.kinds[0].dynamics.type, DynamicsType::kDoubleIntegrator);
  EXPECT_EQ(second.agents[0].motion.waypoints.size(), 2u);
  EXPECT_EQ(second.agents[0].motion.waypoints[1], (Vec3{2, 0, 1}));
  EXPECT_TRUE(second.agents[0].motion.loop);
  EXPECT_EQ(second.agents[1].kind, "zeta");
  EXPECT_EQ(second.agents[1].radius, 0.3);
  EXPECT_EQ(second.agents[1].u_max, 0.7);
  EXPECT_EQ(second.agents[1].dynamics.accel_max, 2.0);
  EXPECT_EQ(second.agents[1].start_region->max, (Vec3{1, 1, 0}));
  EXPECT_FALSE(second.agents[1].start.has_value());
  EXPECT_EQ(second.agents[1].offset, (Vec3{1, -0.1, 0}));
  EXPECT_EQ(second.agents[1].reference, "T");
  EXPECT_EQ(second.agents[2].comm_range, 3.0);
  EXPECT_EQ(second.agents[2].control, ControlLaw::kGoal);
  EXPECT_EQ(second.agents[2].heading, 1.25);
  EXPECT_TRUE(second.agents[2].hears_only_listed);
  EXPECT_FALSE(second.agents[1].hears_only_listed);
  EXPECT_FALSE(second.mission.has_value());
  EXPECT_EQ(second.obstacles[0].id, "obstacle0");
  EXPECT_EQ(second.obstacles[0].motion.amplitude, 1.0);
  EXPECT_EQ(second.obstacles[2].yaw, -0.5);
  EXPECT_TRUE(second.scaling.enabled);
  EXPECT_EQ(second.scaling.look_ahead, 2.5);
  EXPECT_EQ(second.scaling.stations, 3);
  EXPECT_EQ(second.scaling.margin, 0.0);
  EXPECT_EQ(second.scaling.min_factor, 1.0);
  EXPECT_EQ(second.scaling.rate, 0.1 + 0.2);
  ASSERT_EQ(second.faults.size(), 2u);
  EXPECT_EQ(second.faults[0].agent, "L1");
  EXPECT_EQ(second.faults[0].at, 2.5);
  EXPECT_EQ(second.faults[0].mode, FaultMode::kDrift);
  EXPECT_EQ(second.faults[0].drift_velocity, (Vec3{0.1, -0.2, 0}));
  EXPECT_EQ(second.faults[1].agent, "G");
  EXPECT_EQ(second.faults[1].at, 0.0);
  EXPECT_EQ(second.faults[1].mode, FaultMode::kStop);
  EXPECT_EQ(second.faults[1].drift_velocity, (Vec3{}));
  EXPECT_EQ(second.faults[1].where.key, "faults[1]");
  EXPECT_EQ(second.resilience.heartbeat_timeout, 0.25);
  EXPECT_TRUE(second.resilience.reconfigure);
  EXPECT_TRUE(second.resilience.elect_leader);
  EXPECT_EQ(second.resilience.formations, first.resilience.formations);
  ASSERT_EQ(second.resilience.formations.size(), 2u);
  EXPECT_EQ(second.resilience.formations[1][1], (Vec3{0.5, 0, 1e-9}));
  EXPECT_EQ(second.graph.allow, std::vector<std::string>{"leader_reachable"});
  ASSERT_EQ(second.expect.size(), 2u);
  EXPECT_EQ(second.expect[0].min, 0.0);
  EXPECT_EQ(second.expect[1].equals, "round");
  EXPECT_EQ(second.source, "resolved.yaml");
}

// A scenario of generated swarms only; `lines` are the keys of `generate:` after `swarms: 2`.
std::string generated(const std::string& lines = "") {
  return "name: gen\n"
         "kinds:\n"
         "  ugv: {radius: 0.3}\n"
         "generate:\n"
         "  swarms: 2\n" +
         lines + "\n";
}

TEST(ScenarioGenerate, DefaultsWhenAbsent) {
  const GenerateSpec g = load(kMinimal).generate;
  EXPECT_EQ(g.swarms, 0);
  EXPECT_EQ(g.leaders, 4);
  EXPECT_EQ(g.followers, 5);
  EXPECT_EQ(g.spacing, 12.0);
  EXPECT_EQ(g.formation_radius, 2.5);
  EXPECT_EQ(g.obstacle_radius, 0.6);
  EXPECT_EQ(g.speed, 0.3);
  EXPECT_EQ(g.amplitude, 1.0);
  EXPECT_EQ(g.frequency, 0.05);
  EXPECT_EQ(g.kind, "");
}

TEST(ScenarioGenerate, ReadsEveryKey) {
  const ScenarioSpec spec =
      load(generated("  leaders: 6\n"
                     "  followers: 0\n"
                     "  spacing: 20\n"
                     "  formation_radius: 4\n"
                     "  obstacle_radius: 0\n"
                     "  speed: 0\n"
                     "  amplitude: 0.5\n"
                     "  frequency: 0.2\n"
                     "  kind: ugv"));
  EXPECT_TRUE(spec.agents.empty());
  const GenerateSpec& g = spec.generate;
  EXPECT_EQ(g.swarms, 2);
  EXPECT_EQ(g.leaders, 6);
  EXPECT_EQ(g.followers, 0);
  EXPECT_EQ(g.spacing, 20.0);
  EXPECT_EQ(g.formation_radius, 4.0);
  EXPECT_EQ(g.obstacle_radius, 0.0);
  EXPECT_EQ(g.speed, 0.0);
  EXPECT_EQ(g.amplitude, 0.5);
  EXPECT_EQ(g.frequency, 0.2);
  EXPECT_EQ(g.kind, "ugv");
  // Other keys keep their defaults; file agents come as written.
  EXPECT_EQ(load(generated("  followers: 1")).generate.leaders, 4);
  EXPECT_EQ(load(kMinimal + "generate: {swarms: 1}\n").agents.size(), 1u);
}

TEST(ScenarioGenerate, RangeErrors) {
  expect_error_at("name: t\ngenerate:\n  swarms: -1\n", "swarms: -1", "generate.swarms",
                  "expected an integer in [0, 3333333], got -1");
  expect_error_at(generated("  swarm: 3"), "swarm:", "generate.swarm", "did you mean 'swarms'?");
  expect_error_at("name: t\ngenerate:\n  swarms: 1.5\n", "swarms", "generate.swarms",
                  "expected an integer in [0, 3333333]");
  expect_error_at(generated("  leaders: 1"), "leaders", "generate.leaders",
                  "expected an integer in [2, 1000], got 1");
  expect_error_at(generated("  followers: -2"), "followers", "generate.followers",
                  "expected an integer in [0, 1000], got -2");
  expect_error_at(generated("  formation_radius: 0"), "formation_radius",
                  "generate.formation_radius", "expected a number in (0, 1e+06], got 0");
  expect_error_at(generated("  obstacle_radius: -0.1"), "obstacle_radius",
                  "generate.obstacle_radius", "in [0, 1e+06]");
  expect_error_at(generated("  speed: -1"), "speed", "generate.speed", "in [0, 10000]");
  expect_error_at(generated("  amplitude: .inf"), "amplitude", "generate.amplitude", "finite");
  expect_error_at(generated("  frequency: .nan"), "frequency", "generate.frequency", "finite");
  expect_error_at(generated("  kind: ugb"), "kind: ugb", "generate.kind",
                  "unknown kind 'ugb'; did you mean 'ugv'?");
  // spacing > 2 * (formation_radius + 1), reported at spacing with the bound.
  expect_error_at(generated("  formation_radius: 2\n  spacing: 6"), "spacing", "generate.spacing",
                  "expected spacing > 2 * (formation_radius + 1) = 6, got 6");
  // With the default spacing (12) the culprit is formation_radius.
  expect_error_at(generated("  formation_radius: 5"), "formation_radius",
                  "generate.formation_radius", "formation_radius < spacing / 2 - 1 = 5");
  // obstacle_radius < spacing / 2 - formation_radius - 1 = 10 / 2 - 2 - 1 = 2.
  expect_error_at(generated("  spacing: 10\n  formation_radius: 2\n  obstacle_radius: 2"),
                  "obstacle_radius", "generate.obstacle_radius",
                  "expected obstacle_radius < spacing / 2 - formation_radius - 1 = 2");
  // The default obstacle_radius (0.6) no longer fits: reported at spacing.
  expect_error_at(generated("  spacing: 7.2\n  formation_radius: 2.5"), "spacing",
                  "generate.spacing", "the default obstacle_radius 0.6");
  // obstacle_radius 0 (no obstacles) fits any valid spacing.
  EXPECT_EQ(load(generated("  spacing: 7.2\n  obstacle_radius: 0")).generate.spacing, 7.2);
}

TEST(ScenarioGenerate, AgentsMayBeEmptyOnlyWithSwarms) {
  EXPECT_TRUE(load("name: t\ngenerate: {swarms: 1}\n").agents.empty());
  EXPECT_TRUE(load("name: t\nagents: []\ngenerate: {swarms: 1}\n").agents.empty());
  expect_error_at("name: t\nagents: []\ngenerate: {swarms: 0}\n", "agents", "agents",
                  "non-empty list of agents, got an empty list; or generate");
  const ScenarioError missing = load_error("name: t\ngenerate: {leaders: 3}\n");
  EXPECT_EQ(missing.where().line, 1);
  EXPECT_TRUE(contains(missing.message(), "missing key 'agents'")) << missing.what();
  EXPECT_TRUE(contains(missing.message(), "generate: {swarms: N}")) << missing.what();
  // An agents list that is there is still checked.
  expect_error_at("name: t\nagents: {}\ngenerate: {swarms: 1}\n", "agents", "agents",
                  "expected a list of agents");
}

TEST(ScenarioGenerate, Override) {
  const ScenarioSpec spec = load(kMinimal, {parse_override("generate.swarms=1000")});
  EXPECT_EQ(spec.generate.swarms, 1000);
  EXPECT_EQ(spec.generate.leaders, 4);
  const ScenarioSpec only = load("name: t\nagents: []\n", {parse_override("generate.swarms=3"),
                                                           parse_override("generate.spacing=30")});
  EXPECT_EQ(only.generate.swarms, 3);
  EXPECT_EQ(only.generate.spacing, 30.0);
  const ScenarioSpec replaced =
      load(generated("  leaders: 3"), {parse_override("generate.leaders=8")});
  EXPECT_EQ(replaced.generate.leaders, 8);
  EXPECT_EQ(replaced.generate.swarms, 2);
  const ScenarioError e = load_error(kMinimal, {parse_override("generate.swarms=-1")});
  EXPECT_EQ(e.where().file, "--set generate.swarms=-1");
  EXPECT_EQ(e.where().key, "generate.swarms");
  EXPECT_TRUE(contains(e.message(), "integer in [0, 3333333]")) << e.what();
}

TEST(ScenarioGenerate, RoundTrips) {
  const std::string text = generated(
      "  leaders: 3\n"
      "  followers: 7\n"
      "  spacing: 15.5\n"
      "  formation_radius: 0.30000000000000004\n"
      "  obstacle_radius: 1.25\n"
      "  speed: 0.7\n"
      "  amplitude: 2\n"
      "  frequency: 1e-3\n"
      "  kind: ugv");
  const ScenarioSpec first = load(text);
  const std::string yaml = to_resolved_yaml(first);
  EXPECT_TRUE(contains(yaml, "generate:\n  swarms: 2\n  leaders: 3\n")) << yaml;
  const ScenarioSpec second = load_scenario_text(yaml, "resolved.yaml");
  EXPECT_EQ(to_resolved_yaml(second), yaml);
  const GenerateSpec& a = first.generate;
  const GenerateSpec& b = second.generate;
  EXPECT_EQ(b.swarms, a.swarms);
  EXPECT_EQ(b.leaders, a.leaders);
  EXPECT_EQ(b.followers, a.followers);
  EXPECT_EQ(b.spacing, a.spacing);
  EXPECT_EQ(b.formation_radius, 0.1 + 0.2);
  EXPECT_EQ(b.obstacle_radius, a.obstacle_radius);
  EXPECT_EQ(b.speed, a.speed);
  EXPECT_EQ(b.amplitude, a.amplitude);
  EXPECT_EQ(b.frequency, 1e-3);
  EXPECT_EQ(b.kind, "ugv");
  EXPECT_TRUE(second.agents.empty());
  // Defaults are written out too, and an empty kind reads back as "".
  const ScenarioSpec plain = load_scenario_text(to_resolved_yaml(load(kMinimal)), "r.yaml");
  EXPECT_EQ(plain.generate.swarms, 0);
  EXPECT_EQ(plain.generate.kind, "");
  EXPECT_EQ(plain.generate.frequency, 0.05);
}

TEST(ScenarioResilience, DefaultsWhenAbsent) {
  const ScenarioSpec spec = load(kMinimal);
  const ScalingSpec& s = spec.scaling;
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.look_ahead, 3.0);
  EXPECT_EQ(s.stations, 7);
  EXPECT_EQ(s.margin, 0.1);
  EXPECT_EQ(s.min_factor, 0.2);
  EXPECT_EQ(s.rate, 0.5);
  EXPECT_TRUE(spec.faults.empty());
  const ResilienceSpec& r = spec.resilience;
  EXPECT_EQ(r.heartbeat_timeout, 0.5);
  EXPECT_FALSE(r.reconfigure);
  EXPECT_FALSE(r.elect_leader);
  EXPECT_TRUE(r.formations.empty());
  // Empty sections keep every default too.
  const ScenarioSpec empty = load(kMinimal + "scaling: {}\nfaults: []\nresilience: {}\n");
  EXPECT_EQ(empty.scaling.stations, 7);
  EXPECT_TRUE(empty.faults.empty());
  EXPECT_EQ(empty.resilience.heartbeat_timeout, 0.5);
}

TEST(ScenarioResilience, ReadsEveryKey) {
  const std::string text = with_agent_line(
      "scaling:\n"
      "  enabled: true\n"
      "  look_ahead: 4\n"
      "  stations: 1\n"
      "  margin: 0.25\n"
      "  min_factor: 0.5\n"
      "  rate: 2\n"
      "faults:\n"
      "  - agent: F1\n"
      "    at: 3\n"
      "    mode: drift\n"
      "    drift_velocity: [0.1, 0, -0.1]\n"
      "  - {agent: L1, at: 0, mode: stop}\n"
      "resilience:\n"
      "  heartbeat_timeout: 0.2\n"
      "  reconfigure: true\n"
      "  elect_leader: true\n"
      "  formations:\n"
      "    - [[0, 0]]\n"
      "    - [[0, 1], [0, -1, 2]]\n"
      "    - [[1, 0], [-1, 1], [-1, -1]]");
  const ScenarioSpec spec = load(text);
  const ScalingSpec& s = spec.scaling;
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.look_ahead, 4.0);
  EXPECT_EQ(s.stations, 1);
  EXPECT_EQ(s.margin, 0.25);
  EXPECT_EQ(s.min_factor, 0.5);
  EXPECT_EQ(s.rate, 2.0);
  ASSERT_EQ(spec.faults.size(), 2u);
  const FaultSpec& f = spec.faults[0];
  EXPECT_EQ(f.agent, "F1");
  EXPECT_EQ(f.at, 3.0);
  EXPECT_EQ(f.mode, FaultMode::kDrift);
  EXPECT_EQ(f.drift_velocity, (Vec3{0.1, 0, -0.1}));
  EXPECT_EQ(f.where.file, kSource);
  EXPECT_EQ(f.where.line, line_of(text, "agent: F1"));
  EXPECT_EQ(f.where.column, 5);
  EXPECT_EQ(f.where.key, "faults[0]");
  EXPECT_EQ(spec.faults[1].agent, "L1");
  EXPECT_EQ(spec.faults[1].mode, FaultMode::kStop);
  EXPECT_EQ(spec.faults[1].where.line, line_of(text, "agent: L1"));
  EXPECT_EQ(spec.faults[1].where.key, "faults[1]");
  const ResilienceSpec& r = spec.resilience;
  EXPECT_EQ(r.heartbeat_timeout, 0.2);
  EXPECT_TRUE(r.reconfigure);
  EXPECT_TRUE(r.elect_leader);
  ASSERT_EQ(r.formations.size(), 3u);
  EXPECT_EQ(r.formations[0], (std::vector<Vec3>{{0, 0, 0}}));
  EXPECT_EQ(r.formations[1], (std::vector<Vec3>{{0, 1, 0}, {0, -1, 2}}));
  EXPECT_EQ(r.formations[2].size(), 3u);
  EXPECT_EQ(r.formations[2][2], (Vec3{-1, -1, 0}));
  // Mode defaults to stop; the names come from one table.
  EXPECT_EQ(load(with_agent_line("faults: [{agent: L1, at: 1}]")).faults[0].mode, FaultMode::kStop);
  EXPECT_STREQ(to_string(FaultMode::kStop), "stop");
  EXPECT_STREQ(to_string(FaultMode::kDrift), "drift");
}

TEST(ScenarioResilience, ScalingErrors) {
  expect_error_at(with_agent_line("scaling: [1]"), "scaling", "scaling", "expected a scaling map");
  expect_error_at(with_agent_line("scaling:\n  look_ahed: 2"), "look_ahed", "scaling.look_ahed",
                  "unknown key 'look_ahed'; did you mean 'look_ahead'?");
  expect_error_at(with_agent_line("scaling:\n  enabled: on"), "enabled", "scaling.enabled",
                  "expected true or false");
  expect_error_at(with_agent_line("scaling:\n  look_ahead: 0"), "look_ahead", "scaling.look_ahead",
                  "expected a number in (0, 1e+06], got 0");
  expect_error_at(with_agent_line("scaling:\n  look_ahead: .inf"), "look_ahead",
                  "scaling.look_ahead", "finite");
  expect_error_at(with_agent_line("scaling:\n  stations: 0"), "stations", "scaling.stations",
                  "expected an integer in [1, 1000], got 0");
  expect_error_at(with_agent_line("scaling:\n  stations: 2.5"), "stations", "scaling.stations",
                  "expected an integer in [1, 1000], got '2.5'");
  expect_error_at(with_agent_line("scaling:\n  margin: -0.1"), "margin", "scaling.margin",
                  "expected a number in [0, 1e+06], got -0.1");
  expect_error_at(with_agent_line("scaling:\n  min_factor: 0"), "min_factor", "scaling.min_factor",
                  "expected a number in (0, 1], got 0");
  expect_error_at(with_agent_line("scaling:\n  min_factor: 1.5"), "min_factor",
                  "scaling.min_factor", "in (0, 1]");
  expect_error_at(with_agent_line("scaling:\n  rate: 0"), "rate", "scaling.rate",
                  "expected a number in (0, 10000], got 0");
  expect_error_at(with_agent_line("scaling:\n  rate: .nan"), "rate", "scaling.rate", "finite");
  EXPECT_EQ(load(with_agent_line("scaling: {min_factor: 1}")).scaling.min_factor, 1.0);
}

TEST(ScenarioResilience, FaultErrors) {
  expect_error_at(with_agent_line("faults: {agent: L1}"), "faults", "faults",
                  "expected a list of faults");
  expect_error_at(with_agent_line("faults:\n  - [L1, 2]"), "[L1, 2]", "faults[0]",
                  "expected a fault map");
  expect_error_at(with_agent_line("faults:\n  - {agent: L1, at: 1, when: 2}"), "when",
                  "faults[0].when", "unknown key 'when'");
  expect_error_at(with_agent_line("faults:\n  - {at: 1}"), "at: 1", "faults[0]",
                  "missing key 'agent'");
  expect_error_at(with_agent_line("faults:\n  - {agent: L1}"), "agent: L1", "faults[0]",
                  "missing key 'at'");
  expect_error_at(with_agent_line("faults:\n  - {agent: L1, at: -1}"), "at: -1", "faults[0].at",
                  "expected a number in [0, 1e+07], got -1");
  expect_error_at(with_agent_line("faults:\n  - {agent: L1, at: .inf}"), "at: .inf", "faults[0].at",
                  "finite");
  expect_error_at(with_agent_line("faults:\n  - {agent: L1, at: 1, mode: crash}"), "crash",
                  "faults[0].mode", "expected one of stop|drift, got 'crash'");
  expect_error_at(with_agent_line("faults:\n  - {agent: L1, at: 1, mode: drift,\n"
                                  "     drift_velocity: [1, .nan]}"),
                  "drift_velocity", "faults[0].drift_velocity[1]", "finite");
}

TEST(ScenarioResilience, FaultMustNameAnAgent) {
  const std::string near = with_agent_line(
      "faults:\n"
      "  - agent: F1\n"
      "    at: 1\n"
      "  - at: 2\n"
      "    agent: F2\n");
  expect_error_at(near, "agent: F2", "faults[1].agent",
                  "unknown agent id 'F2'; did you mean 'F1'?");
  const ScenarioError e = load_error(near);
  EXPECT_TRUE(contains(e.message(), "agents: L1, F1")) << e.what();
  const ScenarioError far = load_error(with_agent_line("faults: [{agent: zzzzzz, at: 1}]"));
  EXPECT_FALSE(contains(far.message(), "did you mean")) << far.what();
  EXPECT_TRUE(contains(far.message(), "agents: L1, F1")) << far.what();
  // Generated agents have no written id to name.
  expect_error_at("name: t\ngenerate: {swarms: 1}\nfaults: [{agent: s0.L1, at: 1}]\n", "faults",
                  "faults[0].agent", "no agents are listed under 'agents'");
}

TEST(ScenarioResilience, OneFaultPerAgent) {
  const std::string text = with_agent_line(
      "faults:\n"
      "  - {agent: L1, at: 1}\n"
      "  - {agent: F1, at: 2}\n"
      "  - {agent: L1, at: 3, mode: drift}\n");
  expect_error_at(text, "at: 3", "faults[2].agent",
                  "agent 'L1' already has a fault (faults[0]); give each agent at most one fault");
}

TEST(ScenarioResilience, DriftVelocityOnlyWithModeDrift) {
  expect_error_at(with_agent_line("faults:\n"
                                  "  - agent: L1\n"
                                  "    at: 1\n"
                                  "    mode: stop\n"
                                  "    drift_velocity: [1, 0]"),
                  "drift_velocity", "faults[0].drift_velocity",
                  "key 'drift_velocity' does not apply to fault mode stop");
  // Also when stop is the default.
  const ScenarioError e =
      load_error(with_agent_line("faults: [{agent: L1, at: 1, drift_velocity: [1, 0]}]"));
  EXPECT_EQ(e.where().key, "faults[0].drift_velocity");
  EXPECT_TRUE(contains(e.message(), "mode: drift")) << e.what();
  EXPECT_TRUE(contains(e.message(), "valid keys here: agent, at, mode")) << e.what();
}

TEST(ScenarioResilience, ResilienceErrors) {
  expect_error_at(with_agent_line("resilience: 1"), "resilience", "resilience",
                  "expected a resilience map");
  expect_error_at(with_agent_line("resilience:\n  heartbeat: 1"), "heartbeat",
                  "resilience.heartbeat", "did you mean 'heartbeat_timeout'?");
  expect_error_at(with_agent_line("resilience:\n  heartbeat_timeout: 0"), "heartbeat_timeout",
                  "resilience.heartbeat_timeout", "expected a number in (0, 1e+07], got 0");
  expect_error_at(with_agent_line("resilience:\n  heartbeat_timeout: -.inf"), "heartbeat_timeout",
                  "resilience.heartbeat_timeout", "finite");
  expect_error_at(with_agent_line("resilience:\n  reconfigure: 1"), "reconfigure",
                  "resilience.reconfigure", "expected true or false");
  expect_error_at(with_agent_line("resilience:\n  elect_leader: \"true\""), "elect_leader",
                  "resilience.elect_leader", "expected true or false");
  expect_error_at(with_agent_line("resilience:\n  formations: {a: 1}"), "formations",
                  "resilience.formations", "expected a list of formations");
  expect_error_at(with_agent_line("resilience:\n  formations:\n    - [[0, 0]]\n    - 3"), "- 3",
                  "resilience.formations[1]", "expected a list of exactly 2 points");
  expect_error_at(
      with_agent_line("resilience:\n  formations:\n    - [[0, 0]]\n    - [[0, 1], [0, -1, 0, 1]]"),
      "[0, -1, 0, 1]", "resilience.formations[1][1]", "[x, y] or [x, y, z], got a list of 4");
  expect_error_at(with_agent_line("resilience:\n  formations:\n    - [[0, .nan]]"), ".nan",
                  "resilience.formations[0][0][1]", "finite");
  expect_error_at(with_agent_line("resilience:\n  formations:\n    - [[0, 0]]\n    - [[0, 1], 2]"),
                  "[[0, 1], 2]", "resilience.formations[1][1]", "[x, y] or [x, y, z], got '2'");
}

TEST(ScenarioResilience, FormationEntryNeedsKPlusOnePoints) {
  const std::string text = with_agent_line(
      "resilience:\n"
      "  formations:\n"
      "    - [[0, 0]]\n"
      "    - [[0, 1], [0, -1]]\n"
      "    - [[1, 0], [-1, 1]]\n"
      "    - [[1, 0], [-1, 1], [-1, -1], [0, 0]]\n");
  expect_error_at(text, "[[1, 0], [-1, 1]]", "resilience.formations[2]",
                  "expected exactly 3 points (entry k is the formation for k + 1 followers, so "
                  "formations[2] has 3), got 2 points");
  const std::string two = with_agent_line("resilience:\n  formations:\n    - [[0, 0], [1, 0]]");
  expect_error_at(two, "[[0, 0], [1, 0]]", "resilience.formations[0]",
                  "expected exactly 1 point (entry k is the formation for k + 1 followers, so "
                  "formations[0] has 1), got 2 points");
  expect_error_at(with_agent_line("resilience:\n  formations:\n    - []"), "- []",
                  "resilience.formations[0]", "got 0 points");
  // A bare point where a list of one point belongs.
  expect_error_at(with_agent_line("resilience:\n  formations:\n    - [0, 0]"), "- [0, 0]",
                  "resilience.formations[0]",
                  "got a single point (a list of 2 numbers); write one point as [[x, y, z]]");
  EXPECT_TRUE(load(with_agent_line("resilience: {formations: []}")).resilience.formations.empty());
}

TEST(ScenarioResilience, Overrides) {
  const std::string text = with_agent_line("faults: [{agent: F1, at: 1}]");
  const ScenarioSpec spec =
      load(text, {parse_override("scaling.enabled=true"),
                  parse_override("resilience.heartbeat_timeout=0.2"),
                  parse_override("resilience.formations=[[[0, 0]], [[0, 1], [0, -1]]]"),
                  parse_override("faults.F1.at=4"), parse_override("faults.0.mode=drift"),
                  parse_override("faults.F1.drift_velocity=[0, 0.5]")});
  EXPECT_TRUE(spec.scaling.enabled);  // section created by the override
  EXPECT_EQ(spec.scaling.look_ahead, 3.0);
  EXPECT_EQ(spec.resilience.heartbeat_timeout, 0.2);
  EXPECT_FALSE(spec.resilience.reconfigure);
  EXPECT_EQ(spec.resilience.formations.size(), 2u);
  ASSERT_EQ(spec.faults.size(), 1u);
  EXPECT_EQ(spec.faults[0].at, 4.0);
  EXPECT_EQ(spec.faults[0].mode, FaultMode::kDrift);
  EXPECT_EQ(spec.faults[0].drift_velocity, (Vec3{0, 0.5, 0}));
  // A fault can be added by an override too.
  const ScenarioSpec added =
      load(with_agent_line(""), {parse_override("faults=[{agent: L1, at: 2}]")});
  ASSERT_EQ(added.faults.size(), 1u);
  EXPECT_EQ(added.faults[0].where.file, "--set faults=[{agent: L1, at: 2}]");
  EXPECT_EQ(added.faults[0].where.key, "faults[0]");
  {
    const ScenarioError e =
        load_error(with_agent_line(""), {parse_override("resilience.heartbeat_timeout=0")});
    EXPECT_EQ(e.where().file, "--set resilience.heartbeat_timeout=0");
    EXPECT_EQ(e.where().key, "resilience.heartbeat_timeout");
    EXPECT_TRUE(contains(e.message(), "expected a number in (0, 1e+07], got 0")) << e.what();
  }
  {
    const ScenarioError e = load_error(text, {parse_override("faults.L1.at=2")});
    EXPECT_EQ(e.where().file, "--set faults.L1.at=2");
    EXPECT_TRUE(contains(e.message(), "no element with agent 'L1'")) << e.what();
    EXPECT_TRUE(contains(e.message(), "one of the agents: F1")) << e.what();
  }
  {
    const ScenarioError e = load_error(with_agent_line(""), {parse_override("scaling.stations=0")});
    EXPECT_EQ(e.where().file, "--set scaling.stations=0");
    EXPECT_EQ(e.where().key, "scaling.stations");
  }
}

TEST(ScenarioResilience, RoundTrips) {
  // Defaults are written out, and read back equal.
  const std::string plain = to_resolved_yaml(load(kMinimal));
  EXPECT_TRUE(contains(plain,
                       "scaling:\n  enabled: false\n  look_ahead: 3\n  stations: 7\n  margin: 0.1\n"
                       "  min_factor: 0.2\n  rate: 0.5\nfaults: []\nresilience:\n"
                       "  heartbeat_timeout: 0.5\n  reconfigure: false\n  elect_leader: false\n"
                       "  formations: []\n"))
      << plain;
  const ScenarioSpec back = load_scenario_text(plain, "r.yaml");
  EXPECT_EQ(to_resolved_yaml(back), plain);
  EXPECT_EQ(back.scaling.stations, 7);
  EXPECT_TRUE(back.faults.empty());
  EXPECT_TRUE(back.resilience.formations.empty());

  const ScenarioSpec first = load(with_agent_line(
      "faults:\n"
      "  - {agent: F1, at: 0.1, mode: drift, drift_velocity: [0.30000000000000004, 0, -1]}\n"
      "  - {agent: L1, at: 7}\n"
      "resilience:\n"
      "  formations: [[[0, 0]], [[0, 1], [0, -1]]]\n"));
  const std::string yaml = to_resolved_yaml(first);
  // A stop fault is written without drift_velocity, which its mode does not allow.
  EXPECT_TRUE(contains(yaml, "  - agent: \"L1\"\n    at: 7\n    mode: stop\nresilience:")) << yaml;
  EXPECT_TRUE(contains(yaml, "  formations:\n    - [[0, 0, 0]]\n    - [[0, 1, 0], [0, -1, 0]]\n"))
      << yaml;
  const ScenarioSpec second = load_scenario_text(yaml, "resolved.yaml");
  EXPECT_EQ(to_resolved_yaml(second), yaml);
  ASSERT_EQ(second.faults.size(), 2u);
  EXPECT_EQ(second.faults[0].agent, "F1");
  EXPECT_EQ(second.faults[0].at, 0.1);
  EXPECT_EQ(second.faults[0].mode, FaultMode::kDrift);
  EXPECT_EQ(second.faults[0].drift_velocity, (Vec3{0.1 + 0.2, 0, -1}));
  EXPECT_EQ(second.faults[1].mode, FaultMode::kStop);
  EXPECT_EQ(second.resilience.formations, first.resilience.formations);
}

// Two explorers, four rescuers and a lost robot that hears two of them only; `mission` are the
// lines of the `mission:` section (kMissionLines when not given).
const std::string kMissionLines =
    "  explorers: [E1, E2]\n"
    "  rescuers: [R1, R2, R3, R4]\n"
    "  lost: [P1]\n"
    "  area: {min: [0, 0], max: [40, 30]}\n"
    "  safe_zone: [-5, 0]\n";

const std::string kMissionAgents =
    "name: rescue\n"
    "agents:\n"
    "  - {id: E1, role: target, control: mission, start: [0, 0]}\n"
    "  - {id: E2, role: target, control: mission, start: [10, 0]}\n"
    "  - {id: R1, role: leader, start: [1, 0]}\n"
    "  - {id: R2, role: leader, start: [2, 0]}\n"
    "  - {id: R3, role: leader, start: [3, 0]}\n"
    "  - {id: R4, role: leader, start: [4, 0]}\n"
    "  - id: P1\n"
    "    role: follower\n"
    "    start: [20, 20]\n"
    "    comm_range: 3\n"
    "    hears: [R1, R2]\n"
    "    hears_only_listed: true\n";

std::string with_mission(const std::string& mission = kMissionLines) {
  return kMissionAgents + "mission:\n" + mission;
}

TEST(ScenarioMission, AbsentByDefault) {
  const ScenarioSpec spec = load(kMinimal);
  EXPECT_FALSE(spec.mission.has_value());
  EXPECT_FALSE(spec.agents[0].hears_only_listed);
  EXPECT_NE(to_resolved_yaml(spec).find("hears_only_listed: false"), std::string::npos);
  EXPECT_EQ(to_resolved_yaml(spec).find("\nmission:"), std::string::npos);
}

TEST(ScenarioMission, ValidMissionLoadsWithDefaults) {
  const std::string text = with_mission();
  const ScenarioSpec spec = load(text);
  ASSERT_TRUE(spec.mission.has_value());
  const MissionSpec& m = *spec.mission;
  EXPECT_EQ(m.explorers, (std::vector<std::string>{"E1", "E2"}));
  EXPECT_EQ(m.rescuers, (std::vector<std::string>{"R1", "R2", "R3", "R4"}));
  EXPECT_EQ(m.lost, std::vector<std::string>{"P1"});
  EXPECT_TRUE(m.automatic_allocation);
  EXPECT_EQ(m.formation_radius, 2.5);
  EXPECT_TRUE(m.sweep);
  EXPECT_EQ(m.area.min, (Vec3{0, 0, 0}));
  EXPECT_EQ(m.area.max, (Vec3{40, 30, 0}));
  EXPECT_EQ(m.lane_spacing, 8.0);
  EXPECT_EQ(m.safe_zone, (Vec3{-5, 0, 0}));
  EXPECT_EQ(m.safe_radius, 4.0);
  EXPECT_EQ(m.settle_error, 0.5);
  EXPECT_EQ(m.rescued_hold, 2.0);
  EXPECT_EQ(m.where.file, kSource);
  EXPECT_EQ(m.where.line, line_of(text, "mission:"));
  EXPECT_EQ(m.where.column, 1);
  EXPECT_EQ(m.where.key, "mission");
  EXPECT_EQ(spec.agents[0].control, ControlLaw::kMission);
  EXPECT_EQ(spec.agents[1].control, ControlLaw::kMission);
  EXPECT_STREQ(to_string(ControlLaw::kMission), "mission");
  EXPECT_TRUE(spec.agents[6].hears_only_listed);
  EXPECT_FALSE(spec.agents[5].hears_only_listed);
  // `lost` may be left out; `hears_only_listed: false` needs nothing.
  const ScenarioSpec none =
      load(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4]\n"
                        "  area: {min: [0, 0], max: [1, 1]}\n  safe_zone: [0, 0]\n") +
           "graph: {}\n");
  EXPECT_TRUE(none.mission->lost.empty());
  EXPECT_FALSE(load(with_agent_line("    hears_only_listed: false")).agents[1].hears_only_listed);
  // comm_range may come from the kind.
  const ScenarioSpec kind = load(
      "name: k\nkinds:\n  radio: {comm_range: 2}\nagents:\n"
      "  - {id: A, role: leader, start: [0, 0]}\n"
      "  - {id: B, role: follower, kind: radio, start: [0, 0], hears: [A], "
      "hears_only_listed: true}\n");
  EXPECT_TRUE(kind.agents[1].hears_only_listed);
}

TEST(ScenarioMission, ReadsEveryKey) {
  const ScenarioSpec spec =
      load(with_mission("  explorers: [E2, E1]\n"
                        "  rescuers: [R4, R3, R2, R1]\n"
                        "  lost: [P1]\n"
                        "  allocation: fixed\n"
                        "  formation_radius: 1.5\n"
                        "  search: known\n"
                        "  area: {min: [-1, -2, 0], max: [3, 4, 1]}\n"
                        "  lane_spacing: 2\n"
                        "  safe_zone: [1, 2, 3]\n"
                        "  safe_radius: 0.5\n"
                        "  settle_error: 0.25\n"
                        "  rescued_hold: 0\n"));
  const MissionSpec& m = *spec.mission;
  EXPECT_EQ(m.explorers, (std::vector<std::string>{"E2", "E1"}));
  EXPECT_EQ(m.rescuers, (std::vector<std::string>{"R4", "R3", "R2", "R1"}));
  EXPECT_FALSE(m.automatic_allocation);
  EXPECT_EQ(m.formation_radius, 1.5);
  EXPECT_FALSE(m.sweep);
  EXPECT_EQ(m.area.min, (Vec3{-1, -2, 0}));
  EXPECT_EQ(m.area.max, (Vec3{3, 4, 1}));
  EXPECT_EQ(m.lane_spacing, 2.0);
  EXPECT_EQ(m.safe_zone, (Vec3{1, 2, 3}));
  EXPECT_EQ(m.safe_radius, 0.5);
  EXPECT_EQ(m.settle_error, 0.25);
  EXPECT_EQ(m.rescued_hold, 0.0);
  // With search known the area may be left out; explicit defaults read as the defaults.
  const ScenarioSpec known =
      load(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4]\n  search: known\n"
                        "  allocation: auto\n  safe_zone: [0, 0]\n"));
  EXPECT_FALSE(known.mission->sweep);
  EXPECT_TRUE(known.mission->automatic_allocation);
  // Six rescuers for two explorers, three each.
  const ScenarioSpec six =
      load(kMissionAgents +
           "  - {id: R5, role: leader, start: [5, 0]}\n  - {id: R6, role: leader, start: [6, 0]}\n"
           "mission:\n  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4, R5, R6]\n"
           "  area: {min: [0, 0], max: [1, 1]}\n  safe_zone: [0, 0]\n");
  EXPECT_EQ(six.mission->rescuers.size(), 6u);
}

TEST(ScenarioMission, SectionAndValueErrors) {
  expect_error_at(kMissionAgents + "mission: [E1]\n", "mission: [E1]", "mission",
                  "expected a mission map");
  expect_error_at(with_mission(kMissionLines + "  lane_spacng: 4\n"), "lane_spacng",
                  "mission.lane_spacng", "unknown key 'lane_spacng'; did you mean 'lane_spacing'?");
  expect_error_at(with_mission(kMissionLines + "  allocation: greedy\n"), "allocation",
                  "mission.allocation", "expected one of auto|fixed, got 'greedy'");
  expect_error_at(with_mission(kMissionLines + "  allocation: fix\n"), "allocation",
                  "mission.allocation", "did you mean 'fixed'?");
  expect_error_at(with_mission(kMissionLines + "  search: sweeps\n"), "search", "mission.search",
                  "expected one of sweep|known, got 'sweeps'; did you mean 'sweep'?");
  expect_error_at(with_mission(kMissionLines + "  search: [sweep]\n"), "search", "mission.search",
                  "expected one of sweep|known, got a list");
  expect_error_at(with_mission(kMissionLines + "  formation_radius: 0\n"), "formation_radius",
                  "mission.formation_radius", "expected a number in (0, 1e+06], got 0");
  expect_error_at(with_mission(kMissionLines + "  lane_spacing: -1\n"), "lane_spacing",
                  "mission.lane_spacing", "expected a number in (0, 1e+06], got -1");
  expect_error_at(with_mission(kMissionLines + "  safe_radius: 0\n"), "safe_radius",
                  "mission.safe_radius", "in (0, 1e+06]");
  expect_error_at(with_mission(kMissionLines + "  settle_error: .nan\n"), "settle_error",
                  "mission.settle_error", "finite");
  expect_error_at(with_mission(kMissionLines + "  rescued_hold: -0.5\n"), "rescued_hold",
                  "mission.rescued_hold", "expected a number in [0, 1e+07], got -0.5");
  expect_error_at(with_mission(kMissionLines + "  formation_radius: \"2\"\n"), "formation_radius",
                  "mission.formation_radius",
                  "expected a number in (0, 1e+06], got the string '2'");
}

TEST(ScenarioMission, AreaAndSafeZone) {
  const std::string lists = "  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4]\n";
  expect_error_at(with_mission(lists + "  safe_zone: [0, 0]\n"), "mission:", "mission",
                  "missing key 'area'; expected area: {min: [x, y], max: [x, y]}");
  expect_error_at(with_mission(lists + "  search: sweep\n  safe_zone: [0, 0]\n"),
                  "mission:", "mission", "needed with search: sweep");
  expect_error_at(
      with_mission(lists + "  area: {min: [0, 5], max: [40, 5]}\n  safe_zone: [0, 0]\n"), "area",
      "mission.area.max", "expected max > min in x and in y");
  expect_error_at(with_mission(lists + "  area: {min: [9, 0], max: [1, 5]}\n  safe_zone: [0, 0]\n"),
                  "area", "mission.area.max", "got min [9, 0, 0] and max [1, 5, 0]");
  expect_error_at(with_mission(lists + "  area: {max: [1, 5]}\n  safe_zone: [0, 0]\n"), "area",
                  "mission.area", "missing key 'min'");
  expect_error_at(with_mission(lists + "  area: {min: [0, 0], max: [1, 1], z: 1}\n"), "area",
                  "mission.area.z", "unknown key 'z'");
  // With search known an area, when given, is checked too.
  expect_error_at(with_mission(lists + "  search: known\n  area: {min: [0, 0], max: [0, 1]}\n"
                                       "  safe_zone: [0, 0]\n"),
                  "area", "mission.area.max", "max > min");
  expect_error_at(with_mission(lists + "  area: {min: [0, 0], max: [1, 1]}\n"),
                  "mission:", "mission", "missing key 'safe_zone'");
  expect_error_at(with_mission(lists + "  area: {min: [0, 0], max: [1, 1]}\n  safe_zone: [1]\n"),
                  "safe_zone", "mission.safe_zone", "[x, y] or [x, y, z], got a list of 1");
}

TEST(ScenarioMission, ListErrors) {
  const std::string tail = "  area: {min: [0, 0], max: [1, 1]}\n  safe_zone: [0, 0]\n";
  expect_error_at(with_mission("  rescuers: [R1, R2, R3, R4]\n" + tail), "mission:", "mission",
                  "missing key 'explorers'");
  expect_error_at(with_mission("  explorers: [E1, E2]\n" + tail), "mission:", "mission",
                  "missing key 'rescuers'");
  expect_error_at(with_mission("  explorers: []\n  rescuers: [R1, R2]\n" + tail), "explorers",
                  "mission.explorers", "expected a non-empty list of explorer ids");
  expect_error_at(with_mission("  explorers: E1\n  rescuers: [R1, R2]\n" + tail), "explorers",
                  "mission.explorers", "expected a list of agent ids, got 'E1'");
  // An unknown id is reported at its element, with the nearest id.
  const std::string unknown = with_mission(
      "  explorers: [E1, E2]\n"
      "  rescuers:\n"
      "    - R1\n"
      "    - R2\n"
      "    - R3\n"
      "    - R5\n" +
      tail);
  expect_error_at(unknown, "- R5", "mission.rescuers[3]",
                  "unknown agent id 'R5'; did you mean 'R1'?");
  EXPECT_TRUE(contains(load_error(unknown).message(), "agents: E1, E2, R1, R2, R3, R4, P1"));
  expect_error_at(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4]\n"
                               "  lost:\n    - P11\n" +
                               tail),
                  "- P11", "mission.lost[0]", "unknown agent id 'P11'; did you mean 'P1'?");
  const ScenarioError far = load_error(with_mission(
      "  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4]\n  lost: [zzzzzz]\n" + tail));
  EXPECT_FALSE(contains(far.message(), "did you mean")) << far.what();
  EXPECT_EQ(far.where().key, "mission.lost[0]");
  // Each id once, in one list.
  expect_error_at(with_mission("  explorers: [E1, E2, E1]\n  rescuers: [R1, R2, R3, R4]\n" + tail),
                  "explorers", "mission.explorers[2]",
                  "'E1' is listed twice (also mission.explorers[0]); list each id once");
  expect_error_at(with_mission("  explorers: [E1, E2]\n"
                               "  rescuers: [R1, R2, R3, R4]\n"
                               "  lost:\n"
                               "    - P1\n"
                               "    - R2\n" +
                               tail),
                  "- R2", "mission.lost[1]",
                  "'R2' is already a rescuer (mission.rescuers[1]); an agent takes one mission "
                  "role");
  expect_error_at(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, E2]\n" + tail),
                  "rescuers", "mission.rescuers[3]", "'E2' is already an explorer");
  // Explorers have control mission.
  expect_error_at(with_mission("  explorers: [E1, E2, R1]\n  rescuers: [R2, R3, R4]\n" + tail),
                  "explorers", "mission.explorers[2]",
                  "explorer 'R1' has control formation; an explorer needs 'control: mission'");
}

TEST(ScenarioMission, RescuersSplitEvenlyAtLeastTwoEach) {
  const std::string tail = "  area: {min: [0, 0], max: [1, 1]}\n  safe_zone: [0, 0]\n";
  expect_error_at(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2, R3]\n" + tail),
                  "rescuers", "mission.rescuers",
                  "expected the same number of rescuers for each of the 2 explorers, at least 2 "
                  "each: a multiple of 2 that is >= 4, got 3");
  expect_error_at(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2]\n" + tail), "rescuers",
                  "mission.rescuers", "got 2");
  expect_error_at(with_mission("  explorers: [E1, E2]\n  rescuers: []\n" + tail), "rescuers",
                  "mission.rescuers", "got 0");
  expect_error_at(with_mission("  explorers: [E1, E2]\n  rescuers:\n    - R1\n    - R2\n"
                               "    - R3\n    - R4\n    - P1\n" +
                               tail),
                  "rescuers", "mission.rescuers", "got 5");
}

TEST(ScenarioMission, ControlMissionOnlyForExplorers) {
  // E2 has control mission but is not an explorer: reported at its control key.
  const std::string tail = "  area: {min: [0, 0], max: [1, 1]}\n  safe_zone: [0, 0]\n";
  expect_error_at(with_mission("  explorers: [E1]\n  rescuers: [R1, R2, R3, R4]\n" + tail),
                  "id: E2", "agents[1].control",
                  "agent 'E2' has control mission but is not one of mission.explorers (E1)");
  // No mission section at all.
  expect_error_at(kMissionAgents, "id: E1", "agents[0].control",
                  "control mission needs a 'mission:' section that lists 'E1' under 'explorers'");
  expect_error_at(
      "name: t\nagents:\n  - id: X\n    role: target\n    start: [0, 0]\n"
      "    control: mission\n",
      "control", "agents[0].control", "needs a 'mission:' section");
  expect_error_at(with_agent_line("    control: misison"), "control", "agents[1].control",
                  "did you mean 'mission'?");
}

TEST(ScenarioMission, HearsOnlyListedErrors) {
  expect_error_at(with_agent_line("    hears: [L1]\n    hears_only_listed: true"),
                  "hears_only_listed", "agents[1].hears_only_listed",
                  "hears_only_listed needs comm_range > 0");
  expect_error_at(
      with_agent_line("    comm_range: 0\n    hears: [L1]\n    hears_only_listed: true"),
      "hears_only_listed", "agents[1].hears_only_listed", "got comm_range 0");
  expect_error_at(with_agent_line("    comm_range: 2\n    hears_only_listed: true"),
                  "hears_only_listed", "agents[1].hears_only_listed",
                  "needs a non-empty 'hears: [ids]'");
  expect_error_at(with_agent_line("    comm_range: 2\n    hears: []\n    hears_only_listed: true"),
                  "hears_only_listed", "agents[1].hears_only_listed", "non-empty 'hears");
  expect_error_at(with_agent_line("    hears_only_listed: yes"), "hears_only_listed",
                  "agents[1].hears_only_listed", "expected true or false");
  expect_error_at(with_agent_line("    hears_only_list: true"), "hears_only_list",
                  "agents[1].hears_only_list", "did you mean 'hears_only_listed'?");
}

TEST(ScenarioMission, Overrides) {
  const ScenarioSpec spec =
      load(with_mission(),
           {parse_override("mission.allocation=fixed"), parse_override("mission.area.max=[50, 50]"),
            parse_override("mission.rescued_hold=1"),
            parse_override("agents.P1.hears_only_listed=false")});
  EXPECT_FALSE(spec.mission->automatic_allocation);
  EXPECT_EQ(spec.mission->area.max, (Vec3{50, 50, 0}));
  EXPECT_EQ(spec.mission->rescued_hold, 1.0);
  EXPECT_FALSE(spec.agents[6].hears_only_listed);
  const ScenarioError e = load_error(with_mission(), {parse_override("mission.lost=[R1]")});
  EXPECT_EQ(e.where().file, "--set mission.lost=[R1]");
  EXPECT_EQ(e.where().key, "mission.lost[0]");
  EXPECT_TRUE(contains(e.message(), "'R1' is already a rescuer")) << e.what();
}

TEST(ScenarioMission, RoundTrips) {
  const ScenarioSpec first =
      load(with_mission("  explorers: [E2, E1]\n"
                        "  rescuers: [R4, R3, R2, R1]\n"
                        "  lost: [P1]\n"
                        "  allocation: fixed\n"
                        "  formation_radius: 0.30000000000000004\n"
                        "  area: {min: [-1, -2], max: [3, 4, 1]}\n"
                        "  lane_spacing: 2\n"
                        "  safe_zone: [1, 2, 3]\n"
                        "  rescued_hold: 0\n"));
  const std::string yaml = to_resolved_yaml(first);
  EXPECT_TRUE(contains(yaml,
                       "mission:\n"
                       "  explorers: [\"E2\", \"E1\"]\n"
                       "  rescuers: [\"R4\", \"R3\", \"R2\", \"R1\"]\n"
                       "  lost: [\"P1\"]\n"
                       "  allocation: fixed\n"
                       "  formation_radius: 0.30000000000000004\n"
                       "  search: sweep\n"
                       "  area: {min: [-1, -2, 0], max: [3, 4, 1]}\n"
                       "  lane_spacing: 2\n"
                       "  safe_zone: [1, 2, 3]\n"
                       "  safe_radius: 4\n"
                       "  settle_error: 0.5\n"
                       "  rescued_hold: 0\n"
                       "graph:\n"))
      << yaml;
  EXPECT_TRUE(contains(yaml, "    hears: [\"R1\", \"R2\"]\n    hears_only_listed: true\n")) << yaml;
  EXPECT_TRUE(contains(yaml, "    control: mission\n")) << yaml;
  const ScenarioSpec second = load_scenario_text(yaml, "resolved.yaml");
  EXPECT_EQ(to_resolved_yaml(second), yaml);
  ASSERT_TRUE(second.mission.has_value());
  const MissionSpec& a = *first.mission;
  const MissionSpec& b = *second.mission;
  EXPECT_EQ(b.explorers, a.explorers);
  EXPECT_EQ(b.rescuers, a.rescuers);
  EXPECT_EQ(b.lost, a.lost);
  EXPECT_FALSE(b.automatic_allocation);
  EXPECT_EQ(b.formation_radius, 0.1 + 0.2);
  EXPECT_TRUE(b.sweep);
  EXPECT_EQ(b.area.min, a.area.min);
  EXPECT_EQ(b.area.max, a.area.max);
  EXPECT_EQ(b.lane_spacing, a.lane_spacing);
  EXPECT_EQ(b.safe_zone, a.safe_zone);
  EXPECT_EQ(b.safe_radius, a.safe_radius);
  EXPECT_EQ(b.settle_error, a.settle_error);
  EXPECT_EQ(b.rescued_hold, 0.0);
  EXPECT_EQ(b.where.key, "mission");
  EXPECT_EQ(second.agents[0].control, ControlLaw::kMission);
  EXPECT_TRUE(second.agents[6].hears_only_listed);
  EXPECT_FALSE(second.agents[5].hears_only_listed);

  // search known without an area: no area is written, and it reads back the same.
  const ScenarioSpec known =
      load(with_mission("  explorers: [E1, E2]\n  rescuers: [R1, R2, R3, R4]\n  search: known\n"
                        "  safe_zone: [0, 0]\n"));
  const std::string known_yaml = to_resolved_yaml(known);
  EXPECT_TRUE(contains(known_yaml, "  search: known\n  lane_spacing: 8\n")) << known_yaml;
  const ScenarioSpec known_back = load_scenario_text(known_yaml, "resolved.yaml");
  EXPECT_EQ(to_resolved_yaml(known_back), known_yaml);
  EXPECT_FALSE(known_back.mission->sweep);
  EXPECT_TRUE(known_back.mission->lost.empty());
  EXPECT_TRUE(contains(known_yaml, "  lost: []\n")) << known_yaml;
}

TEST(ScenarioLoad, FileAndUnknownName) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "cohort_scenario_loader_test.yaml";
  {
    std::ofstream out(path);
    out << kMinimal;
  }
  const ScenarioSpec spec = load_scenario(path.string());
  EXPECT_EQ(spec.source, path.string());
  EXPECT_EQ(spec.name, "mini");
  const ScenarioSpec overridden = load_scenario_file(path.string(), {{{"dt", "0.5"}}});
  EXPECT_EQ(overridden.dt, 0.5);
  std::filesystem::remove(path);

  try {
    load_scenario("no_such_scenario_anywhere");
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(contains(e.message(), "built-in scenarios")) << e.what();
    for (const BuiltinScenario& b : builtin_scenarios()) {
      EXPECT_TRUE(contains(e.message(), b.name)) << e.what();
    }
  }
}

// Every shipped scenario loads, by name, with its path as the source.
TEST(ScenarioLoad, BuiltinsLoadByName) {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    SCOPED_TRACE(b.name);
    ASSERT_EQ(find_builtin(b.name), &b);
    const ScenarioSpec spec = load_scenario(b.name);
    EXPECT_EQ(spec.source, b.path);
    // And its resolved form reloads to the same text.
    const std::string yaml = to_resolved_yaml(spec);
    EXPECT_EQ(to_resolved_yaml(load_scenario_text(yaml, b.path)), yaml);
  }
  EXPECT_EQ(find_builtin("no_such_scenario_anywhere"), nullptr);
}

// --- Every input is bounded ---

TEST(Bounds, CoordinatesHaveAFiniteRange) {
  // 1e6 is the last accepted value, the next representable step beyond it is refused.
  EXPECT_NO_THROW(load(kMinimal, {{"agents.L1.start", "[1e6, -1e6, 1e6]"}}));
  for (const char* value : {"[1e300, 0]", "[0, -1e300]", "[1000000.0001, 0]"}) {
    const ScenarioError e = load_error(kMinimal, {{"agents.L1.start", value}});
    EXPECT_TRUE(contains(e.message(), "[-1e+06, 1e+06]")) << e.what();
  }
  const ScenarioError region = load_error(
      "name: t\nagents:\n  - {id: A, role: leader, start_region: {min: [-1e300, 0], max: [1, "
      "1]}}\n");
  EXPECT_EQ(region.where().key, "agents[0].start_region.min[0]");
}

TEST(Bounds, GainsTimesAndRangesHaveAFiniteRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"controller.k_f", "1e5"},
      {"apf.k_rep", "1e300"},
      {"network.delay", "1e300"},
      {"duration", "1e18"},
      {"duration", "42949673"},
      {"metrics.settling_tolerance", "2e6"},
      {"output.replay_samples", "2147483647"}};
  for (const auto& [key, value] : cases) {
    const ScenarioError e = load_error(kMinimal, {{key, value}});
    EXPECT_EQ(e.where().key, key) << e.what();
    EXPECT_TRUE(contains(e.message(), "expected")) << e.what();
  }
  const ScenarioError sensor = load_error(kMinimal, {{"agents.L1.sensor_range", "1e308"}});
  EXPECT_EQ(sensor.where().key, "agents[0].sensor_range");
  // An integer beyond int: out of range, not a parse failure and not a wrap-around.
  const ScenarioError wide = load_error(kMinimal, {{"output.trajectory_every", "99999999999"}});
  EXPECT_TRUE(contains(wide.message(), "out of range")) << wide.what();
}

TEST(Bounds, StepsAreCountedIn64BitsAndLimited) {
  // 0 steps and more than kMaxSteps are refused at duration; 1 and kMaxSteps are fine.
  EXPECT_TRUE(contains(load_error(kMinimal, {{"duration", "0.004"}}).message(), "0 steps"));
  const ScenarioError tiny_dt = load_error(kMinimal, {{"dt", "1e-300"}});
  EXPECT_TRUE(contains(tiny_dt.message(), "more than the limit of 100000000")) << tiny_dt.what();
  EXPECT_NO_THROW(load(kMinimal, {{"duration", "0.01"}}));
  EXPECT_NO_THROW(load(kMinimal, {{"duration", "1e6"}, {"dt", "0.01"}}));  // exactly 1e8 steps
  EXPECT_THROW(load(kMinimal, {{"duration", "1000000.01"}, {"dt", "0.01"}}), ScenarioError);
  // The case the 32-bit count got wrong (4 steps): now 4294967300 steps, refused.
  EXPECT_THROW(load(kMinimal, {{"duration", "4294967.3"}, {"dt", "0.001"}}), ScenarioError);
}

TEST(Bounds, AgentCountsAndMemoryAreEstimatedAtLoad) {
  const std::string gen = "name: g\ngenerate: {swarms: 4}\n";
  EXPECT_NO_THROW(load(gen));
  // 1e6 swarms of 10 = 1e7 agents: over kMaxAgents; 700000 of 10 = 7e6 agents, ~6.7 GiB: fine
  // by agents and memory; 500000 swarms of 2001 leaders and followers is over the agent limit.
  const ScenarioError many = load_error(gen, {{"generate.swarms", "1000001"}});
  EXPECT_EQ(many.where().key, "generate.swarms") << many.what();
  EXPECT_TRUE(contains(many.message(), "limit of 10000000")) << many.what();
  EXPECT_NO_THROW(load(gen, {{"generate.swarms", "700000"}}));
  EXPECT_THROW(load(gen, {{"generate.swarms", "9000"}, {"generate.followers", "1000"}}),
               ScenarioError);
  // The delay ring: delay / dt steps of every agent's published state.
  const ScenarioError ring = load_error(kMinimal, {{"network.delay", "5000"}});
  EXPECT_EQ(ring.where().key, "network.delay") << ring.what();
  const ScenarioError memory =
      load_error(gen, {{"generate.swarms", "100000"}, {"network.delay", "100"}, {"dt", "0.01"}});
  EXPECT_TRUE(contains(memory.message(), "GiB of memory")) << memory.what();
  EXPECT_EQ(memory.where().key, "network.delay") << memory.what();
}

TEST(Bounds, EstimateMatchesTheDocumentedFormula) {
  ScenarioSpec spec = load(kMinimal);
  spec.network.delay = 0.5;  // 50 steps of delay at dt 0.01
  const RunSize size = estimate_run_size(spec);
  EXPECT_DOUBLE_EQ(size.steps, 1000.0);
  EXPECT_DOUBLE_EQ(size.agents, 1.0);
  EXPECT_DOUBLE_EQ(size.delay_steps, 50.0);
  // (50 + 1) ring entries of one agent's position, velocity and memory.
  EXPECT_DOUBLE_EQ(size.ring_bytes, 51.0 * (2.0 * sizeof(Vec3) + sizeof(AgentMemory)));
  EXPECT_GT(size.bytes, kBytesPerAgent + size.ring_bytes);  // + the replay's samples
}

TEST(Bounds, ExpectPathsNameSummaryValues) {
  const std::string text = kMinimal + "expect:\n  formation.final_eror: {max: 1}\n";
  const ScenarioError e = load_error(text);
  EXPECT_EQ(e.where().line, line_of(text, "final_eror")) << e.what();
  EXPECT_TRUE(contains(e.message(), "did you mean 'formation.final_error'?")) << e.what();
  // Paths into arrays, the mission and the faults are known although this scenario has none.
  for (const char* path : {"formation.final_error", "containment.per_follower.3.inside",
                           "mission.success", "faults.detected", "scaling.min_factor",
                           "safety.collision_pairs.0.1", "status", "assumptions.2.holds"}) {
    SCOPED_TRACE(path);
    EXPECT_NO_THROW(load(kMinimal + "expect:\n  " + path + ": {equals: x}\n"));
  }
  for (const char* path :
       {"formation.final_error.x", "containment.per_follower.x.inside", "nothing", "safety."}) {
    SCOPED_TRACE(path);
    EXPECT_THROW(load(kMinimal + "expect:\n  " + path + ": {equals: x}\n"), ScenarioError);
  }
}

TEST(Bounds, DeepNestingIsRefusedWithItsPosition) {
  const std::string deep = "name: t\nx: " + std::string(100, '[') + std::string(100, ']') + "\n";
  const ScenarioError e = load_error(deep);
  EXPECT_EQ(e.where().line, 2);
  EXPECT_GT(e.where().column, 64);
  EXPECT_TRUE(contains(e.message(), "nested more than 64")) << e.what();
  // yaml-cpp's own guard at depth 2000 used to say only "bad file".
  const std::string deeper = "name: t\nx: " + std::string(10000, '[') + "\n";
  const ScenarioError parser = load_error(deeper);
  EXPECT_GE(parser.where().line, 2);  // where the parser gave up: in the brackets or at the end
  EXPECT_TRUE(contains(parser.message(), "nested too deep")) << parser.what();
  EXPECT_FALSE(contains(parser.message(), "bad file")) << parser.what();
}

TEST(Bounds, AliasExpansionIsBounded) {
  std::string text = "name: t\na: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  std::string previous = "a";
  for (const char* name : {"b", "c", "d", "e", "f", "g", "h"}) {
    // append() only: GCC 12 warns falsely (-Wrestrict) on chained operator+ here.
    text.append(name).append(": &").append(name).append(" [");
    for (int k = 0; k < 10; ++k) text.append(k ? ", *" : "*").append(previous);
    text.append("]\n");
    previous = name;
  }
  EXPECT_TRUE(contains(load_error(text).message(), "aliases")) << text;
}

TEST(Bounds, ManyKeysLoadInLinearTime) {
  // 100k duplicate-free unknown keys: the old pairwise duplicate check took minutes here.
  std::string text = "name: t\n";
  for (int k = 0; k < 100000; ++k) text.append("k").append(std::to_string(k)).append(": 1\n");
  const auto t0 = std::chrono::steady_clock::now();
  const ScenarioError e = load_error(text);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e.where().key, "k0");
  EXPECT_LT(seconds, 20.0);
  // A duplicate among them is still found, with the line of the first.
  const ScenarioError dup = load_error(text + "k7: 2\n");
  EXPECT_TRUE(contains(dup.message(), "duplicate key 'k7' (first given at line 9)")) << dup.what();
}

TEST(Bounds, FilesMustBeRegularAndSmall) {
  const ScenarioError zero = [] {
    try {
      load_scenario_file("/dev/zero");
    } catch (const ScenarioError& e) {
      return e;
    }
    return ScenarioError({}, "");
  }();
  EXPECT_TRUE(contains(zero.message(), "character device")) << zero.what();
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  EXPECT_THROW(load_scenario_file(dir.string()), ScenarioError);
  const std::filesystem::path big = dir / "cohort_bounds_big.yaml";
  {
    std::ofstream out(big);
    out << "name: t\n" << std::string((16u << 20) + 1, ' ');
  }
  try {
    load_scenario_file(big.string());
    ADD_FAILURE() << "a file over 16 MiB was read";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(contains(e.message(), "16 MiB")) << e.what();
  }
  std::filesystem::remove(big);
  EXPECT_THROW(load(std::string((16u << 20) + 1, ' ')), ScenarioError);
}

TEST(Bounds, EveryBuiltinScenarioIsWithinTheLimits) {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    SCOPED_TRACE(b.name);
    const ScenarioSpec spec = load_scenario(std::string(b.name));
    EXPECT_TRUE(check_run_size(spec).key.empty());
    EXPECT_FALSE(spec.allow_initial_overlap);
  }
}

}  // namespace
}  // namespace cohort
