// Per-thread caches of what is expensive to set up and the same in every Monte Carlo run of a
// scenario (the intersection's road raster, the games' memory): runs differ only in initial
// states and human parameters, which set_states and the human model take at run time.
#pragma once

#include <gnep/model/game.hpp>
#include <gnep/planner/planner.hpp>

#include <memory>

#include <string>

namespace gnep_sim {

// A text key of everything in the spec except the agents' initial states.
std::string game_key(const gnep::ScenarioSpec& spec);
std::string intersection_key(const gnep::IntersectionSpec& spec);

// The intersection of `spec`, built once per thread and key. Throws std::runtime_error.
const gnep::Intersection& cached_intersection(const gnep::IntersectionSpec& spec);
// A copy of the game of `spec` (built once per thread and key; the copy's states are the cached
// game's, so call set_states before use). Throws std::runtime_error.
gnep::IntersectionGame cached_game(const gnep::ScenarioSpec& spec);

// The planner model of `spec` (immutable: shared by every thread and run; built once per key, a
// key of every field). Throws std::runtime_error.
std::string planner_key(const gnep::PlannerSpec& spec);
std::shared_ptr<const gnep::PlannerModel> cached_planner_model(const gnep::PlannerSpec& spec);

}  // namespace gnep_sim
