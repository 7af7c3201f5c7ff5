#pragma once
// Every key a scenario file may hold, section by section, as the loader's field tables define it
// (its type, unit, range and default): the schema docs/scenarios.md documents, and is tested
// against (tests/unit/scenario_keys_test.cpp).

#include <string>
#include <vector>

#include "cohort/export.hpp"

namespace cohort {

struct ScenarioKey {
  // The section: "" = the top level; "controller", "apf", "kinds", "dynamics" (of a kind or an
  // agent), "agents", "motion" (of an agent or an obstacle), "obstacles", "faults", ...
  std::string section;
  std::string key;
  std::string unit;  // SI ("m", "1/s", "m^3/s"); "" = none
  // The range, as docs/scenarios.md writes it: "in (0, 1e4]", "integer in [1, 1000]" (numbers);
  // "[-1e6, 1e6]" (each coordinate of a point or vector); "bool"; "enum" (one of `choices`);
  // "" for strings, ids, lists and maps, which the docs describe in words.
  std::string valid;
  // The default as scenario.resolved.yaml writes it ("0.05", "false", "sign", "[0, 0, 0]"); ""
  // when it has none to show (required keys, lists, maps, defaults that depend on others).
  std::string default_value;
  bool required = false;
  std::vector<std::string> choices;  // the words of an enum
  std::string doc;                   // what it means, one line
};

// Every key of every section, each section's keys in the order of scenario.resolved.yaml.
COHORT_API std::vector<ScenarioKey> scenario_keys();

}  // namespace cohort
