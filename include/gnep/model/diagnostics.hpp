// What the pair kernel's broad phase lets through, counted: for gnep-microbench, not the hot path.
#pragma once

#include "gnep/model/game.hpp"

namespace gnep {

struct BroadPhaseCounts {
  long long steps = 0;          // time steps of the pairs asked
  long long window_steps = 0;   // ... inside windows whose boxes overlap
  long long box_tests = 0;      // footprint separating-axis tests
  long long ellipse_steps = 0;  // contact-scale evaluations
};
// pair_costs, counting into *counts (the same result, bit for bit).
bool pair_costs_counted(const GameModel& model, const GameData& data, int i, int j, int ki, int kj, double* cost_i,
                        double* cost_j, BroadPhaseCounts* counts) noexcept;

}  // namespace gnep
