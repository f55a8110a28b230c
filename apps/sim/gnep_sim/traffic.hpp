// The cars of a run and how their paths meet: every car's reference path, the conflict zone of
// every crossing or merging pair (conflict.hpp; a merge's zone ends at the end of the turn, after
// which the cars share the exit lane) and where cars share a lane (the same arm in or out:
// followed), as each car sees them.
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/human_driver.hpp"
#include "gnep_sim/scenario.hpp"

#include <gnep/geometry/intersection.hpp>
#include <gnep/geometry/reference_path.hpp>
#include <gnep/model/game.hpp>

#include <memory>
#include <vector>

namespace gnep_sim {

struct Traffic {
  std::shared_ptr<const gnep::GameModel> model;  // the scenario's (cached) model: its intersection
  const gnep::Intersection* inter = nullptr;
  std::vector<gnep::ReferencePath> paths;        // per agent
  // zone[i][j]: where car i's path meets car j's, seen from i (self = i); none (has_conflict
  // false) for i == j, paths that never come close, and cars arriving on the same arm.
  std::vector<std::vector<ConflictIntervals>> zone;
  std::vector<std::vector<SharedLane>> lane;     // lane[i][j]: j's lane shared with i's, on i's path

  int cars() const noexcept { return static_cast<int>(paths.size()); }
  // Every car but i as car i's driver sees them, in agent order (a human from i's right has the
  // right of way at a standstill; Ego never).
  std::vector<OtherCar> others_of(int i, const SimScenario& sc) const;
  // Car j arrives from the arm on car i's right (its approach heading is i's turned left by 90
  // degrees, within 45).
  bool from_right(int i, int j) const noexcept;
  // In a merge of two humans, abreast, car i lets car j go first: j from i's right; else (opposite
  // arms) j turning right and i left; else the lower agent index. Of two cars exactly one goes
  // first (merge_first(i, j) == !merge_first(j, i)).
  bool merge_first(int i, int j, const SimScenario& sc) const noexcept;
};

// Throws std::runtime_error naming the scenario on a bad route.
Traffic make_traffic(const SimScenario& sc);

}  // namespace gnep_sim
