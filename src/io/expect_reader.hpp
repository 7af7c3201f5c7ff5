#pragma once
// Reading of the `expect:` section (scenario_loader.cpp calls it).

#include <vector>

#include "cohort/spec.hpp"
#include "io/yaml_reader.hpp"

namespace cohort::io {

// The checks of `expect:`, a map of summary path to {min, max, equals}; fails at a path that
// names no value of summary.json (with the nearest one) and at bounds that cannot hold.
std::vector<ExpectCheck> read_expect(const Value& value);

}  // namespace cohort::io
