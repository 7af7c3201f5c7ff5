// libFuzzer target: any byte string as a scenario file. The loader and compile() must either
// accept it or throw ScenarioError; anything else (a crash, another exception, a sanitizer
// report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cohort/error.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cohort::ScenarioSpec spec = cohort::load_scenario_text(text, "fuzz.yaml");
    // compile() sizes the Model by the scenario: keep generated fields small enough to build
    // thousands of times a second (the sizes themselves are checked by the loader).
    if (spec.generate.swarms > 16 || spec.agents.size() > 64) return 0;
    const cohort::Model model = cohort::compile(spec);
    (void)model;
  } catch (const cohort::ScenarioError&) {
    // The expected answer to bad input.
  }
  return 0;
}
