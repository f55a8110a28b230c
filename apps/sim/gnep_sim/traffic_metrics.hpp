// What a run measures across all cars beyond Ego's own figures: deadlocks (standstills of every
// car not yet done) and the gnep planner's order flips (summary.hpp defines both).
#pragma once

#include "gnep_sim/plan.hpp"

#include <array>
#include <cstdint>

namespace gnep_sim {

// Deadlocks: fed every integration step.
class StandstillMeter {
 public:
  explicit StandstillMeter(double stop_speed) : stop_speed_(stop_speed) {}
  // pending: cars that have not completed; moving: of which some drives above the stop speed.
  void step(double dt, int pending, bool moving) noexcept;
  int deadlocks() const noexcept { return deadlocks_; }
  double longest_s() const noexcept { return longest_; }
  double stop_speed() const noexcept { return stop_speed_; }

 private:
  double stop_speed_;
  double still_ = 0.0, longest_ = 0.0;  // [s]
  int deadlocks_ = 0;
  bool counted_ = false;
};

// Order flips: fed every planning cycle with the planner's played road users.
class OrderFlipCounter {
 public:
  void cycle(const PlanResult& r) noexcept;
  int flips() const noexcept { return flips_; }

 private:
  static constexpr int kIds = 64;  // object ids tracked (the sim's are agent indices)
  std::array<std::int8_t, kIds> last_{};  // 0: never played, 1: ego first, -1: road user first
  int flips_ = 0;
};

}  // namespace gnep_sim
