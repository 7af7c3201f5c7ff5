#pragma once
// The scenarios shipped in scenarios/*.yaml, compiled into the library (names are a contract).

#include <span>
#include <string_view>

#include "cohort/export.hpp"

namespace cohort {

struct BuiltinScenario {
  const char* name;  // file name without .yaml, e.g. "formation_square"
  const char* path;  // path in the source tree, e.g. "scenarios/formation_square.yaml"
  const char* text;  // the YAML text
};

// All built-in scenarios, sorted by name.
COHORT_API std::span<const BuiltinScenario> builtin_scenarios();

// The built-in scenario called `name`, or nullptr.
COHORT_API const BuiltinScenario* find_builtin(std::string_view name);

}  // namespace cohort
