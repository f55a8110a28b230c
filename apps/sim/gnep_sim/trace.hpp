// Trace files of one run: <stem>_trace.csv (one row per planning cycle: Ego's and Opp's states,
// safety ellipses, clearance, planner status and solver figures; with more cars, columns car<i>_*
// for agents 2..) and <stem>_plans.csv (Ego's plan and
// the planner's prediction of Opp at every cycle, one row per sample) and <stem>_map.csv (road
// boundary, reference paths (ego_path, opp_path, car<i>_path), conflict-zone ends: layer,k,x,y).
#pragma once

#include "gnep_sim/closed_loop.hpp"

#include <string>

namespace gnep_sim {

// Writes both files; returns false (and leaves a partial file) when a file cannot be written.
bool write_trace(const RunRecord& rec, const std::string& stem);

}  // namespace gnep_sim
