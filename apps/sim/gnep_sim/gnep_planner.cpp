#include "gnep_sim/gnep_planner.hpp"

#include <gnep/planner/drivability.hpp>

#include "gnep_sim/setup_cache.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace gnep_sim {

GameSolverKind default_game_solver() noexcept { return GameSolverKind::kPso; }

gnep::PlannerSpec planner_spec(const SimScenario& sc, GameSolverKind kind, const gnep::ContinuityOptions* continuity,
                               bool keep_order) {
  gnep::ScenarioSpec duel = sc.game;  // Ego and the model of every human (agent 1)
  duel.agents.resize(2);
  auto planned = gnep::planner_spec(duel);  // agent 1 through the library's human model (as the scenario's)
  if (!planned) throw std::runtime_error(planned.error().message);
  gnep::PlannerSpec spec = planned.value();
  // The library's solvers: gnep's PSO, or exhaustive enumeration (every pure GNE of the grid, the
  // one of least total cost returned). One thread: Monte Carlo runs use the cores.
  spec.solver.kind = kind == GameSolverKind::kPso ? gnep::SolverKind::kPso : gnep::SolverKind::kExhaustive;
  spec.solver.threads = 1;
  spec.max_objects = std::max(4, sc.cars() - 1);
  if (continuity != nullptr) spec.continuity = *continuity;
  spec.selection.keep_order = keep_order;
  return spec;
}

GnepPlanner::~GnepPlanner() = default;

GnepPlanner::GnepPlanner(const SimScenario& sc, GameSolverKind kind, std::uint64_t seed,
                         const gnep::ContinuityOptions* continuity, bool keep_order)
    : model_(cached_planner_model(planner_spec(sc, kind, continuity, keep_order))), deadline_ms_(sc.sim.deadline_ms) {
  auto ws = model_->create_workspace(seed);
  if (!ws) throw std::runtime_error("planner workspace: " + ws.error().message);
  workspace_ = std::move(ws.value());
  result_ = model_->create_result();
}

gnep::WorldSnapshot GnepPlanner::snapshot(const PlannerInput& in, gnep::WorldObject* objects) noexcept {
  for (int j = 0; j < in.num_others; ++j) {
    const CarState& c = in.others[static_cast<std::size_t>(j)];
    objects[j] = gnep::WorldObject{j + 1, c.x, c.y, c.yaw, c.v, c.a, gnep::Intent::kUnknown};
  }
  gnep::WorldSnapshot snap;
  snap.time = static_cast<double>(std::llround(in.time * 1e6)) * 1e-6;  // the car's clock resolution: utime [us]
  snap.ego = gnep::EgoPose{true, in.ego.x, in.ego.y, in.ego.yaw, in.ego.v, in.ego.a};
  snap.objects = objects;
  snap.num_objects = in.num_others;
  return snap;
}

namespace {

int order_sign(gnep::PassageOrder o) {
  return o == gnep::PassageOrder::kEgoFirst ? 1 : o == gnep::PassageOrder::kRoadUserFirst ? -1 : 0;
}

std::string status_string(const gnep::PlanResult& r) {
  const std::string solve = r.solved ? gnep::to_string(r.solve_status) : gnep::to_string(r.reason);
  const std::string checked = r.checked ? "+checked" : "";
  switch (r.status) {
    case gnep::PlanStatus::kEquilibrium:
    case gnep::PlanStatus::kChecked: return solve + checked;
    case gnep::PlanStatus::kEgoAlone: return "ego-alone";
    case gnep::PlanStatus::kStopSign: return r.reason == gnep::PlanReason::kNone ? "stop-sign" : "stop-sign(stop-line)";
    case gnep::PlanStatus::kGiveWay: return gnep::to_string(r.status);  // "give-way"
    case gnep::PlanStatus::kYield: return std::string(gnep::to_string(r.status)) + "(" + solve + ")";  // "yield(certified)"
    case gnep::PlanStatus::kEvade: return "evade(" + solve + ")" + checked;
    default: break;
  }
  if (r.reason == gnep::PlanReason::kUndrivable)  // which limit the refused plan broke
    return std::string(gnep::to_string(r.status)) + "(undrivable:" + gnep::to_string(r.drivability.limit) + ")";
  switch (r.status) {
    default: return std::string(gnep::to_string(r.status)) + "(" + gnep::to_string(r.reason) + ")";
  }
}

}  // namespace

PlanResult GnepPlanner::plan(const PlannerInput& in, Plan* plan) {
  std::array<gnep::WorldObject, kMaxOtherCars> objects;
  const gnep::WorldSnapshot snap = snapshot(in, objects.data());
  const gnep::Clock::time_point deadline =
      deadline_ms_ > 0.0 ? gnep::Clock::now() + std::chrono::microseconds(static_cast<long>(deadline_ms_ * 1000.0))
                         : gnep::Clock::time_point::max();
  gnep::plan(*model_, workspace_, snap, deadline, &result_);
  PlanResult r;
  r.status = status_string(result_);
  r.solver_ms = result_.time_ms;
  r.j_exact = result_.j_exact;
  r.evaluations = result_.evaluations;
  r.ego_strategy = result_.ego_strategy;
  r.opp_strategy = result_.opponent_strategy;
  r.num_players = std::min(result_.num_players, kMaxOtherCars);
  for (int p = 0; p < r.num_players; ++p)
    r.players[static_cast<std::size_t>(p)] = {result_.players[static_cast<std::size_t>(p)].id,
                                              order_sign(result_.players[static_cast<std::size_t>(p)].order)};
  plan->clear();
  // Every plan the library hands over, checked again against the ego's limits (tests count them).
  if (result_.has_ego_plan)
    r.drivable = gnep::check_published(*model_, result_).drivable();
  if (result_.has_ego_plan)
    set_ego_samples(result_.ego.points.data(), result_.ego.num_points, model_->ego_path(), result_.ego_s, plan);
  if (result_.num_predictions > 0) {
    const gnep::PlannedTrajectory& o = result_.predictions[0];
    for (int q = 0; q < o.num_points; ++q) {
      const gnep::TrajectoryPoint& p = o.points[static_cast<std::size_t>(q)];
      plan->opp_x.push_back(p.x);
      plan->opp_y.push_back(p.y);
      plan->opp_yaw.push_back(p.yaw);
      plan->opp_v.push_back(p.v);
    }
  }
  return r;
}

}  // namespace gnep_sim
