// Shared helpers of the planner tests.
#pragma once

#include <gnep/model/composite_game.hpp>
#include <gnep/planner/planner.hpp>

#include <vector>

namespace planner_fixtures {

// A snapshot at time t [s] of the ego and the caller's objects (which must outlive it).
inline gnep::WorldSnapshot snapshot(const gnep::EgoPose& ego, const std::vector<gnep::WorldObject>& objects,
                                    double t = 0.0) {
  gnep::WorldSnapshot s;
  s.time = t;
  s.ego = ego;
  s.objects = objects.data();
  s.num_objects = static_cast<int>(objects.size());
  return s;
}

// The played game of r as the workspace holds it, for an independent check (false: not assignable).
inline bool played_game(const gnep::PlannerModel& m, const gnep::PlannerWorkspace& ws, const gnep::PlanResult& r,
                        gnep::CompositeGame* g) {
  std::vector<gnep::AgentRef> src{gnep::AgentRef{&m.route_game(r.players[0].route), &ws.played_data(0), 0}};
  for (int p = 0; p < r.num_players; ++p)
    src.push_back(gnep::AgentRef{&m.route_game(r.players[static_cast<std::size_t>(p)].route), &ws.played_data(p), 1});
  return g->assign(src.data(), static_cast<int>(src.size())) == gnep::Errc::kOk;
}

}  // namespace planner_fixtures
