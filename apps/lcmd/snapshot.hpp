// What the LCM thread hands to the planner thread: one checked object list (or the reason it was
// rejected), copied into storage sized once. Plain data: copying it never allocates.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

namespace gnep::lcmd {

using MonoClock = std::chrono::steady_clock;

// Wall-clock time [us since the Unix epoch], the LCM convention for utime fields.
std::int64_t wall_utime() noexcept;

// Hard ceiling on objects per list; the configured capacity (--max-objects) is at most this.
inline constexpr int kMaxObjectsHard = 256;

struct TrackedObject {
  std::int64_t id = 0;
  std::int16_t classification = 0;
  double x = 0.0, y = 0.0, yaw = 0.0;  // [m], [m], [rad]
  double v = 0.0, a = 0.0;             // [m/s], [m/s^2]
  double length = 0.0, width = 0.0;    // [m]
};

struct InputSnapshot {
  std::int16_t code = 0;        // planner_status_t code: OK (0) or the ERR_* that rejected it
  const char* detail = "";      // static string naming the check that failed
  std::int64_t seq = -1;        // -1 when the bytes did not say
  std::int64_t utime = 0;       // list utime [us]; 0 when unknown
  MonoClock::time_point received{};  // the daemon's monotonic clock when the bytes arrived
  double age_ms = 0.0;          // our wall clock minus utime at reception [ms] (the input gate's)
  bool has_ego = false;         // ego fields below are finite and checked
  TrackedObject ego;
  int num_objects = 0;
  std::array<TrackedObject, kMaxObjectsHard> objects{};
};

}  // namespace gnep::lcmd
