// Common vocabulary of gnep: sizes, errors returned at setup, and small numeric helpers.
// Units everywhere are SI: m, s, rad, m/s, m/s^2, m/s^3.
#pragma once

// The embedded profile (CMake -DGNEP_EMBEDDED=ON): no exceptions, no RTTI, no printf, no FCL.
#ifndef GNEP_EMBEDDED
#define GNEP_EMBEDDED 0
#endif

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#if !GNEP_EMBEDDED
#include <cstdio>
#endif
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace gnep {

using Vec2 = Eigen::Vector2d;

// Compile-time maximum number of agents in one game (the API takes 2..kMaxAgents).
inline constexpr int kMaxAgents = 8;

// Why a setup call (construction, validation, parsing) refused its input.
enum class Errc : std::uint8_t {
  kOk = 0,
  kNonFinite,         // a NaN or infinite number
  kNonPositive,       // a size, time step or limit that must be > 0
  kOutOfRange,        // a value outside its documented range
  kCapacityExceeded,  // more than the workspace was sized for
  kEmptyGrid,         // a strategy grid with no strategy
  kOffRoad,           // a start or path off the drivable area
  kInvalidArgument,   // anything else that is malformed
  kNotPermitted,      // the system refused a request (e.g. a real-time priority without the privilege)
};

const char* to_string(Errc code) noexcept;

struct Error {
  Errc code = Errc::kOk;
  std::string message;  // names the offending field, e.g. "agents[1].initial.v: must be finite"
};

// Minimal expected<T, Error> for setup calls (C++17 has none). Never used on the hot path.
// Reaching the value of an Expected that holds an error is a programming error: it prints the
// error's message to stderr and aborts, in every build type (check ok() first).
template <class T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT(implicit)
  Expected(Error error) : error_(std::move(error)) {}  // NOLINT(implicit)
  bool ok() const noexcept { return value_.has_value(); }
  explicit operator bool() const noexcept { return ok(); }
  T& value() & { return checked(); }
  const T& value() const& { return checked(); }
  T&& value() && { return std::move(checked()); }
  T* operator->() { return &checked(); }
  const T* operator->() const { return &checked(); }
  T& operator*() & { return checked(); }
  const T& operator*() const& { return checked(); }
  const Error& error() const noexcept { return error_; }

 private:
  T& checked() {
    if (!value_.has_value()) fail();
    return *value_;
  }
  const T& checked() const {
    if (!value_.has_value()) fail();
    return *value_;
  }
  [[noreturn]] void fail() const noexcept {
#if !GNEP_EMBEDDED  // the embedded profile prints nothing
    std::fprintf(stderr, "gnep: value of a failed Expected accessed: %s\n", error_.message.c_str());
#endif
    std::abort();
  }
  std::optional<T> value_;
  Error error_{};
};

inline Error make_error(Errc code, std::string message) { return Error{code, std::move(message)}; }

inline bool all_finite() { return true; }
template <class... Rest>
bool all_finite(double x, Rest... rest) {
  return std::isfinite(x) && all_finite(rest...);
}

// Quintic smootherstep S(u) = 6u^5 - 15u^4 + 10u^3 on [0,1], clamped outside; C2 with zero
// first and second derivatives at both ends.
inline double smootherstep(double u) noexcept {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * u * (u * (6.0 * u - 15.0) + 10.0);
}
inline double smootherstep_d1(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double w = u * (1.0 - u);
  return 30.0 * w * w;
}
inline double smootherstep_d2(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

// Septic smoothstep S7(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7: C3, zero first to third derivatives
// at both ends (lateral offsets blend with it so that curvature and its slope stay continuous).
inline double septic_step(double u) noexcept {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  const double u2 = u * u;
  return u2 * u2 * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u)));
}
inline double septic_step_d1(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double w = u * (1.0 - u);
  return 140.0 * w * w * w;
}
inline double septic_step_d2(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double w = u * (1.0 - u);
  return 420.0 * w * w * (1.0 - 2.0 * u);
}

// Septic Hermite blends from a start slope / curvature to rest: on [0, 1] the value and first
// three derivatives are 0 at u = 1; at u = 0 the value is 0 and (d1, d2, d3) = (1, 0, 0) for
// septic_slope and (0, 1, 0) for septic_bend. Derivatives: _d1, _d2 (in u).
inline double septic_slope(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double m = 1.0 - u;
  return u * m * m * m * m * (1.0 + u * (4.0 + 10.0 * u));
}
inline double septic_slope_d1(double u) noexcept {
  if (u >= 1.0) return 0.0;
  if (u <= 0.0) return 1.0;
  const double u3 = u * u * u;
  return 1.0 + u3 * (-80.0 + u * (225.0 + u * (-216.0 + 70.0 * u)));
}
inline double septic_slope_d2(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return u * u * (-240.0 + u * (900.0 + u * (-1080.0 + 420.0 * u)));
}
inline double septic_bend(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double m = 1.0 - u;
  return 0.5 * u * u * m * m * m * m * (1.0 + 4.0 * u);
}
inline double septic_bend_d1(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double u2 = u * u;
  return u * (1.0 + u2 * (-20.0 + u * (50.0 + u * (-45.0 + 14.0 * u))));
}
inline double septic_bend_d2(double u) noexcept {
  if (u >= 1.0) return 0.0;
  if (u <= 0.0) return 1.0;
  const double u2 = u * u;
  return 1.0 + u2 * (-60.0 + u * (200.0 + u * (-225.0 + 84.0 * u)));
}

inline double wrap_angle(double a) noexcept {  // to (-pi, pi]
  constexpr double kTwoPi = 6.283185307179586;
  a = std::fmod(a + 3.141592653589793, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - 3.141592653589793;
}

}  // namespace gnep

namespace gnep {
// A strategy profile: the chosen strategy index of each agent (entries past the game's agent
// count are unused and kept at 0).
using Profile = std::array<int, kMaxAgents>;
}  // namespace gnep
