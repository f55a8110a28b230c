// Recorded closed-loop states: every planning cycle's WorldSnapshot (time, Ego's pose, the tracked
// objects) as JSON lines, for replaying the library planner on real cycles (gnep-bench --cycle).
//
// A file is one or more runs. Each run starts with a header line
//   {"kind": "gnep-snapshots", "version": 1, "run": "nominal" | "draw 3", "seed": S,
//    "planner": "gnep", "solver": "pso", "scenario": {the resolved scenario, scenario_to_json}}
// followed by one line per cycle
//   {"time": t, "ego": {"x","y","yaw","v","a"}, "objects": [{"id","x","y","yaw","v","a","intent"}],
//    "status": "certified", "ego_strategy": k}
// (status and ego_strategy: what the recording run's planner answered, for comparison).
#pragma once

#include "gnep_sim/scenario.hpp"

#include <gnep/planner/world.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gnep_sim {

struct RecordedCycle {
  double time = 0.0;
  gnep::EgoPose ego;
  std::vector<gnep::WorldObject> objects;
  std::string status;    // the recording planner's status string ("certified", "reuse(...)", ...)
  int ego_strategy = -1;

  // The snapshot of this cycle (points into objects: keep the cycle alive).
  gnep::WorldSnapshot snapshot() const noexcept;
};

struct SnapshotRun {
  std::string run = "nominal";  // "nominal" or "draw I"
  std::uint64_t seed = 1;          // the run's (its draw and human model)
  std::uint64_t planner_seed = 1;  // its planner workspace's (gnep::drive_seed; files without it: seed)
  std::string planner = "gnep", solver = "pso";
  nlohmann::json scenario;      // scenario_to_json of the run's (perturbed) scenario
  std::vector<RecordedCycle> cycles;
};

// The lines of one run (header first), each ending in '\n'.
std::string snapshot_lines(const SnapshotRun& run);
// Every run of a file; throws std::runtime_error naming the file and line on a bad one.
std::vector<SnapshotRun> read_snapshot_file(const std::string& path);

}  // namespace gnep_sim
