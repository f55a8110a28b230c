#include "gnep_sim/human_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace gnep_sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOffsetLimit = 0.45;  // largest lane offset it wanders to [m]
constexpr double kNoiseTau = 1.0;      // correlation time of the acceleration disturbance [s]
constexpr double kGoSpeed = 3.0;       // speed it assumes for itself when it decides to go [m/s]
constexpr double kFollowMinGap = 2.0;  // bumper gap it keeps at rest behind a car (IDM s0) [m]
constexpr double kFollowHeadway = 1.2; // time gap it keeps behind a car (IDM T) [s]
constexpr double kMergeGoing = 1.0;    // a car in a merge faster than this (anticipated) is going [m/s]
constexpr double kMergeTie = 0.5;      // reaching a merge zone within this of each other: a tie [s]
constexpr double kMergeLineReach = 1.0;  // a car this close to its line of a merge is at it [m]
constexpr double kMergeHold = 1.0;     // letting the other go first is kept unless it is this much later [s]
constexpr double kMergeStopMargin = 0.3;  // its front stops this far before the merge zone [m]
constexpr double kAccelWindow = 0.4;   // a car's acceleration is judged from its speeds this far apart [s]
}  // namespace

HumanDriver::HumanDriver(const HumanParams& p, const gnep::ReferencePath& path, const gnep::Vehicle& self,
                         std::vector<OtherCar> others, std::uint64_t seed)
    : p_(p), path_(&path), self_(self), others_(std::move(others)), rng_(seed) {
  if (others_.size() > static_cast<std::size_t>(kMaxOtherCars)) throw std::invalid_argument("HumanDriver: too many other cars");
  offset_ = std::clamp(p_.lateral_sigma * normal_(rng_), -kOffsetLimit, kOffsetLimit);
}

HumanDriver::HumanDriver(const HumanParams& p, const gnep::ReferencePath& path, const gnep::Vehicle& self,
                         const gnep::Vehicle& other, const ConflictIntervals& zone, std::uint64_t seed)
    : HumanDriver(p, path, self, std::vector<OtherCar>{OtherCar{other, zone, SharedLane{}, false}}, seed) {}

bool HumanDriver::yielding() const noexcept {
  for (std::size_t j = 0; j < others_.size(); ++j)
    if (yielding_[j]) return true;
  return false;
}

bool HumanDriver::committed() const noexcept {
  for (std::size_t j = 0; j < others_.size(); ++j)
    if (has_conflict(others_[j].zone) && !committed_[j]) return false;
  return true;
}

double HumanDriver::stop_s() const noexcept {
  double line = kInf;
  for (std::size_t j = 0; j < others_.size(); ++j)
    if (yielding_[j]) line = std::min(line, others_[j].zone.self_stop);
  if (std::isfinite(line)) return line;
  for (std::size_t j = 0; j < others_.size(); ++j)  // not yielding: the nearest line ahead
    if (has_conflict(others_[j].zone) && !committed_[j]) line = std::min(line, others_[j].zone.self_stop);
  return line;
}

const HumanDriver::Seen& HumanDriver::perceived(double t, double delay) const noexcept {
  // The newest sample at least `delay` old (or the oldest kept).
  for (int n = 0; n < count_; ++n) {
    const Seen& h = history_[(head_ - 1 - n + 2 * kHistory) % kHistory];
    if (h.t <= t - delay + 1e-9) return h;
  }
  return history_[(head_ - count_ + kHistory) % kHistory];
}

double HumanDriver::curve_speed_limit(double s) const noexcept {
  return gnep_sim::curve_speed_limit(*path_, s, p_.desired_speed, p_.lat_accel_comfort, p_.decel);
}

void HumanDriver::decide(const Frenet& self, double v, const Seen& seen) noexcept {
  const int n = static_cast<int>(others_.size());
  for (int j = 0; j < n; ++j) {
    if (!p_.attentive || !has_conflict(others_[j].zone)) {
      yielding_[j] = false;
      continue;
    }
    decide_crossing(j, self, v, seen.s[j], seen.v[j]);
  }
  // It does not stop inside a zone it occupies (to yield at a later zone): committed there too.
  for (int j = 0; j < n; ++j) {
    if (!yielding_[j]) continue;
    for (int k = 0; k < n; ++k) {
      const ConflictIntervals& z = others_[k].zone;
      if (k == j || !has_conflict(z)) continue;
      const bool occupies = self.s >= occupancy_begin(z.self_enter, self_) && self.s < occupancy_end(z.self_exit, self_);
      if (occupies && others_[j].zone.self_stop < occupancy_end(z.self_exit, self_)) {
        yielding_[j] = false;
        committed_[j] = true;
      }
    }
  }
}

