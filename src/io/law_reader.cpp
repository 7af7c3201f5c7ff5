#include "io/law_reader.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cohort/control/law.hpp"

namespace cohort {
namespace {

constexpr std::string_view kControlKeys[] = {"law", "params"};

// "; did you mean 'x'?" or "".
std::string nearest_of(std::string_view word, const std::vector<std::string>& names) {
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string guess = io::nearest(word, views);
  return guess.empty() ? "" : "; did you mean '" + guess + "'?";
}

std::string joined(const std::vector<std::string>& names) {
  const std::vector<std::string_view> views(names.begin(), names.end());
  return io::join(views, ", ");
}

// The law called `name`, failing at `node` when no law of that name is registered.
const Law& find_or_fail(const io::Value& node, const std::string& name) {
  const Law* law = law_registry().find(name);
  if (law == nullptr) {
    const std::vector<std::string> names = law_registry().names();
    node.fail("unknown control law '" + name + "'" + nearest_of(name, names) +
              "; laws: " + joined(names));
  }
  return *law;
}

}  // namespace

void read_control(const io::Value& value, ControlLaw& control, LawSpec& law) {
  law = LawSpec{};
  const bool is_map = value.node.IsMap();
  std::optional<io::Value> params;
  io::Value name_node = value;
  if (is_map) {
    const io::MapReader map(value, "a control map {law: NAME, params: {KEY: VALUE}}");
    map.check_keys(kControlKeys);
    name_node = map.require("law", "law: the name of a control law");
    params = map.get("params");
  }
  const std::string name = io::read_string(name_node);
  const Law& found = find_or_fail(name_node, name);
  control = found.builtin;
  if (found.builtin == ControlLaw::kCustom) law.name = found.name;
  if (!params) return;

  // The law's own parameters: each a key of its table, within its range.
  const io::MapReader map(*params, "a map of parameter name to number");
  std::vector<std::string> names;
  for (const LawParameter& p : found.parameters) names.push_back(p.name);
  for (const auto& entry : map.entries()) {
    const std::string& key = entry.first;
    const io::Value& node = entry.second;
    const auto it = std::find_if(found.parameters.begin(), found.parameters.end(),
                                 [&](const LawParameter& p) { return p.name == key; });
    if (it == found.parameters.end()) {
      node.fail("unknown parameter '" + key + "' of control law '" + found.name + "'" +
                nearest_of(key, names) +
                (names.empty() ? std::string("; it takes none") +
                                     (found.builtin != ControlLaw::kCustom
                                          ? " (its gains are the `controller:` section)"
                                          : "")
                               : "; parameters: " + joined(names)));
    }
    law.params.push_back(key);
    law.values.push_back(io::read_number(node, io::Range{it->min, false, it->max, false}));
  }
}

}  // namespace cohort

namespace cohort {

std::string control_text(ControlLaw control, const LawSpec& law) {
  if (control != ControlLaw::kCustom) return std::string(to_string(control));
  std::string out = "{law: " + law.name;
  if (!law.params.empty()) {
    out += ", params: {";
    for (std::size_t i = 0; i < law.params.size(); ++i) {
      out += (i ? ", " : "") + law.params[i] + ": " + io::format_number(law.values[i]);
    }
    out += "}";
  }
  return out + "}";
}

}  // namespace cohort
