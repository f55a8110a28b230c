// The cars of a run and how their paths meet: every car's reference path, the conflict zone of
// every crossing pair (conflict.hpp) and which cars share a lane (same arm: followed, not
// gap-accepted), as each car sees them.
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
  // false) for i == j, paths that never come close, and cars in the same lane.
  std::vector<std::vector<ConflictIntervals>> zone;
  std::vector<std::vector<bool>> same_lane;      // i and j arrive on the same arm
  std::vector<std::vector<double>> shared_until; // arc length up to which i's lane is j's too [m]

  int cars() const noexcept { return static_cast<int>(paths.size()); }
  // Every car but i as car i's driver sees them, in agent order.
  std::vector<OtherCar> others_of(int i, const SimScenario& sc) const;
  // Car j arrives from the arm on car i's right (its approach heading is i's turned left by 90
  // degrees, within 45).
  bool from_right(int i, int j) const noexcept;
};

// Throws std::runtime_error naming the scenario on a bad route.
Traffic make_traffic(const SimScenario& sc);

}  // namespace gnep_sim
