#include "io/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "cohort/io/edit_distance.hpp"

namespace cohort::io {
namespace {

// Plain scalars and explicit !!int/!!float may be numbers; quoted scalars are strings.
bool is_plain(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:int" || tag == "tag:yaml.org,2002:float";
}

bool is_yaml_nan(std::string_view s) { return s == ".nan" || s == ".NaN" || s == ".NAN"; }

bool is_yaml_inf(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s == ".inf" || s == ".Inf" || s == ".INF";
}

// "a number > 0"; with `finite`, "a finite number > 0" (said when the value was .nan or .inf).
std::string expected_number(const Range& range, bool finite = false) {
  const std::string bounds = range.describe();
  return std::string(finite ? "a finite number" : "a number") +
         (bounds.empty() ? "" : " " + bounds);
}

}  // namespace

void OverrideRecord::add(const std::string& path, const std::string& text) {
  std::erase_if(entries_, [&](const auto& entry) { return path_within(entry.first, path); });
  entries_.emplace_back(path, text);
}

const std::string* OverrideRecord::find(std::string_view path) const {
  const std::pair<std::string, std::string>* best = nullptr;
  for (const auto& entry : entries_) {
    if (path_within(path, entry.first) && (!best || entry.first.size() > best->first.size())) {
      best = &entry;
    }
  }
  return best ? &best->second : nullptr;
}

bool path_within(std::string_view path, std::string_view prefix) {
  if (!path.starts_with(prefix)) return false;
  if (path.size() == prefix.size() || prefix.empty()) return true;
  const char next = path[prefix.size()];
  return next == '.' || next == '[';
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

SourceLocation Document::locate(const YAML::Mark& mark, const std::string& path) const {
  if (const std::string* text = overrides_.find(path)) return {"--set " + *text, 0, 0, path};
  if (mark.line < 0) return {source_, 0, 0, path};
  return {source_, mark.line + 1, mark.column + 1, path};
}

void Value::fail(const std::string& message) const { throw ScenarioError(where(), message); }

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return (is_plain(node) ? "'" : "the string '") + node.Scalar() + "'";
    default:
      return "nothing (null)";
  }
}

std::string nearest(std::string_view word, std::span<const std::string_view> candidates) {
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (std::string_view candidate : candidates) {
    const std::size_t d = edit_distance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  // Close means a slip of a key or two, never a rewrite of most of the word.
  const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(3, word.size() / 3));
  if (best_distance <= limit && best_distance < word.size()) return std::string(best);
  // Or an abbreviation / a longer spelling of a key ("maximum" for "max", "tol" for "tolerance").
  for (std::string_view candidate : candidates) {
    const std::size_t shorter = std::min(word.size(), candidate.size());
    if (shorter >= 3 && (word.starts_with(candidate) || candidate.starts_with(word))) {
      return std::string(candidate);
    }
  }
  return "";
}

std::string join(std::span<const std::string_view> words, std::string_view separator) {
  std::string out;
  for (std::string_view word : words) {
    if (!out.empty()) out += separator;
    out += word;
  }
  return out;
}

MapReader::MapReader(const Value& value, std::string_view what) : self_(value) {
  if (!value.node.IsMap()) {
    value.fail("expected " + std::string(what) + " (key: value pairs), got " +
               describe(value.node));
  }
  // Where each key was first given: one hash lookup per key keeps a map of n keys O(n).
  std::unordered_map<std::string, std::size_t> seen;
  for (auto it = value.node.begin(); it != value.node.end(); ++it) {
    // Copies: `it->` yields a proxy that does not outlive the statement.
    const YAML::Node key = it->first;
    Value entry{value.doc, it->second, key.Mark(), ""};
    if (!key.IsScalar()) {
      entry.path = value.path;
      entry.fail("expected a plain key, got " + describe(key));
    }
    entry.path = child_path(value.path, key.Scalar());
    const auto [first, inserted] = seen.emplace(key.Scalar(), entries_.size());
    if (!inserted) {
      const int line = entries_[first->second].second.mark.line + 1;
      entry.fail("duplicate key '" + key.Scalar() + "'" +
                 (line > 0 ? " (first given at line " + std::to_string(line) + ")" : "") +
                 "; give each key once");
    }
    entries_.emplace_back(key.Scalar(), std::move(entry));
  }
}

