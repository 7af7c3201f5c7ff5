#include "cohort/io/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "cohort/io/sweep_stats.hpp"

namespace cohort {
namespace {

[[noreturn]] void grid_fail(const std::string& text, const std::string& key,
                            const std::string& message) {
  throw ScenarioError({"--grid " + text, 0, 0, key}, message);
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// Splits on commas outside brackets and braces (so "[1, 2, 0]" stays one value).
std::vector<std::string> split_values(const std::string& s) {
  std::vector<std::string> out;
  int depth = 0;
  std::string current;
  for (const char c : s) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(trim(current));
      current.clear();
    } else {
      current += c;
    }
  }
  out.push_back(trim(current));
  return out;
}

bool parse_double(const std::string& s, double& out) {
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// Digits after the decimal point of a plain number ("0.25" -> 2); -1 when it has an exponent.
int decimals_of(const std::string& s) {
  if (s.find_first_of("eE") != std::string::npos) return -1;
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

// v with `decimals` digits after the point, trailing zeros dropped ("0.30" -> "0.3", "2.0" -> "2");
// shortest round trip when decimals < 0.
std::string number_text(double v, int decimals) {
  char buffer[64];
  const auto result = decimals < 0
                          ? std::to_chars(buffer, buffer + sizeof buffer, v)
                          : std::to_chars(buffer, buffer + sizeof buffer, v,
                                          std::chars_format::fixed, std::min(decimals, 17));
  std::string s(buffer, result.ptr);
  if (decimals > 0 && s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// A grid value's cell: a number or boolean when its text is one, else the text.
Json grid_cell(const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  double v = 0.0;
  if (parse_double(text, v)) {
    long long i = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, i);
    if (ec == std::errc() && ptr == end) return i;
    return v;
  }
  return text;
}

// The summary's scalar values by dotted path, in the summary's order (lists are left out).
void flatten(const Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, const Json*>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, out);
    } else if (!it->is_array()) {
      out.emplace_back(key, &*it);
    }
  }
}

std::string csv_cell(const Json& v) {
  if (v.is_null()) return "";
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted(1, '"');
  for (const char c : s) {
    if (c == '"') quoted += '"';
    quoted += c == '\n' ? ' ' : c;
  }
  quoted += '"';
  return quoted;
}

bool succeeded(const SweepRun& r) {
  return r.error.empty() && r.summary.value("status", "") == "completed" &&
         r.summary["expect"].value("passed", false);
}

long count_at(const Json& summary, const char* group, const char* key) {
  const auto g = summary.find(group);
  if (g == summary.end() || !g->is_object()) return 0;
  const auto v = g->find(key);
  return v != g->end() && v->is_number() ? v->get<long>() : 0;
}

Json distribution_json(const std::string& key, const Distribution& d, long nulls) {
  Json out = {{"count", d.count}, {"null", nulls}, {"mean", d.mean}, {"median", d.median},
              {"p5", d.p5},       {"p95", d.p95},  {"min", d.min},   {"max", d.max}};
  if (d.min != d.max) {
    const bool smallest = higher_is_better(key);
    out["worst"] = {{"seed", smallest ? d.min_seed : d.max_seed},
                    {"value", smallest ? d.min : d.max},
                    {"is", smallest ? "smallest" : "largest"}};
  }
  return out;
}

// The statistics of one grid point's runs.
Json point_totals(std::span<const GridAxis> axes, const std::vector<const SweepRun*>& runs) {
  Json grid = Json::object();
  for (std::size_t a = 0; a < axes.size(); ++a) {
    grid[axes[a].key] = grid_cell(runs.front()->grid_values[a]);
  }
  long errors = 0;
  long successes = 0;
  // Values per key in order of first appearance; a run without a value adds to the nulls.
  std::vector<std::string> keys;
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::vector<std::uint64_t>> seeds;
  std::map<std::string, long> nulls;
  for (const SweepRun* r : runs) {
    if (!r->error.empty()) {
      ++errors;
      continue;
    }
    successes += succeeded(*r) ? 1 : 0;
    std::vector<std::pair<std::string, const Json*>> flat;
    flatten(r->summary, "", flat);
    for (const auto& [key, v] : flat) {
      if (key == "seed" || key == "wall_time_s") continue;
      if (!v->is_number() && !v->is_boolean() && !v->is_null()) continue;
      if (!values.contains(key)) {
        keys.push_back(key);
        values[key];
      }
      if (v->is_null()) {
        ++nulls[key];
        continue;
      }
      const double x = v->is_boolean() ? (v->get<bool>() ? 1.0 : 0.0) : v->get<double>();
      if (!std::isfinite(x)) {
        ++nulls[key];
        continue;
      }
      values[key].push_back(x);
      seeds[key].push_back(r->seed);
    }
  }
  const long n = static_cast<long>(runs.size());
  const Interval ci = wilson_interval(successes, n);
  Json metrics = Json::object();
  for (const std::string& key : keys) {
    const std::vector<double>& v = values[key];
    if (v.empty()) {
      metrics[key] = {{"count", 0}, {"null", nulls[key]}};
      continue;
    }
    metrics[key] = distribution_json(key, describe(v, seeds[key]), nulls[key]);
  }
  return {{"grid", grid},
          {"runs", n},
          {"errors", errors},
          {"successes", successes},
          {"success_rate", n > 0 ? static_cast<double>(successes) / static_cast<double>(n) : 0.0},
          {"success_interval", {ci.low, ci.high}},
          {"metrics", metrics}};
}

}  // namespace

