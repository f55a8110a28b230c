#include "gnep/model/table_game.hpp"

#include "gnep/model/game.hpp"
#include "gnep/rng.hpp"

#include <cmath>
#include <string>
#include <utility>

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

Error TableGame::set_unary(int i, int k, double cost, bool feasible) {
  const std::string at = "unary[" + std::to_string(i) + "][" + std::to_string(k) + "]";
  if (i < 0 || i >= n_ || k < 0 || k >= sizes_[i]) return make_error(Errc::kOutOfRange, at + ": no such strategy");
  if (feasible && !std::isfinite(cost)) return make_error(Errc::kNonFinite, at + ".cost: must be finite");
  unary_[i][k] = cost;
  unary_ok_[i][k] = feasible ? 1 : 0;
  return {};
}

Error TableGame::set_pair(int i, int j, int ki, int kj, double cost_i, double cost_j, bool feasible) {
  const std::string at = "pair(" + std::to_string(i) + "," + std::to_string(j) + ")[" + std::to_string(ki) + "][" +
                         std::to_string(kj) + "]";
  if (i < 0 || j >= n_ || i >= j) return make_error(Errc::kOutOfRange, at + ": needs agents 0 <= i < j < agents");
  if (ki < 0 || ki >= sizes_[i] || kj < 0 || kj >= sizes_[j])
    return make_error(Errc::kOutOfRange, at + ": no such strategy pair");
  for (const auto& [name, c] : {std::pair<const char*, double>{".cost_i", cost_i}, {".cost_j", cost_j}}) {
    if (!feasible) break;  // an infeasible pair's costs are never read
    if (!std::isfinite(c)) return make_error(Errc::kNonFinite, at + name + ": must be finite");
    if (c < 0.0)
      return make_error(Errc::kOutOfRange, at + name + ": must be >= 0 (the solvers' pruning needs non-negative "
                                                       "interaction costs), got " + std::to_string(c));
  }
  const std::size_t q = index(i, j, ki, kj);
  pair_i_[q] = cost_i;
  pair_j_[q] = cost_j;
  pair_ok_[q] = feasible ? 1 : 0;
  return {};
}

TableGame TableGame::random(const RandomGameSpec& spec, std::uint64_t seed) {
  TableGame g = create(spec.agents, spec.sizes.data()).value();
  detail::Rng rng(seed);
  std::array<double, kMaxAgents> weight{};
  for (int i = 0; i < g.n_; ++i) {
    weight[i] = 0.5 + rng.uniform();
    for (int k = 0; k < g.sizes_[i]; ++k)  // (the draws' order is that of the call: keep its form)
      (void)g.set_unary(i, k, spec.unary_scale * rng.uniform(), rng.uniform() >= spec.infeasible_unary);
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
          const std::size_t q = g.index(i, j, a, b);  // >= 0 and finite by construction
          g.pair_i_[q] = ci;
          g.pair_j_[q] = cj;
          g.pair_ok_[q] = ok ? 1 : 0;
        }
  return g;
}

Expected<TableGame> TableGame::from_game(const GameModel& model, const GameData& data) {
  const int n = model.num_agents();
  if (!data.fits(model)) return make_error(Errc::kInvalidArgument, "from_game: the data was not made for this model");
  int sizes[kMaxAgents] = {};
  for (int i = 0; i < n; ++i) sizes[i] = model.num_strategies(i);
  Expected<TableGame> made = create(n, sizes);
  if (!made) return made.error();
  TableGame& g = *made;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < sizes[i]; ++k) {
      Error e = g.set_unary(i, k, data.unary_cost(i, k), data.unary_feasible(i, k));
      if (e.code != Errc::kOk) return e;
    }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int a = 0; a < sizes[i]; ++a)
        for (int b = 0; b < sizes[j]; ++b) {
          double ci = 0.0, cj = 0.0;
          const bool ok = gnep::pair_costs(model, data, i, j, a, b, &ci, &cj);
          if (!ok) ci = cj = 0.0;  // an infeasible pair's costs are never read
          Error e = g.set_pair(i, j, a, b, ci, cj, ok);
          if (e.code != Errc::kOk) return e;
        }
  return made;
}

}  // namespace gnep
