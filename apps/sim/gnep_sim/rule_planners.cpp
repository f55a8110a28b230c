#include "gnep_sim/rule_planners.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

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
    case RuleKind::kRightBeforeLeft: return "right-before-left";
  }
  return "?";
}

RulePlanner::RulePlanner(RuleKind kind, const RuleParams& p, const gnep::ReferencePath& ego_path,
                         const gnep::Vehicle& ego, std::vector<RuleOther> others)
    : kind_(kind), p_(p), path_(&ego_path), ego_(ego), others_(std::move(others)) {
  if (others_.size() > static_cast<std::size_t>(kMaxOtherCars)) throw std::invalid_argument("RulePlanner: too many other cars");
}

const char* RulePlanner::name() const noexcept { return to_string(kind_); }

double RulePlanner::nominal_speed(double s) const noexcept {
  return curve_speed_limit(*path_, s, p_.cruise_speed, p_.lat_accel_comfort, p_.decel);
}

double RulePlanner::go_accel(double s, double v) const noexcept {
  return std::clamp(p_.speed_gain * (nominal_speed(s) - v), -p_.max_decel, p_.accel);
}

double RulePlanner::stop_accel(double s, double v, double line) const noexcept {
  const double dist = line - s;
  if (dist <= 0.05) return -p_.max_decel;
  const double v_ref = std::min(nominal_speed(s), std::sqrt(2.0 * p_.decel * dist));
  double a = p_.speed_gain * (v_ref - v);
  const double b_req = v * v / (2.0 * dist);
  if (b_req > 0.4 * p_.decel) a = std::min(a, -b_req);
  return std::clamp(a, -p_.max_decel, p_.accel);
}

bool RulePlanner::clear_of(const PlannerInput& in, int j) const noexcept {
  const RuleOther& o = others_[static_cast<std::size_t>(j)];
  const CarState& c = in.others[static_cast<std::size_t>(j)];
  const Frenet& f = in.others_f[static_cast<std::size_t>(j)];
  const double o_begin = occupancy_begin(o.zone.other_enter, o.vehicle), o_end = occupancy_end(o.zone.other_exit, o.vehicle);
  if (f.s >= o_end) return true;                  // it has left the zone
  if (f.s >= o_begin) return false;               // it is in it
  if (c.v < 0.3) return true;                     // it waits outside
  return (o_begin - f.s) / c.v > p_.yield_horizon;
}

bool RulePlanner::gap_ok(const PlannerInput& in, int j, const Plan& go) const noexcept {
  const RuleOther& o = others_[static_cast<std::size_t>(j)];
  const CarState& c = in.others[static_cast<std::size_t>(j)];
  const Frenet& f = in.others_f[static_cast<std::size_t>(j)];
  const double o_begin = occupancy_begin(o.zone.other_enter, o.vehicle), o_end = occupancy_end(o.zone.other_exit, o.vehicle);
  const bool inside = f.s >= o_begin;
  const double o_in = inside ? 0.0 : (c.v < 0.3 ? kInf : (o_begin - f.s) / c.v);
  const double o_out = (o_end - f.s) / std::max(c.v, 0.5);
  const double e_in = time_to_reach(go, occupancy_begin(o.zone.self_enter, ego_));
  const double e_out = time_to_reach(go, occupancy_end(o.zone.self_exit, ego_));
  return e_out + p_.gap < o_in || (!inside && o_out + p_.gap < e_in) || (inside && o_out + p_.gap < e_in);
}

bool RulePlanner::accepts_gap(int j) const noexcept {
  return kind_ == RuleKind::kGapAcceptance ||
         (kind_ == RuleKind::kRightBeforeLeft && !others_[static_cast<std::size_t>(j)].from_right);
}

PlanResult RulePlanner::plan(const PlannerInput& in, Plan* out) {
  const auto t0 = std::chrono::steady_clock::now();
  if (p_.cruise_speed <= 0.0) p_.cruise_speed = std::max(in.ego.v, 1.0);
  PlanResult r;
  const double s0 = in.ego_f.s, v0 = in.ego.v;
  auto go = [this](double s, double v, double) { return go_accel(s, v); };
  speed_plan(*path_, s0, v0, p_.steps, p_.dt, go, out);
  if (kind_ == RuleKind::kConstantSpeed) {
    r.status = "go";
  } else {
    const int n = std::min(static_cast<int>(others_.size()), in.num_others);
    // Per crossing car: committed while going once inside its zone or unable to stop before its
    // line (a yielding car that crept past its line stays stopped); clear; or a gap accepted.
    std::array<bool, kMaxOtherCars> ok{};
    for (int j = 0; j < n; ++j) {
      const ConflictIntervals& z = others_[static_cast<std::size_t>(j)].zone;
      bool& committed = committed_[static_cast<std::size_t>(j)];
      if (!has_conflict(z)) {
        ok[j] = true;
        continue;
      }
      const double line = z.self_stop;
      if (!committed && going_ &&
          (s0 >= occupancy_begin(z.self_enter, ego_) || (s0 < line && v0 * v0 > 2.0 * p_.max_decel * (line - s0))))
        committed = true;
      const bool clear = committed || clear_of(in, j) || s0 >= occupancy_end(z.self_exit, ego_);
      ok[j] = clear || (accepts_gap(j) && gap_ok(in, j, *out));
    }
    // The line it stops at: the nearest of a zone it does not go through, unless that is inside a
    // zone Ego occupies (then it goes on).
    double line = kInf;
    for (int j = 0; j < n; ++j) {
      if (ok[j]) continue;
      const double stop = others_[static_cast<std::size_t>(j)].zone.self_stop;
      bool inside_other = false;
      for (int k = 0; k < n; ++k) {
        const ConflictIntervals& z = others_[static_cast<std::size_t>(k)].zone;
        if (k != j && has_conflict(z) && s0 >= occupancy_begin(z.self_enter, ego_) &&
            s0 < occupancy_end(z.self_exit, ego_) && stop < occupancy_end(z.self_exit, ego_))
          inside_other = true;
      }
      if (inside_other) committed_[static_cast<std::size_t>(j)] = true;
      else line = std::min(line, stop);
    }
    going_ = !std::isfinite(line);
    if (!going_) {
      auto stop = [this, line](double s, double v, double) { return stop_accel(s, v, line); };
      speed_plan(*path_, s0, v0, p_.steps, p_.dt, stop, out);
    }
    bool any = false, all_committed = true;  // to every zone it crosses
    for (int j = 0; j < n; ++j)
      if (has_conflict(others_[static_cast<std::size_t>(j)].zone)) {
        any = true;
        all_committed = all_committed && committed_[static_cast<std::size_t>(j)];
      }
    all_committed = any && all_committed;
    r.status = going_ ? (all_committed ? "committed" : "go") : "yield";
  }
  r.solver_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gnep_sim
