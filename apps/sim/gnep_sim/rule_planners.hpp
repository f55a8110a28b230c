// The rule-based baselines a reviewer asks for. All drive the lane centre at a nominal speed
// (cruise, slowed for the turn to a comfortable lateral acceleration); they differ at the zones
// where Ego's path crosses another car's:
//   constant-speed     keeps the nominal speed and ignores every other car;
//   always-yield       stops before a zone until it is clear of its car (the car has left it, or
//                      is stopped outside it, or is more than yield_horizon away), for every car;
//   gap-acceptance     goes when the time-to-conflict margin to every crossing car (constant-speed
//                      prediction) exceeds `gap`, in front of it or behind it, or it is clear;
//                      stops at the nearest line of a zone where it is not otherwise;
//   right-before-left  always-yield against a car arriving from the arm on Ego's right,
//                      gap-acceptance against the others.
// The yielding rules commit to a zone once Ego's front is in it or it can no longer stop before
// its line, and never stop inside a zone Ego occupies. With one other car: as before N cars.
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/plan.hpp"

#include <gnep/geometry/reference_path.hpp>
#include <gnep/model/vehicle.hpp>

#include <array>
#include <vector>

namespace gnep_sim {

enum class RuleKind { kConstantSpeed, kAlwaysYield, kGapAcceptance, kRightBeforeLeft };

// Another car as a rule sees it (agent j + 1 is PlannerInput::others[j]).
struct RuleOther {
  gnep::Vehicle vehicle;
  ConflictIntervals zone;  // Ego's view (self = Ego's path); none: has_conflict false
  bool from_right = false; // arrives from the arm on Ego's right
};

struct RuleParams {
  double cruise_speed = 0.0;        // [m/s]; 0: Ego's initial speed
  double lat_accel_comfort = 2.0;   // [m/s^2] in the turn
  double accel = 1.5, decel = 2.0;  // comfortable [m/s^2]
  double max_decel = 4.0;           // hardest planned braking [m/s^2]
  double speed_gain = 0.8;          // [1/s]
  double gap = 2.0;                 // accepted time margin (gap-acceptance) [s]
  double yield_horizon = 8.0;       // a car farther than this in time counts as clear (yielding) [s]
  int steps = 81;                   // plan samples
  double dt = 0.1;                  // plan step [s]
};

class RulePlanner final : public Planner {
 public:
  // others[j]: agent j + 1 (at most kMaxOtherCars).
  RulePlanner(RuleKind kind, const RuleParams& p, const gnep::ReferencePath& ego_path, const gnep::Vehicle& ego,
              std::vector<RuleOther> others);
  const char* name() const noexcept override;
  PlanResult plan(const PlannerInput& in, Plan* plan) override;

 private:
  double nominal_speed(double s) const noexcept;
  double go_accel(double s, double v) const noexcept;
  double stop_accel(double s, double v, double line) const noexcept;
  bool clear_of(const PlannerInput& in, int j) const noexcept;
  bool gap_ok(const PlannerInput& in, int j, const Plan& go) const noexcept;
  bool accepts_gap(int j) const noexcept;

  RuleKind kind_;
  RuleParams p_;
  const gnep::ReferencePath* path_;
  gnep::Vehicle ego_;
  std::vector<RuleOther> others_;
  std::array<bool, kMaxOtherCars> committed_{};  // per other car
  bool going_ = false;
};

const char* to_string(RuleKind k) noexcept;

}  // namespace gnep_sim
