#include "gnep/model/game.hpp"

#include "sampling.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace gnep {

// Internal (friends of GameData): one agent's part of set_states, and one strategy's unary values
// with thread's scratch.
void set_agent_state(const GameModel& model, GameData& data, int i, const AgentState& st, Sampling level,
                     int thread) noexcept;
void sample_unary_on(const GameModel& model, GameData& data, int i, int k, int thread) noexcept;

namespace {

// Every perspective group's safety ellipse of the car along row k of its bank.
void sample_zones(const std::vector<SafetyZone>& zones, int T, int k, detail::TrajectoryBank* bank) noexcept {
  detail::TrajectoryBank& b = *bank;
  const Vehicle& car = b.car;
  const int K = b.strategies, G = static_cast<int>(zones.size());
  const std::size_t base = static_cast<std::size_t>(k) * T;
  for (int t = 0; t < T; ++t) {
    const std::size_t q = base + t;
    for (int gi = 0; gi < G; ++gi) {
      const SafetyZone& z = zones[static_cast<std::size_t>(gi)];
      const double ea = z.semi_long(car, b.v[q]), eb = z.semi_lat(car, b.v[q]);
      const std::size_t gq = (static_cast<std::size_t>(gi) * K + k) * T + t;
      b.shape[gq] = shape_of_cs(b.c[q], b.s[q], ea, eb);
      b.radius[gq] = std::max(ea, eb);
    }
  }
}

// Row k's broad-phase window boxes (W windows), inflated by the largest reach of any
// perspective's zone (mu_cut times its larger semi-axis) or the footprint's half diagonal.
void sample_windows(const std::vector<SafetyZone>& zones, int T, int W, int k, detail::TrajectoryBank* bank) noexcept {
  detail::TrajectoryBank& b = *bank;
  const int K = b.strategies, G = static_cast<int>(zones.size());
  const double r_fp = b.car.half_diagonal();
  const std::size_t base = static_cast<std::size_t>(k) * T;
  for (int w = 0; w < W; ++w) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int t = w * GameModel::kWindow; t < std::min(T, (w + 1) * GameModel::kWindow); ++t) {
      double r = r_fp;
      for (int gi = 0; gi < G; ++gi)
        r = std::max(r, zones[static_cast<std::size_t>(gi)].mu_cut * b.radius[(static_cast<std::size_t>(gi) * K + k) * T + t]);
      const std::size_t q = base + t;
      x0 = std::min(x0, b.x[q] - r); x1 = std::max(x1, b.x[q] + r);
      y0 = std::min(y0, b.y[q] - r); y1 = std::max(y1, b.y[q] + r);
    }
    double* box = &b.window_box[(static_cast<std::size_t>(k) * W + w) * 4];
    box[0] = x0; box[1] = x1; box[2] = y0; box[3] = y1;
  }
}

