// Stop signs (ArmSpec::stop, StopSignOptions, docs/planner.md "Stop signs"): in a closed loop the
// ego comes to a full stop with its front at the line and then goes on, from seeded starts; the
// line or a car ahead, whichever is nearer; a drive that starts past the line, a new drive, the
// junction without a sign (bit for bit the plans of the paper's map); bad maps and options refused;
// no allocation.
#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "planner/planner_fixtures.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace gnep;
using planner_fixtures::snapshot;

namespace {

PlannerSpec stop_spec(bool all_way_stop) {
  PlannerSpec spec = planner_spec(paper_scenario(PaperCase::kSimultaneousCrossing, 30, 30)).value();
  spec.max_objects = 8;
  for (ArmSpec& a : spec.map.arms) a.stop = all_way_stop;
  return spec;
}

// Each built on first use (a test case run alone builds only what it needs).
const PlannerModel& model(bool all_way_stop = true) {
  if (all_way_stop) {
    static const PlannerModel on = PlannerModel::create(stop_spec(true)).value();
    return on;
  }
  static const PlannerModel off = PlannerModel::create(stop_spec(false)).value();
  return off;
}

EgoPose ego_at(double s, double v, double a = 0.0) { return planner_fixtures::ego_on(model().ego_path(), s, v, a); }

WorldObject on_path(const ReferencePath& path, double s, double v, std::int64_t id) {
  return planner_fixtures::object_on(path, s, v, 0.0, id);
}

// The ego arm's stop line on the ego's path [m].
double line_s(const PlannerModel& m) {
  const ArmSpec& arm = m.spec().map.arms[static_cast<std::size_t>(m.spec().ego.route.from_arm)];
  return arm.length - arm.stop_line;
}

struct Loop {
  double front_at_stop = -1e300;  // the front's arc length when the stop was made (kStopped first) [m]
  double max_front_before_stop = -1e300;  // the farthest the front got before that [m]
  double min_v_before_line = 1e300;       // the lowest speed before the front reached the line [m/s]
  double final_front = 0.0;
  int approaching = 0, stopped = 0, passed = 0, plans = 0, stop_line_reason = 0, fallback = 0, stop_plans = 0;
  double worst_jerk = 0.0;  // of the executed motion while stopping, |a_{k+1} - a_k| / dt [m/s^3]
  double min_gap_ahead = 1e300;  // the smallest bumper gap to a car ahead on the ego's path [m]
  bool stop_seen = false;
};

// The ego driven along its plans (each cycle to the plan's point at 0.1 s) from (s, v), 25 s,
// among objects(c) at cycle c (objects: fixed ones).
template <class Objects>
Loop drive_among(const PlannerModel& m, double s, double v, Objects objects_at);

Loop drive(const PlannerModel& m, double s, double v, const std::vector<WorldObject>& objects = {}) {
  return drive_among(m, s, v, [&](int) { return objects; });
}

template <class Objects>
Loop drive_among(const PlannerModel& m, double s, double v, Objects objects_at) {
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const double half = 0.5 * m.spec().ego.vehicle.length;
  const double line = line_s(m);
  EgoPose ego = ego_at(s, v);
  Loop out;
  for (int c = 0; c < 250; ++c) {
    const std::vector<WorldObject> objects = objects_at(c);
    plan(m, ws, snapshot(ego, objects, 0.1 * c), Clock::time_point::max(), &r);
    for (const WorldObject& o : objects)  // the bumper gap to a car ahead on the ego's path
      if (const double ds = m.ego_path().project(Vec2(o.x, o.y)).s - r.ego_s; ds > 0.0 && ds < 30.0)
        out.min_gap_ahead = std::min(out.min_gap_ahead, ds - 0.5 * (m.spec().ego.vehicle.length + m.spec().human.vehicle.length));
    REQUIRE(r.has_ego_plan);
    REQUIRE(r.ego.num_points >= 2);
    ++out.plans;
    out.approaching += r.stop_sign == StopSignState::kApproaching;
    out.passed += r.stop_sign == StopSignState::kPassed;
    out.stop_line_reason += r.reason == PlanReason::kStopLine;
    out.fallback += r.stop_sign == StopSignState::kApproaching &&  // the approach and the stop (the turn after: as without a sign)
                    (r.status == PlanStatus::kFallbackStop || r.status == PlanStatus::kFallbackClear || r.status == PlanStatus::kReused);
    out.stop_plans += r.status == PlanStatus::kStopSign;
    const double front = r.ego_s + half;
    if (r.stop_sign == StopSignState::kStopped) {
      ++out.stopped;
      if (!out.stop_seen) out.front_at_stop = front;
      out.stop_seen = true;
    } else if (!out.stop_seen) {
      out.max_front_before_stop = std::max(out.max_front_before_stop, front);
    }
    if (front < line) out.min_v_before_line = std::min(out.min_v_before_line, ego.v);
    out.final_front = front;
    const TrajectoryPoint& next = r.ego.points[1];
    if (c > 0 && r.status == PlanStatus::kStopSign)  // the stop's own jerk, and its step from the plan before
      out.worst_jerk = std::max(out.worst_jerk, std::fabs(next.a - ego.a) / 0.1);
    ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
  }
  return out;
}

}  // namespace

