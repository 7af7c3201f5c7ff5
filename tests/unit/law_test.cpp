// The controller interface (control/law.hpp): the registry refuses malformed laws, the loader
// checks `control: {law, params}` against a law's table, and a registered law decides through the
// same step as the built-ins (what follows it: (28), (1)).
#include "cohort/control/law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cohort/agent.hpp"
#include "cohort/control/consensus.hpp"
#include "cohort/error.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/model.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

// u = -k (p - c): a pull towards the point c = (cx, 0, 0); memory.law[0] counts its calls.
LawOutput pull_decide(const LawInput& in, AgentMemory& next) {
  LawOutput out;
  out.u = (in.obs.position - Vec3{in.params[1], 0.0, 0.0}) * -in.params[0];
  next.law[0] = in.memory.law[0] + 1.0;
  return out;
}

const Law& pull_law() {
  static const Law& law = []() -> const Law& {
    Law l;
    l.name = "test_pull";
    l.doc = "pull towards (cx, 0, 0)";
    l.parameters = {{"k", 1.0, 0.0, 10.0, "1/s", "gain"}, {"cx", 0.0, -5.0, 5.0, "m", "point"}};
    l.decide = pull_decide;
    return register_law(l);
  }();
  return law;
}

TEST(LawRegistry, HoldsTheBuiltinsUnderTheirScenarioNames) {
  const LawRegistry& r = law_registry();
  for (const ControlLaw c : {ControlLaw::kFormation, ControlLaw::kContainment, ControlLaw::kPath,
                             ControlLaw::kGoal, ControlLaw::kNone, ControlLaw::kMission}) {
    ASSERT_NE(r.find(to_string(c)), nullptr) << to_string(c);
    EXPECT_EQ(&r.builtin(c), r.find(to_string(c)));
    EXPECT_EQ(r.builtin(c).builtin, c);
  }
  EXPECT_FALSE(r.builtin(ControlLaw::kPath).apf);
  EXPECT_FALSE(r.builtin(ControlLaw::kNone).filter);
  EXPECT_EQ(r.find("custom"), nullptr);
}

TEST(LawRegistry, RefusesMalformedLaws) {
  (void)pull_law();
  Law dup = pull_law();
  EXPECT_THROW(register_law(dup), std::invalid_argument);  // name taken
  Law bad;
  bad.name = "test_bad";
  EXPECT_THROW(register_law(bad), std::invalid_argument);  // no decide
  bad.decide = pull_decide;
  bad.name = "1bad";
  EXPECT_THROW(register_law(bad), std::invalid_argument);  // name
  bad.name = "test_bad";
  bad.parameters = {{"k", 20.0, 0.0, 10.0, "", ""}};
  EXPECT_THROW(register_law(bad), std::invalid_argument);  // default outside its range
  bad.parameters = {{"k", 1.0, 0.0, 10.0, "", ""}, {"k", 1.0, 0.0, 10.0, "", ""}};
  EXPECT_THROW(register_law(bad), std::invalid_argument);  // twice
  bad.parameters.assign(kMaxLawParameters + 1, LawParameter{"p", 0.0, 0.0, 1.0, "", ""});
  EXPECT_THROW(register_law(bad), std::invalid_argument);  // too many
  EXPECT_EQ(law_registry().find("test_bad"), nullptr);
}

TEST(LawRegistry, TheBuiltinFormationLawIsTheReportsNinth) {
  // Through the registry, with the inputs decide_into gives it: (7) then (9).
  AgentParams self;
  self.control = ControlLaw::kFormation;
  const AgentMemory memory = initial_memory(self);
  Message ref;
  ref.role = Role::kTarget;
  ref.control = ControlLaw::kPath;
  ref.position = {1.0, -2.0, 0.0};
  Observation obs;
  obs.position = {0.5, 0.5, 0.0};
  obs.inbox = std::span(&ref, 1);
  const Vec3 h{0.25, 0.0, 0.0};
  AgentMemory next = memory;
  const LawOutput out = law_registry()
                            .builtin(ControlLaw::kFormation)
                            .decide(LawInput{self, obs, memory, {}, h, {}}, next);
  const ControllerSpec& g = self.profile->gains;
  const Vec3 xi = (obs.position - h) - ref.position;
  EXPECT_EQ(out.xi, xi);
  EXPECT_EQ(out.u, consensus_control(xi, g.k_f, g.gamma, g.switching, g.boundary_layer));
}