void MapReader::check_keys(std::span<const std::string_view> known,
                           std::span<const std::string_view> inapplicable,
                           std::string_view why) const {
  for (const auto& [name, value] : entries_) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    if (std::find(inapplicable.begin(), inapplicable.end(), name) != inapplicable.end()) {
      value.fail("key '" + name + "' does not apply " + std::string(why) +
                 "; valid keys here: " + join(known, ", "));
    }
    std::string message = "unknown key '" + name + "'";
    const std::string guess = nearest(name, known);
    message += guess.empty() ? ";" : "; did you mean '" + guess + "'?";
    value.fail(message + " valid keys: " + join(known, ", "));
  }
}

std::optional<Value> MapReader::get(std::string_view key) const {
  for (const auto& [name, value] : entries_) {
    if (name == key) return value;
  }
  return std::nullopt;
}

Value MapReader::require(std::string_view key, std::string_view expected) const {
  if (auto value = get(key)) return *value;
  self_.fail("missing key '" + std::string(key) + "'; expected " + std::string(expected));
}

std::vector<Value> read_list(const Value& value, std::string_view what) {
  if (!value.node.IsSequence()) {
    value.fail("expected a list of " + std::string(what) + ", got " + describe(value.node));
  }
  std::vector<Value> out;
  out.reserve(value.node.size());
  for (std::size_t i = 0; i < value.node.size(); ++i) {
    const YAML::Node element = value.node[i];
    out.push_back({value.doc, element, element.Mark(), index_path(value.path, i)});
  }
  return out;
}

bool Range::contains(double x) const {
  if (lo && (lo_open ? !(x > *lo) : !(x >= *lo))) return false;
  if (hi && (hi_open ? !(x < *hi) : !(x <= *hi))) return false;
  return true;
}

std::string Range::describe() const {
  if (lo && hi) {
    return "in " + std::string(lo_open ? "(" : "[") + format_number(*lo) + ", " +
           format_number(*hi) + (hi_open ? ")" : "]");
  }
  if (lo) return (lo_open ? "> " : ">= ") + format_number(*lo);
  if (hi) return (hi_open ? "< " : "<= ") + format_number(*hi);
  return "";
}

double read_number(const Value& value, const Range& range) {
  if (!range.lo || !range.hi) {
    throw std::logic_error("read_number at " + value.path + ": the range must be finite");
  }
  const YAML::Node& node = value.node;
  const std::string want = expected_number(range);
  const std::string want_finite = expected_number(range, true);
  if (!node.IsScalar() || !is_plain(node))
    value.fail("expected " + want + ", got " + describe(node));
  const std::string& text = node.Scalar();
  if (is_yaml_nan(text) || is_yaml_inf(text)) {
    value.fail("expected " + want_finite + ", got " + text);
  }
  std::string_view digits = text;
  if (digits.starts_with('+')) digits.remove_prefix(1);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
  if (ec == std::errc::result_out_of_range) {
    value.fail("expected " + want_finite + ", got " + text + " (out of range)");
  }
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    value.fail("expected " + want + ", got " + describe(node));
  }
  if (!std::isfinite(x)) value.fail("expected " + want_finite + ", got " + text);
  if (!range.contains(x)) value.fail("expected " + want + ", got " + text);
  return x;
}

std::uint64_t read_uint64(const Value& value) {
  const YAML::Node& node = value.node;
  if (node.IsScalar() && is_plain(node)) {
    std::string_view digits = node.Scalar();
    if (digits.starts_with('+')) digits.remove_prefix(1);
    std::uint64_t x = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (ec == std::errc() && end == digits.data() + digits.size() && !digits.empty()) return x;
  }
  value.fail("expected a non-negative integer (at most 18446744073709551615), got " +
             describe(node));
}

