// Internal to src/model: the per-cycle sampling steps of set_states, on a model's agent i.
#pragma once

#include "gnep/model/game.hpp"

namespace gnep::detail {

// Path p of agent i, from state st, resampled by reference arc length as far as any strategy can
// drive within the horizon (pose, curvature and its slope, road margin of the footprint) — and no
// further than what is read: driven distance need_sigma [m] and reference arc length need_ds [m]
// ahead (two points past both, so every value read is the one of the full table).
void build_path_table(const GameModel& model, int i, int p, const AgentState& st, double need_sigma, double need_ds,
                      PathTable* table) noexcept;
// Speed profile q of agent i from state st, at every sample time (v, a, jerk, driven distance).
void build_speed_table(const GameModel& model, int i, int q, const AgentState& st, SpeedTable* table) noexcept;
// Strategy k's trajectory (path table x speed table) into row k of bank; the footprint's road
// margin per step into road[num_steps] [m].
void sample_trajectory(const GameModel& model, const PathTable& path, const SpeedTable& speed, int k,
                       TrajectoryBank* bank, double* road) noexcept;
// Driven distance [m] along a path table at reference arc length ds [m] ahead of its start
// (extended at the reference's rate past the table).
double driven_distance(const PathTable& path, double ds, double table_step) noexcept;

}  // namespace gnep::detail
