// The one statistics helper of the apps and benchmarks: percentiles and a run's summary.
//
// Percentile definition (the only one used by gnep-bench, gnep-microbench, gnep-sim, gnep-sim-car):
// linear interpolation between order statistics (Hyndman & Fan type 7, numpy's default). With the
// n values sorted as x[0] <= ... <= x[n-1] and h = q / 100 * (n - 1):
//   percentile(q) = x[floor(h)] + (h - floor(h)) * (x[floor(h) + 1] - x[floor(h)]),
// so q = 0 is the minimum, q = 100 the maximum and q = 50 the usual median.
#pragma once

#include <vector>

namespace gnep_stats {

// Percentile q in [0, 100] of values (copied and sorted). Empty values give NaN ("no data").
// Throws std::invalid_argument when a value is NaN (drop missing values first, see without_nan)
// or when q is not in [0, 100].
double percentile(std::vector<double> values, double q);

// values without their NaN entries (NaN marks "missing", e.g. a run that never completed).
std::vector<double> without_nan(std::vector<double> values);

// Largest value; NaN when empty. Throws std::invalid_argument on a NaN value.
double max_of(const std::vector<double>& values);

struct Summary {
  double mean = 0, ci95 = 0, p50 = 0, p99 = 0, max = 0;  // ci95: half-width 1.96 s / sqrt(n)
};

// mean, 95% confidence half-width of the mean, p50, p99 and max; all zero when empty.
// Throws std::invalid_argument on a NaN value.
Summary summarize(const std::vector<double>& values);

}  // namespace gnep_stats