// Row k's unary terms (trapezoidal weights), its own constraints, feasibility and cost, from its
// path and speed tables (the values sample_trajectory writes, not written here). scratch: 3 T.
void unary_row(const GameModel& m, int i, int k, const detail::PathTable& tb, const detail::SpeedTable& spd,
               double goal, const AgentState& st, double* scratch, detail::TrajectoryBank* bank) noexcept {
  detail::TrajectoryBank& b = *bank;
  const AgentSpec& agent = m.agent(i);
  const VehicleLimits& lim = agent.vehicle.limits;
  const int T = m.num_steps();
  const double dt = m.dt();
  double *acc = scratch, *a_lat = scratch + T, *kappa = scratch + 2 * T;
  UnaryTerms terms;
  UnaryConstraints cons = UnaryConstraints::none();
  int j = 0;
  for (int t = 0; t < T; ++t) {
    const double v = spd.v[t], a = spd.a[t];
    const detail::PathSample p = detail::path_sample(tb, spd.progress[t], &j);
    const double al = detail::lateral_accel(v, p.kappa);
    const double wt = (t == 0 || t == T - 1) ? 0.5 * dt : dt;
    add_sample(terms, lim, wt, spd.j[t], detail::lateral_jerk(v, a, p.kappa, p.dkappa), p.d);
    note_sample(cons, lim, v, a, al, p.road);
    acc[t] = a;
    a_lat[t] = al;
    kappa[t] = p.kappa;
  }
  if (agent.drivable_only) {
    const Vehicle& car = agent.vehicle;
    const double kappa_max = std::tan(car.limits.steer_max) / car.wheelbase;
    for (int t = 1; t < T; ++t) note_step(cons, car, kappa_max, dt, acc[t - 1], acc[t], a_lat[t - 1], a_lat[t], kappa[t - 1], kappa[t]);
  }
  if (st.leader.active) {  // the car ahead on its path (LeaderState): the gap to stop behind it
    const LeaderState& l = st.leader;
    double worst = -1e9, e0 = 0.0;
    for (int t = 0; t < T; ++t) {
      double s_l = 0.0, v_l = 0.0;
      leader_at(l.s, l.v, l.a, t * dt, &s_l, &v_l);
      const double e = leader_deficit(st.s + spd.progress[t], spd.v[t], s_l, v_l, l.gap, l.response, l.own_decel,
                                      l.leader_decel);
      if (t == 0) e0 = std::max(e, 0.0);
      const double allowed = l.recover_time > 0.0 ? e0 * std::max(0.0, 1.0 - t * dt / l.recover_time) : 0.0;
      worst = std::max(worst, e - allowed);
    }
    cons.leader = worst;
  }
  terms.time = completion_time(spd.progress.data(), T, dt, spd.v[T - 1], goal);
  b.terms[k] = terms;
  b.constraints[k] = cons;
  b.unary_cost[k] = weighted(agent.weights, terms);
  b.feasible[k] = satisfied(cons) ? 1 : 0;
}

}  // namespace

Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count) noexcept {
  return set_states(model, data, states, count, nullptr);
}

Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count,
                const Sampling* levels) noexcept {
  return set_states(model, data, states, count, levels, nullptr);
}

namespace {

struct SetStatesTask {
  const GameModel* model;
  GameData* data;
  const AgentState* states;
  const Sampling* levels;
};

}  // namespace

// Agent i's part of set_states (its own tables, bank and flags only: agents may run side by side).
void set_agent_state(const GameModel& model, GameData& data, int i, const AgentState& st, Sampling level,
                     int thread) noexcept {
  const int T = model.num_steps();
  data.states_[i] = st;
  auto& paths = data.path_tables_[i];
  auto& speeds = data.speed_tables_[i];
  const AgentSpec& a = model.agent(i);
  const double goal_s = model.path(i).turn_end_s + a.completion_margin;
  double need_sigma = 0.0;  // the farthest any speed profile drives [m]
  for (int q = 0; q < static_cast<int>(speeds.size()); ++q) {
    detail::build_speed_table(model, i, q, st, &speeds[q]);
    need_sigma = std::max(need_sigma, speeds[q].progress[T - 1]);
  }
  data.need_sigma_[i] = need_sigma;
  data.need_ds_[i] = goal_s - st.s;
  const StrategyGrid& grid = model.grid(i);
  detail::TrajectoryBank& b = data.banks_[i];
  b.car = a.vehicle;
  std::copy(grid.path_index.begin(), grid.path_index.end(), b.path_index.begin());
  std::copy(grid.speed_index.begin(), grid.speed_index.end(), b.speed_index.begin());
  b.sampled.next_cycle();  // every row's samples are now stale: written on first read
  std::fill(data.path_ready_[i].begin(), data.path_ready_[i].end(), 0);
  data.reference_[i].filled = 0;  // a new state: new reference points
  std::fill(data.unary_ready_[i].begin(), data.unary_ready_[i].end(), 0);
  if (level == Sampling::kOnDemand) return;
  for (int p = 0; p < static_cast<int>(paths.size()); ++p) {
    detail::build_path_table(model, i, p, st, need_sigma, goal_s - st.s, &data.reference_[i], &paths[p]);
    data.path_ready_[i][static_cast<std::size_t>(p)] = 1;
  }
  for (int k = 0; k < b.strategies; ++k) sample_unary_on(model, data, i, k, thread);
}

Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count, const Sampling* levels,
                const ChunkRunner* runner) noexcept {
  if (states == nullptr || count != model.num_agents() || !data.fits(model)) return Errc::kInvalidArgument;
  for (int i = 0; i < count; ++i) {
    const Errc e = model.check_state(i, states[i]);
    if (e != Errc::kOk) return e;
  }
  std::copy_n(&model.group_zone(0), model.num_groups(), data.group_zone_.begin());
  data.windows_ = model.num_windows();
  SetStatesTask task{&model, &data, states, levels};
  auto agent = [](void* ctx, int i, int thread) noexcept {
    const SetStatesTask& t = *static_cast<const SetStatesTask*>(ctx);
    const Sampling level = t.levels != nullptr ? t.levels[i] : Sampling::kFull;
    if (level != Sampling::kNone) set_agent_state(*t.model, *t.data, i, t.states[i], level, thread);
  };
  if (runner != nullptr && runner->run != nullptr && count > 1) {
    runner->run(runner->self, agent, &task, count);
  } else {
    for (int i = 0; i < count; ++i) agent(&task, i, 0);
  }
  return Errc::kOk;
}

