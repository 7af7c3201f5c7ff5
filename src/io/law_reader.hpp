#pragma once
// The scenario key `control` (an agent's or a kind's): a built-in law's name, a registered law's
// name, or `{law: NAME, params: {KEY: VALUE}}` checked against the law's parameter table.

#include "cohort/spec.hpp"
#include "io/yaml_reader.hpp"

namespace cohort {

// Reads `value` into `control` and, for a registered law, `law`; fails at the offending node
// (file:line:col: key: ...) for an unknown law or parameter (with the nearest name) or a value
// outside the parameter's range.
void read_control(const io::Value& value, ControlLaw& control, LawSpec& law);

// `control` as scenario.resolved.yaml writes it: the built-in law's name, or the map form
// `{law: NAME, params: {...}}` of a registered law.
std::string control_text(ControlLaw control, const LawSpec& law);

}  // namespace cohort
