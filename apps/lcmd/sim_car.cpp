#include "sim_car.hpp"

#include <gnep_lcm/object_list_t.hpp>
#include <gnep_lcm/planner_status_t.hpp>
#include <gnep_lcm/trajectory_t.hpp>

#include "statistics.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <utility>
#include <thread>

namespace gnep::lcmd {

namespace {

constexpr std::int64_t kEgoId = 1;  // agent i's object id: kEgoId + i
constexpr double kWorldDt = 0.02;  // largest integration step of the other car (gnep-sim's sim_dt) [s]

void traj_cb(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  static_cast<SimCar*>(user)->on_trajectory(rbuf->data, static_cast<int>(rbuf->data_size));
}
void status_cb(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  static_cast<SimCar*>(user)->on_status(rbuf->data, static_cast<int>(rbuf->data_size));
}

gnep_lcm::object_t car(std::int64_t id, double x, double y, double yaw, double v, double a, const Vehicle& veh) {
  gnep_lcm::object_t o{};
  o.id = id;
  o.classification = gnep_lcm::object_t::CLASS_CAR;
  o.x = x; o.y = y; o.yaw = wrap_angle(yaw); o.v = std::max(0.0, v); o.a = a;
  o.length = veh.length;
  o.width = veh.width;
  o.existence_probability = 1.0;
  o.position_covariance[0] = o.position_covariance[3] = 0.01;
  o.position_covariance[1] = o.position_covariance[2] = 0.0;
  o.yaw_variance = 1e-4;
  o.v_variance = 0.01;
  return o;
}

std::vector<Vehicle> vehicles_of(const gnep_sim::SimScenario& sc) {
  std::vector<Vehicle> v;
  for (const AgentSpec& a : sc.game.agents) v.push_back(a.vehicle);
  return v;
}

// Car i's human seed from the scenario's index, as gnep-sim's from its run seed.
std::uint64_t human_seed(std::uint64_t seed, int agent) {
  return seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(agent - 1);
}

}  // namespace

std::string SimReport::text() const {
  std::ostringstream os;
  os << "lists " << lists << " (scenarios " << scenarios << "), answered by exactly one trajectory "
     << with_one_trajectory << ", by exactly one status " << with_one_status << "; missing trajectory "
     << missing_trajectory << ", missing status " << missing_status << ", duplicate trajectory "
     << duplicate_trajectory << ", duplicate status " << duplicate_status << "; superseded (ERR_OVERLOAD) "
     << superseded << ", deadline missed " << deadline_missed << ", plans out of order " << plans_out_of_order
     << ", silences " << silences.size() << " (lists lost in them " << lost_in_silence << ")\n";
  os << "status codes (code: lists):";
  const char* sep = " ";
  for (const auto& [code, n] : status_codes) os << std::exchange(sep, ", ") << code << ": " << n;
  os << "; trajectory types (type: trajectories):";
  sep = " ";
  for (const auto& [type, n] : trajectory_types) os << std::exchange(sep, ", ") << type << ": " << n;
  os << "\nlatency (object list published -> trajectory received) ms: p50 " << p50_ms << ", p99 " << p99_ms
     << ", max " << max_ms << " over " << latency_ms.size() << " lists\n";
  os << "closest approach of the ego's centre to another car's: " << min_gap_m << " m\n";
  if (collision) {
    os << "collision: YES, the footprints overlapped (first at t = " << collision_first_s << " s of a scenario, "
       << collision_steps << " steps; pairs";
    for (const std::string& p : collision_pairs) os << " " << p;
    os << ")";
  }
  else
    os << "collision: no (footprints at least " << min_clearance_m << " m apart)";
  return os.str();
}

SimCar::SimCar(const SimOptions& options, lcm_t* lcm)
    : options_(options), lcm_(lcm), traffic_(gnep_sim::make_traffic(options.scenario)),
      checker_(vehicles_of(options.scenario)) {
  const gnep_sim::SimScenario& sc = options_.scenario;
  const int n = sc.cars();
  if (n < 2 || static_cast<int>(sc.humans.size()) != n - 1) return;
  states_.resize(static_cast<std::size_t>(n));
  // Standing cars at the outer ends of arms 1 and 3, 59 m from the centre and 7 m apart.
  const Intersection& map = *traffic_.inter;
  Expected<ReferencePath> q1 = map.reference_path(Route{1, Manoeuvre::kStraight});
  Expected<ReferencePath> q3 = map.reference_path(Route{3, Manoeuvre::kStraight});
  if (!q1 || !q3) return;
  const double s1 = sc.game.intersection.arms[1].length - 59.0, s3 = sc.game.intersection.arms[3].length - 59.0;
  for (int k = 0; k < 8; ++k) {  // up to 8 cars per arm
    queued_.push_back(q1.value().at(s1 + 7.0 * k));
    queued_.push_back(q3.value().at(s3 + 7.0 * k));
  }
  sub_traj_ = lcm_subscribe(lcm_, options_.trajectory_channel.c_str(), &traj_cb, this);
  sub_status_ = lcm_subscribe(lcm_, options_.status_channel.c_str(), &status_cb, this);
  ok_ = sub_traj_ != nullptr && sub_status_ != nullptr;
  if (ok_) {  // LCM's default queue (30 messages) drops answers that come in a burst
    lcm_subscription_set_queue_capacity(sub_traj_, 10000);
    lcm_subscription_set_queue_capacity(sub_status_, 10000);
  }
  reset_scenario();
}

SimCar::~SimCar() {
  if (sub_traj_ != nullptr) lcm_unsubscribe(lcm_, sub_traj_);
  if (sub_status_ != nullptr) lcm_unsubscribe(lcm_, sub_status_);
}

void SimCar::reset_scenario() {
  const gnep_sim::SimScenario& sc = options_.scenario;
  const AgentState& e = sc.game.agents[0].initial;
  const PathPoint p = traffic_.paths[0].at(e.s);
  ego_x_ = p.x; ego_y_ = p.y; ego_yaw_ = p.yaw; ego_v_ = e.v; ego_a_ = e.a; ego_s_ = e.s;
  cars_.clear();
  humans_.clear();
  frenet_.clear();
  for (int i = 1; i < sc.cars(); ++i) {  // every other car, driven by its scenario's human
    const AgentSpec& a = sc.game.agents[static_cast<std::size_t>(i)];
    const ReferencePath& path = traffic_.paths[static_cast<std::size_t>(i)];
    cars_.emplace_back(a.vehicle, gnep_sim::Actuators{});
    cars_.back().reset(path, a.initial.s, a.initial.d, a.initial.v);
    const gnep_sim::CarState& c = cars_.back().state();
    frenet_.push_back(gnep_sim::project_local(path, c.x, c.y, c.yaw, a.initial.s));
    gnep_sim::HumanParams h = sc.human(i);
    h.attentive = h.attentive && options_.human_attentive;
    humans_.emplace_back(h, path, a.vehicle, traffic_.others_of(i, sc),
                         human_seed(static_cast<std::uint64_t>(report_.scenarios), i));
  }
  scenario_t_ = 0.0;
  have_plan_ = false;
  report_.scenarios++;
}

void SimCar::on_trajectory(const void* data, int size) noexcept {
  gnep_lcm::trajectory_t m{};
  try {
    if (m.decode(data, 0, size) != size) return;
  } catch (const std::exception&) {
    return;
  }
  report_.trajectory_types[m.type]++;
  if (m.type == gnep_lcm::trajectory_t::TYPE_NORMAL && m.source_seq >= 1) {
    if (m.source_seq < last_plan_seq_) report_.plans_out_of_order++;
    last_plan_seq_ = std::max(last_plan_seq_, m.source_seq);
  }
  self_stop_ = false;  // a trajectory from a live daemon replaces the car's own stop
  const std::int64_t i = m.source_seq - 1;
  if (i >= 0 && i < static_cast<std::int64_t>(trajectories_.size())) {
    if (trajectories_[static_cast<std::size_t>(i)]++ == 0) {
      latency_.push_back(std::chrono::duration<double, std::milli>(MonoClock::now() -
                                                                   published_at_[static_cast<std::size_t>(i)])
                             .count());
    }
  }
  if (m.num_points < 1) {  // ESTOP: stop where we are
    have_plan_ = false;
    ego_v_ = 0.0;
    ego_a_ = 0.0;
    return;
  }
  plan_.source_utime = m.source_utime;
  for (auto* v : {&plan_.t, &plan_.x, &plan_.y, &plan_.yaw, &plan_.v, &plan_.a}) v->clear();
  for (const auto& q : m.points) {
    plan_.t.push_back(q.t); plan_.x.push_back(q.x); plan_.y.push_back(q.y);
    plan_.yaw.push_back(q.yaw); plan_.v.push_back(q.v); plan_.a.push_back(q.a);
  }
  have_plan_ = true;
}

void SimCar::on_status(const void* data, int size) noexcept {
  gnep_lcm::planner_status_t m{};
  try {
    if (m.decode(data, 0, size) != size) return;
  } catch (const std::exception&) {
    return;
  }
  have_status_ = true;
  last_status_ = MonoClock::now();
  last_status_utime_ = wall_utime();
  if (silent_) {  // answers again: the silence ends
    silent_ = false;
    Silence& s = report_.silences.back();
    s.resumed_utime = last_status_utime_;
    s.first_code = m.code;
    s.first_source_seq = m.source_seq;
    s.v_resumed = ego_v_;
    silence_spans_.back().second = last_status_;
  }
  const std::int64_t i = m.source_seq - 1;
  if (i >= 0 && i < static_cast<std::int64_t>(statuses_.size())) {
    if (statuses_[static_cast<std::size_t>(i)]++ == 0) codes_[static_cast<std::size_t>(i)] = m.code;
    report_.status_codes[m.code]++;
  }
}

void SimCar::check_heartbeat() {
  if (!have_status_ || silent_) return;
  const MonoClock::time_point now = MonoClock::now();
  if (std::chrono::duration<double, std::milli>(now - last_status_).count() <= options_.status_timeout_ms) return;
  // The daemon is gone (or stalled): stop by ourselves, forget its last plan.
  silent_ = true;
  self_stop_ = true;
  have_plan_ = false;
  Silence s;
  s.last_status_utime = last_status_utime_;
  s.detected_utime = wall_utime();
  s.last_seq_before = next_seq_ - 1;
  s.v_detected = ego_v_;
  report_.silences.push_back(s);
  silence_spans_.emplace_back(last_status_, MonoClock::time_point::max());
}

void SimCar::step(double dt, std::int64_t now_utime) {
  scenario_t_ += dt;
  // Ego: its own stop after a silence; else follow the latest plan at the current time; before any
  // plan, keep speed along the lane.
  if (self_stop_) {
    ego_a_ = ego_v_ > 0.0 ? -options_.self_stop_decel : 0.0;
    ego_v_ = std::max(0.0, ego_v_ - options_.self_stop_decel * dt);
    ego_s_ += ego_v_ * dt;
    const PathPoint p = traffic_.paths[0].at(ego_s_);
    ego_x_ = p.x; ego_y_ = p.y; ego_yaw_ = p.yaw;
  } else if (have_plan_) {
    const double tau = (static_cast<double>(now_utime) - static_cast<double>(plan_.source_utime)) * 1e-6;
    const std::size_t n = plan_.t.size();
    if (tau <= plan_.t.front()) {
      ego_x_ = plan_.x.front(); ego_y_ = plan_.y.front(); ego_yaw_ = plan_.yaw.front();
      ego_v_ = plan_.v.front(); ego_a_ = plan_.a.front();
    } else if (tau >= plan_.t.back()) {
      const double extra = tau - plan_.t.back();
      ego_yaw_ = plan_.yaw.back(); ego_v_ = plan_.v.back(); ego_a_ = 0.0;
      ego_x_ = plan_.x.back() + ego_v_ * extra * std::cos(ego_yaw_);
      ego_y_ = plan_.y.back() + ego_v_ * extra * std::sin(ego_yaw_);
    } else {
      const std::size_t i = static_cast<std::size_t>(
          std::upper_bound(plan_.t.begin(), plan_.t.end(), tau) - plan_.t.begin()) - 1;
      const std::size_t j = std::min(i + 1, n - 1);
      const double w = plan_.t[j] > plan_.t[i] ? (tau - plan_.t[i]) / (plan_.t[j] - plan_.t[i]) : 0.0;
      auto lerp = [w](double a, double b) { return a + w * (b - a); };
      ego_x_ = lerp(plan_.x[i], plan_.x[j]); ego_y_ = lerp(plan_.y[i], plan_.y[j]);
      ego_yaw_ = plan_.yaw[i] + w * wrap_angle(plan_.yaw[j] - plan_.yaw[i]);
      ego_v_ = lerp(plan_.v[i], plan_.v[j]); ego_a_ = lerp(plan_.a[i], plan_.a[j]);
    }
    ego_s_ = traffic_.paths[0].project(Vec2(ego_x_, ego_y_)).s;
  } else {
    ego_s_ += ego_v_ * dt;
    const PathPoint p = traffic_.paths[0].at(ego_s_);
    ego_x_ = p.x; ego_y_ = p.y; ego_yaw_ = p.yaw;
  }
  // Every other car: gnep-sim's human driver on a kinematic car, in steps of at most kWorldDt,
  // each seeing every other car (agent order, itself skipped) as gnep-sim's closed loop does; the
  // footprints of every pair checked at every step.
  const int n = options_.scenario.cars();
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / kWorldDt - 1e-9)));
  std::array<double, gnep_sim::kMaxOtherCars> seen_s{}, seen_v{};
  std::array<gnep_sim::DriverCommand, gnep_sim::kMaxOtherCars> cmd{};
  gnep_sim::CarState& ego = states_[0];
  ego.x = ego_x_;
  ego.y = ego_y_;
  ego.yaw = ego_yaw_;
  ego.v = ego_v_;
  for (int k = 0; k < substeps; ++k) {
    const double h = dt / substeps;
    for (int i = 1; i < n; ++i) {
      int q = 0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        seen_s[static_cast<std::size_t>(q)] = j == 0 ? ego_s_ : frenet_[static_cast<std::size_t>(j - 1)].s;
        seen_v[static_cast<std::size_t>(q++)] = j == 0 ? ego_v_ : cars_[static_cast<std::size_t>(j - 1)].state().v;
      }
      const std::size_t c = static_cast<std::size_t>(i - 1);
      cmd[c] = humans_[c].step(scenario_t_ - dt + k * h, frenet_[c], cars_[c].state().v, seen_s.data(), seen_v.data(), h);
    }
    for (int i = 1; i < n; ++i) {
      const std::size_t c = static_cast<std::size_t>(i - 1);
      cars_[c].step(cmd[c].accel, cmd[c].kappa, h);
      const gnep_sim::CarState& os = cars_[c].state();
      frenet_[c] = gnep_sim::project_local(traffic_.paths[static_cast<std::size_t>(i)], os.x, os.y, os.yaw, frenet_[c].s);
      states_[static_cast<std::size_t>(i)] = os;
      report_.min_gap_m = std::min(report_.min_gap_m, std::hypot(os.x - ego_x_, os.y - ego_y_));
    }
    bool collide = false;
    const double clear = checker_.step(states_.data(), [this, &collide](int i, int j) {
      collide = true;
      const std::string name = std::to_string(i) + "-" + std::to_string(j);
      if (std::find(report_.collision_pairs.begin(), report_.collision_pairs.end(), name) == report_.collision_pairs.end())
        report_.collision_pairs.push_back(name);
    });
    report_.min_clearance_m = std::min(report_.min_clearance_m, clear);
    if (collide) {
      if (!report_.collision) report_.collision_first_s = scenario_t_;
      report_.collision = true;
      ++report_.collision_steps;
    }
  }
}

