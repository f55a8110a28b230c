// The car ahead on the ego's own path (FollowOptions, docs/planner.md "The car ahead"): which
// tracked object is the leader, the LeaderState its games' ego strategies keep the gap to
// (a hard unary constraint: UnaryConstraints::leader, src/model/game_data.cpp), why no strategy
// is left, and where the minimum-risk stop must end behind it. Never allocates, throws or prints.
#include "planner/impl.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::planner_detail {

LeaderState find_leader(const PlannerModel::Impl& m, const WorldSnapshot& snap, double ego_s, PlanResult* r) noexcept {
  LeaderState l;
  const FollowOptions& f = m.spec.follow;
  if (!f.enabled || snap.objects == nullptr) return l;
  const int looked = std::min(std::max(0, snap.num_objects), m.spec.max_objects);
  const double length = m.ego_path.length();
  int best = -1;
  double best_s = 0.0;
  for (int i = 0; i < looked; ++i) {
    const WorldObject& o = snap.objects[i];
    if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.yaw) || !std::isfinite(o.v) ||
        !std::isfinite(o.a))
      continue;  // counted by match_objects
    const ReferencePath::Projection pr = m.ego_path.project(Vec2(o.x, o.y));
    if (pr.s < 0.0 || pr.s > length || pr.s <= ego_s || pr.s - ego_s > f.range) continue;
    if (std::fabs(pr.lateral) > f.max_lateral) continue;
    if (std::fabs(wrap_angle(o.yaw - m.ego_path.at(pr.s).yaw)) > m.spec.match.max_heading) continue;
    if (best < 0 || pr.s < best_s) {
      best = i;
      best_s = pr.s;
    }
  }
  if (best < 0) return l;
  const WorldObject& o = snap.objects[best];
  const double half_lengths = 0.5 * (m.spec.ego.vehicle.length + m.spec.human.vehicle.length);
  l.active = true;
  l.s = best_s;
  l.v = std::max(o.v, 0.0);
  l.a = std::clamp(o.a, -f.leader_decel, 0.0);  // braking as measured (at most hard), else constant speed
  l.gap = half_lengths + f.gap;
  l.response = f.response;
  l.own_decel = f.ego_decel;
  l.leader_decel = f.leader_decel;
  l.recover_time = f.recover_time;
  r->leader_id = o.id;
  r->leader_s = best_s;
  r->leader_gap = best_s - ego_s - half_lengths;
  r->leader_v = l.v;
  return l;
}

PlanReason no_strategy_reason(const GameRef& g, const LeaderState& l) noexcept {
  if (!l.active) return PlanReason::kNoEgoStrategy;
  for (int k = 0; k < g.num_strategies(0); ++k) {
    UnaryConstraints c = g.ready(0, k).unary_constraints(0, k);
    c.leader = -1e9;
    if (satisfied(c)) return PlanReason::kLeaderGap;  // drivable, only too close to the leader
  }
  return PlanReason::kNoEgoStrategy;
}

double leader_stop_limit(const LeaderState& l) noexcept {
  if (!l.active) return 1e300;
  return l.s + l.v * l.v / (2.0 * l.leader_decel) - l.gap;
}

}  // namespace gnep::planner_detail
