#include "planner.hpp"

#include <gnep/model/scenarios.hpp>
#include <gnep_lcm/planner_status_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace gnep::lcmd {

using Status = gnep_lcm::planner_status_t;

namespace {

template <class... Args>
void say(PlanOutcome& out, const char* fmt, Args... args) noexcept {
  std::snprintf(out.message.data(), out.message.size(), fmt, args...);
}

constexpr double kHumanLatAccel = 6.0;  // a human's lateral acceleration in the model [m/s^2]
constexpr double kHumanDecel = 6.0;     // a human's braking in the model [m/s^2]

AgentSpec agent_spec(const AgentSpec& base, const Route& route, int strategies) {
  AgentSpec a = base;
  a.route = route;
  a.grid = paper_grid(strategies);
  a.initial = AgentState{10.0, 0.0, 5.0, 0.0};  // any valid start; plan() sets the real states
  return a;
}

}  // namespace

std::unique_ptr<Planner> Planner::create(const PlannerOptions& options, std::string* error) {
  auto fail = [&](const std::string& why) -> std::unique_ptr<Planner> {
    if (error != nullptr) *error = why;
    return nullptr;
  };
  std::unique_ptr<Planner> p(new Planner());
  p->options_ = options;
  Expected<Intersection> map = Intersection::create(options.map);
  if (!map) return fail("map: " + map.error().message);
  p->map_ = std::move(map.value());
  Expected<ReferencePath> ego_path = p->map_.reference_path(options.ego_route);
  if (!ego_path) return fail("ego route: " + ego_path.error().message);
  p->ego_path_ = std::move(ego_path.value());

  // Agent models as in the paper's experiments (the ego is the Zoe, the opponent a human driver).
  const ScenarioSpec paper = paper_scenario(PaperCase::kSimultaneousCrossing, options.ego_strategies,
                                            options.opp_strategies);
  const AgentSpec ego = agent_spec(paper.agents[0], options.ego_route, options.ego_strategies);
  const double half_width = 0.5 * ego.vehicle.width + ego.zone.lat_margin;
  p->routes_ = conflicting_routes(p->map_, options.ego_route, p->ego_path_, half_width);

  ScenarioSpec spec;
  spec.intersection = options.map;
  spec.horizon = options.horizon;
  spec.name = "lcmd-solo";
  spec.agents = {ego};
  Expected<GameModel> solo = GameModel::create(spec);
  if (!solo) return fail("ego-alone game: " + solo.error().message);
  p->solo_ = std::move(solo.value());
  p->solo_data_ = p->solo_.create_data();
  // The opponent is a human: the model must not be stricter than how humans drive, or a human who
  // enters the turn faster than the Zoe would leaves the game without any feasible profile (seen:
  // 18-23 % of the closed-loop lists answered ERR_PLANNER with the Zoe's own limits). gnep-sim
  // models its human the same way.
  AgentSpec human = paper.agents[1];
  human.vehicle.limits.a_lat_max = std::max(human.vehicle.limits.a_lat_max, kHumanLatAccel);
  human.vehicle.limits.d_max = std::max(human.vehicle.limits.d_max, kHumanDecel);
  for (const OpponentRoute& r : p->routes_) {
    spec.name = "lcmd-duel";
    spec.agents = {ego, agent_spec(human, r.route, options.opp_strategies)};
    Expected<GameModel> duel = GameModel::create(spec);
    if (!duel) return fail("two-agent game: " + duel.error().message);
    p->duels_.push_back(std::move(duel.value()));
    p->duel_data_.push_back(p->duels_.back().create_data());
  }
  if (!p->duels_.empty()) {
    std::string why;
    p->solver_ = DuelSolver::create(p->duels_.front(), options.solver, options.solver_threads, &why);
    if (!p->solver_) return fail("solver: " + why);
  }
  return p;
}

void Planner::fill(const GameData& game, int agent, int k, const InputSnapshot& in, std::int64_t id,
                   PlanTrajectory& out) const noexcept {
  const TrajectoryView tv = game.trajectory(agent, k);
  const int n = std::min(tv.steps, kMaxPlanPoints);
  double s = 0.0;
  for (int q = 0; q < n; ++q) {
    PlanPoint& p = out.points[static_cast<std::size_t>(q)];
    if (q > 0) s += std::hypot(tv.x[q] - tv.x[q - 1], tv.y[q] - tv.y[q - 1]);
    p = PlanPoint{tv.t[q], tv.x[q], tv.y[q], tv.yaw[q], tv.v[q], tv.a[q], tv.kappa[q], s};
  }
  out.num_points = n;
  out.type = 0;  // TYPE_NORMAL
  out.object_id = id;
  out.source_utime = in.utime;
  out.source_seq = in.seq;
}