void sample_unary_on(const GameModel& model, GameData& data, int i, int k, int thread) noexcept {
  unsigned char& ready = data.unary_ready_[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
  if (ready != 0) return;
  const StrategyGrid& grid = model.grid(i);
  const int p = grid.path_index[k];
  detail::PathTable& tb = data.path_tables_[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)];
  const AgentState& st = data.states_[static_cast<std::size_t>(i)];
  if (data.path_ready_[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)] == 0) {
    detail::build_path_table(model, i, p, st, data.need_sigma_[static_cast<std::size_t>(i)],
                             data.need_ds_[static_cast<std::size_t>(i)], &data.reference_[static_cast<std::size_t>(i)], &tb);
    data.path_ready_[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)] = 1;
  }
  const double goal = detail::driven_distance(tb, data.need_ds_[static_cast<std::size_t>(i)], model.table_step());
  unary_row(model, i, k, tb, data.speed_tables_[static_cast<std::size_t>(i)][static_cast<std::size_t>(grid.speed_index[k])],
            goal, st, data.scratch_.data() + static_cast<std::size_t>(thread) * 3 * model.num_steps(),
            &data.banks_[static_cast<std::size_t>(i)]);
  ready = 1;
}

void sample_unary(const GameModel& model, GameData& data, int i, int k) noexcept { sample_unary_on(model, data, i, k, 0); }

void GameData::fill_row(int i, int k) const noexcept {
  detail::TrajectoryBank& b = banks_[i];
  std::atomic<std::uint32_t>& tag = b.sampled.tag[k];
  const std::uint32_t done = b.sampled.done, busy = done + 1;
  std::uint32_t seen = tag.load(std::memory_order_acquire);
  for (int spins = 0;; ++spins) {
    if (seen == done) return;
    if (seen != busy) {
      if (!tag.compare_exchange_weak(seen, busy, std::memory_order_acquire, std::memory_order_acquire)) continue;
      const auto& paths = path_tables_[static_cast<std::size_t>(i)];
      const auto& speeds = speed_tables_[static_cast<std::size_t>(i)];
      detail::sample_trajectory(steps_, paths[static_cast<std::size_t>(b.path_index[k])],
                                speeds[static_cast<std::size_t>(b.speed_index[k])], k, &b);
      sample_zones(group_zone_, steps_, k, &b);
      sample_windows(group_zone_, steps_, windows_, k, &b);
      tag.store(done, std::memory_order_release);
      return;
    }
    // The other thread is sampling this row (a few microseconds): wait for its release.
    if (spins >= 64) std::this_thread::yield();
    seen = tag.load(std::memory_order_acquire);
  }
}

double GameData::progress(int i, int k, int step) const noexcept {
  const detail::TrajectoryBank& b = banks_[i];
  return speed_tables_[static_cast<std::size_t>(i)][static_cast<std::size_t>(b.speed_index[k])].progress[step];
}

