#include "gnep_sim/traffic.hpp"

#include "gnep_sim/setup_cache.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gnep_sim {

Traffic make_traffic(const SimScenario& sc) {
  Traffic w;
  w.model = cached_model(sc.game);
  w.inter = &w.model->intersection();
  const int n = sc.cars();
  for (int i = 0; i < n; ++i) {
    auto p = w.inter->reference_path(sc.game.agents[static_cast<std::size_t>(i)].route);
    if (!p) throw std::runtime_error("scenario " + sc.name + ": bad route of agent " + std::to_string(i));
    w.paths.push_back(std::move(p.value()));
  }
  ConflictIntervals none;
  none.self_enter = none.self_exit = none.other_enter = none.other_exit = none.self_point = none.other_point = 1e9;
  none.self_stop = none.other_stop = 1e9;
  w.zone.assign(static_cast<std::size_t>(n), std::vector<ConflictIntervals>(static_cast<std::size_t>(n), none));
  w.lane.assign(static_cast<std::size_t>(n), std::vector<SharedLane>(static_cast<std::size_t>(n)));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const gnep::AgentSpec& ai = sc.game.agents[static_cast<std::size_t>(i)];
      const gnep::AgentSpec& aj = sc.game.agents[static_cast<std::size_t>(j)];
      const gnep::ReferencePath& pi = w.paths[static_cast<std::size_t>(i)];
      const gnep::ReferencePath& pj = w.paths[static_cast<std::size_t>(j)];
      const bool same_in = ai.route.from_arm == aj.route.from_arm;
      const bool same_out = w.inter->exit_arm(ai.route) == w.inter->exit_arm(aj.route);
      if (same_in) {
        // Both arc lengths count from the same arm's end: they agree up to where the paths part.
        const double until = same_out ? std::min(pi.length(), pj.length()) : std::min(pi.turn_begin_s, pj.turn_begin_s);
        w.lane[i][j] = w.lane[j][i] = SharedLane{true, 0.0, 0.0, until};
        continue;
      }
      ConflictIntervals z = conflict_intervals(*w.inter, pi, ai.vehicle, pj, aj.vehicle);
      if (same_out) {
        // A merge: the zone ends with the turns; then both arc lengths count to the same arm's end.
        z.self_exit = std::max(z.self_enter, std::min(z.self_exit, pi.turn_end_s));
        z.other_exit = std::max(z.other_enter, std::min(z.other_exit, pj.turn_end_s));
        w.lane[i][j] = SharedLane{true, pi.length() - pj.length(), pi.turn_end_s, pi.length()};
        w.lane[j][i] = SharedLane{true, pj.length() - pi.length(), pj.turn_end_s, pj.length()};
      }
      w.zone[i][j] = z;
      w.zone[j][i] = swapped(z);
    }
  return w;
}

std::vector<OtherCar> Traffic::others_of(int i, const SimScenario& sc) const {
  std::vector<OtherCar> out;
  for (int j = 0; j < cars(); ++j) {
    if (j == i) continue;
    OtherCar o{sc.game.agents[static_cast<std::size_t>(j)].vehicle, zone[i][j], lane[i][j], j != 0 && from_right(i, j)};
    const std::size_t ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    o.merge_watch = i != 0 && j != 0 && has_conflict(zone[ui][uj]) && lane[ui][uj].shared;
    if (o.merge_watch) o.merge_first = merge_first(i, j, sc);
    out.push_back(o);
  }
  return out;
}

bool Traffic::merge_first(int i, int j, const SimScenario& sc) const noexcept {
  if (from_right(i, j)) return true;
  if (from_right(j, i)) return false;
  // Opposite arms (a left and a right turn into one exit): the right turn first; else the lower index.
  const gnep::Manoeuvre mi = sc.game.agents[static_cast<std::size_t>(i)].route.manoeuvre;
  const gnep::Manoeuvre mj = sc.game.agents[static_cast<std::size_t>(j)].route.manoeuvre;
  if (mi != mj) return static_cast<int>(mj) > static_cast<int>(mi);
  return j < i;
}

bool Traffic::from_right(int i, int j) const noexcept {
  constexpr double kPi = 3.14159265358979323846;
  double diff = paths[static_cast<std::size_t>(j)].at(0.0).yaw - paths[static_cast<std::size_t>(i)].at(0.0).yaw;
  diff = std::remainder(diff, 2.0 * kPi);
  return std::fabs(diff - 0.5 * kPi) < 0.25 * kPi;
}

}  // namespace gnep_sim