constexpr const char* kScene = R"(name: pull
dt: 0.1
duration: 1
kinds:
  bot: {radius: 0.1, u_max: 1.0, control: {law: test_pull, params: {k: 2}}}
agents:
  - {id: A, role: follower, kind: bot, start: [1, 0]}
  - {id: B, role: follower, kind: bot, start: [0, 3], control: {law: test_pull, params: {cx: 2}}}
  - {id: C, role: follower, kind: bot, start: [0, -3], control: test_pull}
)";

TEST(LawScenario, PerKindAndPerAgentWithDefaults) {
  (void)pull_law();
  const Model m = compile(load_scenario_text(kScene, "pull.yaml"));
  ASSERT_EQ(m.agents.size(), 3U);
  for (const AgentParams& a : m.agents) {
    ASSERT_EQ(a.control, ControlLaw::kCustom);
    ASSERT_NE(a.profile->law, nullptr);
    EXPECT_EQ(a.profile->law->law, &pull_law());
  }
  EXPECT_EQ(m.agents[0].profile->law->params[0], 2.0);  // the kind's k
  EXPECT_EQ(m.agents[0].profile->law->params[1], 0.0);  // cx default
  EXPECT_EQ(m.agents[1].profile->law->params[0], 1.0);  // its own map: k default
  EXPECT_EQ(m.agents[1].profile->law->params[1], 2.0);
  EXPECT_EQ(m.agents[2].profile->law->params[0], 1.0);
}

TEST(LawScenario, ARegisteredLawGoesThroughSaturationAndKeepsItsMemory) {
  (void)pull_law();
  const Model m = compile(load_scenario_text(kScene, "pull.yaml"));
  Simulation sim(m);
  sim.step();
  // A: u = -2 (1 - 0) = -2 m/s, cut to u_max = 1 by (1); dt 0.1.
  EXPECT_DOUBLE_EQ(sim.state().position[0].x, 0.9);
  // B: u = -(0 - 2, 3) = (2, -3), cut to unit length.
  const double s = std::sqrt(13.0);
  EXPECT_NEAR(sim.state().position[1].x, 0.1 * 2.0 / s, 1e-15);
  EXPECT_NEAR(sim.state().position[1].y, 3.0 - 0.1 * 3.0 / s, 1e-15);
  sim.step();
  EXPECT_EQ(sim.next_memory()[0].law[0], 3.0);  // decided at t = 0, 0.1, 0.2
}

// The error message of loading `text` (with the law registered), or "". Columns are 1-based:
// 5:69 is the `kk` of line 5.
std::string load_error(const std::string& text) {
  (void)pull_law();
  try {
    (void)load_scenario_text(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(LawScenario, UnknownLawsAndParametersNameThePlaceAndTheNearest) {
  const std::string base = kScene;
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_EQ(load_error(replaced("params: {k: 2}", "params: {kk: 2}")),
            "bad.yaml:5:69: kinds.bot.control.params.kk: unknown parameter 'kk' of control law "
            "'test_pull'; did you mean 'k'?; parameters: k, cx");
  EXPECT_NE(load_error(replaced("params: {k: 2}", "params: {k: 11}")).find("bad.yaml:5:"),
            std::string::npos);
  EXPECT_NE(load_error(replaced("control: test_pull", "control: test_pul"))
                .find("unknown control law 'test_pul'; did you mean 'test_pull'?"),
            std::string::npos);
  EXPECT_NE(load_error(replaced("control: test_pull", "control: {law: formation, params: {k: 1}}"))
                .find("it takes none (its gains are the `controller:` section)"),
            std::string::npos);
  EXPECT_NE(load_error(replaced("control: test_pull", "control: {lw: test_pull}")).find("lw"),
            std::string::npos);
}

}  // namespace
}  // namespace cohort
