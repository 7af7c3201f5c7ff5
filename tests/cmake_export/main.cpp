// Loads a built-in scenario through the installed library, runs it step by step and checks what
// a user would rely on; exits 1 with a line per failed check.
#include <cmath>
#include <cohort/error.hpp>
#include <cohort/io/builtin_scenarios.hpp>
#include <cohort/io/replay.hpp>
#include <cohort/io/scenario_loader.hpp>
#include <cohort/io/summary.hpp>
#include <cohort/model.hpp>
#include <cohort/simulation.hpp>
#include <cstdio>
#include <string>
#include <string_view>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what);
    ++failures;
  }
}

}  // namespace

int main() {
  // The built-in scenarios and the replay page are compiled into the library.
  check(cohort::find_builtin("formation_square") != nullptr, "formation_square is built in");
  const std::string_view page = cohort::replay_template();
  check(page.find("<html") != std::string_view::npos, "the replay template is an HTML page");

  const cohort::Model model = cohort::compile(cohort::load_scenario("formation_square"));
  check(model.agent_count > 0, "the compiled model has agents");

  // Step by hand to the end: the clock advances by dt per step and nothing turns non-finite.
  cohort::Simulation sim(model);
  long steps = 0;
  while (!sim.finished()) {
    sim.step();
    ++steps;
  }
  check(!sim.failed(), "the run does not fail");
  check(steps > 0, "the run takes steps");
  check(std::abs(sim.state().t - static_cast<double>(steps) * model.spec.dt) < 1e-9,
        "t = steps * dt");

  // The scenario's own `expect:` block holds for the run.
  cohort::Json summary = cohort::summarize(sim, 0.0);
  for (const std::string& line : cohort::check_expectations(model.spec, summary)) {
    std::fprintf(stderr, "expect: %s\n", line.c_str());
    ++failures;
  }

  // A scenario error thrown inside the library is caught by type out here.
  bool caught = false;
  try {
    (void)cohort::load_scenario_text("dt: -1\n", "bad.yaml");
  } catch (const cohort::ScenarioError& error) {
    caught = std::string(error.what()).find("bad.yaml") != std::string::npos;
  }
  check(caught, "bad input throws cohort::ScenarioError naming the file");

  if (failures == 0) {
    std::printf("downstream: formation_square ran %ld steps to t = %.2f s, expectations met\n",
                steps, sim.state().t);
  }
  return failures == 0 ? 0 : 1;
}
