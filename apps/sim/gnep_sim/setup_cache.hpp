// Per-thread cache of what is expensive to set up and the same in every Monte Carlo run of a
// scenario: the game model (its road raster, routes and grids). Runs differ only in initial
// states and human parameters, which set_states and the human model take at run time; each user
// of a model holds its own GameData.
#pragma once

#include <gnep/model/game.hpp>
#include <gnep/planner/planner.hpp>

#include <memory>
#include <string>

namespace gnep_sim {

// The cache key of a spec: its complete JSON form (the scenario writer, tested to round-trip
// every field) without the agents' initial states.
std::string model_key(const gnep::ScenarioSpec& spec);

// The model of `spec`, built once per thread and key (shared, immutable). Throws
// std::runtime_error naming the scenario when the spec is refused.
std::shared_ptr<const gnep::GameModel> cached_model(const gnep::ScenarioSpec& spec);

// The planner model of `spec` (immutable: shared by every thread and run; built once per key, a
// key of every field). Throws std::runtime_error.
std::string planner_key(const gnep::PlannerSpec& spec);
std::shared_ptr<const gnep::PlannerModel> cached_planner_model(const gnep::PlannerSpec& spec);

}  // namespace gnep_sim
