#pragma once
// Applies --set overrides to a parsed YAML tree before it is interpreted, so an override goes
// through exactly the checks a value written in the file does.

#include <yaml-cpp/yaml.h>

#include <span>

#include "cohort/io/scenario_loader.hpp"
#include "io/yaml_reader.hpp"

namespace cohort::io {

// Edits `root` (a map) in place and returns which key paths each override replaced.
OverrideRecord apply_overrides(YAML::Node& root, std::span<const Override> overrides);

}  // namespace cohort::io
