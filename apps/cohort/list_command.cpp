#include <algorithm>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "cohort/control/law.hpp"
#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "commands.hpp"

namespace cohort::cli {

// Names in one column as wide as the longest, descriptions after them.
int list_scenarios() {
  std::vector<std::pair<std::string, std::string>> rows;
  std::size_t width = 0;
  for (const BuiltinScenario& b : builtin_scenarios()) {
    std::string description;
    try {
      description = load_scenario_text(b.text, b.path).description;
    } catch (const ScenarioError& e) {
      description = std::string("(does not load: ") + e.what() + ")";
    }
    rows.emplace_back(b.name, description);
    width = std::max(width, rows.back().first.size());
  }
  for (const auto& [name, description] : rows) {
    std::cout << name << std::string(width + 2 - name.size(), ' ') << description << '\n';
  }
  return 0;
}

// Every registered law, then its parameters: name, default, range, unit, what it does.
int list_laws() {
  for (const Law& law : law_registry().laws()) {
    std::cout << law.name << "  " << law.doc << '\n';
    for (const LawParameter& p : law.parameters) {
      std::cout << "    " << p.name << " = " << p.default_value << "  [" << p.min << ", " << p.max
                << "]" << (p.unit.empty() ? "" : " " + p.unit) << "  " << p.doc << '\n';
    }
  }
  return 0;
}

}  // namespace cohort::cli
