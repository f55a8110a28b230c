// Shared helpers of the planner tests.
#pragma once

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

}  // namespace planner_fixtures
