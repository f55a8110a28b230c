// Step 1, map matching: the ego on its route; every object on every route its lane and heading
// allow (world pose -> s, d on the route's path), kept while before the route's conflict zone's
// exit and within MatchOptions::max_ttc of it. Non-finite objects, objects on no route and objects
// out of range are counted, never used.
#include "planner/impl.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::planner_detail {

namespace {

bool finite(double a, double b, double c, double d, double e) noexcept {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && std::isfinite(d) && std::isfinite(e);
}

// (s, d) of a pose on path when within the lane (lateral offset, heading, the path's extent).
bool match_lane(const ReferencePath& path, double x, double y, double yaw, const MatchOptions& o, double* s,
                double* d) noexcept {
  const ReferencePath::Projection pr = path.project(Vec2(x, y));
  if (pr.s < 0.0 || pr.s > path.length()) return false;
  if (std::fabs(pr.lateral) > o.max_lateral) return false;
  if (std::fabs(wrap_angle(yaw - path.at(pr.s).yaw)) > o.max_heading) return false;
  *s = pr.s;
  *d = pr.lateral;
  return true;
}

bool intent_allows(Intent intent, Manoeuvre m) noexcept {
  switch (intent) {
    case Intent::kUnknown: return true;
    case Intent::kLeft: return m == Manoeuvre::kLeft;
    case Intent::kStraight: return m == Manoeuvre::kStraight;
    case Intent::kRight: return m == Manoeuvre::kRight;
  }
  return true;
}

}  // namespace

bool match_ego(const PlannerModel::Impl& m, const EgoPose& ego, double* s, double* d) noexcept {
  return match_lane(m.ego_path, ego.x, ego.y, ego.yaw, m.spec.match, s, d);
}

void match_objects(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, double ego_s,
                   PlanResult* result) noexcept {
  const MatchOptions& opt = m.spec.match;
  w.num_candidates = 0;
  const int n = std::max(0, snap.objects != nullptr ? snap.num_objects : 0);
  const int looked = std::min(n, m.spec.max_objects);
  result->objects_over_capacity = n - looked;
  for (int i = 0; i < looked; ++i) {
    const WorldObject& o = snap.objects[i];
    if (!finite(o.x, o.y, o.yaw, o.v, o.a)) {
      ++result->objects_bad;
      continue;
    }
    int best = -1;
    for (int r = 0; r < static_cast<int>(m.routes.size()); ++r) {
      const PlannerRoute& route = m.routes[static_cast<std::size_t>(r)];
      if (!intent_allows(o.intent, route.route.manoeuvre)) continue;
      if (ego_s > route.ego_zone_end) continue;  // the ego is past this conflict
      double s = 0.0, d = 0.0;
      if (!match_lane(m.paths[static_cast<std::size_t>(r)], o.x, o.y, o.yaw, opt, &s, &d)) continue;
      const double rear_out = route.zone.b_exit + 0.5 * m.spec.human.vehicle.length;
      if (s > rear_out) continue;  // past the zone
      const double ttc = std::max(0.0, route.zone.b_enter - s) / std::max(o.v, opt.min_speed_ttc);
      if (ttc > opt.max_ttc) continue;
      Candidate& c = w.candidates[static_cast<std::size_t>(w.num_candidates)];
      c = Candidate{i, r, s, d, ttc, false};
      if (best < 0 || ttc < w.candidates[static_cast<std::size_t>(best)].ttc) best = w.num_candidates;
      ++w.num_candidates;
    }
    if (best >= 0) {
      w.candidates[static_cast<std::size_t>(best)].best_of_object = true;
      ++result->objects_matched;
    } else {
      ++result->objects_ignored;
    }
  }
}

}  // namespace gnep::planner_detail