void HumanDriver::decide_crossing(int j, const Frenet& self, double v, double other_s, double other_v) noexcept {
  const ConflictIntervals& zone = others_[j].zone;
  const gnep::Vehicle& other = others_[j].vehicle;
  bool& yielding = yielding_[j];
  bool& committed = committed_[j];
  const double my_begin = occupancy_begin(zone.self_enter, self_), my_end = occupancy_end(zone.self_exit, self_);
  const double o_begin = occupancy_begin(zone.other_enter, other), o_end = occupancy_end(zone.other_exit, other);
  if (self.s >= my_end) {  // past the zone: nothing left to decide
    yielding = false;
    committed = true;
    return;
  }
  // Committed once inside, or when it could no longer stop before the line with hard braking
  // (between the line and the zone it can still stop).
  const double to_line = zone.self_stop - self.s;
  if (self.s >= my_begin || (!yielding && to_line > 0.0 && v * v > 2.0 * p_.max_decel * to_line)) committed = true;
  if (committed) {
    yielding = false;
    return;
  }
  if (other_s >= o_end) {  // the other car has left the zone
    yielding = false;
    return;
  }
  // Its own times assume it drives at least kGoSpeed (it accelerates once it decides to go).
  const double my_in = std::max(my_begin - self.s, 0.0) / std::max(v, kGoSpeed);
  const double my_out = (my_end - self.s) / std::max(v, kGoSpeed);
  const bool other_inside = other_s >= o_begin;
  // A car waiting outside never arrives, unless it has the right of way: then it is about to go
  // and expected as fast as this driver expects itself (kGoSpeed at least).
  const double o_in = other_inside                ? 0.0
                      : others_[j].priority       ? (o_begin - other_s) / std::max(other_v, kGoSpeed)
                      : other_v < 0.3             ? kInf
                                                  : (o_begin - other_s) / other_v;
  const double o_out = (o_end - other_s) / std::max(other_v, 0.5);
  // Hysteresis: going needs the full gap, a decision to go is kept down to half the gap.
  const double gap = yielding ? p_.critical_gap : 0.5 * p_.critical_gap;
  const double my_claim = my_in + (1.0 - p_.assertiveness) * (my_out - my_in);
  const bool before_other = my_claim + gap < o_in;
  const bool after_other = !other_inside && o_out + gap < my_in;
  yielding = !(before_other || after_other);
}

double HumanDriver::follow_accel(const Frenet& self, double v, const Seen& seen) const noexcept {
  // IDM's interaction term behind the nearest car ahead in its lane; +inf: none.
  double best_gap = kInf, lead_v = 0.0;
  for (std::size_t j = 0; j < others_.size(); ++j) {
    const SharedLane& lane = others_[j].lane;
    const double at = seen.s[j] + lane.offset;  // on this driver's path
    if (!lane.shared || self.s < lane.from || self.s > lane.until || at < lane.from || at > lane.until || at <= self.s)
      continue;
    const double gap = at - self.s - 0.5 * (self_.length + others_[j].vehicle.length);
    if (gap < best_gap) {
      best_gap = gap;
      lead_v = seen.v[j];
    }
  }
  if (!std::isfinite(best_gap)) return kInf;
  return idm_accel(v, best_gap, lead_v);
}

double HumanDriver::idm_accel(double v, double gap, double lead_v) const noexcept {
  const double wanted = kFollowMinGap + v * kFollowHeadway + v * (v - lead_v) / (2.0 * std::sqrt(p_.accel * p_.decel));
  const double ratio = std::max(wanted, 0.0) / std::max(gap, 0.1);
  return p_.accel * (1.0 - ratio * ratio);
}

double HumanDriver::stop_accel(double dist, double v) const noexcept {
  // Towards a stop `dist` ahead: the speed law capped by comfortable braking to the point, and at
  // least the braking the point needs.
  if (dist <= 0.05) return -p_.max_decel;
  const double v_ref = std::sqrt(2.0 * p_.decel * dist);
  double a = p_.speed_gain * (v_ref - v);
  const double b_req = v * v / (2.0 * dist);
  if (b_req > 0.4 * p_.decel) a = std::min(a, -b_req);
  return a;
}

