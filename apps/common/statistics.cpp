#include "statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gnep_stats {

namespace {
void refuse_nan(const std::vector<double>& values, const char* what) {
  if (std::any_of(values.begin(), values.end(), [](double x) { return std::isnan(x); }))
    throw std::invalid_argument(std::string(what) + ": a value is NaN (drop missing values first)");
}
}  // namespace

double percentile(std::vector<double> values, double q) {
  if (!(q >= 0.0 && q <= 100.0)) throw std::invalid_argument("percentile: q = " + std::to_string(q) + " is not in [0, 100]");
  refuse_nan(values, "percentile");
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = q / 100.0 * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::vector<double> without_nan(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return std::isnan(x); }), values.end());
  return values;
}

double max_of(const std::vector<double>& values) {
  refuse_nan(values, "max_of");
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return *std::max_element(values.begin(), values.end());
}

Summary summarize(const std::vector<double>& values) {
  refuse_nan(values, "summarize");
  Summary s;
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  double sum = 0;
  for (double x : values) sum += x;
  s.mean = sum / n;
  double var = 0;
  for (double x : values) var += (x - s.mean) * (x - s.mean);
  const double sd = values.size() > 1 ? std::sqrt(var / (n - 1.0)) : 0.0;
  s.ci95 = 1.96 * sd / std::sqrt(n);
  s.p50 = percentile(values, 50);
  s.p99 = percentile(values, 99);
  s.max = max_of(values);
  return s;
}

}  // namespace gnep_stats