void SimCar::publish_list(std::int64_t now_utime) {
  gnep_lcm::object_list_t m;
  m.utime = now_utime;
  m.seq = next_seq_++;
  m.frame_id = "map";
  m.has_ego = 1;
  const gnep_sim::SimScenario& sc = options_.scenario;
  const Vehicle& veh = sc.game.agents[0].vehicle;
  m.ego = car(kEgoId, ego_x_, ego_y_, ego_yaw_, ego_v_, ego_a_, veh);
  for (std::size_t c = 0; c < cars_.size(); ++c) {  // every other car (agent c + 1)
    const gnep_sim::CarState& op = cars_[c].state();
    m.objects.push_back(car(kEgoId + 1 + static_cast<std::int64_t>(c), op.x, op.y, op.yaw, op.v, op.a,
                            sc.game.agents[c + 1].vehicle));
  }
  // Cars queued, standing, at the outer ends of arms 1 and 3 (two-car scenarios: no conflict with the ego's turn).
  const std::int64_t first_queued = kEgoId + static_cast<std::int64_t>(sc.cars());
  for (std::size_t k = 0; k < queued_.size() && static_cast<int>(m.objects.size()) < options_.objects; ++k) {
    const PathPoint& q = queued_[k];
    m.objects.push_back(car(first_queued + static_cast<std::int64_t>(k), q.x, q.y, q.yaw, 0.0, 0.0, veh));
  }
  m.num_objects = static_cast<std::int32_t>(m.objects.size());
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  published_at_.push_back(MonoClock::now());
  trajectories_.push_back(0);
  statuses_.push_back(0);
  codes_.push_back(-1);
  lcm_publish(lcm_, options_.object_list_channel.c_str(), buf.data(), static_cast<unsigned int>(buf.size()));
}

