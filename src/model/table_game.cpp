#include "gnep/model/table_game.hpp"

#include "gnep/model/game.hpp"
#include "gnep/solver/rng.hpp"

#include <string>

namespace gnep {

Expected<TableGame> TableGame::create(int agents, const int* sizes) {
  if (agents < 1 || agents > kMaxAgents)
    return make_error(Errc::kOutOfRange, "agents: must be 1.." + std::to_string(kMaxAgents));
  TableGame g;
  g.n_ = agents;
  std::int64_t total = 0;
  for (int i = 0; i < agents; ++i) {
    if (sizes[i] < 1) return make_error(Errc::kEmptyGrid, "sizes[" + std::to_string(i) + "]: must be >= 1");
    if (sizes[i] > 100000) return make_error(Errc::kCapacityExceeded, "sizes[" + std::to_string(i) + "]: at most 1e5");
    g.sizes_[i] = sizes[i];
    g.unary_[i].assign(sizes[i], 0.0);
    g.unary_ok_[i].assign(sizes[i], 1);
  }
  for (int i = 0; i < agents; ++i)
    for (int j = i + 1; j < agents; ++j) {
      g.offset_[i][j] = total;
      total += static_cast<std::int64_t>(sizes[i]) * sizes[j];
    }
  if (total > 200'000'000) return make_error(Errc::kCapacityExceeded, "pair tables: more than 2e8 entries");
  g.pair_i_.assign(static_cast<std::size_t>(total), 0.0);
  g.pair_j_.assign(static_cast<std::size_t>(total), 0.0);
  g.pair_ok_.assign(static_cast<std::size_t>(total), 1);
  return g;
}

void TableGame::set_unary(int i, int k, double cost, bool feasible) noexcept {
  unary_[i][k] = cost;
  unary_ok_[i][k] = feasible ? 1 : 0;
}

void TableGame::set_pair(int i, int j, int ki, int kj, double cost_i, double cost_j, bool feasible) noexcept {
  const std::size_t q = index(i, j, ki, kj);
  pair_i_[q] = cost_i;
  pair_j_[q] = cost_j;
  pair_ok_[q] = feasible ? 1 : 0;
}

TableGame TableGame::random(const RandomGameSpec& spec, std::uint64_t seed) {
  TableGame g = create(spec.agents, spec.sizes.data()).value();
  Rng rng(seed);
  std::array<double, kMaxAgents> weight{};
  for (int i = 0; i < g.n_; ++i) {
    weight[i] = 0.5 + rng.uniform();
    for (int k = 0; k < g.sizes_[i]; ++k)
      g.set_unary(i, k, spec.unary_scale * rng.uniform(), rng.uniform() >= spec.infeasible_unary);
  }
  for (int i = 0; i < g.n_; ++i)
    for (int j = i + 1; j < g.n_; ++j)
      for (int a = 0; a < g.sizes_[i]; ++a)
        for (int b = 0; b < g.sizes_[j]; ++b) {
          const bool ok = rng.uniform() >= spec.infeasible_pair;
          double ci = 0.0, cj = 0.0;
          if (rng.uniform() < spec.pair_density) {
            const double shared = spec.pair_scale * rng.uniform();
            ci = spec.potential ? weight[i] * shared : shared;
            cj = spec.potential ? weight[j] * shared : spec.pair_scale * rng.uniform();
          }
          g.set_pair(i, j, a, b, ci, cj, ok);
        }
  return g;
}

TableGame TableGame::from_game(const IntersectionGame& game) {
  const int n = game.num_agents();
  int sizes[kMaxAgents] = {};
  for (int i = 0; i < n; ++i) sizes[i] = game.num_strategies(i);
  TableGame g = create(n, sizes).value();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < sizes[i]; ++k) g.set_unary(i, k, game.unary_cost(i, k), game.unary_feasible(i, k));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int a = 0; a < sizes[i]; ++a)
        for (int b = 0; b < sizes[j]; ++b) {
          double ci = 0.0, cj = 0.0;
          const bool ok = game.pair_costs(i, j, a, b, &ci, &cj);
          g.set_pair(i, j, a, b, ci, cj, ok);
        }
  return g;
}

}  // namespace gnep