int read_int(const Value& value, int min, int max) {
  const YAML::Node& node = value.node;
  const std::string want =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (node.IsScalar() && is_plain(node)) {
    std::string_view digits = node.Scalar();
    if (digits.starts_with('+')) digits.remove_prefix(1);
    int x = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    const bool whole = end == digits.data() + digits.size() && !digits.empty();
    if (ec == std::errc() && whole) {
      if (x >= min && x <= max) return x;
      value.fail("expected " + want + ", got " + node.Scalar());
    }
    if (ec == std::errc::result_out_of_range && whole) {
      value.fail("expected " + want + ", got " + node.Scalar() + " (out of range)");
    }
  }
  value.fail("expected " + want + ", got " + describe(node));
}

bool read_bool(const Value& value) {
  const YAML::Node& node = value.node;
  if (node.IsScalar() && is_plain(node)) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  value.fail("expected true or false, got " + describe(node));
}

std::string read_string(const Value& value) {
  if (!value.node.IsScalar()) value.fail("expected a string, got " + describe(value.node));
  return value.node.Scalar();
}

std::size_t read_choice(const Value& value, std::span<const std::string_view> choices) {
  if (value.node.IsScalar()) {
    const std::string& word = value.node.Scalar();
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (word == choices[i]) return i;
    }
  }
  std::string message = "expected one of " + join(choices, "|") + ", got " + describe(value.node);
  if (value.node.IsScalar()) {
    const std::string guess = nearest(value.node.Scalar(), choices);
    if (!guess.empty()) message += "; did you mean '" + guess + "'?";
  }
  value.fail(message);
}

Vec3 read_vec3(const Value& value, const Range& range) {
  const YAML::Node& node = value.node;
  if (!node.IsSequence() || node.size() < 2 || node.size() > 3) {
    std::string got = describe(node);
    if (node.IsSequence()) got = "a list of " + std::to_string(node.size());
    value.fail("expected a point or vector [x, y] or [x, y, z], got " + got);
  }
  const std::vector<Value> items = read_list(value, "numbers");
  Vec3 v;
  v.x = read_number(items[0], range);
  v.y = read_number(items[1], range);
  if (items.size() == 3) v.z = read_number(items[2], range);
  return v;
}

void check_tree(const YAML::Node& root, const std::string& source) {
  // Depth first with an explicit stack: the walk itself must not recurse as deep as the input.
  std::vector<std::pair<YAML::Node, int>> stack;
  stack.emplace_back(root, 0);
  std::size_t visited = 0;
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    const YAML::Mark mark = node.Mark();
    const SourceLocation where{source, mark.line + 1, mark.column + 1, ""};
    if (++visited > kMaxNodes) {
      throw ScenarioError(where, "the scenario has more than " + std::to_string(kMaxNodes) +
                                     " values once its aliases (*name) are expanded; write "
                                     "fewer or expand fewer aliases");
    }
    if (depth > kMaxNesting) {
      throw ScenarioError(where, "maps and lists nested more than " + std::to_string(kMaxNesting) +
                                     " deep here; a scenario needs a few levels (see "
                                     "docs/scenarios.md)");
    }
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        stack.emplace_back(it->second, depth + 1);
        stack.emplace_back(it->first, depth + 1);
      }
    } else if (node.IsSequence()) {
      for (auto it = node.begin(); it != node.end(); ++it) stack.emplace_back(*it, depth + 1);
    }
  }
}

std::string format_number(double x) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (ec != std::errc()) return "?";
  std::string text(buffer, end);
  // YAML reads "inf"/"nan" as strings; a spec never holds them, but keep the text readable.
  if (!std::isfinite(x)) text = std::isnan(x) ? ".nan" : (x > 0 ? ".inf" : "-.inf");
  return text;
}

std::string format_vec3(const Vec3& v) {
  return "[" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + "]";
}

}  // namespace cohort::io