TEST_CASE("stop sign: in a closed loop the ego stops with its front at the line, then goes on (40 seeded starts)") {
  const PlannerModel& m = model(true);
  const StopSignOptions& o = m.spec().stop_sign;
  const double line = line_s(m);
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 40; ++i) {
    const double s = 2.0 + 30.0 * u(rng), v = 2.0 + 5.0 * u(rng);  // up to the paper's 7 m/s
    const Loop l = drive(m, s, v);
    CAPTURE(i, s, v, l.front_at_stop, l.max_front_before_stop, l.min_v_before_line, l.final_front, l.fallback,
            l.stop_line_reason, l.stop_plans, l.worst_jerk);
    REQUIRE(l.stop_seen);
    CHECK(l.stop_plans >= 5);                          // a planned stop, not a fallback
    CHECK(l.fallback == 0);
    CHECK(l.stop_line_reason == 0);                    // never too late for it
    CHECK(l.worst_jerk <= m.spec().ego.vehicle.limits.j_lon_max * 1.01);
    CHECK(l.max_front_before_stop <= line);            // never past the line before the stop
    CHECK(l.front_at_stop >= line - o.reach);          // stopped at the line, not short of it
    CHECK(l.min_v_before_line <= o.rest_speed);        // a full stop
    CHECK(l.passed == 0);
    CHECK(l.final_front > line + 10.0);                // and then into the junction and on
  }
}

TEST_CASE("stop sign: without one the ego does not stop, and its plans are the paper map's bit for bit") {
  const Loop l = drive(model(false), 10.0, 7.0);
  CHECK_FALSE(l.stop_seen);
  CHECK(l.approaching == 0);
  CHECK(l.min_v_before_line > 1.0);
  // Past the line (a drive that starts inside the junction): nothing to stop at, the plans the
  // sign-less map's, bit for bit.
  const PlannerModel &on = model(true), &off = model(false);
  auto ws_on = on.create_workspace(1).value(), ws_off = off.create_workspace(1).value();
  PlanResult a = on.create_result(), b = off.create_result();
  const double s0 = line_s(on) - 0.5 * on.spec().ego.vehicle.length + 1.0;  // the front 1 m past
  const std::vector<WorldObject> none;
  for (int c = 0; c < 20; ++c) {
    const EgoPose e = ego_at(s0 + 0.5 * c, 5.0);
    plan(on, ws_on, snapshot(e, none, 0.1 * c), Clock::time_point::max(), &a);
    plan(off, ws_off, snapshot(e, none, 0.1 * c), Clock::time_point::max(), &b);
    CHECK(a.stop_sign == StopSignState::kPassed);
    CHECK(b.stop_sign == StopSignState::kNone);
    REQUIRE(a.ego.num_points == b.ego.num_points);
    for (int q = 0; q < a.ego.num_points; ++q) {
      REQUIRE(a.ego.points[static_cast<std::size_t>(q)].x == b.ego.points[static_cast<std::size_t>(q)].x);
      REQUIRE(a.ego.points[static_cast<std::size_t>(q)].v == b.ego.points[static_cast<std::size_t>(q)].v);
    }
  }
  CHECK(std::string(to_string(StopSignState::kPassed)) == "passed");
  CHECK(std::string(to_string(PlanReason::kStopLine)) == "stop-line");
}

TEST_CASE("stop sign: a new drive must stop again, a stop short of the line does not count") {
  const PlannerModel& m = model(true);
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const std::vector<WorldObject> none;
  const double at_line = line_s(m) - 0.5 * m.spec().ego.vehicle.length - 0.5;  // the front 0.5 m before it
  for (int c = 0; c < 8; ++c) plan(m, ws, snapshot(ego_at(at_line, 0.0), none, 0.1 * c), Clock::time_point::max(), &r);
  CHECK(r.stop_sign == StopSignState::kStopped);  // 0.7 s at rest >= rest_time
  // The time going back is a new drive: its stop is still to make.
  plan(m, ws, snapshot(ego_at(at_line, 0.0), none, 0.0), Clock::time_point::max(), &r);
  CHECK(r.stop_sign == StopSignState::kApproaching);
  // At rest 10 m short of the line (e.g. queued): not the stop.
  auto ws2 = m.create_workspace(1).value();
  for (int c = 0; c < 20; ++c) plan(m, ws2, snapshot(ego_at(at_line - 10.0, 0.0), none, 0.1 * c), Clock::time_point::max(), &r);
  CHECK(r.stop_sign == StopSignState::kApproaching);
  CHECK(r.stop_line_gap == Approx(10.5));
}

