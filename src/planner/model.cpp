// Building the planner's model (once: allocates) and its workspaces and results.
#include "planner/impl.hpp"

#include "gnep/planner/drivability.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

namespace gnep {

PlannerModel::PlannerModel(PlannerModel&&) noexcept = default;
PlannerModel& PlannerModel::operator=(PlannerModel&&) noexcept = default;
PlannerModel::~PlannerModel() = default;
PlannerWorkspace::PlannerWorkspace() = default;
PlannerWorkspace::PlannerWorkspace(PlannerWorkspace&&) noexcept = default;
PlannerWorkspace& PlannerWorkspace::operator=(PlannerWorkspace&&) noexcept = default;
PlannerWorkspace::~PlannerWorkspace() = default;

namespace {

Error check_options(const PlannerSpec& s) {
  auto bad = [](const std::string& field, const std::string& why) { return Error{Errc::kInvalidArgument, field + ": " + why}; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (s.max_objects < 1 || s.max_objects > 4096) return bad("max_objects", "must be in 1..4096");
  if (s.max_players < 2 || s.max_players > kMaxPlayers)
    return bad("max_players", "must be in 2.." + std::to_string(kMaxPlayers) + " (the ego and up to " +
                                  std::to_string(kMaxPlayers - 1) + " road users)");
  if (s.selection.rounds < 1 || s.selection.rounds > 1000) return bad("selection.rounds", "must be in 1..1000");
  const ContinuityOptions& c = s.continuity;
  if (!positive(c.speed_tol) || !positive(c.accel_tol) || !std::isfinite(c.max_age) || c.max_age < 0.0)
    return bad("continuity", "speed_tol and accel_tol must be > 0, max_age >= 0");
  if (!positive(c.yaw_tol) || !positive(c.offset_tol) || !std::isfinite(c.heading_min_speed) || c.heading_min_speed < 0.0)
    return bad("continuity", "yaw_tol and offset_tol must be > 0, heading_min_speed >= 0");
  if (!std::isfinite(s.drivable_slack) || s.drivable_slack < 0.0 || s.drivable_slack > 1.0)
    return bad("drivable_slack", "must be in [0, 1]");
  const MatchOptions& m = s.match;
  if (!positive(m.max_lateral)) return bad("match.max_lateral", "must be > 0");
  if (!positive(m.max_heading)) return bad("match.max_heading", "must be > 0");
  if (!positive(m.min_speed_ttc)) return bad("match.min_speed_ttc", "must be > 0");
  if (!positive(m.max_ttc)) return bad("match.max_ttc", "must be > 0");
  const SafetyOptions& f = s.safety;
  if (!positive(f.check_horizon)) return bad("safety.check_horizon", "must be > 0");
  if (!std::isfinite(f.check_margin) || f.check_margin < 0.0) return bad("safety.check_margin", "must be >= 0");
  if (!positive(f.wait_decel)) return bad("safety.wait_decel", "must be > 0");
  if (!std::isfinite(f.goes_below) || !std::isfinite(f.braking_below)) return bad("safety.goes_below", "must be finite");
  if (!std::isfinite(f.starting_above)) return bad("safety.starting_above", "must be finite");
  if (!std::isfinite(f.rest_speed) || !std::isfinite(f.rest_margin)) return bad("safety.rest_speed", "must be finite");
  if (!std::isfinite(f.zone_lat_margin) || f.zone_lat_margin < 0.0) return bad("safety.zone_lat_margin", "must be >= 0");
  if (!std::isfinite(f.reuse_for) || f.reuse_for < 0.0) return bad("safety.reuse_for", "must be >= 0");
  const FallbackOptions& b = s.fallback;
  if (!positive(b.decel)) return bad("fallback.decel", "must be > 0");
  if (!positive(b.jerk)) return bad("fallback.jerk", "must be > 0");
  if (!positive(b.jerk_max)) return bad("fallback.jerk_max", "must be > 0");
  if (!positive(b.lat_accel_max)) return bad("fallback.lat_accel_max", "must be > 0");
  if (!(s.plan_margin > 0.0 && s.plan_margin <= 1.0)) return bad("plan_margin", "must be in (0, 1]");
  if (!std::isfinite(b.zone_margin) || b.zone_margin < 0.0) return bad("fallback.zone_margin", "must be >= 0");
  const FollowOptions& l = s.follow;
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(l.max_lateral)) return bad("follow.max_lateral", "must be > 0");
  if (!positive(l.range)) return bad("follow.range", "must be > 0");
  if (!non_negative(l.gap)) return bad("follow.gap", "must be >= 0");
  if (!non_negative(l.response)) return bad("follow.response", "must be >= 0");
  if (!positive(l.ego_decel) || l.ego_decel > s.ego.vehicle.limits.d_max + 1e-12)
    return bad("follow.ego_decel", "must be > 0 and <= the ego's d_max");
  if (!positive(l.leader_decel)) return bad("follow.leader_decel", "must be > 0");
  if (!non_negative(l.recover_time)) return bad("follow.recover_time", "must be >= 0");
  const StopSignOptions& st = s.stop_sign;
  if (!positive(st.rest_speed)) return bad("stop_sign.rest_speed", "must be > 0");
  if (!non_negative(st.rest_time)) return bad("stop_sign.rest_time", "must be >= 0");
  if (!positive(st.reach)) return bad("stop_sign.reach", "must be > 0");
  if (!non_negative(st.margin) || st.margin >= st.reach) return bad("stop_sign.margin", "must be >= 0 and < reach");
  if (!positive(st.decel) || st.decel > s.ego.vehicle.limits.d_max + 1e-12)
    return bad("stop_sign.decel", "must be > 0 and <= the ego's d_max");
  if (!non_negative(st.response)) return bad("stop_sign.response", "must be >= 0");
  const GiveWayOptions& g = s.give_way;
  if (!non_negative(g.clear_margin)) return bad("give_way.clear_margin", "must be >= 0");
  if (!positive(g.min_speed)) return bad("give_way.min_speed", "must be > 0");
  if (!positive(g.merge_length)) return bad("give_way.merge_length", "must be > 0");
  return {};
}

}  // namespace

Expected<PlannerModel> PlannerModel::create(const PlannerSpec& spec) {
  if (Error e = check_options(spec); e.code != Errc::kOk) return e;
  PlannerModel model;
  model.impl_ = std::make_unique<Impl>();
  Impl& m = *model.impl_;
  m.spec = spec;
  Expected<Intersection> map = Intersection::create(spec.map);
  if (!map) return Error{map.error().code, "map: " + map.error().message};
  m.map = std::move(map.value());
  Expected<ReferencePath> ego_path = m.map.reference_path(spec.ego.route);
  if (!ego_path) return Error{ego_path.error().code, "ego.route: " + ego_path.error().message};
  m.ego_path = std::move(ego_path.value());
  {  // the ego arm's stop line on its path (the straight approach from the arm's end)
    const ArmSpec& arm = spec.map.arms[static_cast<std::size_t>(spec.ego.route.from_arm)];
    m.stop_line_s = arm.stop && spec.stop_sign.obey ? arm.length - arm.stop_line : -1.0;
    m.line_s = arm.length - arm.stop_line;
  }

  ScenarioSpec game;
  game.name = "planner-ego";
  game.intersection = spec.map;
  game.horizon = spec.horizon;
  AgentSpec ego = spec.ego;
  ego.initial = AgentState{10.0, 0.0, 5.0, 0.0};  // any valid start; plan() sets the real states
  ego.drivable_only = true;  // the ego plays only what it can drive: the certificate covers the plan
  VehicleLimits& lim = ego.vehicle.limits;
  lim.j_lon_max *= spec.plan_margin;
  lim.j_lat_max *= spec.plan_margin;
  lim.steer_rate_max *= spec.plan_margin;
  game.agents = {ego};
  Expected<GameModel> solo = GameModel::create(game);
  if (!solo) return Error{solo.error().code, "ego: " + solo.error().message};
  m.solo = std::move(solo.value());

  // Every manoeuvre from every other arm whose path meets the ego's (the ego's own arm: not a
  // crossing; the car ahead on the ego's path is the leader, leader.cpp; a follower is not modelled).
  const double hw_ego = 0.5 * spec.ego.vehicle.width + spec.safety.zone_lat_margin;
  const double hw_human = 0.5 * spec.human.vehicle.width + spec.safety.zone_lat_margin;
  for (int arm = 0; arm < 4; ++arm) {
    if (arm == spec.ego.route.from_arm) continue;
    for (Manoeuvre man : {Manoeuvre::kLeft, Manoeuvre::kStraight, Manoeuvre::kRight}) {
      const Route r{arm, man};
      Expected<ReferencePath> path = m.map.reference_path(r);
      if (!path) continue;
      const ConflictZone zone = m.map.conflict_zone(m.ego_path, hw_ego, path.value(), hw_human);
      if (!zone.exists) continue;
      PlannerRoute pr;
      pr.route = r;
      pr.zone = zone;
      pr.ego_stop_limit = zone.a_enter - 0.5 * spec.ego.vehicle.length;
      pr.ego_zone_end = zone.a_exit + 0.5 * spec.ego.vehicle.length;
      pr.right_of_way = m.map.right_of_way(spec.ego.route, r);
      // A merge: the zone runs on to both paths' ends (conflict_zone's 0.25 m scan).
      pr.merge = zone.a_exit >= m.ego_path.length() - 0.5 && zone.b_exit >= path.value().length() - 0.5;
      pr.give_way_end = pr.merge ? std::min(pr.ego_zone_end, zone.a_enter + spec.give_way.merge_length + 0.5 * spec.ego.vehicle.length)
                                 : pr.ego_zone_end;
      m.gives_way = m.gives_way || (spec.give_way.obey && pr.right_of_way == RightOfWay::kSecond);
      AgentSpec human = spec.human;
      human.route = r;
      human.initial = AgentState{10.0, 0.0, 5.0, 0.0};
      game.name = "planner-duel";
      game.agents = {ego, human};
      Expected<GameModel> duel = GameModel::create(game);
      if (!duel)
        return Error{duel.error().code, std::string("human on arm ") + std::to_string(arm) + " " + to_string(man) +
                                            ": " + duel.error().message};
      m.routes.push_back(pr);
      m.paths.push_back(std::move(path.value()));
      m.duels.push_back(std::move(duel.value()));
    }
  }
  m.check_steps = std::min(m.solo.num_steps(), static_cast<int>(std::lround(spec.safety.check_horizon / spec.horizon.dt)) + 1);
  return model;
}

std::uint64_t drive_seed(DriveSeeding seeding, std::uint64_t run_seed) noexcept {
  return seeding == DriveSeeding::kPerRun ? run_seed : kCarSeed;
}

const char* to_string(DriveSeeding seeding) noexcept { return seeding == DriveSeeding::kPerRun ? "run" : "car"; }

bool parse_drive_seeding(const char* name, DriveSeeding* out) noexcept {
  if (name == nullptr) return false;
  const std::string_view n(name);
  if (n == "car") *out = DriveSeeding::kCar;
  else if (n == "run") *out = DriveSeeding::kPerRun;
  else return false;
  return true;
}

Expected<PlannerWorkspace> PlannerModel::create_workspace(std::uint64_t seed) const {
  const Impl& m = *impl_;
  PlannerWorkspace ws;
  ws.impl = std::make_unique<PlannerWorkspace::Impl>();
  PlannerWorkspace::Impl& w = *ws.impl;
  for (const GameModel& g : m.duels) w.duels.push_back(g.create_data());
  w.solo = m.solo.create_data();
  if (!w.duels.empty()) {
    // One slot per playable road user, and a solver per size of the played game (2..max_players
    // agents), each sized on a composite of the first route's game (every route's has its sizes).
    for (int p = 0; p + 1 < m.spec.max_players; ++p) w.players.push_back(m.duels.front().create_data());
    AgentRef sources[kMaxPlayers];
    sources[0] = AgentRef{&m.duels.front(), &w.players.front(), 0};
    for (int n = 2; n <= m.spec.max_players; ++n) {
      sources[n - 1] = AgentRef{&m.duels.front(), &w.players[static_cast<std::size_t>(n - 2)], 1};
      CompositeGame sizing;
      if (sizing.assign(sources, n) != Errc::kOk) return Error{Errc::kInvalidArgument, "played game: the route games differ"};
      Expected<CompositeSolver> solver = CompositeSolver::create(sizing, m.spec.solver);
      if (!solver) return Error{solver.error().code, "solver: " + solver.error().message};
      w.solvers[static_cast<std::size_t>(n)] = std::make_unique<CompositeSolver>(std::move(solver.value()));
      if (!m.spec.selection.keep_order) continue;
      SolverOptions keep = SolverOptions::of(SolverKind::kIbr);  // one thread: a few best responses
      keep.threads = 1;
      keep.tolerance = m.spec.solver.tolerance;
      keep.max_ibr_rounds = m.spec.selection.rounds;
      Expected<CompositeSolver> keeper = CompositeSolver::create(sizing, keep);
      if (!keeper) return Error{keeper.error().code, "order keeper: " + keeper.error().message};
      w.order_keepers[static_cast<std::size_t>(n)] = std::make_unique<CompositeSolver>(std::move(keeper.value()));
    }
  }
  const int routes = static_cast<int>(m.routes.size());
  w.candidates.resize(static_cast<std::size_t>(m.spec.max_objects * std::max(routes, 1)));
  w.hypotheses.resize(2 * w.candidates.size());
  w.boxes.resize(w.hypotheses.size() * static_cast<std::size_t>(m.check_steps));
  w.seed = seed;
  return ws;
}

Vehicle publish_limits(const PlannerSpec& spec, PlanStatus status) noexcept {
  Vehicle car = spec.ego.vehicle;
  if (status == PlanStatus::kFallbackStop || status == PlanStatus::kFallbackClear) {
    const FallbackOptions& f = spec.fallback;
    car.limits.j_lon_max = std::max(car.limits.j_lon_max, f.jerk_max);
    car.limits.j_lat_max = std::max(car.limits.j_lat_max, f.jerk_max);
    car.limits.a_lat_max = std::max(car.limits.a_lat_max, f.lat_accel_max);
  }
  return car;
}

Drivability check_published(const PlannerModel& model, const PlanResult& r) noexcept {
  if (!r.has_ego_plan) return Drivability{};
  return check_published(model.spec(), r.status, r.ego);
}

Drivability check_published(const PlannerSpec& spec, PlanStatus status, const PlannedTrajectory& plan) noexcept {
  return check_drivable(plan, publish_limits(spec, status), spec.drivable_slack);
}

Expected<PlannerSpec> planner_spec(const ScenarioSpec& scenario) {
  if (scenario.agents.size() != 2)
    return Error{Errc::kInvalidArgument, "scenario " + scenario.name + ": the planner needs exactly 2 agents (the ego and "
                                         "the model of every other road user)"};
  PlannerSpec spec;
  spec.map = scenario.intersection;
  spec.horizon = scenario.horizon;
  spec.ego = scenario.agents[0];
  spec.human = human_model(scenario.agents[1]);
  spec.solver.threads = 1;
  return spec;
}

std::size_t PlannerWorkspace::memory_bytes() const noexcept {
  if (!impl) return 0;
  const Impl& w = *impl;
  std::size_t bytes = sizeof(Impl) + w.solo.memory_bytes();
  for (const GameData& d : w.duels) bytes += sizeof(GameData) + d.memory_bytes();
  for (const GameData& d : w.players) bytes += sizeof(GameData) + d.memory_bytes();
  for (const auto& solver : w.solvers)
    if (solver) bytes += sizeof(CompositeSolver) + solver->workspace_bytes();
  bytes += w.candidates.capacity() * sizeof(planner_detail::Candidate);
  bytes += w.hypotheses.capacity() * sizeof(planner_detail::Hypothesis);
  bytes += w.boxes.capacity() * sizeof(OrientedBox);
  return bytes;
}

PlanResult PlannerModel::create_result() const {
  PlanResult r;
  r.predictions.resize(static_cast<std::size_t>(impl_->spec.max_objects));
  return r;
}

const PlannerSpec& PlannerModel::spec() const noexcept { return impl_->spec; }
const Intersection& PlannerModel::map() const noexcept { return impl_->map; }
const ReferencePath& PlannerModel::ego_path() const noexcept { return impl_->ego_path; }
int PlannerModel::num_routes() const noexcept { return static_cast<int>(impl_->routes.size()); }
const PlannerRoute& PlannerModel::route(int r) const noexcept { return impl_->routes[static_cast<std::size_t>(r)]; }
const ReferencePath& PlannerModel::route_path(int r) const noexcept { return impl_->paths[static_cast<std::size_t>(r)]; }
const GameModel& PlannerModel::route_game(int r) const noexcept { return impl_->duels[static_cast<std::size_t>(r)]; }
const GameData& PlannerWorkspace::route_data(int r) const noexcept { return impl->duels[static_cast<std::size_t>(r)]; }
int PlannerWorkspace::num_played() const noexcept { return impl->played.n; }
const GameData& PlannerWorkspace::played_data(int p) const noexcept { return impl->players[static_cast<std::size_t>(p)]; }

const char* to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kEquilibrium: return "equilibrium";
    case PlanStatus::kChecked: return "checked";
    case PlanStatus::kEgoAlone: return "ego-alone";
    case PlanStatus::kEvade: return "evade";
    case PlanStatus::kReused: return "reuse";
    case PlanStatus::kFallbackStop: return "fallback-stop";
    case PlanStatus::kFallbackClear: return "fallback-clear";
    case PlanStatus::kEstop: return "estop";
    case PlanStatus::kStopSign: return "stop-sign";
    case PlanStatus::kGiveWay: return "give-way";
    case PlanStatus::kYield: return "yield";
  }
  return "?";
}

