// Map matching: which route's lane an object is driving on, where (arc length, lateral offset),
// and how soon it reaches the conflict zone with the ego's path.
#pragma once

#include "snapshot.hpp"

#include <gnep/geometry/intersection.hpp>

#include <vector>

namespace gnep::lcmd {

struct MatchOptions {
  double max_lateral = 1.6;       // |lateral offset| from the lane centre to match [m]
  double max_heading = 0.7854;    // |heading error| to match [rad] (45 deg)
  double min_speed_ttc = 1.0;     // speed floor in time-to-conflict estimates [m/s]
  double max_ttc = 12.0;          // opponents further away in time than this are ignored [s]
};

struct LaneMatch {
  bool matched = false;
  double s = 0.0, d = 0.0;        // arc length and lateral offset on the route's path [m]
};

// Projects (x, y, yaw) on `path`; matched when within max_lateral, max_heading and the path.
LaneMatch match_lane(const ReferencePath& path, const TrackedObject& o, const MatchOptions& options) noexcept;

// A route another road user may drive, with its conflict zone against the ego's path.
struct OpponentRoute {
  Route route;
  ReferencePath path;
  ConflictZone zone;  // a_*: on the ego's path; b_*: on this route's path
};

// Every route from another arm whose path meets the ego's path (setup: allocates).
std::vector<OpponentRoute> conflicting_routes(const Intersection& map, const Route& ego_route,
                                              const ReferencePath& ego_path, double half_width);

// The most critical conflicting road user: the one that reaches its conflict zone first among
// those before the zone's exit. When an object matches several routes (the approach lane is
// shared by left, straight and right), the earliest conflict is assumed (the cautious choice).
struct OpponentChoice {
  int object = -1;         // index into the snapshot's objects; -1: none
  int route = -1;          // index into the routes
  LaneMatch lane;
  double ttc = 0.0;        // time to the conflict zone [s]
  int num_conflicting = 0; // objects on a conflicting route before its zone's exit
};
OpponentChoice choose_opponent(const InputSnapshot& in, const std::vector<OpponentRoute>& routes, double ego_s,
                               const MatchOptions& options) noexcept;

}  // namespace gnep::lcmd
