#pragma once
// summary.json (a contract: extend, never rename) and the `expect:` checks evaluated against it.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/simulation.hpp"

namespace cohort {

using Json = nlohmann::ordered_json;

// The summary of a finished (or stopped) run, with "expect" filled in by check_expectations.
// Keys that do not apply are null, not absent.
COHORT_API Json summarize(const Simulation& sim, double wall_time_s);

// Evaluates the scenario's `expect:` block against `summary`, writes summary["expect"] =
// {"passed", "failed": [...]} and returns the failures, one readable line each.
COHORT_API std::vector<std::string> check_expectations(const ScenarioSpec& spec, Json& summary);

}  // namespace cohort