GridAxis parse_grid_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    grid_fail(text, "", "expected KEY=V1,V2,... or KEY=START:STOP:STEP");
  }
  GridAxis axis;
  axis.key = trim(text.substr(0, eq));
  const std::string rest = trim(text.substr(eq + 1));
  if (axis.key.empty()) grid_fail(text, "", "expected KEY=VALUES with a non-empty KEY");
  if (axis.key == "seed") {
    grid_fail(text, axis.key, "the seeds are not a grid axis: use --seeds N and --first-seed K");
  }
  if (rest.empty()) grid_fail(text, axis.key, "no values: expected V1,V2,... or START:STOP:STEP");

  // A range: exactly three numbers separated by ':'.
  const std::vector<std::string> parts = [&] {
    std::vector<std::string> p;
    std::size_t begin = 0;
    while (true) {
      const auto colon = rest.find(':', begin);
      p.push_back(trim(rest.substr(begin, colon - begin)));
      if (colon == std::string::npos) break;
      begin = colon + 1;
    }
    return p;
  }();
  double start = 0.0, stop = 0.0, step = 0.0;
  if (parts.size() == 3 && rest.find_first_of("[{,") == std::string::npos) {
    if (!parse_double(parts[0], start) || !parse_double(parts[1], stop) ||
        !parse_double(parts[2], step)) {
      grid_fail(text, axis.key,
                "a range is START:STOP:STEP with three finite numbers, e.g. 0:0.5:0.1");
    }
    if (!(step > 0.0)) grid_fail(text, axis.key, "the range's STEP must be > 0");
    if (stop < start) grid_fail(text, axis.key, "the range's STOP must be >= START");
    // Inclusive of STOP when it lies within rounding of a step (0.5 / 0.1 = 4.999999...).
    const double steps = std::floor((stop - start) / step + 1e-9);
    if (steps + 1.0 > static_cast<double>(kMaxAxisValues)) {
      grid_fail(text, axis.key,
                "the range has more than " + std::to_string(kMaxAxisValues) + " values");
    }
    int decimals = 0;
    for (const std::string& p : parts) {
      const int d = decimals_of(p);
      decimals = d < 0 || decimals < 0 ? -1 : std::max(decimals, d);
    }
    for (long k = 0; k <= static_cast<long>(steps); ++k) {
      axis.values.push_back(number_text(start + static_cast<double>(k) * step, decimals));
    }
    return axis;
  }
  axis.values = split_values(rest);
  for (const std::string& v : axis.values) {
    if (v.empty()) grid_fail(text, axis.key, "an empty value: write V1,V2,... without gaps");
  }
  if (static_cast<long>(axis.values.size()) > kMaxAxisValues) {
    grid_fail(text, axis.key, "more than " + std::to_string(kMaxAxisValues) + " values");
  }
  return axis;
}

std::vector<std::vector<Override>> grid_points(std::span<const GridAxis> axes) {
  std::vector<std::vector<Override>> points(1);
  for (const GridAxis& axis : axes) {
    std::vector<std::vector<Override>> next;
    next.reserve(points.size() * axis.values.size());
    for (const std::vector<Override>& p : points) {
      for (const std::string& v : axis.values) {
        next.push_back(p);
        next.back().push_back({axis.key, v});
      }
    }
    points = std::move(next);
  }
  return points;
}

void rethrow_as_grid_error(const ScenarioError& e, std::span<const GridAxis> axes) {
  const SourceLocation& where = e.where();
  for (const GridAxis& axis : axes) {
    for (const std::string& v : axis.values) {
      if (where.file == "--set " + axis.key + "=" + v) {
        throw ScenarioError({"--grid " + axis.key + "=" + v, where.line, where.column, where.key},
                            e.message());
      }
    }
  }
  throw e;
}