void Planner::plan(const InputSnapshot& in, MonoClock::time_point deadline, PlanOutcome& out) noexcept {
  out.has_ego_plan = out.has_prediction = false;
  out.solve_ms = 0.0;
  out.j_exact = 0.0;
  out.evaluations = 0;
  out.opponent_id = -1;
  out.num_conflicting = 0;
  out.message[0] = '\0';

  const LaneMatch ego_lane = match_lane(ego_path_, in.ego, options_.match);
  out.ego_matched = ego_lane.matched && map_.on_road(Vec2(in.ego.x, in.ego.y));
  if (!out.ego_matched) {
    out.code = Status::ERR_EGO_OFF_MAP;
    say(out, "ego (%.2f, %.2f) is not on the lane of its route", in.ego.x, in.ego.y);
    return;
  }
  out.ego_s = ego_lane.s;
  out.ego_d = ego_lane.d;
  const AgentState ego_state{ego_lane.s, ego_lane.d, in.ego.v, in.ego.a};

  const OpponentChoice choice = choose_opponent(in, routes_, ego_lane.s, options_.match);
  out.num_conflicting = choice.num_conflicting;
  if (choice.object < 0) {
    have_last_ = false;
    const MonoClock::time_point t0 = MonoClock::now();
    const Errc e = set_states(solo_, solo_data_, &ego_state, 1);
    if (e != Errc::kOk) {
      out.code = e == Errc::kOffRoad ? Status::ERR_EGO_OFF_MAP : Status::ERR_PLANNER;
      say(out, "ego-alone game refused the ego state: %s", to_string(e));
      return;
    }
    const int k = best_solo_strategy(solo_, solo_data_);
    out.solve_ms = std::chrono::duration<double, std::milli>(MonoClock::now() - t0).count();
    if (k < 0) {
      out.code = Status::ERR_PLANNER;
      const UnaryConstraints& c = solo_data_.unary_constraints(0, 0);
      say(out, "no feasible ego strategy (s %.2f d %.2f v %.2f a %.2f; strategy 0 excess: speed %.2f accel %.2f "
          "decel %.2f lat %.2f road %.2f)", ego_state.s, ego_state.d, ego_state.v, ego_state.a, c.speed, c.accel,
          c.decel, c.lat_accel, c.road);
      return;
    }
    fill(solo_data_, 0, k, in, in.ego.id, out.ego_plan);
    out.has_ego_plan = true;
    out.code = Status::OK_EGO_ALONE;
    say(out, "no conflicting road user: ego alone, strategy %d", k);
    return;
  }

  const TrackedObject& opp = in.objects[static_cast<std::size_t>(choice.object)];
  const GameModel& model = duels_[static_cast<std::size_t>(choice.route)];
  GameData& game = duel_data_[static_cast<std::size_t>(choice.route)];
  const AgentState states[2] = {ego_state, AgentState{choice.lane.s, choice.lane.d, opp.v, opp.a}};
  const Errc e = set_states(model, game, states, 2);
  if (e != Errc::kOk) {
    have_last_ = false;
    out.code = Status::ERR_PLANNER;
    say(out, "game refused the states (opponent %lld): %s", static_cast<long long>(opp.id), to_string(e));
    return;
  }
  const bool warm = have_last_ && last_opponent_ == opp.id && last_route_ == choice.route;
  const DuelResult r =
      solver_->solve(model, game, static_cast<std::uint64_t>(in.seq) + 1u, deadline, warm ? &last_profile_ : nullptr);
  out.solve_ms = r.time_ms;
  out.j_exact = r.j_exact;
  out.evaluations = r.evaluations;
  out.opponent_id = opp.id;
  const bool usable = r.status == DuelStatus::kCertified || r.status == DuelStatus::kApproximate ||
                      r.status == DuelStatus::kDeadline;
  if (!usable || !evaluate(model, game, r.profile).feasible) {
    have_last_ = false;
    out.code = Status::ERR_PLANNER;
    say(out, "no feasible profile against opponent %lld (solver status %d; ego s %.2f d %.2f v %.2f a %.2f, "
        "opp s %.2f d %.2f v %.2f)", static_cast<long long>(opp.id), static_cast<int>(r.status), ego_state.s,
        ego_state.d, ego_state.v, ego_state.a, states[1].s, states[1].d, states[1].v);
    return;
  }
  have_last_ = true;
  last_profile_ = r.profile;
  last_opponent_ = opp.id;
  last_route_ = choice.route;
  fill(game, 0, r.profile[0], in, in.ego.id, out.ego_plan);
  fill(game, 1, r.profile[1], in, opp.id, out.prediction);
  out.has_ego_plan = out.has_prediction = true;
  const Route& route = routes_[static_cast<std::size_t>(choice.route)].route;
  out.code = r.status == DuelStatus::kCertified     ? Status::OK
             : r.status == DuelStatus::kApproximate ? Status::OK_APPROXIMATE
                                                    : Status::DEADLINE_MISSED;
  say(out, "%s vs opponent %lld (arm %d, %s, ttc %.2f s): ego %d, opp %d", solver_->name(),
      static_cast<long long>(opp.id), route.from_arm, to_string(route.manoeuvre), choice.ttc, r.profile[0],
      r.profile[1]);
}

}  // namespace gnep::lcmd
