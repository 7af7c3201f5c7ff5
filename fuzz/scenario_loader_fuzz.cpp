// libFuzzer target: any byte string as a scenario file. The loader, compile() and a few steps of
// the Simulation must either accept it or throw ScenarioError; anything else (a crash, another
// exception, a sanitizer report, a timeout) is a bug. scripts/fuzz.sh seeds it with every built-in
// scenario.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cohort/error.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/model.hpp"
#include "cohort/simulation.hpp"

namespace {

// What one input may cost, so the fuzzer runs thousands a second: larger scenarios are still
// loaded and size-checked (the loader's own limits), but not compiled and stepped.
constexpr double kMaxFuzzAgents = 256;
constexpr double kMaxFuzzDelaySteps = 1000;
constexpr std::size_t kMaxFuzzObstacles = 256;
constexpr int kFuzzSteps = 4;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cohort::ScenarioSpec spec = cohort::load_scenario_text(text, "fuzz.yaml");
    const cohort::RunSize run = cohort::estimate_run_size(spec);
    if (run.agents > kMaxFuzzAgents || run.delay_steps > kMaxFuzzDelaySteps ||
        spec.obstacles.size() > kMaxFuzzObstacles) {
      return 0;
    }
    const cohort::Model model = cohort::compile(spec);
    cohort::Simulation sim(model, {1});
    for (int k = 0; k < kFuzzSteps && !sim.finished(); ++k) sim.step();
    const cohort::Json summary = cohort::summarize(sim, 0.0);
    (void)summary;
  } catch (const cohort::ScenarioError&) {
    // The expected answer to bad input.
  }
  return 0;
}
