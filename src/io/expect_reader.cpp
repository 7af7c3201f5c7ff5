// `expect:`: each path is checked against the paths a summary can have, taken from a summary
// itself, so the check cannot drift from summary.cpp.

#include "io/expect_reader.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/model.hpp"
#include "cohort/simulation.hpp"
#include "io/scenario_fields.hpp"

namespace cohort::io {
namespace {

// A tiny scenario with every optional part of the summary present (formation slots, a follower,
// scaling, a fault, the mission), summarized after one step: the summary's keys as summary.cpp
// writes them, so the `expect:` check cannot drift from it.
constexpr const char* kSummaryProbe = R"(name: summary_keys
duration: 0.01
scaling: {enabled: true}
faults: [{agent: R2, at: 100}]
mission: {explorers: [E], rescuers: [R1, R2], lost: [F], search: known, safe_zone: [0, 0]}
agents:
  - {id: E, role: target, control: mission, start: [0, 0]}
  - {id: R1, role: leader, start: [2, 0], hears: [E]}
  - {id: R2, role: leader, start: [-2, 0], hears: [E]}
  - {id: F, role: follower, start: [0, 1], hears: [R1, R2]}
obstacles:
  - {shape: sphere, center: [0, 20], radius: 1}
graph: {allow: [spanning_tree, leader_reachable, hull]}
)";

const Json& summary_skeleton() {
  static const Json skeleton = [] {
    const Model model = compile(load_scenario_text(kSummaryProbe, "summary_keys"));
    Simulation sim(model, {1});
    sim.step();
    return summarize(sim, 0.0);
  }();
  return skeleton;
}

// Every path to a value of the skeleton, arrays through their element 0 ("a.b.0.c").
void leaf_paths(const Json& node, const std::string& prefix, std::vector<std::string>& out) {
  if (!prefix.empty()) out.push_back(prefix);
  const std::string dot = prefix.empty() ? "" : prefix + ".";
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      leaf_paths(it.value(), dot + it.key(), out);
  } else if (node.is_array() && !node.empty()) {
    leaf_paths(node.front(), dot + "0", out);
  }
}

// True when `path` names a value of a summary (summary.cpp find_path): object keys by name,
// array elements by index; below an array the skeleton has empty, anything is accepted.
bool is_summary_path(const std::string& path) {
  const Json* node = &summary_skeleton();
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = std::min(path.find('.', begin), path.size());
    const std::string part = path.substr(begin, dot - begin);
    begin = dot + 1;
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) return false;
      node = &*it;
    } else if (node->is_array()) {
      if (part.empty() ||
          !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        return false;
      }
      if (node->empty()) return true;
      node = &node->front();
    } else {
      return false;  // a single value has nothing inside it
    }
  }
  return true;
}

}  // namespace

std::vector<ExpectCheck> read_expect(const Value& value) {
  const MapReader checks(value, "a map of summary path to {min, max, equals}");
  std::vector<ExpectCheck> out;
  for (const auto& [path, bounds] : checks.entries()) {
    if (path.empty()) bounds.fail("expected a summary path such as formation.final_error");
    if (!is_summary_path(path)) {
      std::vector<std::string> paths;
      leaf_paths(summary_skeleton(), "", paths);
      const std::vector<std::string_view> views(paths.begin(), paths.end());
      const std::string guess = nearest(path, views);
      bounds.fail("'" + path + "' names no value of summary.json" +
                  (guess.empty() ? "; see the summary.json keys in docs/scenarios.md"
                                 : "; did you mean '" + guess + "'?"));
    }
    const MapReader map(bounds, "a map with any of min, max, equals");
    check_fields(map, kExpectFields);
    ExpectCheck check;
    check.path = path;
    if (auto min = map.get("min")) check.min = read_number(*min, kFinite);
    const auto max = map.get("max");
    if (max) check.max = read_number(*max, kFinite);
    if (auto equals = map.get("equals")) {
      if (!equals->node.IsScalar()) {
        equals->fail("expected a single value to compare with, got " + describe(equals->node));
      }
      check.equals = equals->node.Scalar();
    }
    if (!check.min && !check.max && !check.equals) {
      bounds.fail("expected at least one of min, max, equals");
    }
    if (check.min && check.max && *check.min > *check.max) {
      max->fail("expected max >= min (" + format_number(*check.min) + "), got " +
                format_number(*check.max));
    }
    check.where = bounds.where();
    out.push_back(std::move(check));
  }
  return out;
}

}  // namespace cohort::io