TEST_CASE("stop sign: a car stopped before the line holds the ego behind it, then the line does") {
  const PlannerModel& m = model(true);
  const double line = line_s(m);
  const double half_lengths = 0.5 * (m.spec().ego.vehicle.length + m.spec().human.vehicle.length);
  // A car at rest 12 m before the line (its centre), never moving: the ego stops behind it at the gap.
  const std::vector<WorldObject> queued = {on_path(m.ego_path(), line - 12.0, 0.0, 7)};
  const Loop l = drive(m, 5.0, 6.0, queued);
  CAPTURE(l.final_front, l.max_front_before_stop);
  CHECK_FALSE(l.stop_seen);  // at rest behind the car, far from the line: not the stop
  CHECK(l.final_front <= line - 12.0 - half_lengths + 0.5 * m.spec().ego.vehicle.length);
  // A car far beyond the line on the ego's path: the line is nearer, the ego stops there first.
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const std::vector<WorldObject> far = {on_path(m.ego_path(), line + 30.0, 0.0, 8)};
  const double half = 0.5 * m.spec().ego.vehicle.length;
  plan(m, ws, snapshot(ego_at(line - half - 8.0, 5.0), far, 0.0), Clock::time_point::max(), &r);  // front 8 m before
  CHECK(r.leader_id == 8);
  CHECK(r.stop_sign == StopSignState::kApproaching);
  CHECK(r.status == PlanStatus::kStopSign);
  double front_end = -1e300;
  for (int q = 0; q < r.ego.num_points; ++q) front_end = std::max(front_end, r.ego.points[static_cast<std::size_t>(q)].s);
  CHECK(r.ego_s + front_end + half <= line);  // the plan ends before the line
  CHECK(r.ego.points[static_cast<std::size_t>(r.ego.num_points - 1)].v == 0.0);
}

TEST_CASE("stop sign: behind a car that drives through, the ego keeps its gap and still stops at the line") {
  const PlannerModel& m = model(true);
  const StopSignOptions& o = m.spec().stop_sign;
  const double line = line_s(m);
  for (double lead_v : {3.0, 5.0, 7.0}) {
    // A car 14 m ahead of the ego (centres), both at lead_v, that never stops (it ran its sign).
    const double ego_s = 8.0;
    const Loop l = drive_among(m, ego_s, lead_v, [&](int c) {
      return std::vector<WorldObject>{on_path(m.ego_path(), std::min(ego_s + 14.0 + lead_v * 0.1 * c, m.ego_path().length() - 1.0), lead_v, 9)};
    });
    CAPTURE(lead_v, l.front_at_stop, l.max_front_before_stop, l.min_gap_ahead, l.stop_line_reason, l.worst_jerk);
    REQUIRE(l.stop_seen);
    CHECK(l.max_front_before_stop <= line);
    CHECK(l.front_at_stop >= line - o.reach);
    CHECK(l.stop_line_reason == 0);
    CHECK(l.min_gap_ahead >= m.spec().follow.gap - 0.05);
    CHECK(l.worst_jerk <= m.spec().ego.vehicle.limits.j_lon_max * 1.01);
  }
}

TEST_CASE("stop sign: bad maps and options are refused, naming the field") {
  auto refused = [](auto edit) {
    PlannerSpec s = stop_spec(true);
    edit(s);
    const auto m = PlannerModel::create(s);
    return m ? std::string() : m.error().message;
  };
  CHECK(refused([](PlannerSpec& s) { s.map.arms[1].stop_line = 3.0; }).find("arms[1].stop_line") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.map.arms[2].stop_line = 60.0; }).find("arms[2].stop_line") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.map.arms[0].stop_line = std::nan(""); }).find("arms[0].stop_line") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.stop_sign.rest_speed = 0.0; }).find("stop_sign.rest_speed") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.stop_sign.margin = 5.0; }).find("stop_sign.margin") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.stop_sign.decel = 100.0; }).find("stop_sign.decel") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.stop_sign.rest_time = -1.0; }).find("stop_sign.rest_time") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.stop_sign.response = std::nan(""); }).find("stop_sign.response") != std::string::npos);
  // Without a sign an arm's stop_line is not used (but must be finite).
  CHECK(refused([](PlannerSpec& s) { s.map.arms[1].stop = false; s.map.arms[1].stop_line = 3.0; }).empty());
  CHECK(refused([](PlannerSpec&) {}).empty());
}

TEST_CASE("plan() allocates nothing with a stop sign: approaching, stopping, stopped, gone", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  const PlannerModel& m = model(true);
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  std::vector<WorldObject> objs;
  EgoPose ego = ego_at(20.0, 6.0);
  plan(m, ws, snapshot(ego, objs, 0.0), Clock::time_point::max(), &r);  // warm-up
  long allocations = 0;
  int approaching = 0, stopped = 0;
  {
    gnep_testing::AllocationScope a;
    for (int c = 1; c < 200; ++c) {
      const TrajectoryPoint& next = r.ego.points[1];
      ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
      plan(m, ws, snapshot(ego, objs, 0.1 * c), Clock::time_point::max(), &r);
      approaching += r.stop_sign == StopSignState::kApproaching;
      stopped += r.stop_sign == StopSignState::kStopped;
    }
    allocations = a.count();
  }
  CHECK(approaching >= 10);
  CHECK(stopped >= 10);
  CHECK(allocations == 0);
}
