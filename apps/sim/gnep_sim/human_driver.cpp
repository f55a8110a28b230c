#include "gnep_sim/human_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gnep_sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOffsetLimit = 0.45;  // largest lane offset it wanders to [m]
constexpr double kNoiseTau = 1.0;      // correlation time of the acceleration disturbance [s]
constexpr double kGoSpeed = 3.0;       // speed it assumes for itself when it decides to go [m/s]
}  // namespace

HumanDriver::HumanDriver(const HumanParams& p, const gnep::ReferencePath& path, const gnep::Vehicle& self,
                         const gnep::Vehicle& other, const ConflictIntervals& zone, std::uint64_t seed)
    : p_(p), path_(&path), self_(self), other_(other), zone_(zone), rng_(seed) {
  offset_ = std::clamp(p_.lateral_sigma * normal_(rng_), -kOffsetLimit, kOffsetLimit);
}

double HumanDriver::stop_s() const noexcept { return zone_.self_stop; }

HumanDriver::Seen HumanDriver::perceived(double t) const noexcept {
  // The newest sample at least reaction_time old (or the oldest kept).
  Seen out = history_[(head_ - count_ + kHistory) % kHistory];
  for (int n = 0; n < count_; ++n) {
    const Seen& h = history_[(head_ - 1 - n + 2 * kHistory) % kHistory];
    if (h.t <= t - p_.reaction_time + 1e-9) return h;
  }
  return out;
}

double HumanDriver::curve_speed_limit(double s) const noexcept {
  return gnep_sim::curve_speed_limit(*path_, s, p_.desired_speed, p_.lat_accel_comfort, p_.decel);
}

void HumanDriver::decide(const Frenet& self, double v, const Seen& other) noexcept {
  if (!p_.attentive) {
    yielding_ = false;
    return;
  }
  const double my_begin = occupancy_begin(zone_.self_enter, self_), my_end = occupancy_end(zone_.self_exit, self_);
  const double o_begin = occupancy_begin(zone_.other_enter, other_), o_end = occupancy_end(zone_.other_exit, other_);
  if (self.s >= my_end) {  // past the zone: nothing left to decide
    yielding_ = false;
    committed_ = true;
    return;
  }
  // Committed once inside, or when it could no longer stop before the line with hard braking
  // (between the line and the zone it can still stop).
  const double to_line = stop_s() - self.s;
  if (self.s >= my_begin || (!yielding_ && to_line > 0.0 && v * v > 2.0 * p_.max_decel * to_line)) committed_ = true;
  if (committed_) {
    yielding_ = false;
    return;
  }
  if (other.s >= o_end) {  // the other car has left the zone
    yielding_ = false;
    return;
  }
  // Its own times assume it drives at least kGoSpeed (it accelerates once it decides to go).
  const double my_in = std::max(my_begin - self.s, 0.0) / std::max(v, kGoSpeed);
  const double my_out = (my_end - self.s) / std::max(v, kGoSpeed);
  const bool other_inside = other.s >= o_begin;
  const double o_in = other_inside ? 0.0 : (other.v < 0.3 ? kInf : (o_begin - other.s) / other.v);
  const double o_out = (o_end - other.s) / std::max(other.v, 0.5);
  // Hysteresis: going needs the full gap, a decision to go is kept down to half the gap.
  const double gap = yielding_ ? p_.critical_gap : 0.5 * p_.critical_gap;
  const double my_claim = my_in + (1.0 - p_.assertiveness) * (my_out - my_in);
  const bool before_other = my_claim + gap < o_in;
  const bool after_other = !other_inside && o_out + gap < my_in;
  yielding_ = !(before_other || after_other);
}

DriverCommand HumanDriver::step(double t, const Frenet& self, double v, double other_s, double other_v, double dt) {
  history_[head_] = Seen{t, other_s, other_v};
  head_ = (head_ + 1) % kHistory;
  count_ = std::min(count_ + 1, kHistory);
  decide(self, v, perceived(t));

  // Longitudinal: speed law towards the reference, plus a correlated disturbance.
  v_ref_ = curve_speed_limit(self.s);
  double a = p_.speed_gain * (v_ref_ - v);
  if (yielding_) {
    const double dist = stop_s() - self.s;
    if (dist <= 0.05) {
      a = -p_.max_decel;
    } else {
      v_ref_ = std::min(v_ref_, std::sqrt(2.0 * p_.decel * dist));
      a = p_.speed_gain * (v_ref_ - v);
      const double b_req = v * v / (2.0 * dist);
      if (b_req > 0.4 * p_.decel) a = std::min(a, -b_req);
    }
  }
  accel_noise_ += -accel_noise_ / kNoiseTau * dt + p_.accel_noise * std::sqrt(2.0 * dt / kNoiseTau) * normal_(rng_);
  a = std::clamp(a, -p_.max_decel, p_.accel) + (v > 0.5 ? accel_noise_ : 0.0);

  // Lateral: Ornstein-Uhlenbeck wander of the lane offset, tracked by the steering.
  offset_ += -offset_ / p_.lateral_tau * dt + p_.lateral_sigma * std::sqrt(2.0 * dt / p_.lateral_tau) * normal_(rng_);
  offset_ = std::clamp(offset_, -kOffsetLimit, kOffsetLimit);
  const gnep::PathPoint ref = path_->at(self.s);
  DriverCommand cmd;
  cmd.accel = a;
  cmd.kappa = tracking_curvature(ref, self, offset_, 0.0, std::max(4.0, 1.2 * v));
  return cmd;
}

}  // namespace gnep_sim
