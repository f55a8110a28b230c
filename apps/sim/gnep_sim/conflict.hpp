// The conflict zone of two routes as arc-length intervals of each car's centre, and when a car
// occupies it (any part of its footprint inside: front past the entry, rear not past the exit).
#pragma once

#include <gnep/geometry/intersection.hpp>
#include <gnep/model/vehicle.hpp>

#include <algorithm>

namespace gnep_sim {

inline constexpr double kConflictLatMargin = 0.3;  // added to each car's half width [m]
inline constexpr double kWideLeadMax = 4.0;        // the wide zone's entry at most this before the zone's [m]

struct ConflictIntervals {
  double self_enter = 0.0, self_exit = 0.0;    // on the own path [m]
  double other_enter = 0.0, other_exit = 0.0;  // on the other car's path [m]
  double self_point = 0.0, other_point = 0.0;  // the closest approach of the centre lines [m]
  // Where a car that yields stops its centre [m]: its front 0.5 m before the wide zone (centre
  // lines closer than the sum of the half diagonals: any footprint overlap happens inside it).
  double self_stop = 0.0, other_stop = 0.0;
};

// Where the two centre lines come closer than the cars' half widths plus kConflictLatMargin each.
inline ConflictIntervals conflict_intervals(const gnep::Intersection& x, const gnep::ReferencePath& self,
                                            const gnep::Vehicle& vs, const gnep::ReferencePath& other,
                                            const gnep::Vehicle& vo) {
  const gnep::ConflictZone z = x.conflict_zone(self, 0.5 * vs.width + kConflictLatMargin, other,
                                               0.5 * vo.width + kConflictLatMargin);
  ConflictIntervals c;
  if (!z.exists) {
    c.self_enter = c.self_exit = c.other_enter = c.other_exit = c.self_point = c.other_point = 1e9;
    c.self_stop = c.other_stop = 1e9;
    return c;
  }
  c.self_enter = z.a_enter;
  c.self_exit = z.a_exit;
  c.other_enter = z.b_enter;
  c.other_exit = z.b_exit;
  c.self_point = self.project(z.point).s;
  c.other_point = other.project(z.point).s;
  const gnep::ConflictZone wide = x.conflict_zone(self, vs.half_diagonal(), other, vo.half_diagonal());
  // The wide zone's entry, but not more than kWideLeadMax before the zone's (lanes side by side,
  // e.g. a turn's exit beside the other's approach, are closer than the half diagonals all along).
  c.self_stop = std::max(std::min(wide.a_enter, z.a_enter), z.a_enter - kWideLeadMax) - 0.5 * vs.length - 0.5;
  c.other_stop = std::max(std::min(wide.b_enter, z.b_enter), z.b_enter - kWideLeadMax) - 0.5 * vo.length - 0.5;
  return c;
}

// False for the intervals of two paths that never come close (conflict_intervals' 1e9 marks).
inline bool has_conflict(const ConflictIntervals& c) noexcept { return c.self_enter < 1e8; }

inline ConflictIntervals swapped(const ConflictIntervals& c) {
  return {c.other_enter, c.other_exit, c.self_enter, c.self_exit, c.other_point, c.self_point, c.other_stop, c.self_stop};
}

// Centre arc lengths at which a car of length L starts and stops occupying [enter, exit].
inline double occupancy_begin(double enter, const gnep::Vehicle& v) { return enter - 0.5 * v.length; }
inline double occupancy_end(double exit, const gnep::Vehicle& v) { return exit + 0.5 * v.length; }

}  // namespace gnep_sim
