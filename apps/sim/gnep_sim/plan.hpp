// What a planner hands to Ego's controller: a time-sampled trajectory on Ego's route, and the
// controller that tracks it with the kinematic car (speed by feed-forward + feedback, path by the
// offset-tracking law). Also the planner interface every planner implements.
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/frenet.hpp"
#include "gnep_sim/human_driver.hpp"
#include "gnep_sim/kinematic_car.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gnep_sim {

struct Plan {
  // Ego's planned samples from the planning instant: time [s], pose, speed, acceleration, and
  // arc length / offset on Ego's reference path [m].
  std::vector<double> t, x, y, yaw, v, a, s, d;
  // The planner's prediction of Opp (gnep only; empty otherwise).
  std::vector<double> opp_x, opp_y, opp_yaw, opp_v;
  int size() const noexcept { return static_cast<int>(t.size()); }
  void clear() noexcept;
};

// Sets Ego's samples of `plan` from a world-frame trajectory: points with t, x, y, yaw, v, a and
// driven distance s (gnep::TrajectoryPoint, or the LCM message's point), each point's arc length
// and offset on `path` from a local projection near the previous one, starting near s0 [m]; arc
// length never decreases.
template <class Point>
void set_ego_samples(const Point* points, int n, const gnep::ReferencePath& path, double s0, Plan* plan) {
  double s = s0;
  for (int q = 0; q < n; ++q) {
    const Point& p = points[q];
    if (q > 0) s += p.s - points[q - 1].s;  // a guess, refined by the projection
    const Frenet f = project_local(path, p.x, p.y, p.yaw, s);
    s = std::max(f.s, q > 0 ? plan->s.back() : f.s);
    plan->t.push_back(p.t);
    plan->x.push_back(p.x);
    plan->y.push_back(p.y);
    plan->yaw.push_back(p.yaw);
    plan->v.push_back(p.v);
    plan->a.push_back(p.a);
    plan->s.push_back(s);
    plan->d.push_back(f.d);
  }
}

// Everything a planner may look at in one cycle (the other cars as the sensors see them, now).
struct PlannerInput {
  double time = 0.0;  // [s]
  CarState ego;
  Frenet ego_f;       // on Ego's reference path
  int num_others = 0;  // agents 1..num_others: others[j] is agent j + 1 (others[0]: Opp)
  std::array<CarState, kMaxOtherCars> others{};
  std::array<Frenet, kMaxOtherCars> others_f{};  // each on its own reference path
};

// A road user the gnep planner played this cycle and the order of passage it chose against it.
struct PlayedOrder {
  std::int64_t id = -1;   // its object id: its agent index
  int order = 0;          // gnep::PlayedRoadUser::order: 1 the ego first, -1 the road user first, 0 undecided
};

struct PlanResult {
  std::string status = "rule";  // solver status, or the rule's decision ("go", "yield", ...)
  double solver_ms = 0.0;       // planning time of this cycle [ms]
  double j_exact = 0.0;         // exact equilibrium residual (gnep), 0 otherwise
  std::int64_t evaluations = 0;
  int ego_strategy = -1, opp_strategy = -1;
  int drivable = -1;            // the library plan handed over passed (1) / failed (0) check_drivable; -1: none
  int num_players = 0;          // road users played in the game (gnep only; rules: 0)
  std::array<PlayedOrder, kMaxOtherCars> players{};
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual const char* name() const noexcept = 0;
  // Fills `plan` (its vectors are reused) for this cycle.
  virtual PlanResult plan(const PlannerInput& in, Plan* plan) = 0;
};

// Linear interpolation of ys over increasing xs at q, clamped at both ends.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double q) noexcept;

// Tracks a Plan with Ego's kinematic car.
class PlanFollower {
 public:
  explicit PlanFollower(const gnep::ReferencePath& path, double preview = 0.8) : path_(&path), preview_(preview) {}
  // Command at tau [s] after the plan's start, from Ego's map-matched pose and speed.
  DriverCommand command(const Plan& plan, double tau, const Frenet& at, double v) const noexcept;

 private:
  const gnep::ReferencePath* path_;
  double preview_;  // speed preview time [s]
};

// A plan that follows the lane centre of `path` under an acceleration law a(s, v, t): integrated
// forward from (s0, v0) for `steps` samples of dt. Used by the rule-based planners.
template <class Law>
void speed_plan(const gnep::ReferencePath& path, double s0, double v0, int steps, double dt, Law law, Plan* out);

}  // namespace gnep_sim

#include "gnep_sim/plan_inl.hpp"
