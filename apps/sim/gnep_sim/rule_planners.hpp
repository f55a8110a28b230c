// The rule-based baselines a reviewer asks for. All drive the lane centre at a nominal speed
// (cruise, slowed for the turn to a comfortable lateral acceleration); they differ at the zone:
//   constant-speed  keeps the nominal speed and ignores Opp;
//   always-yield    stops before the conflict zone until it is clear (Opp has left it, or is
//                   stopped outside it, or is more than yield_horizon away);
//   gap-acceptance  goes when the time-to-conflict margin to Opp (constant-speed prediction)
//                   exceeds `gap`, in front of Opp or behind it, and stops at the line otherwise.
// Both yielding rules commit once Ego's front is in the zone or it can no longer stop.
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/plan.hpp"

#include <gnep/geometry/reference_path.hpp>
#include <gnep/model/vehicle.hpp>

namespace gnep_sim {

enum class RuleKind { kConstantSpeed, kAlwaysYield, kGapAcceptance };

struct RuleParams {
  double cruise_speed = 0.0;        // [m/s]; 0: Ego's initial speed
  double lat_accel_comfort = 2.0;   // [m/s^2] in the turn
  double accel = 1.5, decel = 2.0;  // comfortable [m/s^2]
  double max_decel = 4.0;           // hardest planned braking [m/s^2]
  double speed_gain = 0.8;          // [1/s]
  double gap = 2.0;                 // accepted time margin (gap-acceptance) [s]
  double yield_horizon = 8.0;       // Opp farther than this in time counts as clear (always-yield) [s]
  int steps = 81;                   // plan samples
  double dt = 0.1;                  // plan step [s]
};

class RulePlanner final : public Planner {
 public:
  RulePlanner(RuleKind kind, const RuleParams& p, const gnep::ReferencePath& ego_path, const gnep::Vehicle& ego,
              const gnep::Vehicle& opp, const ConflictIntervals& zone);
  const char* name() const noexcept override;
  PlanResult plan(const PlannerInput& in, Plan* plan) override;

 private:
  double nominal_speed(double s) const noexcept;
  double go_accel(double s, double v) const noexcept;
  double stop_accel(double s, double v) const noexcept;
  bool opp_clear(const PlannerInput& in) const noexcept;
  bool gap_ok(const PlannerInput& in, const Plan& go) const noexcept;

  RuleKind kind_;
  RuleParams p_;
  const gnep::ReferencePath* path_;
  gnep::Vehicle ego_, opp_;
  ConflictIntervals zone_;
  bool committed_ = false, going_ = false;
};

const char* to_string(RuleKind k) noexcept;

}  // namespace gnep_sim
