#include "gnep/model/cost.hpp"

#include "gnep/geometry/ellipse.hpp"
#include "gnep/model/diagnostics.hpp"
#include "gnep/model/game.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

double completion_time(const double* progress, int T, double dt, double v_end, double goal) noexcept {
  if (goal <= 0.0) return 0.0;
  for (int t = 1; t < T; ++t) {
    const double p0 = progress[t - 1], p1 = progress[t];
    if (p1 >= goal) return (t - 1) * dt + dt * (goal - p0) / std::max(p1 - p0, 1e-12);
  }
  const double rest = goal - progress[T - 1];
  return (T - 1) * dt + rest / std::max(v_end, 0.5);
}

namespace {

// One perspective's zone terms at one step: the contact scale mu of the two zones (shapes A, B;
// r_sum the sum of their larger semi-axes) folded into proximity = max phi(mu) and overlap +=
// wt psi(mu). kCull: mu only where the zones' circles (scaled by mu_cut) meet, and only if below
// mu_cut; otherwise always, and the smallest mu is kept.
template <bool kCull>
inline void zone_step(double dx, double dy, double d2, const EllipseShape& A, const EllipseShape& B, double r_sum,
                      double mu_cut, double wt, double* prox, double* overlap, double* min_scale,
                      long long* evaluated) noexcept {
  double mu;
  if constexpr (kCull) {
    if (!(d2 < mu_cut * mu_cut * r_sum * r_sum)) return;
    if (evaluated != nullptr) ++*evaluated;
    mu = contact_scale_if_below(dx, dy, A, B, mu_cut);
  } else {
    mu = contact_scale(dx, dy, A, B);
    *min_scale = std::min(*min_scale, mu);
  }
  *prox = std::max(*prox, proximity_term(mu, mu_cut));
  *overlap += wt * overlap_term(mu);
}

// The pair kernel: agents a (i) and b (j) on strategies ki, kj, each from its game (the same game,
// or two games of one horizon and one set of perspective groups: a composite game), step by step, the footprints' separating
// axis gap (the shared constraint) and each perspective's zone terms. kCull (the hot path):
// windows whose boxes are apart are skipped, the footprint test only runs where the footprints'
// circles meet, mu only where it can be below mu_cut, and the first collision ends the pair
// (false). Without kCull every step is evaluated (min_separation, min_scale reported). kCount
// counts what the broad phase let through. One loop for both, so the two cannot drift apart.
template <bool kCull, bool kCount>
bool pair_kernel(const AgentRef& a, const AgentRef& b, int ki, int kj, PairTerms* out,
                 BroadPhaseCounts* counts) noexcept {
  const GameModel& m = *a.model;  // the horizon, windows and perspective groups (b's are the same)
  const int i = a.agent, j = b.agent;
  a.data->sample_row(i, ki);
  b.data->sample_row(j, kj);
  const detail::TrajectoryBank& A = a.data->bank(i);
  const detail::TrajectoryBank& B = b.data->bank(j);
  const int T = m.num_steps(), W = m.num_windows(), KW = GameModel::kWindow;
  const int gi = m.group(i), gj = b.model->group(j);
  const bool same = gi == gj;
  const double mci = m.group_zone(gi).mu_cut, mcj = m.group_zone(gj).mu_cut;
  const double dt = m.dt();
  const Vehicle& vi = m.agent(i).vehicle;
  const Vehicle& vj = b.model->agent(j).vehicle;
  const double hli = 0.5 * vi.length, hwi = 0.5 * vi.width, hlj = 0.5 * vj.length, hwj = 0.5 * vj.width;
  const double rfp = vi.half_diagonal() + vj.half_diagonal(), rfp2 = rfp * rfp;
  const std::size_t ai = static_cast<std::size_t>(ki) * T, bj = static_cast<std::size_t>(kj) * T;
  const std::size_t gai = (static_cast<std::size_t>(gi) * A.strategies + ki) * T;
  const std::size_t gbi = (static_cast<std::size_t>(gi) * B.strategies + kj) * T;
  const std::size_t gaj = (static_cast<std::size_t>(gj) * A.strategies + ki) * T;
  const std::size_t gbj = (static_cast<std::size_t>(gj) * B.strategies + kj) * T;
  const double* wa = &A.window_box[static_cast<std::size_t>(ki) * W * 4];
  const double* wb = &B.window_box[static_cast<std::size_t>(kj) * W * 4];
  long long* ellipse_count = kCount ? &counts->ellipse_steps : nullptr;
  double prox_i = 0.0, ov_i = 0.0, prox_j = 0.0, ov_j = 0.0, min_sep = 1e9, min_scale = 1e9, unused = 1e9;
  bool feasible = true;
  for (int w = 0; w < W; ++w) {
    const int t_end = std::min(T, (w + 1) * KW);
    if constexpr (kCount) counts->steps += t_end - w * KW;
    if constexpr (kCull) {
      const double *p = wa + 4 * w, *q = wb + 4 * w;
      if (p[1] < q[0] || q[1] < p[0] || p[3] < q[2] || q[3] < p[2]) continue;
    }
    if constexpr (kCount) counts->window_steps += t_end - w * KW;
    for (int t = w * KW; t < t_end; ++t) {
      const double dx = B.x[bj + t] - A.x[ai + t], dy = B.y[bj + t] - A.y[ai + t];
      const double d2 = dx * dx + dy * dy;
      if (!kCull || d2 < rfp2) {
        if constexpr (kCount) ++counts->box_tests;
        const double sep = box_separation(A.x[ai + t], A.y[ai + t], A.c[ai + t], A.s[ai + t], hli, hwi, B.x[bj + t],
                                          B.y[bj + t], B.c[bj + t], B.s[bj + t], hlj, hwj);
        if (kCull && sep < 0.0) return false;
        min_sep = std::min(min_sep, sep);
        if (sep < 0.0) feasible = false;
      }
      const double wt = (t == 0 || t == T - 1) ? 0.5 * dt : dt;
      zone_step<kCull>(dx, dy, d2, A.shape[gai + t], B.shape[gbi + t], A.radius[gai + t] + B.radius[gbi + t], mci, wt,
                       &prox_i, &ov_i, &min_scale, ellipse_count);
      if (!same)  // agent j sizes the zones its own way (min_scale is agent i's)
        zone_step<kCull>(dx, dy, d2, A.shape[gaj + t], B.shape[gbj + t], A.radius[gaj + t] + B.radius[gbj + t], mcj,
                         wt, &prox_j, &ov_j, &unused, nullptr);
    }
  }
  if (same) {  // one zone for both: the same terms
    prox_j = prox_i;
    ov_j = ov_i;
  }
  *out = PairTerms{feasible, prox_i, ov_i, prox_j, ov_j, min_sep, min_scale};
  return feasible;
}

template <bool kCount>
bool weighted_pair_costs(const AgentRef& a, const AgentRef& b, int ki, int kj, double* cost_i, double* cost_j,
                         BroadPhaseCounts* counts) noexcept {
  PairTerms pt;
  if (!pair_kernel<true, kCount>(a, b, ki, kj, &pt, counts)) return false;
  const CostWeights& wi = a.model->agent(a.agent).weights;
  const CostWeights& wj = b.model->agent(b.agent).weights;
  *cost_i = wi.proximity * pt.proximity_i + wi.overlap * pt.overlap_i;
  *cost_j = wj.proximity * pt.proximity_j + wj.overlap * pt.overlap_j;
  return true;
}

}  // namespace

