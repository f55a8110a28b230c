// The intersection game's per-cycle data: the agents' states and every strategy sampled from them
// (trajectories, safety zones, unary costs and constraints). Made by GameModel::create_data(),
// sized once; set_states(model, data, ...) overwrites it each cycle without allocating. A
// strategy's samples are written on first read (any reader: trajectory(), the pair costs,
// footprints), exactly as a full sampling writes them; two threads may read at once.
#pragma once

#include "gnep/model/constraints.hpp"
#include "gnep/model/cost.hpp"
#include "gnep/model/detail/trajectory_storage.hpp"
#include "gnep/model/spec.hpp"
#include "gnep/model/trajectory.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gnep {

class GameModel;
enum class Sampling : std::uint8_t;
struct ChunkRunner;
struct AgentState;

class GameData {
 public:
  GameData() = default;

  int num_agents() const noexcept { return static_cast<int>(states_.size()); }
  const AgentState& state(int i) const noexcept { return states_[i]; }
  // Unary part U_i(k) and feasibility of strategy k alone (dynamic limits, road boundary).
  double unary_cost(int i, int k) const noexcept { return banks_[i].unary_cost[k]; }
  bool unary_feasible(int i, int k) const noexcept { return banks_[i].feasible[k] != 0; }
  const UnaryTerms& unary_terms(int i, int k) const noexcept { return banks_[i].terms[k]; }
  const UnaryConstraints& unary_constraints(int i, int k) const noexcept { return banks_[i].constraints[k]; }
  TrajectoryView trajectory(int i, int k) const noexcept;

  // Whether this data was made for a model of the model's sizes (agents, strategies, steps).
  bool fits(const GameModel& model) const noexcept;
  // Bytes of trajectory storage held (for the bench's workspace figures).
  std::size_t memory_bytes() const noexcept;

  // Driven distance [m] of strategy k at `step` (trajectory(i, k).progress[step], without sampling
  // the row).
  double progress(int i, int k, int step) const noexcept;

  // Samples row k of agent i's bank unless this cycle's samples are there (thread-safe: one
  // thread samples, another reading the row waits for it). Every reader of bank() calls it first.
  void sample_row(int i, int k) const noexcept {
    const detail::TrajectoryBank& b = banks_[i];
    if (b.sampled.tag[k].load(std::memory_order_acquire) != b.sampled.done) fill_row(i, k);
  }
  // The sampled storage, for the model's own kernels (src/model): rows read must be sample_row'd.
  const detail::TrajectoryBank& bank(int i) const noexcept { return banks_[i]; }

 private:
  friend class GameModel;
  friend Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count,
                         const Sampling* levels, const ChunkRunner* runner) noexcept;
  friend void set_agent_state(const GameModel& model, GameData& data, int i, const AgentState& st, Sampling level,
                              int thread) noexcept;
  friend void sample_unary_on(const GameModel& model, GameData& data, int i, int k, int thread) noexcept;

  void fill_row(int i, int k) const noexcept;

  std::vector<double> t_;  // sample times [s]
  int steps_ = 0, windows_ = 0;
  std::vector<AgentState> states_;
  mutable std::vector<detail::TrajectoryBank> banks_;  // rows sampled on first read
  std::vector<SafetyZone> group_zone_;  // the model's perspective groups (for rows sampled later)
  std::vector<std::vector<detail::PathTable>> path_tables_;
  std::vector<detail::ReferenceSamples> reference_;  // per agent, shared by its path tables
  std::vector<std::vector<detail::SpeedTable>> speed_tables_;
  // Sampling::kOnDemand: per agent, which paths' tables and strategies' unary values are this
  // cycle's (1) and the tables' reach (the farthest driven distance, the goal's arc length) [m].
  std::vector<std::vector<unsigned char>> path_ready_, unary_ready_;
  std::vector<double> need_sigma_, need_ds_;
  std::vector<double> scratch_;  // one strategy's a, a_lat, kappa per step, per thread of set_states
};

}  // namespace gnep