double HumanDriver::merge_accel(const Frenet& self, double v, const Seen& seen, const Seen& before) noexcept {
  // The merge with another human, from this driver's stop line of it on (or once committed to
  // it), committed or not; +inf: nothing to do. The other car is judged where it is now (seen
  // reaction_time late, at its seen speed and acceleration: the Human Driver Model's temporal
  // anticipation), and only while it is going: moving, or inside the zone, or, with the right of
  // way, at its line (as the gap acceptance expects a car from the right to go); a car without it
  // waiting before the zone may wait for this one or for a third car, and the gap acceptance
  // settles that. Who goes first:
  // - this one is inside the merge zone, the other is not: this one;
  // - both are inside: the one ahead by the distance left to the shared exit; the other falls in
  //   behind (IDM; with both at rest exactly one is behind);
  // - neither is: the one that reaches its zone first at its speed (at least kGoSpeed), the
  //   `merge_first` one if the two are within kMergeTie; the other stops before the merge zone
  //   (at its line if it still can), or falls in behind if there is room for it, and keeps to that
  //   unless the other turns out kMergeHold later.
  // Seen alike, of two humans exactly one goes first; each sees the other late, so the margins
  // (kMergeTie, the right of way at the line) lean towards letting the other go.
  double a = kInf;
  for (std::size_t j = 0; j < others_.size(); ++j) {
    const OtherCar& o = others_[j];
    bool& held = merge_held_[j];
    const bool was_held = held;
    held = false;
    if (!o.merge_watch || !o.lane.shared || !has_conflict(o.zone)) continue;
    const ConflictIntervals& z = o.zone;
    if ((self.s < z.self_stop - 0.1 && !committed_[j]) || self.s > o.lane.until) continue;
    // Where it is now and how fast: from its seen speed and the acceleration seen over kAccelWindow
    // before (a car starting from its line is not taken for one creeping), at rest at the least.
    const double dt_seen = seen.t - before.t;
    const double aj = dt_seen > 0.05 ? std::clamp((seen.v[j] - before.v[j]) / dt_seen, -p_.max_decel, p_.accel + 1.0) : 0.0;
    const double tr = p_.reaction_time;
    const double t_stop = aj < 0.0 ? std::min(tr, seen.v[j] / -aj) : tr;  // it does not reverse
    const double sj = seen.s[j] + seen.v[j] * t_stop + 0.5 * aj * t_stop * t_stop;
    const double vj = std::max(seen.v[j] + aj * tr, 0.0);
    const double my_begin = occupancy_begin(z.self_enter, self_);
    const double o_begin = occupancy_begin(z.other_enter, o.vehicle), o_end = occupancy_end(z.other_exit, o.vehicle);
    const bool other_inside = sj >= o_begin;
    // A car with the right of way at (or just before) its line is about to go, as the gap
    // acceptance expects it (a car from the right); towards the other one only moving counts.
    const bool about_to_go = o.merge_first && seen.s[j] >= z.other_stop - kMergeLineReach;
    if (!other_inside && !about_to_go && vj < kMergeGoing) continue;
    const double ahead = sj + o.lane.offset - self.s;  // the other car ahead by this [m]
    const double room = ahead - 0.5 * (self_.length + o.vehicle.length);
    if (sj >= o_end) {  // past the merge: a car ahead in the lane
      if (ahead > 0.0 && sj + o.lane.offset <= o.lane.until) a = std::min(a, idm_accel(v, room, vj));
      continue;
    }
    bool other_first;
    if (self.s >= my_begin) {
      if (other_inside && ahead > 0.0) a = std::min(a, idm_accel(v, room, vj));
      continue;
    }
    if (other_inside) {
      other_first = true;
    } else {
      // Hysteresis: once it lets the other go first it keeps to it unless the other is clearly later.
      const double my_in = (my_begin - self.s) / std::max(v, kGoSpeed);
      const double o_in = (o_begin - sj) / std::max(vj, kGoSpeed);
      other_first = o_in < my_in + (o.merge_first ? kMergeTie : -kMergeTie) + (was_held ? kMergeHold : 0.0);
    }
    if (!other_first) continue;
    held = true;
    if (room > kFollowMinGap) {
      a = std::min(a, idm_accel(v, room, vj));
      continue;
    }
    // Stop before the merge zone: at its line if it can still stop there comfortably, else its
    // front just before the zone; it goes on if it cannot stop there even braking hard.
    const double line_dist = z.self_stop - self.s, zone_dist = my_begin - kMergeStopMargin - self.s;
    if (line_dist > 0.05 && v * v <= 2.0 * p_.decel * line_dist) {
      a = std::min(a, stop_accel(line_dist, v));
    } else if (zone_dist > 0.0 && v * v <= 2.0 * p_.max_decel * zone_dist) {
      a = std::min(a, stop_accel(zone_dist, v));
    }
  }
  return a;
}

DriverCommand HumanDriver::step(double t, const Frenet& self, double v, const double* others_s, const double* others_v,
                                double dt) {
  Seen& now = history_[head_];
  now.t = t;
  for (std::size_t j = 0; j < others_.size(); ++j) {
    now.s[j] = others_s[j];
    now.v[j] = others_v[j];
  }
  head_ = (head_ + 1) % kHistory;
  count_ = std::min(count_ + 1, kHistory);
  const Seen& seen = perceived(t, p_.reaction_time);
  const Seen& before = perceived(t, p_.reaction_time + kAccelWindow);
  decide(self, v, seen);

  // Longitudinal: speed law towards the reference, plus a correlated disturbance.
  v_ref_ = curve_speed_limit(self.s);
  double a = p_.speed_gain * (v_ref_ - v);
  if (yielding()) {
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
  if (p_.attentive) a = std::min({a, follow_accel(self, v, seen), merge_accel(self, v, seen, before)});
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
