#pragma once
// Shared by the subcommands: scenario loading with --set overrides.

#include <string>
#include <vector>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/model.hpp"

namespace cohort::cli {

// Loads and compiles; throws ScenarioError.
inline Model load_model(const std::string& scenario, const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  overrides.reserve(sets.size());
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  return compile(load_scenario(scenario, overrides));
}

}  // namespace cohort::cli
