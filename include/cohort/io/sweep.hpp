#pragma once
// A parameter study (docs/sweeps.md): a Cartesian grid of `--set` values times a range of seeds,
// one run each. This is the part `cohort sweep` and cohort.sweep in Python share: the grid from
// its text, the rows of sweep.csv and the totals per grid point (totals.json). Running the runs
// is the caller's (threads in the CLI; threads or a Dask cluster in Python).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/io/summary.hpp"

namespace cohort {

// One axis of the grid: a key `--set` accepts and the values it takes, each as the YAML text an
// override would carry ("2", "0.1", "tanh", "[1, 2, 0]").
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

// At most this many values on one axis, and grid points times seeds in one study.
inline constexpr long kMaxAxisValues = 10000;
inline constexpr long kMaxSweepRuns = 1000000;

// Parses `--grid KEY=V1,V2,...` (commas inside [] or {} do not split) or `--grid
// KEY=START:STOP:STEP`, a range from START by STEP up to STOP inclusive, within a 1e-9 of a step
// of rounding (0:0.5:0.1 gives 0, 0.1, 0.2, 0.3, 0.4, 0.5, written with the decimals of its
// three numbers, so never 0.30000000000000004). The key is checked later, by loading the scenario
// with the values (validate_grid). Throws ScenarioError (file "--grid TEXT") naming what is wrong:
// no '=', an empty key or value, the key `seed` (use --seeds and --first-seed), a range that is
// not three finite numbers with STEP > 0 and STOP >= START, or more than kMaxAxisValues values.
COHORT_API GridAxis parse_grid_axis(const std::string& text);

// Every combination of the axes' values (the last axis varies fastest), each as the overrides
// that set it. No axes: one point without overrides.
COHORT_API std::vector<std::vector<Override>> grid_points(std::span<const GridAxis> axes);

// Rethrows a ScenarioError raised while loading a scenario with a grid point's overrides so that
// it names `--grid KEY=VALUE` instead of `--set KEY=VALUE`; other errors pass unchanged.
[[noreturn]] void rethrow_as_grid_error(const ScenarioError& e, std::span<const GridAxis> axes);

// One run of the study: its grid point (one value per axis, in axis order), its seed, and its
// summary (summary.json's object) or, when it could not be made or failed to load, the error.
struct SweepRun {
  std::vector<std::string> grid_values;
  std::uint64_t seed = 0;
  Json summary;       // null when `error` is set
  std::string error;  // "" = the run was made
};

// sweep.csv as a table: columns "seed", the grid keys, every scalar of the summaries by dotted
// path in the summary's order (the union over the runs, in order of first appearance; lists are
// left out), then "sweep_error". A grid value is a number or true/false when its text is one,
// else the text. One row per run, in the order of `runs`.
struct SweepTable {
  std::vector<std::string> columns;
  std::vector<std::vector<Json>> rows;  // rows[r][c]; null = empty cell
};
COHORT_API SweepTable sweep_table(std::span<const GridAxis> axes, std::span<const SweepRun> runs);

// The table as CSV: null cells empty, strings as they are (quoted when they hold a comma or a
// quote), numbers as the summary writes them (shortest round trip).
COHORT_API std::string sweep_csv(const SweepTable& table);

// totals.json: the whole study's counts (runs, errors, expectation failures, violations,
// collisions: the keys of a sweep without a grid) and, under "points", per grid point in grid
// order: its values, runs, errors, successes (status completed and every `expect:` held),
// success_rate with its Wilson 95 % interval, and for every numeric summary value (booleans as
// 0/1; seed and wall_time_s left out) the Distribution over its runs, with "null" = how many runs
// had no value (e.g. never settled), and "worst": {"seed", "value", "is": "smallest" | "largest"}
// when the values differ: the smallest for margins and counts of what went well (inside,
// reached, rescued, detected, passed, success, min_factor), else the largest.
COHORT_API Json sweep_totals(const std::string& scenario, std::span<const GridAxis> axes,
                             std::uint64_t first_seed, long seeds, std::span<const SweepRun> runs);

// True when a larger value of this summary key (dotted path) is better: margins and counts of
// what went well. Decides which end of a distribution is the worst seed.
COHORT_API bool higher_is_better(const std::string& key);

}  // namespace cohort
