#pragma once
// YAML scenario -> ScenarioSpec. Every problem throws ScenarioError naming file, line, column and
// key and saying what was expected: syntax errors, wrong types, unknown keys (with the nearest
// known key suggested), non-finite or out-of-range values, duplicate ids, references to ids that
// do not exist. Graph assumptions are checked later, by compile() (model.hpp).

#include <span>
#include <string>

#include "cohort/export.hpp"
#include "cohort/spec.hpp"

namespace cohort {

// One `--set KEY=VALUE`: KEY is a dotted path into the YAML tree ("controller.k_f", "seed",
// "agents.L1.start" — a list element by its id or by its 0-based index); VALUE is parsed as YAML
// ("2", "[1, 2, 0]", "sign").
struct Override {
  std::string path;
  std::string value;
};

// Parses "KEY=VALUE"; throws ScenarioError (file "--set") when there is no '=' or KEY is empty.
COHORT_API Override parse_override(const std::string& text);

// Loads `text` as a scenario; `source` names it in messages (a path or "scenarios/x.yaml").
COHORT_API ScenarioSpec load_scenario_text(const std::string& text, const std::string& source,
                                           std::span<const Override> overrides = {});

// Loads a YAML file; throws ScenarioError when it cannot be read.
COHORT_API ScenarioSpec load_scenario_file(const std::string& path,
                                           std::span<const Override> overrides = {});

// A path to a .yaml/.yml file or the name of a built-in scenario. Throws ScenarioError naming the
// built-in scenarios when it is neither.
COHORT_API ScenarioSpec load_scenario(const std::string& path_or_name,
                                      std::span<const Override> overrides = {});

// The scenario with every value written out, defaults included: loading it again gives an equal
// spec. This is what a run writes as scenario.resolved.yaml.
COHORT_API std::string to_resolved_yaml(const ScenarioSpec& spec);

}  // namespace cohort