SweepTable sweep_table(std::span<const GridAxis> axes, std::span<const SweepRun> runs) {
  SweepTable t;
  t.columns.emplace_back("seed");
  for (const GridAxis& a : axes) t.columns.push_back(a.key);
  std::vector<std::string> summary_columns;
  std::vector<std::vector<std::pair<std::string, const Json*>>> flats(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].summary.is_object()) flatten(runs[r].summary, "", flats[r]);
    for (const auto& entry : flats[r]) {
      const std::string& key = entry.first;
      if (key == "seed") continue;
      if (std::find(summary_columns.begin(), summary_columns.end(), key) == summary_columns.end()) {
        summary_columns.push_back(key);
      }
    }
  }
  t.columns.insert(t.columns.end(), summary_columns.begin(), summary_columns.end());
  t.columns.emplace_back("sweep_error");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    std::vector<Json> row;
    row.reserve(t.columns.size());
    row.emplace_back(runs[r].seed);
    for (std::size_t a = 0; a < axes.size(); ++a) row.push_back(grid_cell(runs[r].grid_values[a]));
    for (const std::string& c : summary_columns) {
      const auto it = std::find_if(flats[r].begin(), flats[r].end(),
                                   [&](const auto& p) { return p.first == c; });
      row.push_back(it == flats[r].end() ? Json(nullptr) : *it->second);
    }
    row.push_back(runs[r].error.empty() ? Json(nullptr) : Json(runs[r].error));
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string sweep_csv(const SweepTable& table) {
  std::string out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (c > 0) out += ',';
    out += csv_cell(table.columns[c]);
  }
  out += '\n';
  for (const std::vector<Json>& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) out += ',';
      out += csv_cell(row[c]);
    }
    out += '\n';
  }
  return out;
}

bool higher_is_better(const std::string& key) {
  const auto last = key.rfind('.');
  const std::string leaf = last == std::string::npos ? key : key.substr(last + 1);
  static const char* const kGood[] = {"followers_inside", "reached", "rescued",   "detected",
                                      "passed",           "success", "min_factor"};
  if (leaf.size() >= 6 && leaf.compare(leaf.size() - 6, 6, "margin") == 0) return true;
  return std::any_of(std::begin(kGood), std::end(kGood), [&](const char* g) { return leaf == g; });
}

Json sweep_totals(const std::string& scenario, std::span<const GridAxis> axes,
                  std::uint64_t first_seed, long seeds, std::span<const SweepRun> runs) {
  // The counts of the whole study (what totals.json held before there were grids).
  long errors = 0, failed = 0, obstacle_violations = 0, agent_violations = 0, collisions = 0;
  long violating_runs = 0, colliding_runs = 0;
  for (const SweepRun& r : runs) {
    if (!r.error.empty()) {
      ++errors;
      continue;
    }
    failed += succeeded(r) ? 0 : 1;
    const long ov = count_at(r.summary, "safety", "obstacle_violations");
    const long av = count_at(r.summary, "safety", "agent_violations");
    const long co = count_at(r.summary, "safety", "collisions");
    obstacle_violations += ov;
    agent_violations += av;
    collisions += co;
    violating_runs += (ov + av) > 0 ? 1 : 0;
    colliding_runs += co > 0 ? 1 : 0;
  }
  Json grid = Json::object();
  for (const GridAxis& a : axes) {
    Json values = Json::array();
    for (const std::string& v : a.values) values.push_back(grid_cell(v));
    grid[a.key] = values;
  }
  // Grid points in order of first appearance.
  std::vector<std::vector<const SweepRun*>> groups;
  for (const SweepRun& r : runs) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return g.front()->grid_values == r.grid_values; });
    if (it == groups.end()) {
      groups.push_back({&r});
    } else {
      it->push_back(&r);
    }
  }
  Json points = Json::array();
  for (const auto& g : groups) points.push_back(point_totals(axes, g));
  return {{"scenario", scenario},
          {"runs", static_cast<long>(runs.size())},
          {"first_seed", first_seed},
          {"seeds", seeds},
          {"grid", grid},
          {"errors", errors},
          {"expectation_failures", failed},
          {"obstacle_violations", obstacle_violations},
          {"agent_violations", agent_violations},
          {"runs_with_violations", violating_runs},
          {"collisions", collisions},
          {"runs_with_collisions", colliding_runs},
          {"points", points}};
}

}  // namespace cohort
