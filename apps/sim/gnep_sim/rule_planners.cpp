#include "gnep_sim/rule_planners.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gnep_sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// First time the plan's arc length reaches s_target, extrapolated at the last speed.
double time_to_reach(const Plan& p, double s_target) noexcept {
  const int n = p.size();
  if (n == 0) return kInf;
  if (p.s[0] >= s_target) return 0.0;
  for (int k = 1; k < n; ++k)
    if (p.s[k] >= s_target) {
      const double w = (s_target - p.s[k - 1]) / std::max(p.s[k] - p.s[k - 1], 1e-9);
      return p.t[k - 1] + w * (p.t[k] - p.t[k - 1]);
    }
  const double v = p.v[n - 1];
  return v > 0.1 ? p.t[n - 1] + (s_target - p.s[n - 1]) / v : kInf;
}
}  // namespace

const char* to_string(RuleKind k) noexcept {
  switch (k) {
    case RuleKind::kConstantSpeed: return "constant-speed";
    case RuleKind::kAlwaysYield: return "always-yield";
    case RuleKind::kGapAcceptance: return "gap-acceptance";
  }
  return "?";
}

RulePlanner::RulePlanner(RuleKind kind, const RuleParams& p, const gnep::ReferencePath& ego_path,
                         const gnep::Vehicle& ego, const gnep::Vehicle& opp, const ConflictIntervals& zone)
    : kind_(kind), p_(p), path_(&ego_path), ego_(ego), opp_(opp), zone_(zone) {}

const char* RulePlanner::name() const noexcept { return to_string(kind_); }

double RulePlanner::nominal_speed(double s) const noexcept {
  return curve_speed_limit(*path_, s, p_.cruise_speed, p_.lat_accel_comfort, p_.decel);
}

double RulePlanner::go_accel(double s, double v) const noexcept {
  return std::clamp(p_.speed_gain * (nominal_speed(s) - v), -p_.max_decel, p_.accel);
}

double RulePlanner::stop_accel(double s, double v) const noexcept {
  const double dist = zone_.self_stop - s;
  if (dist <= 0.05) return -p_.max_decel;
  const double v_ref = std::min(nominal_speed(s), std::sqrt(2.0 * p_.decel * dist));
  double a = p_.speed_gain * (v_ref - v);
  const double b_req = v * v / (2.0 * dist);
  if (b_req > 0.4 * p_.decel) a = std::min(a, -b_req);
  return std::clamp(a, -p_.max_decel, p_.accel);
}

bool RulePlanner::opp_clear(const PlannerInput& in) const noexcept {
  const double o_begin = occupancy_begin(zone_.other_enter, opp_), o_end = occupancy_end(zone_.other_exit, opp_);
  if (in.opp_f.s >= o_end) return true;                  // Opp has left the zone
  if (in.opp_f.s >= o_begin) return false;               // Opp is in it
  if (in.opp.v < 0.3) return true;                       // Opp waits outside
  return (o_begin - in.opp_f.s) / in.opp.v > p_.yield_horizon;
}

bool RulePlanner::gap_ok(const PlannerInput& in, const Plan& go) const noexcept {
  const double o_begin = occupancy_begin(zone_.other_enter, opp_), o_end = occupancy_end(zone_.other_exit, opp_);
  const bool opp_inside = in.opp_f.s >= o_begin;
  const double o_in = opp_inside ? 0.0 : (in.opp.v < 0.3 ? kInf : (o_begin - in.opp_f.s) / in.opp.v);
  const double o_out = (o_end - in.opp_f.s) / std::max(in.opp.v, 0.5);
  const double e_in = time_to_reach(go, occupancy_begin(zone_.self_enter, ego_));
  const double e_out = time_to_reach(go, occupancy_end(zone_.self_exit, ego_));
  return e_out + p_.gap < o_in || (!opp_inside && o_out + p_.gap < e_in) || (opp_inside && o_out + p_.gap < e_in);
}

PlanResult RulePlanner::plan(const PlannerInput& in, Plan* out) {
  const auto t0 = std::chrono::steady_clock::now();
  if (p_.cruise_speed <= 0.0) p_.cruise_speed = std::max(in.ego.v, 1.0);
  PlanResult r;
  const double s0 = in.ego_f.s, v0 = in.ego.v;
  auto go = [this](double s, double v, double) { return go_accel(s, v); };
  auto stop = [this](double s, double v, double) { return stop_accel(s, v); };
  speed_plan(*path_, s0, v0, p_.steps, p_.dt, go, out);
  if (kind_ == RuleKind::kConstantSpeed) {
    r.status = "go";
  } else {
    const double line = zone_.self_stop;
    // Committed while going once inside the zone or unable to stop before it (a yielding car that
    // crept past its line stays stopped).
    if (!committed_ && going_ &&
        (s0 >= occupancy_begin(zone_.self_enter, ego_) || (s0 < line && v0 * v0 > 2.0 * p_.max_decel * (line - s0))))
      committed_ = true;
    const bool clear = committed_ || opp_clear(in) || s0 >= occupancy_end(zone_.self_exit, ego_);
    going_ = clear || (kind_ == RuleKind::kGapAcceptance && gap_ok(in, *out));
    if (!going_) speed_plan(*path_, s0, v0, p_.steps, p_.dt, stop, out);
    r.status = going_ ? (committed_ ? "committed" : "go") : "yield";
  }
  r.solver_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gnep_sim
