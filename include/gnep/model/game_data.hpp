// The intersection game's per-cycle data: the agents' states and every strategy sampled from them
// (trajectories, safety zones, unary costs and constraints). Made by GameModel::create_data(),
// sized once; set_states(model, data, ...) overwrites it each cycle without allocating.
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

  // The sampled storage, for the model's own kernels (src/model).
  const detail::TrajectoryBank& bank(int i) const noexcept { return banks_[i]; }

 private:
  friend class GameModel;
  friend Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count,
                         const Sampling* levels) noexcept;

  std::vector<double> t_;  // sample times [s]
  int steps_ = 0;
  std::vector<AgentState> states_;
  std::vector<detail::TrajectoryBank> banks_;
  std::vector<std::vector<detail::PathTable>> path_tables_;
  std::vector<std::vector<detail::SpeedTable>> speed_tables_;
  std::vector<double> road_;  // one strategy's road margin per step [m] (scratch)
};

}  // namespace gnep
