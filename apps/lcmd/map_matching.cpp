#include "map_matching.hpp"

#include <gnep/common.hpp>

#include <algorithm>
#include <cmath>

namespace gnep::lcmd {

LaneMatch match_lane(const ReferencePath& path, const TrackedObject& o, const MatchOptions& options) noexcept {
  LaneMatch m;
  if (path.empty()) return m;
  const ReferencePath::Projection pr = path.project(Vec2(o.x, o.y));
  if (pr.s < 0.0 || pr.s > path.length()) return m;
  if (std::fabs(pr.lateral) > options.max_lateral) return m;
  const double heading_error = wrap_angle(o.yaw - path.at(pr.s).yaw);
  if (std::fabs(heading_error) > options.max_heading) return m;
  m.matched = true;
  m.s = pr.s;
  m.d = pr.lateral;
  return m;
}

std::vector<OpponentRoute> conflicting_routes(const Intersection& map, const Route& ego_route,
                                              const ReferencePath& ego_path, double half_width) {
  std::vector<OpponentRoute> routes;
  for (int arm = 0; arm < 4; ++arm) {
    if (arm == ego_route.from_arm) continue;  // same approach: a leader or follower, not a crossing
    for (Manoeuvre m : {Manoeuvre::kLeft, Manoeuvre::kStraight, Manoeuvre::kRight}) {
      const Route r{arm, m};
      Expected<ReferencePath> path = map.reference_path(r);
      if (!path) continue;
      ConflictZone zone = map.conflict_zone(ego_path, half_width, path.value(), half_width);
      if (!zone.exists) continue;
      routes.push_back(OpponentRoute{r, std::move(path.value()), zone});
    }
  }
  return routes;
}

OpponentChoice choose_opponent(const InputSnapshot& in, const std::vector<OpponentRoute>& routes, double ego_s,
                               const MatchOptions& options) noexcept {
  OpponentChoice best;
  for (int i = 0; i < in.num_objects; ++i) {
    const TrackedObject& o = in.objects[static_cast<std::size_t>(i)];
    bool conflicting = false;
    for (int r = 0; r < static_cast<int>(routes.size()); ++r) {
      const OpponentRoute& route = routes[static_cast<std::size_t>(r)];
      if (ego_s > route.zone.a_exit) continue;  // the ego is past this conflict already
      const LaneMatch lane = match_lane(route.path, o, options);
      if (!lane.matched || lane.s > route.zone.b_exit) continue;
      const double ttc = std::max(0.0, route.zone.b_enter - lane.s) / std::max(o.v, options.min_speed_ttc);
      if (ttc > options.max_ttc) continue;
      conflicting = true;
      if (best.object < 0 || ttc < best.ttc) {
        best.object = i;
        best.route = r;
        best.lane = lane;
        best.ttc = ttc;
      }
    }
    if (conflicting) ++best.num_conflicting;
  }
  return best;
}

}  // namespace gnep::lcmd
