#include "planner.hpp"

#include <gnep/model/scenarios.hpp>
#include <gnep/planner/drivability.hpp>
#include <gnep_lcm/planner_status_t.hpp>
#include <gnep_lcm/trajectory_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace gnep::lcmd {

using Status = gnep_lcm::planner_status_t;
using Traj = gnep_lcm::trajectory_t;

namespace {

template <class... Args>
void say(PlanOutcome& out, const char* fmt, Args... args) noexcept {
  std::snprintf(out.message.data(), out.message.size(), fmt, args...);
}

template <class... Args>
void say_more(PlanOutcome& out, const char* fmt, Args... args) noexcept {  // appends, truncating at the end
  const std::size_t used = std::strlen(out.message.data());
  if (used + 1 < out.message.size()) std::snprintf(out.message.data() + used, out.message.size() - used, fmt, args...);
}

void copy(const PlannedTrajectory& from, std::int8_t type, std::int64_t id, const InputSnapshot& in,
          PlanTrajectory& to) noexcept {
  to.num_points = from.num_points;
  for (int q = 0; q < from.num_points; ++q) to.points[static_cast<std::size_t>(q)] = from.points[static_cast<std::size_t>(q)];
  to.type = type;
  to.object_id = id;
  to.source_utime = in.utime;
  to.source_seq = in.seq;
}

std::int16_t code_of(const gnep::PlanResult& r) noexcept {
  switch (r.status) {
    case PlanStatus::kEquilibrium:
    case PlanStatus::kChecked:
      return r.solve_status == SolveStatus::kCertified     ? Status::OK
             : r.solve_status == SolveStatus::kApproximate ? Status::OK_APPROXIMATE
                                                           : Status::DEADLINE_MISSED;
    case PlanStatus::kEgoAlone: return Status::OK_EGO_ALONE;
    case PlanStatus::kStopSign: return Status::OK_STOP_SIGN;
    case PlanStatus::kGiveWay: return Status::OK_GIVE_WAY;
    case PlanStatus::kYield: return Status::OK_YIELD;
    case PlanStatus::kEvade: return Status::OK_APPROXIMATE;
    default: break;
  }
  if (r.reason == PlanReason::kEgoOffRoute) return Status::ERR_EGO_OFF_MAP;
  if (r.reason == PlanReason::kDeadline) return Status::DEADLINE_MISSED;
  return Status::ERR_PLANNER;
}

}  // namespace

bool planner_spec(const PlannerOptions& o, PlannerSpec* spec, std::string* error) {
  if (o.ego_strategies < 1 || o.ego_strategies > 1024 || o.opp_strategies < 1 || o.opp_strategies > 1024) {
    *error = "strategies: grid sizes must be in 1..1024";
    return false;
  }
  // The paper's cars on the configured map and route, as gnep-sim validates them.
  ScenarioSpec sc = paper_scenario(PaperCase::kSimultaneousCrossing, o.ego_strategies, o.opp_strategies);
  sc.intersection = o.map;
  sc.horizon = o.horizon;
  sc.agents[0].route = o.ego_route;
  sc.agents[0].weights.time = kValidatedEgoTimeWeight;  // as gnep-sim's validated Ego
  sc.agents[0].grid = planner_grid(o.ego_strategies);
  sc.agents[1].grid = planner_grid(o.opp_strategies);
  sc.agents[0].vehicle = o.ego_vehicle;  // the configured car's limits (--wheelbase, --*-max)
  PlannerSpec& s = *spec;
  s = planner_spec(sc).value();  // two agents: always a spec
  s.match = o.match;
  s.fallback = o.fallback;
  SolverKind kind;
  if (!parse_solver_kind(o.solver.c_str(), &kind)) {
    *error = "unknown solver '" + o.solver + "' (pso, pso-paper, ibr, exhaustive)";
    return false;
  }
  s.solver = SolverOptions::of(kind);
  s.solver.threads = o.solver_threads;
  s.max_objects = kMaxObjectsHard;
  if (o.max_players < 2 || o.max_players > kMaxPlayers) {
    *error = "max-players: must be in 2.." + std::to_string(kMaxPlayers);
    return false;
  }
  s.max_players = o.max_players;
  return true;
}

std::unique_ptr<Planner> Planner::create(const PlannerOptions& options, std::string* error) {
  PlannerSpec spec;
  std::string why;
  if (!planner_spec(options, &spec, &why)) {
    if (error != nullptr) *error = why;
    return nullptr;
  }
  return create(spec, options.solver, error, gnep::drive_seed(gnep::DriveSeeding::kCar));  // the car's seeding
}

std::unique_ptr<Planner> Planner::create(const PlannerSpec& spec, const std::string& solver_name, std::string* error,
                                         std::uint64_t seed) {
  auto fail = [&](const std::string& why) -> std::unique_ptr<Planner> {
    if (error != nullptr) *error = why;
    return nullptr;
  };
  if (spec.max_objects > kMaxObjectsHard) return fail("max_objects: at most " + std::to_string(kMaxObjectsHard));
  std::unique_ptr<Planner> p(new Planner());
  Expected<PlannerModel> model = PlannerModel::create(spec);
  if (!model) return fail("planner: " + model.error().message);
  p->model_ = std::make_unique<PlannerModel>(std::move(model.value()));
  Expected<PlannerWorkspace> ws = p->model_->create_workspace(seed);
  if (!ws) return fail("planner: " + ws.error().message);
  p->workspace_ = std::move(ws.value());
  p->result_ = p->model_->create_result();
  p->solver_name_ = solver_name;
  return p;
}

