// The order of passage of the ego and each played road user (PlayedRoadUser::order), and its
// memory across cycles: the safety layer keeps the last decided order where a safe plan can.
#include "planner/impl.hpp"

#include <algorithm>

namespace gnep::planner_detail {

double time_to_reach(const TrajectoryView& tv, double distance) noexcept {
  if (distance <= 0.0) return tv.t[0];
  for (int q = 1; q < tv.steps; ++q)
    if (tv.progress[q] >= distance) {
      const double p0 = tv.progress[q - 1], p1 = tv.progress[q];
      return tv.t[q - 1] + (tv.t[q] - tv.t[q - 1]) * (distance - p0) / std::max(p1 - p0, 1e-12);
    }
  return 1e300;
}

// Who reaches the middle of the route's conflict zone first (centre arc lengths). A middle
// both have passed, or neither reaches within the horizon, decides nothing.
PassageOrder passage_order(const PlannerModel::Impl& m, const GameRef& ego, int k_ego, double ego_s, const GameRef& opp,
                           int route, double s, int k) noexcept {
  const ConflictZone& z = m.routes[static_cast<std::size_t>(route)].zone;
  const double t_ego = time_to_reach(ego.trajectory(0, k_ego), 0.5 * (z.a_enter + z.a_exit) - ego_s);
  const double t_road_user = time_to_reach(opp.trajectory(1, k), 0.5 * (z.b_enter + z.b_exit) - s);
  if (t_ego == t_road_user) return PassageOrder::kUndecided;
  return t_ego < t_road_user ? PassageOrder::kEgoFirst : PassageOrder::kRoadUserFirst;
}

int order_changes(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const WorldSnapshot& snap,
                  const Played& played, int k_ego, const int* k_players, double ego_s) noexcept {
  int changes = 0;
  for (int p = 0; p < played.n; ++p) {
    if (k_players[p] < 0) continue;
    const Candidate& cand = w.candidates[static_cast<std::size_t>(played.candidate[static_cast<std::size_t>(p)])];
    const PassageOrder last = w.orders.of(snap.objects[cand.object].id);
    if (last == PassageOrder::kUndecided) continue;
    const PassageOrder now = passage_order(m, played.ego(), k_ego, ego_s, played.game[static_cast<std::size_t>(p)],
                                           cand.route, cand.s, k_players[p]);
    changes += now != PassageOrder::kUndecided && now != last ? 1 : 0;
  }
  return changes;
}

}  // namespace gnep::planner_detail
