#include "gnep_sim/traffic_metrics.hpp"

#include "gnep_sim/summary.hpp"

#include <algorithm>

namespace gnep_sim {

void StandstillMeter::step(double dt, int pending, bool moving) noexcept {
  if (pending == 0 || moving) {
    still_ = 0.0;
    counted_ = false;
    return;
  }
  still_ += dt;
  longest_ = std::max(longest_, still_);
  if (!counted_ && still_ > kDeadlockTime + 1e-9) {
    ++deadlocks_;
    counted_ = true;
  }
}

void OrderFlipCounter::cycle(const PlanResult& r) noexcept {
  for (int p = 0; p < r.num_players; ++p) {
    const PlayedOrder& o = r.players[static_cast<std::size_t>(p)];
    if (o.id < 0 || o.id >= kIds || o.order == 0) continue;  // an undecided cycle changes no order
    std::int8_t& last = last_[static_cast<std::size_t>(o.id)];
    const auto now = static_cast<std::int8_t>(o.order);
    flips_ += last != 0 && last != now ? 1 : 0;
    last = now;
  }
}

}  // namespace gnep_sim
