#pragma once
// Typed, located reading of a YAML tree: every value knows its dotted key path and where it was
// written (file position or the --set that produced it), so every error can say both.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cohort/error.hpp"
#include "cohort/vec3.hpp"
#include "io/enum_names.hpp"

namespace cohort::io {

// The key paths ("agents[0].start") that --set replaced, each with the text of its --set.
class OverrideRecord {
 public:
  // A later override of a path replaces any earlier record at or below it.
  void add(const std::string& path, const std::string& text);
  // The --set text covering `path` (the longest recorded prefix), or nullptr.
  const std::string* find(std::string_view path) const;

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

// True when `path` is `prefix` or lies below it ("a.b" and "a.b[0]" lie below "a.b", "a.bc" not).
bool path_within(std::string_view path, std::string_view prefix);

std::string child_path(const std::string& parent, std::string_view key);
std::string index_path(const std::string& parent, std::size_t index);

class Document {
 public:
  Document(std::string source, OverrideRecord overrides)
      : source_(std::move(source)), overrides_(std::move(overrides)) {}

  // Where the node at `path`, written at `mark`, came from; `key` defaults to `path`.
  SourceLocation locate(const YAML::Mark& mark, const std::string& path) const;
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  OverrideRecord overrides_;
};

// A node in context: its key path and the position of its key (map entries) or of itself.
struct Value {
  const Document* doc = nullptr;
  YAML::Node node;
  YAML::Mark mark;
  std::string path;

  SourceLocation where() const { return doc->locate(mark, path); }
  [[noreturn]] void fail(const std::string& message) const;
};

// "a map", "a list", "nothing (null)", "'text'", "the string 'text'": what the user wrote.
std::string describe(const YAML::Node& node);

// Closest candidate by edit distance when it is close enough to be a likely typo, else "".
std::string nearest(std::string_view word, std::span<const std::string_view> candidates);

std::string join(std::span<const std::string_view> words, std::string_view separator);

// A map with its entries in file order; rejects non-scalar and duplicate keys.
class MapReader {
 public:
  // `what` names the map in messages ("controller", "an agent").
  explicit MapReader(const Value& value, std::string_view what = "a map");

  // Fails on the first key not in `known`. Keys in `inapplicable` are known to the format but
  // not allowed here; `why` completes "key 'x' does not apply ...".
  void check_keys(std::span<const std::string_view> known,
                  std::span<const std::string_view> inapplicable = {},
                  std::string_view why = "") const;

  std::optional<Value> get(std::string_view key) const;
  Value require(std::string_view key, std::string_view expected) const;
  const Value& self() const { return self_; }
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }

 private:
  Value self_;
  std::vector<std::pair<std::string, Value>> entries_;
};

// Every element of a list, with its path "parent[i]".
std::vector<Value> read_list(const Value& value, std::string_view what);

// Bounds of a number. Open bounds are strict. Every number a scenario gives is read against a
// finite range (docs/scenarios.md "Ranges"), so nothing downstream meets 1e300 or an overflow.
struct Range {
  std::optional<double> lo;
  bool lo_open = false;
  std::optional<double> hi;
  bool hi_open = false;

  bool contains(double x) const;
  std::string describe() const;  // "> 0", ">= 0", "in (0, 1]", "" when unbounded
};

// The ranges of docs/scenarios.md "Ranges" (SI units).
inline constexpr double kMaxCoordinate = 1e6;  // m: |x|, |y|, |z| of any point
inline constexpr Range kCoordinate{-kMaxCoordinate, false, kMaxCoordinate, false};
inline constexpr Range kAngle{-1e3, false, 1e3, false};          // rad
inline constexpr Range kBodySize{0.0, true, 1e3, false};         // m: radii of bodies
inline constexpr Range kBodySizeOrZero{0.0, false, 1e3, false};  // m: safety buffers
inline constexpr Range kLength{0.0, true, 1e6, false};           // m: ranges, sizes, tolerances
inline constexpr Range kLengthOrZero{0.0, false, 1e6, false};    // m
inline constexpr Range kSpeed{0.0, true, 1e4, false};            // m/s
inline constexpr Range kSpeedOrZero{0.0, false, 1e4, false};     // m/s
inline constexpr Range kVelocity{-1e4, false, 1e4, false};       // m/s, per component
inline constexpr Range kRate{0.0, true, 1e4, false};             // 1/s, m/s^2, rad/s: gains, rates
inline constexpr Range kRateOrZero{0.0, false, 1e4, false};
inline constexpr Range kFrequency{0.0, false, 1e3, false};    // Hz
inline constexpr Range kTime{0.0, true, 1e7, false};          // s
inline constexpr Range kTimeOrZero{0.0, false, 1e7, false};   // s
inline constexpr Range kFinite{-1e300, false, 1e300, false};  // any finite value (expect bounds)

// Limits on the file itself (docs/scenarios.md "Limits").
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{16} << 20;  // 16 MiB
inline constexpr int kMaxNesting = 64;                                   // maps and lists deep
inline constexpr std::size_t kMaxNodes = std::size_t{4} << 20;           // after aliases expand

// Refuses a tree nested deeper than kMaxNesting or with more than kMaxNodes nodes once aliases
// are expanded (a few lines of aliases can stand for billions of nodes), naming the node's line
// and column in `source`. Stops as soon as a limit is passed, so its cost is bounded too.
void check_tree(const YAML::Node& root, const std::string& source);

// Throws std::logic_error unless both ends of `range` are given: an unbounded read is a bug.
double read_number(const Value& value, const Range& range);
std::uint64_t read_uint64(const Value& value);
// An integer in [min, max].
int read_int(const Value& value, int min, int max);
bool read_bool(const Value& value);
std::string read_string(const Value& value);
// [x, y] or [x, y, z] of finite numbers, each within `range`.
Vec3 read_vec3(const Value& value, const Range& range);

// Shortest text that reads back as the same double (std::to_chars).
std::string format_number(double x);
std::string format_vec3(const Vec3& v);

template <class E>
E read_enum(const Value& value) {
  if (value.node.IsScalar()) {
    if (auto parsed = enum_from_string<E>(value.node.Scalar())) return *parsed;
  }
  std::string message = "expected one of " + enum_choices<E>() + ", got " + describe(value.node);
  if (value.node.IsScalar()) {
    std::vector<std::string_view> names;
    for (const auto& entry : enum_names(E{})) names.emplace_back(entry.name);
    const std::string guess = nearest(value.node.Scalar(), names);
    if (!guess.empty()) message += "; did you mean '" + guess + "'?";
  }
  value.fail(message);
}

// A word of a fixed set that is not an enum of the spec (`allocation: auto|fixed`): its index in
// `choices`; fails with the choices and the nearest one when it is none of them.
std::size_t read_choice(const Value& value, std::span<const std::string_view> choices);

}  // namespace cohort::io