const char* to_string(PassageOrder o) noexcept {
  switch (o) {
    case PassageOrder::kUndecided: return "undecided";
    case PassageOrder::kEgoFirst: return "ego-first";
    case PassageOrder::kRoadUserFirst: return "road-user-first";
  }
  return "?";
}

const char* to_string(PlanReason r) noexcept {
  switch (r) {
    case PlanReason::kNone: return "none";
    case PlanReason::kNoEgoState: return "no-ego-state";
    case PlanReason::kEgoOffRoute: return "ego-off-route";
    case PlanReason::kModelRefused: return "model-refused";
    case PlanReason::kNoFeasibleProfile: return "no-feasible-profile";
    case PlanReason::kNoOpponentStrategy: return "no-opponent-strategy";
    case PlanReason::kUnsafe: return "unsafe";
    case PlanReason::kNoEgoStrategy: return "no-ego-strategy";
    case PlanReason::kDeadline: return "deadline";
    case PlanReason::kUndrivable: return "undrivable";
    case PlanReason::kLeaderGap: return "leader-gap";
    case PlanReason::kStopLine: return "stop-line";
  }
  return "?";
}

const char* to_string(GiveWayState s) noexcept {
  switch (s) {
    case GiveWayState::kNone: return "none";
    case GiveWayState::kGap: return "gap";
    case GiveWayState::kYield: return "yield";
    case GiveWayState::kCommitted: return "committed";
    case GiveWayState::kGapPlan: return "gap-plan";
  }
  return "?";
}

const char* to_string(StopSignState s) noexcept {
  switch (s) {
    case StopSignState::kNone: return "none";
    case StopSignState::kApproaching: return "approaching";
    case StopSignState::kStopped: return "stopped";
    case StopSignState::kPassed: return "passed";
  }
  return "?";
}

}  // namespace gnep
