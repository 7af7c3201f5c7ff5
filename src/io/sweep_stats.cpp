#include "cohort/io/sweep_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace cohort {

Interval wilson_interval(long successes, long n, double z) {
  if (n < 0 || successes < 0 || successes > n) {
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= n");
  }
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // At p = 0 (or 1) the bound is 0 (1) exactly; rounding must not push it outside [0, 1].
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == n ? 1.0 : std::min(1.0, centre + half)};
}

double percentile(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("percentile: no values");
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile: p outside [0, 100]");
  const double h = static_cast<double>(sorted.size() - 1) * p / 100.0;
  const double below = std::floor(h);
  const auto k = static_cast<std::size_t>(below);
  if (k + 1 >= sorted.size()) return sorted.back();
  return sorted[k] + (h - below) * (sorted[k + 1] - sorted[k]);
}

Distribution describe(std::span<const double> values, std::span<const std::uint64_t> seeds) {
  if (values.size() != seeds.size()) throw std::invalid_argument("describe: a seed per value");
  if (values.empty()) throw std::invalid_argument("describe: no values");
  Distribution d;
  d.count = static_cast<long>(values.size());
  d.min = values[0];
  d.max = values[0];
  d.min_seed = seeds[0];
  d.max_seed = seeds[0];
  double sum = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    if (!std::isfinite(v)) throw std::invalid_argument("describe: a value is not finite");
    sum += v;  // row order: the same bits for any schedule of the runs
    // Strict comparisons: the first run at the extreme names it.
    if (v < d.min) {
      d.min = v;
      d.min_seed = seeds[k];
    }
    if (v > d.max) {
      d.max = v;
      d.max_seed = seeds[k];
    }
  }
  d.mean = sum / static_cast<double>(values.size());
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  d.median = percentile(sorted, 50.0);
  d.p5 = percentile(sorted, 5.0);
  d.p95 = percentile(sorted, 95.0);
  return d;
}

}  // namespace cohort
