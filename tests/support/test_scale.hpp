// How much of a randomized test's sample one run covers. The release run covers all of it; the
// sanitizer runs (scripts/test.sh: GNEP_TEST_SCALE=0.25) run the same code paths on a quarter of
// the seeds, draws or cycles, because the sanitizers are there for memory and thread errors, not
// for the statistics (a sanitized run is 3-10 times slower).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace gnep_testing {

// GNEP_TEST_SCALE: unset or empty is 1; otherwise a number in (0, 1]. Anything else is an error
// (thrown: the test fails and says why), never a silent full or empty run.
inline double test_scale() {
  const char* text = std::getenv("GNEP_TEST_SCALE");
  if (text == nullptr || *text == '\0') return 1.0;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !std::isfinite(v) || v <= 0.0 || v > 1.0) {
    throw std::invalid_argument(std::string("GNEP_TEST_SCALE must be a number in (0, 1], got '") + text + "'");
  }
  return v;
}

// n scaled by GNEP_TEST_SCALE, rounded up, at least `at_least` (and never more than n).
inline int scaled(int n, int at_least = 1) {
  const int s = static_cast<int>(std::ceil(static_cast<double>(n) * test_scale()));
  const int floor_n = at_least < n ? at_least : n;
  return s < floor_n ? floor_n : s;
}

}  // namespace gnep_testing
