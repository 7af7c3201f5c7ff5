#pragma once
// The statistics of a parameter study (docs/sweeps.md): a success rate with its Wilson score
// interval, and the distribution of one summary value over the seeds of a grid point. Shared by
// `cohort sweep` (totals.json) and cohort.sweep in Python, so both report the same numbers.

#include <cstdint>
#include <span>

#include "cohort/export.hpp"

namespace cohort {

// z for a two-sided 95 % interval: the 0.975 quantile of the standard normal.
inline constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double low = 0.0;
  double high = 1.0;
};

// Wilson score interval for `successes` out of `n` trials (0 <= successes <= n):
//   centre = (p + z²/2n) / (1 + z²/n),  half = z / (1 + z²/n) · sqrt(p(1 - p)/n + z²/4n²)
// with p = successes / n. Unlike p ± z·sqrt(p(1-p)/n) it stays inside [0, 1] and is not empty
// at p = 0 or 1. n = 0 gives [0, 1] (nothing known). Throws std::invalid_argument on
// successes < 0, n < 0 or successes > n.
COHORT_API Interval wilson_interval(long successes, long n, double z = kZ95);

// The p-th percentile (0 <= p <= 100) of ascending `sorted` values by linear interpolation
// between closest ranks (Hyndman & Fan type 7, NumPy's default "linear"): with h = (n - 1) p/100,
// x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]). p = 50 is the median; one value is
// every percentile of itself. Throws std::invalid_argument when `sorted` is empty or p is outside
// [0, 100].
COHORT_API double percentile(std::span<const double> sorted, double p);

// The distribution of one value over the runs of a grid point.
struct Distribution {
  long count = 0;  // finite values described (null cells, e.g. "never settled", are not)
  double mean = 0.0;
  double median = 0.0;
  double p5 = 0.0;
  double p95 = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::uint64_t min_seed = 0;  // the seed of the first (in row order) run at the minimum
  std::uint64_t max_seed = 0;  // ... at the maximum
};

// Describes `values` (one per run, in row order) whose runs had `seeds` (same length). The mean
// sums in row order, so it is the same bits however the runs were scheduled. Throws
// std::invalid_argument when the spans differ in length or are empty, or a value is not finite.
COHORT_API Distribution describe(std::span<const double> values,
                                 std::span<const std::uint64_t> seeds);

}  // namespace cohort
