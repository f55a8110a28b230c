// A game given by explicit tables: unary cost and feasibility of each strategy, interaction costs
// (>= 0) and feasibility of each strategy pair. The solvers' pruned best responses are exact only
// because every interaction cost is >= 0 (Q_i(k, .) >= U_i(k)), so set_pair refuses a negative or
// non-finite cost of a feasible pair and set_unary a non-finite cost of a feasible strategy (a
// negative unary cost is fine: the bound holds; infeasible entries' costs are never read). It serves tests (random games with or without pure
// equilibria, N players), the .nfg export of an IntersectionGame, and anyone with their own costs.
#pragma once

#include "gnep/common.hpp"

#include <cstdint>
#include <vector>

namespace gnep {

class GameModel;
class GameData;

// A table game's per-cycle data: none (the tables are the model).
struct TableData {};

struct RandomGameSpec {
  int agents = 2;
  std::array<int, kMaxAgents> sizes{{10, 10, 10, 10, 10, 10, 10, 10}};
  double unary_scale = 1.0;          // U_i ~ uniform [0, unary_scale]
  double pair_scale = 1.0;           // interaction costs ~ uniform [0, pair_scale] where non-zero
  double pair_density = 0.5;         // share of pairs with a non-zero interaction cost
  double infeasible_unary = 0.05;    // share of strategies infeasible on their own
  double infeasible_pair = 0.1;      // share of pairs that collide
  bool potential = true;             // P_i = w_i S(ki, kj): a weighted potential game (a pure GNE exists)
};

class TableGame {
 public:
  using Data = TableData;
  TableGame() = default;
  static Expected<TableGame> create(int agents, const int* sizes);
  static TableGame random(const RandomGameSpec& spec, std::uint64_t seed);
  // Tabulates every unary and pairwise term of an intersection game (model at data's states).
  // Fails (naming the entry) if the game's terms break the preconditions above.
  static Expected<TableGame> from_game(const GameModel& model, const GameData& data);
  TableData create_data() const noexcept { return {}; }

  // Both refuse, naming the entry, an index out of range, i >= j, or a cost the solvers cannot
  // prune with (the table is then unchanged); Errc::kOk otherwise.
  [[nodiscard]] Error set_unary(int i, int k, double cost, bool feasible);
  [[nodiscard]] Error set_pair(int i, int j, int ki, int kj, double cost_i, double cost_j, bool feasible);

  int num_agents() const noexcept { return n_; }
  int num_strategies(int i) const noexcept { return sizes_[i]; }
  int num_axes(int) const noexcept { return 1; }
  int axis_size(int i, int) const noexcept { return sizes_[i]; }
  int axis_stride(int, int) const noexcept { return 1; }
  double unary_cost(int i, int k) const noexcept { return unary_[i][k]; }
  bool unary_feasible(int i, int k) const noexcept { return unary_ok_[i][k] != 0; }
  static constexpr bool interaction_costs_nonnegative() noexcept { return true; }  // set_pair enforces it
  bool pair_costs(int i, int j, int ki, int kj, double* cost_i, double* cost_j) const noexcept {
    const std::size_t q = index(i, j, ki, kj);
    *cost_i = pair_i_[q];
    *cost_j = pair_j_[q];
    return pair_ok_[q] != 0;
  }

 private:
  std::size_t index(int i, int j, int ki, int kj) const noexcept {
    return static_cast<std::size_t>(offset_[i][j]) + static_cast<std::size_t>(ki) * sizes_[j] + kj;
  }
  int n_ = 0;
  std::array<int, kMaxAgents> sizes_{};
  std::vector<double> unary_[kMaxAgents];
  std::vector<unsigned char> unary_ok_[kMaxAgents];
  std::int64_t offset_[kMaxAgents][kMaxAgents]{};
  std::vector<double> pair_i_, pair_j_;
  std::vector<unsigned char> pair_ok_;
};

// The model concept's free functions (gnep/solver/solver.hpp).
inline double unary_cost(const TableGame& t, const TableData&, int i, int k) noexcept { return t.unary_cost(i, k); }
inline bool unary_feasible(const TableGame& t, const TableData&, int i, int k) noexcept { return t.unary_feasible(i, k); }
inline bool pair_costs(const TableGame& t, const TableData&, int i, int j, int ki, int kj, double* ci, double* cj) noexcept {
  return t.pair_costs(i, j, ki, kj, ci, cj);
}

}  // namespace gnep