bool pair_costs(const GameModel& m, const GameData& data, int i, int j, int ki, int kj, double* cost_i,
                double* cost_j) noexcept {
  return weighted_pair_costs<false>(AgentRef{&m, &data, i}, AgentRef{&m, &data, j}, ki, kj, cost_i, cost_j, nullptr);
}

bool pair_costs(const AgentRef& a, const AgentRef& b, int ka, int kb, double* cost_a, double* cost_b) noexcept {
  return weighted_pair_costs<false>(a, b, ka, kb, cost_a, cost_b, nullptr);
}

bool pair_costs_counted(const GameModel& m, const GameData& data, int i, int j, int ki, int kj, double* cost_i,
                        double* cost_j, BroadPhaseCounts* counts) noexcept {
  return weighted_pair_costs<true>(AgentRef{&m, &data, i}, AgentRef{&m, &data, j}, ki, kj, cost_i, cost_j, counts);
}

PairTerms pair_terms(const GameModel& m, const GameData& data, int i, int j, int ki, int kj) noexcept {
  PairTerms out;
  pair_kernel<false, false>(AgentRef{&m, &data, i}, AgentRef{&m, &data, j}, ki, kj, &out, nullptr);
  return out;
}

PairTerms pair_terms(const AgentRef& a, const AgentRef& b, int ka, int kb) noexcept {
  PairTerms out;
  pair_kernel<false, false>(a, b, ka, kb, &out, nullptr);
  return out;
}

}  // namespace gnep
