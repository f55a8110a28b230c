// Scenario files (JSON) for the apps: the documented schema of docs/scenario-schema.md, parsed
// strictly by json_reader.hpp (unknown keys are errors) with messages that name the field.
#pragma once

#include <gnep/model/game.hpp>
#include <gnep/model/scenarios.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace gnep::io {

// The built-in scenarios: the paper's cases and the crowded ones (gnep/model/scenarios.hpp).
inline constexpr const char* kBuiltinScenarios[] = {"paper-case1",      "paper-case2",     "three-cars",
                                                    "four-cars",        "three-cars-case2", "four-cars-case2"};
bool is_builtin_scenario(const std::string& name);
std::string builtin_scenario_list();  // "paper-case1, paper-case2, ..."

// A built-in scenario by name (Ego n_ego strategies, every other agent n_opp).
Expected<ScenarioSpec> builtin_scenario(const std::string& name, int n_ego, int n_opp);

// Parses a scenario document. A "base" key starts from a built-in scenario; every other key
// overrides. Errors are kInvalidArgument with a message like "agents[1].initial.v: expected a number".
Expected<ScenarioSpec> scenario_from_json(const nlohmann::json& doc);
Expected<ScenarioSpec> load_scenario_file(const std::string& path);

nlohmann::json scenario_to_json(const ScenarioSpec& spec);

// The intersection object of a scenario file, also gnep-lcmd's --map file: {lane_width [m],
// path_ds [m], arms: 4 x {heading_deg [deg, counter-clockwise], length [m], turn_start [m]}};
// missing keys keep *spec's values. `path` names it in messages ("intersection", "map").
void parse_intersection(const nlohmann::json& j, const std::string& path, IntersectionSpec* spec, Error* err);
nlohmann::json intersection_to_json(const IntersectionSpec& spec);

}  // namespace gnep::io
