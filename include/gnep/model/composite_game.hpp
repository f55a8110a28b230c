// A game assembled from agents of other games: agent i of the composite is agent sources[i].agent
// of (sources[i].model, sources[i].data). The planner's played game of N players is one: the ego
// from one route's game, each road user from the game of the route it drives (its own data), so
// that no game per combination of routes is built. Every source must have the same horizon and
// perspective groups (games built from the same vehicles, zones and grids: checked by assign());
// pairs then cost what they cost inside one game, bit for bit. A model of the solvers' concept
// (gnep/solver/solver.hpp) whose data is empty: the sources' data is read as it is.
#pragma once

#include "gnep/model/game.hpp"

#include <array>

namespace gnep {

class CompositeGame {
 public:
  struct Data {};  // the sources' data (empty: nothing per solve)

  // kOk, or kInvalidArgument (and unchanged) when count is outside [1, kMaxAgents], a source is
  // null or names no agent of its model, its data was not made for its model, or two sources
  // differ in horizon, windows or perspective groups. No allocation.
  Errc assign(const AgentRef* sources, int count) noexcept;

  int num_agents() const noexcept { return n_; }
  const AgentRef& source(int i) const noexcept { return src_[static_cast<std::size_t>(i)]; }
  int num_strategies(int i) const noexcept { return src_[static_cast<std::size_t>(i)].model->num_strategies(agent(i)); }
  int num_axes(int i) const noexcept { return src_[static_cast<std::size_t>(i)].model->num_axes(agent(i)); }
  int axis_size(int i, int d) const noexcept { return src_[static_cast<std::size_t>(i)].model->axis_size(agent(i), d); }
  int axis_stride(int i, int d) const noexcept {
    return src_[static_cast<std::size_t>(i)].model->axis_stride(agent(i), d);
  }
  static constexpr bool interaction_costs_nonnegative() noexcept { return GameModel::interaction_costs_nonnegative(); }

  double unary_cost(int i, int k) const noexcept { return src_[static_cast<std::size_t>(i)].data->unary_cost(agent(i), k); }
  bool unary_feasible(int i, int k) const noexcept {
    return src_[static_cast<std::size_t>(i)].data->unary_feasible(agent(i), k);
  }
  bool pair_costs(int i, int j, int ki, int kj, double* cost_i, double* cost_j) const noexcept {
    return gnep::pair_costs(src_[static_cast<std::size_t>(i)], src_[static_cast<std::size_t>(j)], ki, kj, cost_i, cost_j);
  }

 private:
  int agent(int i) const noexcept { return src_[static_cast<std::size_t>(i)].agent; }
  std::array<AgentRef, kMaxAgents> src_{};
  int n_ = 0;
};

// The model concept's free functions.
inline double unary_cost(const CompositeGame& g, const CompositeGame::Data&, int i, int k) noexcept {
  return g.unary_cost(i, k);
}
inline bool unary_feasible(const CompositeGame& g, const CompositeGame::Data&, int i, int k) noexcept {
  return g.unary_feasible(i, k);
}
inline bool pair_costs(const CompositeGame& g, const CompositeGame::Data&, int i, int j, int ki, int kj, double* ci,
                       double* cj) noexcept {
  return g.pair_costs(i, j, ki, kj, ci, cj);
}

}  // namespace gnep
