// Strategies of one agent: a lateral-offset path relative to its reference path and a speed
// profile; and the finite strategy grid the game is played on. How a strategy becomes a
// trajectory (its path and speed halves, sampled): gnep/model/trajectory.hpp.
#pragma once

#include "gnep/common.hpp"

#include <array>
#include <string>
#include <vector>

namespace gnep {

inline constexpr int kPathKnots = 3;  // lateral-offset control points per path

// Lateral offsets [m] (> 0 left) at the knots of the agent's route (see AgentSpec::knot_s), joined
// by septic smoothstep blends: C3 with zero slope at every knot.
struct PathParams {
  std::array<double, kPathKnots> offsets{{0.0, 0.0, 0.0}};
};

// Shape of the speed ramp S(u), u = t / t_reach in [0, 1]; both reach v_target with zero
// acceleration and zero jerk at u = 1.
//  - kQuartic: S = 6u^2 - 8u^3 + 3u^4. The initial jerk 12 (v_target - v0) / t_reach^2 is free, so a
//    plan re-made every cycle from the measured (v, a) keeps accelerating (a receding-horizon loop
//    settles at a = 2 (v_target - v) / t_reach). The default.
//  - kQuintic: the smootherstep S = 10u^3 - 15u^4 + 6u^5, with zero initial jerk: the smoothest
//    single plan, but a loop that re-plans every 0.1 s from (v, a) barely leaves a stop (rest to
//    3 m/s in 13 s instead of 1.4 s).
enum class SpeedShape : unsigned char { kQuartic, kQuintic };
const char* to_string(SpeedShape s) noexcept;

// Speed [m/s] along the driven path: from the current speed v0 and acceleration a0 to v_target at
// t_reach [s], then constant: v(t) = v0 + (v_target - v0) S(u) + a0 t_reach u (1-u)^3, u = t/t_reach.
// Acceleration is continuous (a(0) = a0, a(t_reach) = 0); v is clamped at 0 (no reversing).
struct SpeedParams {
  double v_target = 5.0;
  double t_reach = 3.0;
  SpeedShape shape = SpeedShape::kQuartic;
};

struct Strategy {
  PathParams path;
  SpeedParams speed;
};

// A product grid over path amplitude x target speed x reach time. Path control points are
// amplitude * path_shape. Index k = (i_amplitude * n_speeds + i_speed) * n_times + i_time.
struct GridSpec {
  std::vector<double> path_amplitudes{0.0};           // [m]
  std::array<double, kPathKnots> path_shape{{0.5, 1.0, 0.5}};
  std::vector<double> target_speeds{5.0};             // [m/s]
  std::vector<double> reach_times{3.0};               // [s]
  SpeedShape speed_shape = SpeedShape::kQuartic;      // of every product-grid profile
  // Or, when non-empty, an explicit list of strategies (one axis).
  std::vector<Strategy> explicit_strategies;

  // A product grid with exactly n strategies spread over the given ranges: n = paths x speeds x
  // times with the path count the largest divisor of n not above max_paths.
  static GridSpec with_size(int n, double max_offset, double v_lo, double v_hi, double t_lo, double t_hi,
                            int max_paths = 8);
  int size() const noexcept;
};

// The expanded grid: every strategy, its axes (for the swarm's coordinates) and labels.
struct StrategyGrid {
  std::vector<Strategy> strategies;
  std::vector<int> path_index;           // which distinct path each strategy uses
  std::vector<PathParams> paths;         // the distinct paths
  std::vector<int> speed_index;          // which distinct speed profile each strategy uses
  std::vector<SpeedParams> speeds;       // the distinct speed profiles
  std::array<int, 3> axis_size{{1, 1, 1}};
  std::array<int, 3> axis_stride{{1, 1, 1}};
  int num_axes = 1;

  // The strategy nearest to s (offsets scaled by 0.3 m, speeds by 1 m/s, times by 1 s): carries a
  // warm start across a change of grid.
  int nearest(const Strategy& s) const noexcept;

  static Expected<StrategyGrid> build(const GridSpec& spec, int max_strategies, const std::string& field);
  int size() const noexcept { return static_cast<int>(strategies.size()); }
  std::string label(int k) const;  // e.g. "d=+0.25 v=4.0 T=3.0"
};

}  // namespace gnep