void Planner::plan(const InputSnapshot& in, MonoClock::time_point deadline, PlanOutcome& out) noexcept {
  const int n = std::clamp(in.num_objects, 0, kMaxObjectsHard);
  for (int i = 0; i < n; ++i) {
    const TrackedObject& o = in.objects[static_cast<std::size_t>(i)];
    objects_[static_cast<std::size_t>(i)] = WorldObject{o.id, o.x, o.y, o.yaw, o.v, o.a, Intent::kUnknown};
  }
  // The list's time [s] from the first list of this drive (a gap longer than the planner's memory,
  // or the time going back, starts a new drive, as the library's memory does): differences of
  // whole microseconds, so the last plan ages exactly as in gnep-sim (whose runs start at t = 0),
  // not in seconds since 1970 (a double there resolves 0.24 us).
  const std::int64_t gap_us = in.utime - last_utime_;
  if (!have_epoch_ || gap_us < 0 || static_cast<double>(gap_us) * 1e-6 > memory_horizon(model_->spec())) epoch_utime_ = in.utime;
  have_epoch_ = true;
  last_utime_ = in.utime;
  WorldSnapshot snap;
  snap.time = static_cast<double>(in.utime - epoch_utime_) * 1e-6;
  snap.ego = EgoPose{in.has_ego, in.ego.x, in.ego.y, in.ego.yaw, in.ego.v, in.ego.a};
  snap.objects = objects_.data();
  snap.num_objects = n;
  gnep::plan(*model_, workspace_, snap, deadline, &result_);
  publish(result_, in, out);
}

void Planner::publish(const gnep::PlanResult& r, const InputSnapshot& in, PlanOutcome& out) const noexcept {
  out.has_ego_plan = out.has_prediction = false;
  out.num_predictions = 0;
  out.message[0] = '\0';
  out.code = code_of(r);
  out.solve_ms = r.time_ms;
  out.j_exact = r.j_exact;
  out.evaluations = r.evaluations;
  out.opponent_id = r.opponent_id;
  out.num_conflicting = r.objects_matched;
  out.ego_matched = r.ego_matched;
  out.ego_s = r.ego_s;
  out.ego_d = r.ego_d;
  const bool fallback = r.status == PlanStatus::kFallbackStop || r.status == PlanStatus::kFallbackClear;
  // The library never hands out a plan that breaks the ego's limits; the daemon checks again
  // before it publishes (a plan that fails is refused: ERR_PLANNER, no trajectory).
  const Drivability drive = check_published(*model_, r);
  if (!drive.drivable()) {
    out.code = Status::ERR_PLANNER;
    say(out, "refused: the plan breaks the ego's %s limit at point %d (%.3g, limit %.3g)", to_string(drive.limit),
        drive.sample, drive.value, drive.bound);
    return;
  }
  if (r.has_ego_plan) {
    copy(r.ego, fallback ? Traj::TYPE_FALLBACK : Traj::TYPE_NORMAL, in.ego.id, in, out.ego_plan);
    out.has_ego_plan = true;
  }
  out.num_predictions = std::clamp(r.num_predictions, 0, static_cast<int>(r.predictions.size()));
  if (out.num_predictions > 0) {
    prediction(r, 0, in, out.prediction);
    out.has_prediction = true;
  }
  const char* route = "-";
  if (r.opponent_route >= 0) route = to_string(model_->route(r.opponent_route).route.manoeuvre);
  say(out, "%s (%s; solve %s): %s vs opponent %lld (arm %d, %s), %d matched, %d ignored, %d bad, %d hypotheses: ego %d, opp %d",
      to_string(r.status), to_string(r.reason), r.solved ? to_string(r.solve_status) : "none", solver_name_.c_str(),
      static_cast<long long>(r.opponent_id), r.opponent_route >= 0 ? model_->route(r.opponent_route).route.from_arm : -1,
      route, r.objects_matched, r.objects_ignored, r.objects_bad, r.hypotheses, r.ego_strategy, r.opponent_strategy);
  if (r.reason == PlanReason::kUndrivable)  // which limit the refused strategy plan broke
    say_more(out, "; refused plan broke the %s limit at point %d (%.3g, limit %.3g)", to_string(r.drivability.limit),
             r.drivability.sample, r.drivability.value, r.drivability.bound);
}

void Planner::prediction(int q, const InputSnapshot& in, PlanTrajectory& out) const noexcept {
  prediction(result_, q, in, out);
}

void Planner::prediction(const gnep::PlanResult& r, int q, const InputSnapshot& in, PlanTrajectory& out) noexcept {
  const int n = std::clamp(r.num_predictions, 0, static_cast<int>(r.predictions.size()));
  if (q < 0 || q >= n) {
    out.num_points = 0;
    return;
  }
  const PlannedTrajectory& p = r.predictions[static_cast<std::size_t>(q)];
  copy(p, Traj::TYPE_NORMAL, p.object_id, in, out);
}

}  // namespace gnep::lcmd
