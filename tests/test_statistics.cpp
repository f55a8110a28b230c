// apps/common/statistics: the one percentile definition against hand-computed values and edge cases.
#include "statistics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using gnep_stats::percentile;

TEST_CASE("percentile interpolates linearly between order statistics (type 7)") {
  // Sorted: 1 2 3 4 10; h = q/100 * 4.
  const std::vector<double> v{10, 2, 4, 1, 3};
  CHECK(percentile(v, 0) == 1.0);
  CHECK(percentile(v, 100) == 10.0);
  CHECK(percentile(v, 50) == 3.0);                  // h = 2
  CHECK(percentile(v, 25) == 2.0);                  // h = 1
  CHECK(percentile(v, 90) == Approx(7.6));          // h = 3.6: 4 + 0.6 * 6
  CHECK(percentile(v, 99) == Approx(9.76));         // h = 3.96: 4 + 0.96 * 6
  CHECK(percentile({1, 2, 3, 4}, 50) == 2.5);       // even count: the mean of the middle two
  CHECK(percentile({0, 100}, 37.5) == Approx(37.5));
}

TEST_CASE("percentile edge cases: empty, one value, ties, NaN and q out of range refused") {
  CHECK(std::isnan(percentile({}, 50)));
  for (double q : {0.0, 1.0, 50.0, 99.0, 100.0}) CHECK(percentile({4.25}, q) == 4.25);
  CHECK(percentile({3, 3, 3}, 99) == 3.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(percentile({1, nan, 3}, 50), std::invalid_argument);
  CHECK_THROWS_AS(percentile({1, 2}, -1), std::invalid_argument);
  CHECK_THROWS_AS(percentile({1, 2}, 100.5), std::invalid_argument);
  CHECK_THROWS_AS(percentile({1, 2}, nan), std::invalid_argument);
  CHECK(gnep_stats::without_nan({nan, 1, nan, 2}) == std::vector<double>{1, 2});
  CHECK(std::isnan(gnep_stats::max_of({})));
  CHECK_THROWS_AS(gnep_stats::max_of({nan}), std::invalid_argument);
  CHECK_THROWS_AS(gnep_stats::summarize({1, nan}), std::invalid_argument);
}

TEST_CASE("percentile is monotone in q and bounded by min and max (seeded random samples)") {
  std::mt19937 rng(11);
  std::normal_distribution<double> x(0.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> v(1 + trial % 17);
    for (double& e : v) e = x(rng);
    double prev = -std::numeric_limits<double>::infinity();
    for (double q = 0; q <= 100; q += 2.5) {
      const double p = percentile(v, q);
      CHECK(p >= prev);
      prev = p;
    }
    CHECK(percentile(v, 0) == *std::min_element(v.begin(), v.end()));
    CHECK(percentile(v, 100) == *std::max_element(v.begin(), v.end()));
  }
}

TEST_CASE("summarize: mean, 95% half-width, p50, p99, max by hand") {
  const gnep_stats::Summary s = gnep_stats::summarize({1, 2, 3, 4});
  CHECK(s.mean == 2.5);
  // sample sd = sqrt(5/3); ci95 = 1.96 sd / 2
  CHECK(s.ci95 == Approx(1.96 * std::sqrt(5.0 / 3.0) / 2.0));
  CHECK(s.p50 == 2.5);
  CHECK(s.p99 == Approx(3.97));  // h = 2.97
  CHECK(s.max == 4.0);
  const gnep_stats::Summary one = gnep_stats::summarize({7});
  CHECK(one.ci95 == 0.0);
  CHECK(one.p99 == 7.0);
  const gnep_stats::Summary none = gnep_stats::summarize({});
  CHECK(none.max == 0.0);
}
