// Scenario files (JSON): a built-in case as the base, then any overrides. Every key is optional:
//   {"base": "paper-case1" | "paper-case2" | "three-cars" | "four-cars" | "three-cars-case2" |
//            "four-cars-case2", "grid": "paper" | "monte-carlo", "name": "...",
//    "ego": {"s","d","v","a"}, "opp": {...}, "ego_weights": {CostWeights}, "opp_weights": {...},
//    "human": {HumanParams} (Opp's), "cars": [{"initial": {"s","d","v","a"}, "human": {...}}, ...]
//    (agents 2.. of a crowded base, in order), "sim": {SimSettings}, "ranges": {ScenarioRanges},
//    "horizon": {"dt", "duration"}}
// Unknown keys are refused (a typo must not silently run the default).
#pragma once

#include "gnep_sim/scenario.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gnep_sim {

// Throws std::runtime_error naming the offending key.
SimScenario scenario_from_json(const nlohmann::json& j);
SimScenario load_scenario_file(const std::string& path);
// The resolved scenario (every key), e.g. to record what a run used.
nlohmann::json scenario_to_json(const SimScenario& sc);
// A built-in name (kBuiltinSimScenarios) or a file path.
SimScenario resolve_scenario(const std::string& name_or_path, GridSize grid);

}  // namespace gnep_sim