bool GameData::fits(const GameModel& model) const noexcept {
  const int n = model.num_agents();
  if (num_agents() != n || steps_ != model.num_steps() || group_zone_.size() != static_cast<std::size_t>(model.num_groups()))
    return false;
  for (int i = 0; i < n; ++i) {
    const detail::TrajectoryBank& b = banks_[i];
    const std::size_t kt = static_cast<std::size_t>(b.strategies) * steps_;
    if (b.strategies != model.num_strategies(i) || b.shape.size() != kt * model.num_groups() ||
        b.window_box.size() != static_cast<std::size_t>(b.strategies) * model.num_windows() * 4 ||
        b.sampled.n != b.strategies || b.path_index.size() != static_cast<std::size_t>(b.strategies) ||
        unary_ready_[i].size() != static_cast<std::size_t>(b.strategies) || path_ready_[i].size() != model.grid(i).paths.size() ||
        path_tables_[i].size() != model.grid(i).paths.size() || speed_tables_[i].size() != model.grid(i).speeds.size())
      return false;
    for (const detail::PathTable& pt : path_tables_[i])
      if (pt.n != model.table_points()) return false;
    if (reference_.size() != static_cast<std::size_t>(n) || reference_[i].x.size() != static_cast<std::size_t>(model.table_points()))
      return false;
  }
  return true;
}

TrajectoryView GameData::trajectory(int i, int k) const noexcept {
  sample_row(i, k);
  const detail::TrajectoryBank& b = banks_[i];
  const std::size_t o = static_cast<std::size_t>(k) * steps_;
  return {t_.data(), &b.x[o], &b.y[o], &b.yaw[o], &b.v[o], &b.a[o], &b.j_lon[o], &b.kappa[o], &b.a_lat[o],
          &b.j_lat[o], &b.progress[o], &b.offset[o], steps_};
}

std::size_t GameData::memory_bytes() const noexcept {
  std::size_t bytes = 0;
  for (const detail::TrajectoryBank& b : banks_) {
    bytes += 13 * b.x.size() * sizeof(double) + b.shape.size() * sizeof(EllipseShape) + b.radius.size() * sizeof(double) +
             b.window_box.size() * sizeof(double) + b.strategies * (sizeof(double) + sizeof(UnaryTerms) +
                                                                    sizeof(UnaryConstraints) + 1);
  }
  for (const auto& v : path_tables_)
    for (const detail::PathTable& t : v) bytes += 10 * t.sigma.size() * sizeof(double);
  for (const detail::ReferenceSamples& r : reference_) bytes += 7 * r.x.size() * sizeof(double);
  return bytes;
}

ProfileReport evaluate(const GameModel& model, const GameData& data, const Profile& profile) noexcept {
  ProfileReport r;
  const int n = model.num_agents();
  r.num_agents = n;
  r.feasible = data.fits(model);
  if (!r.feasible) return r;
  for (int i = 0; i < n; ++i) {
    const int k = profile[i];
    if (k < 0 || k >= model.num_strategies(i)) {
      r.feasible = false;
      return r;
    }
    r.unary_cost[i] = data.unary_cost(i, k);
    r.unary[i] = data.unary_terms(i, k);
    r.constraints[i] = data.unary_constraints(i, k);
    if (!data.unary_feasible(i, k)) r.feasible = false;
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const PairTerms pt = pair_terms(model, data, i, j, profile[i], profile[j]);
      double ci = 0.0, cj = 0.0;
      // Costs come from the hot-path routine so that reports match the solver to the bit.
      if (!pair_costs(model, data, i, j, profile[i], profile[j], &ci, &cj)) r.feasible = false;
      r.interaction_cost[i] += ci;
      r.interaction_cost[j] += cj;
      r.worst_collision = std::max(r.worst_collision, -pt.min_separation);
      if (i == 0) r.min_scale = std::min(r.min_scale, pt.min_scale);
    }
  for (int i = 0; i < n; ++i) r.cost[i] = r.unary_cost[i] + r.interaction_cost[i];
  return r;
}

Ellipse safety_ellipse(const GameModel& model, const GameData& data, int perspective, int i, int k, int step) noexcept {
  const TrajectoryView tr = data.trajectory(i, k);
  const SafetyZone& z = model.agent(perspective).zone;
  const Vehicle& car = model.agent(i).vehicle;
  return {tr.x[step], tr.y[step], tr.yaw[step], z.semi_long(car, tr.v[step]), z.semi_lat(car, tr.v[step])};
}

OrientedBox footprint(const GameModel& model, const GameData& data, int i, int k, int step) noexcept {
  const TrajectoryView tr = data.trajectory(i, k);
  const Vehicle& car = model.agent(i).vehicle;
  return {tr.x[step], tr.y[step], tr.yaw[step], 0.5 * car.length, 0.5 * car.width};
}

}  // namespace gnep
