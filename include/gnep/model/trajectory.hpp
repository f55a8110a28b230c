// A strategy as a trajectory: its path half (the lateral offset d(s) from the reference path) and
// its speed half (v(t) along the driven path), and the read-only view of a sampled trajectory.
// How the game samples every strategy of a grid each cycle: src/model/trajectory.cpp.
#pragma once

#include "gnep/model/spec.hpp"
#include "gnep/model/strategy.hpp"

#include <array>
#include <limits>

namespace gnep {

// Speed profile state at time t [s] from the start: speed [m/s], acceleration [m/s^2], jerk [m/s^3].
struct SpeedSample {
  double v = 0.0, a = 0.0, j = 0.0;
};
// The speed half of a strategy, from the current speed v0 [m/s] and acceleration a0 [m/s^2]; its
// initial jerk is the profile's own (the quartic's 12 dv / T^2 - 6 a0 / T, the quintic's -6 a0 / T).
SpeedSample speed_at(const SpeedParams& p, double v0, double a0, double t) noexcept;
// The same profile starting with jerk j0 [m/s^3] (continuity from a last plan, AgentState::has_jerk):
// the jerk is handed back to the profile's own within blend / 12 and the speed and acceleration
// that adds are taken back by blend [s] (its jerk then stays within 0.136 |j0 - j_own| of the
// profile's); v0, a0 and everything from blend on are kept.
SpeedSample speed_at(const SpeedParams& p, double v0, double a0, double j0, double blend, double t) noexcept;
// The profile built from the handed-over state (v0, a0, j0) (AgentSpec::jerk_start = kQuintic):
// the quintic reaching v_target with a = j = 0 at t_reach; with j0 the shape's own initial jerk
// it is speed_at(p, v0, a0, t).
SpeedSample speed_from(const SpeedParams& p, double v0, double a0, double j0, double t) noexcept;
// Or (kRamp): the jerk ramps linearly from j0 over ramp [s] (at most t_reach / 2) to the initial
// jerk of the shape's own profile from the state there, with reach time t_reach - ramp, which it
// then is: j continuous, v_target reached at t_reach, |j| <= max(|j0|, |j1|) on the ramp.
SpeedSample speed_ramped(const SpeedParams& p, double v0, double a0, double j0, double ramp, double t) noexcept;

// The path half: lateral offset d(s) [m] through knots (s_q, d_q), joined by septic smoothstep
// blends so that d is C3 and the driven curvature and its slope stay continuous. Constant before
// the first knot and after the last. The first blend may start with a slope d' [-] and a
// curvature d'' [1/m] (continuity from a last plan: septic_slope, septic_bend), 0 by default.
struct OffsetCurve {
  std::array<double, kPathKnots + 2> s{}, d{};  // knots [m]
  int n = 0;
  double d1_start = 0.0, d2_start = 0.0;        // d' and d'' at s[0]
  double knot0 = std::numeric_limits<double>::infinity();  // the first path knot's own place [m] (s[1] or before)
  // d, d' = dd/ds and d'' at arc length x [m].
  void eval(double x, double* d0, double* d1, double* d2) const noexcept;
  // The first path knot it goes through [m] (+inf: none; AgentState::first_knot).
  double first_knot() const noexcept;
};
// Path pp of agent a from state st: starts at (st.s, st.d) (with has_heading: slope st.d1 and
// curvature st.d2), through the path knots AgentState::first_knot selects, back to 0 over
// knot_relax after the last.
OffsetCurve offset_curve(const AgentSpec& a, const PathParams& pp, const AgentState& st) noexcept;

// A read-only view of one sampled trajectory (strategy k of agent i): times [s], pose (x, y [m],
// yaw [rad]), speed [m/s], acceleration [m/s^2], jerks [m/s^3], curvature [1/m], lateral
// acceleration [m/s^2], driven distance [m] and lateral offset [m], `steps` samples each.
struct TrajectoryView {
  const double *t, *x, *y, *yaw, *v, *a, *j_lon, *kappa, *a_lat, *j_lat, *progress, *offset;
  int steps;
};

}  // namespace gnep