SimReport SimCar::run(const volatile bool* stop) {
  const double dt = 1.0 / std::clamp(options_.rate_hz, 0.1, 1000.0);
  const auto period = std::chrono::duration_cast<MonoClock::duration>(std::chrono::duration<double>(dt));
  MonoClock::time_point next = MonoClock::now();
  bool first = true;
  auto pump_until = [&](MonoClock::time_point until) {
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - MonoClock::now()).count();
      if (left <= 0) break;
      lcm_handle_timeout(lcm_, static_cast<int>(std::min<long long>(left, 10)));
      check_heartbeat();
    }
  };
  for (;;) {
    if (stop != nullptr && *stop) break;
    const std::int64_t now = wall_utime();
    if (!first) step(dt, now);
    first = false;
    bool all_done = ego_s_ > traffic_.paths[0].turn_end_s + 15.0;
    for (std::size_t c = 0; c < frenet_.size(); ++c)
      all_done = all_done && frenet_[c].s > traffic_.paths[c + 1].turn_end_s + 15.0;
    const bool scenario_over = all_done || scenario_t_ > options_.scenario_max_s;
    const std::int64_t sent = next_seq_ - 1;
    if (options_.lists > 0 && sent >= options_.lists) break;
    if (scenario_over) {
      if (options_.lists <= 0) break;
      reset_scenario();
    }
    publish_list(wall_utime());
    next += period;
    pump_until(next);
  }
  // Late answers.
  auto expects_trajectory = [](int code) {  // planned from the list itself: a plan, or the stop from its state
    return code >= 0 && (code < 100 || code == gnep_lcm::planner_status_t::ERR_EGO_OFF_MAP ||
                         code == gnep_lcm::planner_status_t::ERR_PLANNER);
  };
  const MonoClock::time_point until =
      MonoClock::now() + std::chrono::duration_cast<MonoClock::duration>(
                             std::chrono::duration<double, std::milli>(options_.answer_timeout_ms));
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < statuses_.size() && all; ++i)
      all = statuses_[i] > 0 && (!expects_trajectory(codes_[i]) || trajectories_[i] > 0);
    if (all || MonoClock::now() >= until) break;
    lcm_handle_timeout(lcm_, 20);
    check_heartbeat();
  }
  auto in_silence = [&](MonoClock::time_point t) {
    for (const auto& [from, to] : silence_spans_)
      if (t >= from && t <= to) return true;
    return false;
  };
  report_.lists = static_cast<std::int64_t>(statuses_.size());
  for (std::size_t i = 0; i < statuses_.size(); ++i) {
    if (statuses_[i] == 0 && in_silence(published_at_[i])) {
      report_.lost_in_silence++;
      continue;
    }
    const bool wants = expects_trajectory(codes_[i]);
    report_.with_one_status += statuses_[i] == 1;
    report_.missing_status += statuses_[i] == 0;
    report_.duplicate_status += statuses_[i] > 1;
    report_.superseded += codes_[i] == gnep_lcm::planner_status_t::ERR_OVERLOAD;
    report_.deadline_missed += codes_[i] == gnep_lcm::planner_status_t::DEADLINE_MISSED;
    report_.with_one_trajectory += trajectories_[i] == 1;
    report_.missing_trajectory += wants && trajectories_[i] == 0;
    report_.duplicate_trajectory += trajectories_[i] > 1;
  }
  report_.latency_ms = latency_;
  // apps/common/statistics.hpp's definition (interpolated, as gnep-bench's); 0 when no list was answered.
  report_.p50_ms = latency_.empty() ? 0.0 : gnep_stats::percentile(latency_, 50.0);
  report_.p99_ms = latency_.empty() ? 0.0 : gnep_stats::percentile(latency_, 99.0);
  report_.max_ms = latency_.empty() ? 0.0 : *std::max_element(latency_.begin(), latency_.end());
  return report_;
}

}  // namespace gnep::lcmd
