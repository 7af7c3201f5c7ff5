#include <iostream>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "commands.hpp"

namespace cohort::cli {

int list_scenarios() {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    std::string description;
    try {
      description = load_scenario_text(b.text, b.path).description;
    } catch (const ScenarioError& e) {
      description = std::string("(does not load: ") + e.what() + ")";
    }
    std::cout << b.name << "  " << description << '\n';
  }
  return 0;
}

}  // namespace cohort::cli
