#include "cohort/io/builtin_scenarios.hpp"

namespace cohort {

const BuiltinScenario* find_builtin(std::string_view name) {
  for (const BuiltinScenario& scenario : builtin_scenarios()) {
    if (name == scenario.name) return &scenario;
  }
  return nullptr;
}

}  // namespace cohort
