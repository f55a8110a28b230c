// Shared helpers of the planner tests.
#pragma once

#include <gnep/model/composite_game.hpp>
#include <gnep/planner/planner.hpp>

#include <cmath>
#include <cstdint>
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

// The ego at arc length s [m] on path, along it, at speed v [m/s] and acceleration a [m/s^2].
inline gnep::EgoPose ego_on(const gnep::ReferencePath& path, double s, double v, double a = 0.0) {
  const gnep::PathPoint p = path.at(s);
  return gnep::EgoPose{true, p.x, p.y, p.yaw, v, a};
}

// An object at arc length s [m] on path, d [m] to its left, along it.
inline gnep::WorldObject object_on(const gnep::ReferencePath& path, double s, double v, double a, std::int64_t id,
                                   double d = 0.0) {
  const gnep::PathPoint p = path.at(s);
  return gnep::WorldObject{id, p.x - d * std::sin(p.yaw), p.y + d * std::cos(p.yaw), p.yaw, v, a, gnep::Intent::kUnknown};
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
