#include "gnep/model/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gnep {

const char* to_string(SpeedShape s) noexcept { return s == SpeedShape::kQuintic ? "quintic" : "quartic"; }

int GridSpec::size() const noexcept {
  if (!explicit_strategies.empty()) return static_cast<int>(explicit_strategies.size());
  return static_cast<int>(path_amplitudes.size() * target_speeds.size() * reach_times.size());
}

namespace {
std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1);
  return v;
}
int largest_divisor_at_most(int n, int cap) {
  for (int d = std::min(n, cap); d >= 1; --d)
    if (n % d == 0) return d;
  return 1;
}
}  // namespace

GridSpec GridSpec::with_size(int n, double max_offset, double v_lo, double v_hi, double t_lo, double t_hi,
                             int max_paths) {
  GridSpec g;
  if (n < 1) {
    g.path_amplitudes.clear();
    return g;
  }
  const int np = largest_divisor_at_most(n, max_paths);
  const int rest = n / np;
  // Split the speed axis from the time axis: times get the largest divisor up to 4.
  const int nt = largest_divisor_at_most(rest, rest >= 12 ? 4 : (rest >= 4 ? 2 : 1));
  const int nv = rest / nt;
  g.path_amplitudes = np == 1 ? std::vector<double>{0.0} : linspace(-max_offset, max_offset, np);
  g.target_speeds = linspace(v_lo, v_hi, nv);
  g.reach_times = linspace(t_lo, t_hi, nt);
  return g;
}

Expected<StrategyGrid> StrategyGrid::build(const GridSpec& spec, int max_strategies, const std::string& field) {
  StrategyGrid g;
  const int n = spec.size();
  if (n < 1) return make_error(Errc::kEmptyGrid, field + ": the strategy grid is empty");
  if (n > max_strategies)
    return make_error(Errc::kCapacityExceeded, field + ": " + std::to_string(n) + " strategies exceed the capacity of " +
                                                   std::to_string(max_strategies));
  auto check_speed = [&](const SpeedParams& s, const std::string& f) -> Error {
    if (!all_finite(s.v_target, s.t_reach)) return make_error(Errc::kNonFinite, f + ": must be finite");
    if (s.v_target < 0.0 || s.v_target > 70.0) return make_error(Errc::kOutOfRange, f + ".v_target: must be in [0, 70] m/s");
    if (s.t_reach <= 0.05 || s.t_reach > 60.0) return make_error(Errc::kOutOfRange, f + ".t_reach: must be in (0.05, 60] s");
    return {};
  };
  auto check_path = [&](const PathParams& p, const std::string& f) -> Error {
    for (double d : p.offsets) {
      if (!std::isfinite(d)) return make_error(Errc::kNonFinite, f + ".offsets: must be finite");
      if (std::fabs(d) > 5.0) return make_error(Errc::kOutOfRange, f + ".offsets: must be within +-5 m");
    }
    return {};
  };
  if (!spec.explicit_strategies.empty()) {
    for (int k = 0; k < n; ++k) {
      const Strategy& s = spec.explicit_strategies[k];
      const std::string f = field + ".strategies[" + std::to_string(k) + "]";
      if (Error e = check_path(s.path, f + ".path"); e.code != Errc::kOk) return e;
      if (Error e = check_speed(s.speed, f + ".speed"); e.code != Errc::kOk) return e;
      // Reuse a path already seen (exact match) so that paths are sampled once.
      int pi = -1;
      for (std::size_t q = 0; q < g.paths.size(); ++q)
        if (g.paths[q].offsets == s.path.offsets) pi = static_cast<int>(q);
      if (pi < 0) {
        pi = static_cast<int>(g.paths.size());
        g.paths.push_back(s.path);
      }
      int si = -1;
      for (std::size_t q = 0; q < g.speeds.size(); ++q)
        if (g.speeds[q].v_target == s.speed.v_target && g.speeds[q].t_reach == s.speed.t_reach &&
            g.speeds[q].shape == s.speed.shape)
          si = static_cast<int>(q);
      if (si < 0) {
        si = static_cast<int>(g.speeds.size());
        g.speeds.push_back(s.speed);
      }
      g.strategies.push_back(s);
      g.path_index.push_back(pi);
      g.speed_index.push_back(si);
    }
    g.num_axes = 1;
    g.axis_size = {n, 1, 1};
    g.axis_stride = {1, 1, 1};
    return g;
  }
  for (double a : spec.path_amplitudes)
    if (!std::isfinite(a) || std::fabs(a) > 5.0) return make_error(Errc::kOutOfRange, field + ".path_amplitudes: must be finite, within +-5 m");
  for (double s : spec.path_shape)
    if (!std::isfinite(s) || std::fabs(s) > 2.0) return make_error(Errc::kOutOfRange, field + ".path_shape: must be finite, within +-2");
  const int na = static_cast<int>(spec.path_amplitudes.size());
  const int nv = static_cast<int>(spec.target_speeds.size());
  const int nt = static_cast<int>(spec.reach_times.size());
  for (int ia = 0; ia < na; ++ia) {
    PathParams p;
    for (int q = 0; q < kPathKnots; ++q) p.offsets[q] = spec.path_amplitudes[ia] * spec.path_shape[q];
    g.paths.push_back(p);
  }
  for (int iv = 0; iv < nv; ++iv)
    for (int it = 0; it < nt; ++it) {
      const SpeedParams sp{spec.target_speeds[iv], spec.reach_times[it], spec.speed_shape};
      if (Error e = check_speed(sp, field + ".grid"); e.code != Errc::kOk) return e;
      g.speeds.push_back(sp);
    }
  for (int ia = 0; ia < na; ++ia)
    for (int iv = 0; iv < nv; ++iv)
      for (int it = 0; it < nt; ++it) {
        g.strategies.push_back(Strategy{g.paths[ia], g.speeds[iv * nt + it]});
        g.path_index.push_back(ia);
        g.speed_index.push_back(iv * nt + it);
      }
  g.axis_size = {na, nv, nt};
  g.axis_stride = {nv * nt, nt, 1};
  g.num_axes = 3;
  return g;
}

int StrategyGrid::nearest(const Strategy& s) const noexcept {
  int best = 0;
  double best_d = 1e300;
  for (int k = 0; k < size(); ++k) {
    const Strategy& c = strategies[k];
    double d = 0.0;
    for (int q = 0; q < kPathKnots; ++q) {
      const double e = (c.path.offsets[q] - s.path.offsets[q]) / 0.3;
      d += e * e;
    }
    const double ev = c.speed.v_target - s.speed.v_target, et = c.speed.t_reach - s.speed.t_reach;
    d += ev * ev + et * et;
    if (d < best_d) { best_d = d; best = k; }
  }
  return best;
}

std::string StrategyGrid::label(int k) const {
  const Strategy& s = strategies[k];
  char buf[96];
  std::snprintf(buf, sizeof buf, "d=%+.2f/%+.2f/%+.2f v=%.2f T=%.2f", s.path.offsets[0], s.path.offsets[1],
                s.path.offsets[2], s.speed.v_target, s.speed.t_reach);
  return buf;
}

}  // namespace gnep
