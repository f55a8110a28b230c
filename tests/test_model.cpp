// The game model: sampled trajectories, cost terms, shared constraints, bad input.
#include <gnep/gnep.hpp>

#include "support/game_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

using namespace gnep;

namespace {

// Two cars going straight through from opposite arms: they pass side by side, lanes 3.15 m apart.
ScenarioSpec passing_scenario(const std::vector<double>& offsets, double v_target = 6.0) {
  ScenarioSpec sc;
  sc.name = "passing";
  for (int a = 0; a < 2; ++a) {
    AgentSpec ag;
    ag.name = a == 0 ? "ego" : "opp";
    ag.route = {a == 0 ? kArmNorthEast : kArmSouthWest, Manoeuvre::kStraight};
    ag.initial = {30.0, 0.0, 6.0, 0.0};
    for (double d : offsets) ag.grid.explicit_strategies.push_back({{{d, d, d}}, {v_target, 3.0}});
    sc.agents.push_back(ag);
  }
  return sc;
}

// Ego straight from NE, opp straight from NW: perpendicular paths crossing at the centre.
ScenarioSpec crossing_scenario(int n) {
  ScenarioSpec sc;
  sc.name = "crossing";
  AgentSpec ego, opp;
  ego.route = {kArmNorthEast, Manoeuvre::kStraight};
  opp.route = {kArmNorthWest, Manoeuvre::kStraight};
  ego.initial = {35.0, 0.0, 7.0, 0.0};
  opp.initial = {35.0, 0.0, 7.0, 0.0};
  ego.grid = GridSpec::with_size(n, 0.5, 2.0, 9.0, 1.5, 4.0);
  opp.grid = ego.grid;
  sc.agents = {ego, opp};
  return sc;
}

gnep_testing::ModelData make(const ScenarioSpec& sc) {
  auto g = gnep_testing::make_game(sc);
  INFO((g.ok() ? std::string() : g.error().message));
  REQUIRE(g.ok());
  return std::move(g.value());
}

double min_speed(const TrajectoryView& tr) {
  double m = 1e9;
  for (int t = 0; t < tr.steps; ++t) m = std::min(m, tr.v[t]);
  return m;
}

}  // namespace

TEST_CASE("sampled trajectories agree with finite differences", "[model]") {
  const gnep_testing::ModelData g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 100, 100));
  const double dt = g.model.dt();
  int checked = 0;
  for (int i = 0; i < g.model.num_agents(); ++i)
    for (int k = 0; k < g.model.num_strategies(i); ++k) {
      const TrajectoryView tr = g.data.trajectory(i, k);
      // Realistic dynamics only (violent profiles are infeasible anyway), and no stop (the profile
      // is clamped there, not differentiable).
      if (min_speed(tr) < 0.2 || !g.data.unary_feasible(i, k)) continue;
      CAPTURE(i, k, g.model.grid(i).label(k));
      for (int t = 1; t + 1 < tr.steps; ++t) {
        const double v_fd = (tr.progress[t + 1] - tr.progress[t - 1]) / (2 * dt);
        const double a_fd = (tr.v[t + 1] - tr.v[t - 1]) / (2 * dt);
        const double j_fd = (tr.a[t + 1] - tr.a[t - 1]) / (2 * dt);
        const double jl_fd = (tr.a_lat[t + 1] - tr.a_lat[t - 1]) / (2 * dt);
        const double chord = std::hypot(tr.x[t + 1] - tr.x[t - 1], tr.y[t + 1] - tr.y[t - 1]) / (2 * dt);
        const double heading = std::atan2(tr.y[t + 1] - tr.y[t - 1], tr.x[t + 1] - tr.x[t - 1]);
        // A central difference is the mean of the derivative over the stencil: its error is about
        // dt^2/6 times the third derivative, which the sampled jerk bounds.
        const double* j = tr.j_lon;
        const double jmax = std::max({std::fabs(j[t - 1]), std::fabs(j[t]), std::fabs(j[t + 1])});
        const double dj = std::max(std::fabs(j[t + 1] - j[t]), std::fabs(j[t] - j[t - 1]));
        REQUIRE(v_fd == Approx(tr.v[t]).margin(2e-3 + 1.5 * dt * dt / 6 * jmax));
        REQUIRE(a_fd == Approx(tr.a[t]).margin(2e-3 + 2.0 * dt / 6 * dj));
        REQUIRE(j_fd == Approx(tr.j_lon[t]).margin(5e-3 + std::fabs(j[t + 1] - 2 * j[t] + j[t - 1])));
        REQUIRE(tr.a_lat[t] == Approx(tr.v[t] * tr.v[t] * tr.kappa[t]).margin(1e-12));
        const double* q = tr.j_lat;
        REQUIRE(jl_fd == Approx(q[t]).margin(0.02 + std::max(std::fabs(q[t + 1] - q[t]), std::fabs(q[t] - q[t - 1]))));
        REQUIRE(chord == Approx(tr.v[t]).margin(0.02));
        REQUIRE(std::fabs(wrap_angle(heading - tr.yaw[t])) < 0.02);
      }
      ++checked;
    }
  CHECK(checked > 20);
}

TEST_CASE("speed profiles start from the current state and reach their target", "[model]") {
  for (SpeedShape shape : {SpeedShape::kQuartic, SpeedShape::kQuintic})
  for (double v0 : {0.0, 3.0, 8.0})
    for (double a0 : {-1.5, 0.0, 1.0})
      for (double vt : {0.5, 4.0, 9.0}) {
        CAPTURE(to_string(shape), v0, a0, vt);
        const SpeedParams p{vt, 3.0, shape};
        const SpeedSample s0 = speed_at(p, v0, a0, 0.0), s1 = speed_at(p, v0, a0, 3.0), s2 = speed_at(p, v0, a0, 5.0);
        if (v0 > 0.0) {
          CHECK(s0.v == Approx(v0));
          CHECK(s0.a == Approx(a0));
        }
        CHECK(s1.v == Approx(vt));
        CHECK(s2.v == Approx(vt));
        CHECK(s1.a == Approx(0.0).margin(1e-12));
        // Acceleration and jerk are continuous across t_reach.
        CHECK(speed_at(p, v0, a0, 3.0 - 1e-6).a == Approx(0.0).margin(1e-4));
        CHECK(speed_at(p, v0, a0, 3.0 - 1e-6).j == Approx(0.0).margin(1e-4));
        // a and j are the derivatives of v and a (central differences, h = 1e-4 s).
        for (double t = 0.05; t < 2.96; t += 0.1) {
          const SpeedSample m = speed_at(p, v0, a0, t - 1e-4), c = speed_at(p, v0, a0, t), q = speed_at(p, v0, a0, t + 1e-4);
          if (m.v <= 0.0 || q.v <= 0.0) continue;  // clamped at rest
          CHECK((q.v - m.v) / 2e-4 == Approx(c.a).margin(1e-5));
          CHECK((q.a - m.a) / 2e-4 == Approx(c.j).margin(1e-4));
        }
        // From a steady state the ramp is monotone: v stays between v0 and v_target.
        if (a0 == 0.0)
          for (double t = 0.0; t <= 3.0; t += 0.01) {
            const double v = speed_at(p, v0, a0, t).v;
            CHECK(v >= std::min(v0, vt) - 1e-12);
            CHECK(v <= std::max(v0, vt) + 1e-12);
          }
      }
}

TEST_CASE("a speed profile with an initial jerk starts with it, hands it back and reaches its target as before", "[model]") {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const SpeedShape shape = trial % 2 ? SpeedShape::kQuartic : SpeedShape::kQuintic;
    const SpeedParams p{9.0 * u(rng), 1.5 + 3.0 * u(rng), shape};
    const double v0 = 0.5 + 8.0 * u(rng), a0 = -2.0 + 3.5 * u(rng), j0 = -3.0 + 6.0 * u(rng);
    const double blend = 0.3 + 4.0 * u(rng);  // shorter or longer than the reach time
    CAPTURE(trial, to_string(shape), p.v_target, p.t_reach, v0, a0, j0, blend);
    const SpeedSample s0 = speed_at(p, v0, a0, j0, blend, 0.0);
    CHECK(s0.v == Approx(v0).epsilon(1e-12));
    CHECK(s0.a == Approx(a0).margin(1e-12));
    CHECK(s0.j == Approx(j0).margin(1e-12));
    // From max(t_reach, blend) on the profile is the target's, with a = j = 0 continuous there.
    const double settle = std::max(p.t_reach, blend);
    const SpeedSample end = speed_at(p, v0, a0, j0, blend, settle), before = speed_at(p, v0, a0, j0, blend, settle - 1e-7);
    CHECK(end.v == p.v_target);
    if (before.v > 0.0) {
      CHECK(before.v == Approx(p.v_target).margin(1e-6));
      CHECK(before.a == Approx(0.0).margin(1e-5));
      CHECK(before.j == Approx(0.0).margin(1e-4));
    }
    // a and j are the derivatives of v and a (the hand-back is C1 in j at blend / 12).
    const SpeedSample free0 = speed_at(p, v0, a0, 0.0);
    const double e = j0 - free0.j;  // the hand-back's size
    for (double t = 0.05; t < settle + 0.3; t += 0.1) {
      const SpeedSample m = speed_at(p, v0, a0, j0, blend, t - 1e-5), c = speed_at(p, v0, a0, j0, blend, t),
                        q = speed_at(p, v0, a0, j0, blend, t + 1e-5);
      if (m.v <= 0.0 || q.v <= 0.0 || std::fabs(t - p.t_reach) < 2e-5) continue;
      CHECK((q.v - m.v) / 2e-5 == Approx(c.a).margin(1e-5));
      CHECK((q.a - m.a) / 2e-5 == Approx(c.j).margin(1e-4));
      // After the kernel (blend / 12) the jerk differs from the free profile's by at most 0.136 |e|.
      const SpeedSample f = speed_at(p, v0, a0, t);
      if (t >= blend / 12.0 && c.v > 0.0 && f.v > 0.0) CHECK(std::fabs(c.j - f.j) <= 0.136 * std::fabs(e) + 1e-9);
    }
    // From the blend time on it is the free profile, bit for bit.
    for (double t = blend; t < settle + 0.5; t += 0.1) {
      const SpeedSample f = speed_at(p, v0, a0, t), w = speed_at(p, v0, a0, j0, blend, t);
      CHECK(w.v == f.v);
      CHECK(w.a == f.a);
      CHECK(w.j == f.j);
    }
    // With the profile's own initial jerk the profile is the free one.
    for (double t = 0.0; t < p.t_reach; t += 0.25) {
      const SpeedSample f = speed_at(p, v0, a0, t), w = speed_at(p, v0, a0, free0.j, blend, t);
      CHECK(w.v == Approx(f.v).margin(1e-12));
      CHECK(w.a == Approx(f.a).margin(1e-12));
      CHECK(w.j == Approx(f.j).margin(1e-11));
    }
  }
}

TEST_CASE("a speed profile built from (v, a, j) starts with them and reaches its target at its reach time", "[model]") {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const SpeedShape shape = trial % 2 ? SpeedShape::kQuartic : SpeedShape::kQuintic;
    const SpeedParams p{9.0 * u(rng), 1.5 + 3.0 * u(rng), shape};
    const double v0 = 0.5 + 8.0 * u(rng), a0 = -2.0 + 3.5 * u(rng), j0 = -3.0 + 6.0 * u(rng);
    CAPTURE(trial, to_string(shape), p.v_target, p.t_reach, v0, a0, j0);
    const SpeedSample s0 = speed_from(p, v0, a0, j0, 0.0);
    CHECK(s0.v == Approx(v0).epsilon(1e-12));
    CHECK(s0.a == Approx(a0).margin(1e-12));
    CHECK(s0.j == Approx(j0).margin(1e-12));
    // At t_reach the target, with a = j = 0 continuous there (unless it stopped on the way).
    const SpeedSample before = speed_from(p, v0, a0, j0, p.t_reach - 1e-7);
    CHECK(speed_from(p, v0, a0, j0, p.t_reach).v == p.v_target);
    CHECK(speed_from(p, v0, a0, j0, p.t_reach + 1.0).v == p.v_target);
    if (before.v > 0.0) {
      CHECK(before.v == Approx(p.v_target).margin(1e-6));
      CHECK(before.a == Approx(0.0).margin(1e-5));
      CHECK(before.j == Approx(0.0).margin(1e-4));
    }
    // a and j are the derivatives of v and a.
    for (double t = 0.05; t < p.t_reach - 1e-3; t += 0.1) {
      const SpeedSample m = speed_from(p, v0, a0, j0, t - 1e-5), c = speed_from(p, v0, a0, j0, t),
                        q = speed_from(p, v0, a0, j0, t + 1e-5);
      if (m.v <= 0.0 || q.v <= 0.0) continue;
      CHECK((q.v - m.v) / 2e-5 == Approx(c.a).margin(1e-5));
      CHECK((q.a - m.a) / 2e-5 == Approx(c.j).margin(1e-4));
    }
    // With the shape's own initial jerk it is the shape's profile.
    const double own = speed_at(p, v0, a0, 0.0).j;
    for (double t = 0.0; t < p.t_reach + 0.5; t += 0.1) {
      const SpeedSample f = speed_at(p, v0, a0, t), w = speed_from(p, v0, a0, own, t);
      CHECK(w.v == Approx(f.v).margin(1e-9));
      CHECK(w.a == Approx(f.a).margin(1e-9));
      CHECK(w.j == Approx(f.j).margin(1e-9));
    }
  }
}

TEST_CASE("a speed profile ramping its jerk from the handed-over one keeps it continuous and reaches its target", "[model]") {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const SpeedShape shape = trial % 2 ? SpeedShape::kQuartic : SpeedShape::kQuintic;
    const SpeedParams p{9.0 * u(rng), 0.4 + 4.0 * u(rng), shape};
    const double v0 = 0.5 + 8.0 * u(rng), a0 = -2.0 + 3.5 * u(rng), j0 = -3.0 + 6.0 * u(rng);
    const double ramp = 0.05 + 0.6 * u(rng), eps = std::min(ramp, 0.5 * p.t_reach);
    CAPTURE(trial, to_string(shape), p.v_target, p.t_reach, v0, a0, j0, ramp);
    const SpeedSample s0 = speed_ramped(p, v0, a0, j0, ramp, 0.0);
    CHECK(s0.v == Approx(v0).epsilon(1e-12));
    CHECK(s0.a == Approx(a0).margin(1e-12));
    CHECK(s0.j == Approx(j0).margin(1e-12));
    CHECK(speed_ramped(p, v0, a0, j0, ramp, p.t_reach).v == p.v_target);
    // From the ramp's end on it is the shape's own profile from the state there, reach t_reach - eps.
    const SpeedSample e = speed_ramped(p, v0, a0, j0, ramp, eps), eb = speed_ramped(p, v0, a0, j0, ramp, eps - 1e-9);
    if (eb.v > 0.0 && e.v > 0.0) {
      CHECK(eb.j == Approx(e.j).margin(1e-6));  // the jerk does not step at the ramp's end
      CHECK(eb.a == Approx(e.a).margin(1e-8));
      const SpeedParams rest{p.v_target, p.t_reach - eps, shape};
      for (double t = eps; t < p.t_reach + 0.5; t += 0.1) {
        const SpeedSample w = speed_ramped(p, v0, a0, j0, ramp, t), f = speed_at(rest, e.v, e.a, t - eps);
        CHECK(w.v == Approx(f.v).margin(1e-9));
        CHECK(w.a == Approx(f.a).margin(1e-9));
        CHECK(w.j == Approx(f.j).margin(1e-9));
      }
      // On the ramp the jerk is between j0 and the profile's own, linearly.
      for (double t = 0.0; t < eps; t += eps / 7.0) {
        const SpeedSample w = speed_ramped(p, v0, a0, j0, ramp, t);
        if (w.v <= 0.0) break;
        CHECK(w.j >= std::min(j0, e.j) - 1e-9);
        CHECK(w.j <= std::max(j0, e.j) + 1e-9);
      }
    }
    // a and j are the derivatives of v and a.
    for (double t = 0.013; t < p.t_reach - 1e-3; t += 0.05) {
      const SpeedSample m = speed_ramped(p, v0, a0, j0, ramp, t - 1e-5), c = speed_ramped(p, v0, a0, j0, ramp, t),
                        q = speed_ramped(p, v0, a0, j0, ramp, t + 1e-5);
      if (m.v <= 0.0 || q.v <= 0.0 || std::fabs(t - eps) < 2e-5) continue;
      CHECK((q.v - m.v) / 2e-5 == Approx(c.a).margin(1e-5));
      CHECK((q.a - m.a) / 2e-5 == Approx(c.j).margin(1e-4));
    }
  }
}

TEST_CASE("an offset curve may start with a slope and a curvature, d stays C3 at the knots", "[model]") {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    OffsetCurve oc;
    oc.n = 3;
    oc.s = {};
    oc.d = {};
    oc.s[0] = 20.0 * u(rng);
    oc.s[1] = oc.s[0] + 3.0 + 20.0 * u(rng);
    oc.s[2] = oc.s[1] + 5.0 + 20.0 * u(rng);
    oc.d[0] = -1.0 + 2.0 * u(rng);
    oc.d[1] = -1.0 + 2.0 * u(rng);
    oc.d[2] = 0.0;
    OffsetCurve plain = oc;
    oc.d1_start = -0.4 + 0.8 * u(rng);
    oc.d2_start = -0.5 + 1.0 * u(rng);
    CAPTURE(trial, oc.s[0], oc.s[1], oc.d[0], oc.d[1], oc.d1_start, oc.d2_start);
    double d0, d1, d2;
    oc.eval(oc.s[0], &d0, &d1, &d2);
    CHECK(d0 == oc.d[0]);
    CHECK(d1 == oc.d1_start);
    CHECK(d2 == oc.d2_start);
    oc.eval(oc.s[0] + 1e-9, &d0, &d1, &d2);
    CHECK(d1 == Approx(oc.d1_start).margin(1e-7));
    CHECK(d2 == Approx(oc.d2_start).margin(1e-6));
    // At the first knot and beyond it is the curve without start rates.
    for (double x : {oc.s[1] - 1e-9, oc.s[1], oc.s[1] + 0.5 * (oc.s[2] - oc.s[1]), oc.s[2] + 1.0}) {
      double p0, p1, p2;
      oc.eval(x, &d0, &d1, &d2);
      plain.eval(x, &p0, &p1, &p2);
      CHECK(d0 == Approx(p0).margin(1e-9));
      CHECK(d1 == Approx(p1).margin(1e-7));
      CHECK(d2 == Approx(p2).margin(1e-5));
    }
    // d' and d'' are the derivatives of d and d' along the first blend.
    const double h = 1e-5;
    for (double x = oc.s[0] + 0.1; x < oc.s[1] - 0.1; x += 0.37) {
      double m0, m1, m2, q0, q1, q2;
      oc.eval(x - h, &m0, &m1, &m2);
      oc.eval(x, &d0, &d1, &d2);
      oc.eval(x + h, &q0, &q1, &q2);
      CHECK((q0 - m0) / (2 * h) == Approx(d1).margin(1e-6));
      CHECK((q1 - m1) / (2 * h) == Approx(d2).margin(1e-5));
    }
  }
}

TEST_CASE("offset curves: the knots beyond max(5 m, 1 s) ahead, continued, the ones the last had", "[model]") {
  gnep_testing::ModelData g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 40, 40));
  AgentSpec a = g.model.agent(0);
  a.blend_kappa = 0.0;  // the knots where they are (the sized first blend: the next test)
  const PathParams pp{{0.3, 0.6, 0.3}};
  const auto knots = [](const OffsetCurve& oc) { return oc.n - 2; };  // between the start and the return to 0
  int seen[kPathKnots + 1] = {};
  for (double s = a.knot_s[0] - 20.0; s < a.knot_s[2] + 2.0; s += 0.25) {
    for (double v : {1.0, 4.0, 8.0}) {
      AgentState st{s, 0.1, v, 0.0};
      const OffsetCurve lead = offset_curve(a, pp, st);
      int expect = 0;
      for (double k : a.knot_s) expect += k > s + std::max(5.0, v) ? 1 : 0;
      CAPTURE(s, v, lead.n);
      REQUIRE(knots(lead) == expect);
      ++seen[expect];
      // Continuing that curve (the planner's handover): the same knots until each is within the gap.
      st.has_heading = true;
      st.first_knot = lead.first_knot();
      for (double ahead = 0.0; ahead < 8.0; ahead += 0.5) {
        AgentState later = st;
        later.s = s + ahead;
        const OffsetCurve cont = offset_curve(a, pp, later);
        int keep = 0;
        for (int q = 1; q + 1 < lead.n; ++q) keep += lead.s[q] > later.s + kKnotMinGap ? 1 : 0;
        CAPTURE(ahead, cont.n);
        REQUIRE(knots(cont) == keep);
        if (keep > 0) REQUIRE(cont.first_knot() > later.s + kKnotMinGap);
      }
    }
  }
  for (int c = 0; c <= kPathKnots; ++c) CHECK(seen[c] > 0);  // every count of knots was met
  AgentState none{a.knot_s[2] + 1.0, 0.0, 3.0, 0.0};
  CHECK(std::isinf(offset_curve(a, pp, none).first_knot()));
}

TEST_CASE("offset curves continued with a sized first blend: long enough for its offset change, the knot kept", "[model]") {
  gnep_testing::ModelData g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 40, 40));
  AgentSpec a = g.model.agent(0);
  a.blend_kappa = 0.05;
  a.blend_time = 1.0;
  a.knot_s = {a.knot_s[0], a.knot_s[0] + 6.0, a.knot_s[0] + 12.0};  // close enough to give way
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int moved = 0, gave_way = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const PathParams pp{{-0.6 + 1.2 * u(rng), -0.6 + 1.2 * u(rng), -0.6 + 1.2 * u(rng)}};
    AgentState st{a.knot_s[0] - 10.0 + (a.knot_s[2] - a.knot_s[0] + 12.0) * u(rng), -0.3 + 0.6 * u(rng), 8.0 * u(rng), 0.0};
    st.has_heading = true;
    st.d1 = -0.2 + 0.4 * u(rng);
    st.d2 = -0.1 + 0.2 * u(rng);
    st.first_knot = a.knot_s[static_cast<std::size_t>(trial % kPathKnots)];
    CAPTURE(trial, st.s, st.d, st.v, st.first_knot);
    const OffsetCurve oc = offset_curve(a, pp, st);
    // The knots used: those at or beyond first_knot and more than the gap ahead, the first one
    // possibly moved ahead (or given way to the next): never one before first_knot.
    if (oc.n == 2) {  // none left: back to 0 over knot_relax
      CHECK(std::isinf(oc.first_knot()));
      continue;
    }
    int q0 = -1;
    for (int q = 0; q < kPathKnots; ++q)
      if (a.knot_s[q] == oc.first_knot()) q0 = q;
    REQUIRE(q0 >= 0);
    CHECK(oc.first_knot() >= st.first_knot);
    CHECK(oc.first_knot() > st.s + kKnotMinGap);
    CHECK(oc.d[1] == pp.offsets[static_cast<std::size_t>(q0)]);
    // The first blend is as long as its offset change needs at blend_kappa and blend_time of travel.
    const double h = oc.s[1] - oc.s[0];
    CHECK(h >= std::sqrt(7.51 * std::fabs(oc.d[1] - st.d) / a.blend_kappa) - 1e-9);
    CHECK(h >= st.v * a.blend_time - 1e-9);
    CHECK(oc.s[1] >= oc.first_knot());
    if (oc.s[1] > oc.first_knot()) ++moved;
    if (q0 > 0 && a.knot_s[static_cast<std::size_t>(q0 - 1)] >= st.first_knot && a.knot_s[static_cast<std::size_t>(q0 - 1)] > st.s + kKnotMinGap) ++gave_way;
    // It starts as handed over and the knots stay in order.
    double d0, d1, d2;
    oc.eval(st.s, &d0, &d1, &d2);
    CHECK(d0 == Approx(st.d).margin(1e-12));
    CHECK(d1 == Approx(st.d1).margin(1e-12));
    CHECK(d2 == Approx(st.d2).margin(1e-12));
    for (int q = 1; q < oc.n; ++q) CHECK(oc.s[q] > oc.s[q - 1] + kKnotMinGap - 1e-9);
  }
  CHECK(moved > 50);
  CHECK(gave_way > 5);
}

TEST_CASE("set_states with a jerk and a heading: every strategy starts with the given jerk, heading and curvature", "[model]") {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (PaperCase which : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    gnep_testing::ModelData g = make(paper_scenario(which, 40, 40));
    const ReferencePath& path = g.model.path(0);
    for (int trial = 0; trial < 60; ++trial) {
      AgentState st[2] = {AgentState{10.0 + 50.0 * u(rng), -0.4 + 0.8 * u(rng), 0.5 + 7.5 * u(rng), -1.5 + 2.5 * u(rng)},
                          g.data.state(1)};
      st[0].has_jerk = st[0].has_heading = true;
      st[0].j = -2.0 + 4.0 * u(rng);
      st[0].d1 = -0.2 + 0.4 * u(rng);
      st[0].d2 = -0.1 + 0.2 * u(rng);
      CAPTURE(trial, st[0].s, st[0].d, st[0].v, st[0].a, st[0].j, st[0].d1, st[0].d2);
      REQUIRE(set_states(g.model, g.data, st, 2) == Errc::kOk);
      const PathPoint r = path.at(st[0].s);
      const double A = 1.0 - r.kappa * st[0].d, gg = std::sqrt(A * A + st[0].d1 * st[0].d1);
      const double yaw = r.yaw + std::atan2(st[0].d1, A);
      const double kappa = (A * (r.kappa * A + st[0].d2) - st[0].d1 * (-r.dkappa * st[0].d - 2.0 * r.kappa * st[0].d1)) /
                           (gg * gg * gg);
      for (int k = 0; k < g.model.num_strategies(0); ++k) {
        const TrajectoryView tv = g.data.trajectory(0, k);
        REQUIRE(tv.j_lon[0] == Approx(st[0].j).margin(1e-9));
        REQUIRE(tv.a[0] == Approx(st[0].a).margin(1e-12));
        REQUIRE(wrap_angle(tv.yaw[0] - yaw) == Approx(0.0).margin(1e-9));
        REQUIRE(tv.kappa[0] == Approx(kappa).margin(1e-9));
        ++checked;
      }
    }
    // Without rates the same states give the paper's profiles: its own jerk, the lane's heading.
    AgentState plain[2] = {AgentState{30.0, 0.0, 6.0, 0.5}, g.data.state(1)};
    REQUIRE(set_states(g.model, g.data, plain, 2) == Errc::kOk);
    const double yaw_before = g.data.trajectory(0, 3).yaw[0], j_before = g.data.trajectory(0, 3).j_lon[0];
    plain[0].has_jerk = plain[0].has_heading = true;
    plain[0].j = 0.7;
    plain[0].d1 = 0.1;
    REQUIRE(set_states(g.model, g.data, plain, 2) == Errc::kOk);
    CHECK(g.data.trajectory(0, 3).j_lon[0] != j_before);
    CHECK(g.data.trajectory(0, 3).yaw[0] != yaw_before);
  }
  CHECK(checked > 4000);
}

// A receding-horizon loop: every 0.1 s a fresh plan from the current (v, a), followed for 0.1 s.
// The quartic ramp's free initial jerk lets the loop accelerate out of a stop; the quintic's
// initial jerk -6 a0 / T keeps decaying what acceleration it has (it settles near 0.16 dv / T).
TEST_CASE("re-planning every cycle from the measured state makes progress with the quartic ramp", "[model]") {
  auto time_to = [](SpeedShape shape, double v_goal) {  // [s] from rest to v_goal, target 6 m/s in 3 s
    const SpeedParams p{6.0, 3.0, shape};
    double v = 0.0, a = 0.0;
    for (int cycle = 1; cycle <= 600; ++cycle) {
      const SpeedSample next = speed_at(p, v, a, 0.1);
      v = next.v;
      a = next.a;
      CHECK(v <= 6.0 * 1.01);  // no more than 1 % overshoot
      if (v >= v_goal) return 0.1 * cycle;
    }
    return 1e9;
  };
  const double quartic = time_to(SpeedShape::kQuartic, 3.0), quintic = time_to(SpeedShape::kQuintic, 3.0);
  CAPTURE(quartic, quintic);
  CHECK(quartic < 3.0);  // one plan alone would take 1.5 s (half its 3 s ramp)
  CHECK(quintic > 4.0 * quartic);
  CHECK(time_to(SpeedShape::kQuartic, 5.5) < 6.0);
}

TEST_CASE("safety cost rises as the cars come closer", "[model][cost]") {
  // Offsets toward the other lane (> 0 is left, i.e. towards the oncoming car for both).
  const gnep_testing::ModelData g = make(passing_scenario({-0.4, 0.0, 0.4}));
  double prev_i = -1.0, prev_j = -1.0, prev_sep = 1e9;
  for (int k = 0; k < 3; ++k) {
    double ci, cj;
    REQUIRE(pair_costs(g.model, g.data, 0, 1, k, k, &ci, &cj));
    const PairTerms pt = pair_terms(g.model, g.data, 0, 1, k, k);
    CAPTURE(k, ci, pt.min_separation, pt.min_scale);
    CHECK(pt.min_separation < prev_sep);
    CHECK(ci > prev_i);
    CHECK(cj > prev_j);
    prev_i = ci; prev_j = cj; prev_sep = pt.min_separation;
  }
  CHECK(prev_i > 0.0);
  // The terms themselves: proximity decreases with the contact scale, overlap only below 1.
  for (double mu = 0.0; mu < 3.0; mu += 0.01) {
    CHECK(proximity_term(mu + 0.01, 1.6) <= proximity_term(mu, 1.6));
    CHECK(overlap_term(mu + 0.01) <= overlap_term(mu));
  }
  CHECK(proximity_term(1.0, 1.6) == Approx(1.0));
  CHECK(proximity_term(1.6, 1.6) == 0.0);
  CHECK(overlap_term(1.0) == 0.0);
}

TEST_CASE("comfort and efficiency terms point the right way", "[model][cost]") {
  ScenarioSpec sc = passing_scenario({0.0});
  AgentSpec& ego = sc.agents[0];
  ego.grid.explicit_strategies = {
      {{{0.0, 0.0, 0.0}}, {3.0, 1.5}},  // 0: abrupt slow-down
      {{{0.0, 0.0, 0.0}}, {3.0, 5.0}},  // 1: gentle slow-down
      {{{0.6, 0.6, 0.6}}, {3.0, 5.0}},  // 2: gentle, with a lateral manoeuvre
      {{{0.0, 0.0, 0.0}}, {8.0, 5.0}},  // 3: faster
  };
  const gnep_testing::ModelData g = make(sc);
  const UnaryTerms abrupt = g.data.unary_terms(0, 0), gentle = g.data.unary_terms(0, 1), lateral = g.data.unary_terms(0, 2),
                   fast = g.data.unary_terms(0, 3);
  CHECK(abrupt.jerk_lon > gentle.jerk_lon);
  CHECK(lateral.jerk_lat > gentle.jerk_lat);
  CHECK(gentle.jerk_lat == Approx(0.0).margin(1e-9));  // straight lane, no offset
  CHECK(lateral.offset > gentle.offset);
  CHECK(fast.time < gentle.time);
  CHECK(abrupt.jerk_limit > 0.0);  // about 4.7 m/s^3 peak, over the 2.5 limit
  CHECK(gentle.jerk_limit == 0.0);
  CHECK(g.data.unary_cost(0, 0) > g.data.unary_cost(0, 1));
  CHECK(g.data.unary_cost(0, 3) < g.data.unary_cost(0, 1));
}

TEST_CASE("footprint collisions: the hot-path verdict agrees with FCL on every pair", "[model][fcl]") {
  const gnep_testing::ModelData g = make(crossing_scenario(12));
  int collisions = 0, disagreements = 0;
  for (int a = 0; a < g.model.num_strategies(0); ++a)
    for (int b = 0; b < g.model.num_strategies(1); ++b) {
      double ci, cj;
      const bool free = pair_costs(g.model, g.data, 0, 1, a, b, &ci, &cj);
      const FclVerdict v = fcl_verify_pair(g.model, g.data, 0, a, 1, b);
      if (free != v.collision_free) ++disagreements;
      collisions += !free;
      const PairTerms pt = pair_terms(g.model, g.data, 0, 1, a, b);
      CHECK(pt.feasible == free);
    }
  CHECK(collisions > 0);  // the grid contains real collisions
  CHECK(collisions < g.model.num_strategies(0) * g.model.num_strategies(1));
  CHECK(disagreements == 0);
}

TEST_CASE("road boundary and dynamic limits make strategies infeasible", "[model][constraints]") {
  ScenarioSpec sc = passing_scenario({0.0});
  sc.agents[0].grid.explicit_strategies = {
      {{{0.0, 0.0, 0.0}}, {6.0, 3.0}},    // 0: fine
      {{{-2.4, -2.4, -2.4}}, {6.0, 3.0}},  // 1: leaves the road to the right
      {{{0.0, 0.0, 0.0}}, {20.0, 3.0}},   // 2: above v_max and a_max
      {{{0.0, 0.0, 0.0}}, {0.0, 1.0}},    // 3: brakes beyond d_max
  };
  const gnep_testing::ModelData g = make(sc);
  CHECK(g.data.unary_feasible(0, 0));
  CHECK(g.data.unary_constraints(0, 0).worst() <= 0.0);
  CHECK_FALSE(g.data.unary_feasible(0, 1));
  CHECK(g.data.unary_constraints(0, 1).road > 0.0);
  CHECK_FALSE(g.data.unary_feasible(0, 2));
  CHECK(g.data.unary_constraints(0, 2).speed > 0.0);
  CHECK(g.data.unary_constraints(0, 2).accel > 0.0);
  CHECK_FALSE(g.data.unary_feasible(0, 3));
  CHECK(g.data.unary_constraints(0, 3).decel > 0.0);
  // A left turn taken too fast breaks the lateral acceleration limit.
  ScenarioSpec turn = paper_scenario(PaperCase::kSimultaneousCrossing, 1, 1);
  turn.agents[0].grid.explicit_strategies = {{{{0, 0, 0}}, {9.0, 2.0}}, {{{0, 0, 0}}, {3.0, 3.0}}};
  const gnep_testing::ModelData gt = make(turn);
  CHECK(gt.data.unary_constraints(0, 0).lat_accel > 0.0);
  CHECK(gt.data.unary_constraints(0, 1).lat_accel <= 0.0);
}

TEST_CASE("every profile of the paper's scenarios has Q_v, Q_o and h", "[model][paper]") {
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    const gnep_testing::ModelData g = make(paper_scenario(c, 50, 50));
    int feasible = 0;
    for (int a = 0; a < 50; ++a)
      for (int b = 0; b < 50; ++b) {
        const Profile p{a, b};
        const ProfileReport r = evaluate(g.model, g.data, p);
        double ci, cj;
        const bool pair_ok = pair_costs(g.model, g.data, 0, 1, a, b, &ci, &cj);
        REQUIRE(r.feasible == (pair_ok && g.data.unary_feasible(0, a) && g.data.unary_feasible(1, b)));
        REQUIRE((r.worst_collision < 0.0) == pair_ok);
        REQUIRE(std::isfinite(r.cost[0]));
        REQUIRE(std::isfinite(r.cost[1]));
        if (pair_ok) {
          REQUIRE(r.cost[0] == g.data.unary_cost(0, a) + ci);
          REQUIRE(r.cost[1] == g.data.unary_cost(1, b) + cj);
          REQUIRE(ci >= 0.0);
          REQUIRE(cj >= 0.0);
        }
        feasible += r.feasible;
      }
    CHECK(feasible > 100);
  }
}

TEST_CASE("grids of every size from 1 to 256, exactly", "[model][grid]") {
  for (int n = 1; n <= 256; ++n) {
    const GridSpec g = paper_grid(n);
    REQUIRE(g.size() == n);
    auto built = StrategyGrid::build(g, 256, "grid");
    REQUIRE(built.ok());
    REQUIRE(built->size() == n);
    // Axis strides address every strategy exactly once.
    std::vector<int> hit(n, 0);
    for (int a = 0; a < built->axis_size[0]; ++a)
      for (int b = 0; b < built->axis_size[1]; ++b)
        for (int c = 0; c < built->axis_size[2]; ++c)
          ++hit[a * built->axis_stride[0] + b * built->axis_stride[1] + c * built->axis_stride[2]];
    for (int k = 0; k < n; ++k) REQUIRE(hit[k] == 1);
  }
  for (int n : {50, 100, 160}) CHECK(make(paper_scenario(PaperCase::kEarlyCrossing, n, n)).model.num_strategies(1) == n);
}

TEST_CASE("perspective-dependent safety zones give each agent its own interaction cost", "[model][cost]") {
  ScenarioSpec sc = passing_scenario({0.0, 0.3});
  sc.agents[1].zone.lat_margin = 0.8;  // a cautious human
  sc.agents[1].zone.long_headway = 0.9;
  const gnep_testing::ModelData g = make(sc);
  const PairTerms t = pair_terms(g.model, g.data, 0, 1, 1, 1);
  CHECK(t.proximity_j > t.proximity_i);
}

TEST_CASE("bad input is rejected at setup with a message naming the field", "[model][bad-input]") {
  auto expect = [](ScenarioSpec sc, Errc code, const std::string& field) {
    auto g = GameModel::create(sc);
    REQUIRE_FALSE(g.ok());
    CHECK(g.error().code == code);
    CHECK(g.error().message.find(field) != std::string::npos);
  };
  const ScenarioSpec base = paper_scenario(PaperCase::kSimultaneousCrossing, 10, 10);
  ScenarioSpec s = base;
  s.agents[1].initial.v = std::nan("");
  expect(s, Errc::kNonFinite, "agents[1].initial");
  s = base;
  s.agents[0].initial.a = INFINITY;
  expect(s, Errc::kNonFinite, "agents[0].initial");
  s = base;
  s.agents[0].vehicle.length = -4.0;
  expect(s, Errc::kNonPositive, "agents[0].vehicle");
  s = base;
  s.agents[1].vehicle.limits.a_lat_max = 0.0;
  expect(s, Errc::kNonPositive, "agents[1].vehicle.limits");
  s = base;
  s.intersection.lane_width = 0.0;
  expect(s, Errc::kNonPositive, "lane_width");
  s = base;
  s.agents[0].jerk_ramp = std::nan("");
  expect(s, Errc::kNonFinite, "agents[0]: jerk_blend, jerk_ramp");
  s = base;
  s.agents[1].blend_kappa = -0.1;
  expect(s, Errc::kOutOfRange, "agents[1]: jerk_blend, jerk_ramp, blend_kappa");
  s = base;
  s.agents[0].grid.target_speeds.clear();
  expect(s, Errc::kEmptyGrid, "agents[0].grid");
  s = base;
  s.agents[1].grid = paper_grid(300);
  expect(s, Errc::kCapacityExceeded, "agents[1].grid");
  s = base;
  s.agents[0].initial.d = 4.9;  // beyond the road's edge
  expect(s, Errc::kOffRoad, "agents[0].initial");
  s = base;
  s.horizon.dt = 0.0;
  expect(s, Errc::kNonPositive, "horizon");
  s = base;
  s.horizon.duration = 8.05;
  expect(s, Errc::kOutOfRange, "horizon.duration");
  s = base;
  s.horizon.duration = 30.0;
  expect(s, Errc::kCapacityExceeded, "horizon");
  s = base;
  s.agents[0].weights.time = -1.0;
  expect(s, Errc::kOutOfRange, "agents[0].weights");
  s = base;
  s.agents[1].zone.mu_cut = 1.0;
  expect(s, Errc::kOutOfRange, "agents[1].zone.mu_cut");
  s = base;
  s.agents[0].knot_s = {60.0, 50.0, 70.0};
  expect(s, Errc::kOutOfRange, "agents[0].knot_s");
  s = base;
  s.agents[0].route.from_arm = 4;
  expect(s, Errc::kOutOfRange, "agents[0].route");
  s = base;
  s.agents.clear();
  expect(s, Errc::kOutOfRange, "agents");
  s = base;
  s.agents.resize(kMaxAgents + 1, base.agents[0]);
  expect(s, Errc::kCapacityExceeded, "agents");
  s = base;
  s.agents[0].grid.explicit_strategies = {{{{0, std::nan(""), 0}}, {3.0, 2.0}}};
  expect(s, Errc::kNonFinite, "agents[0].grid.strategies[0]");
}

TEST_CASE("set_states rejects bad states and keeps the game as it was", "[model][bad-input]") {
  gnep_testing::ModelData g = make(paper_scenario(PaperCase::kEarlyCrossing, 20, 20));
  const double x_before = g.data.trajectory(0, 5).x[40];
  AgentState st[2] = {g.data.state(0), g.data.state(1)};
  st[1].v = std::nan("");
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kNonFinite);
  st[1] = g.data.state(1);
  st[0].d = -4.9;
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kOffRoad);
  st[0] = g.data.state(0);
  st[0].v = -1.0;
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kOutOfRange);
  st[0] = g.data.state(0);
  st[0].has_jerk = st[0].has_heading = true;
  st[0].j = std::nan("");
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kNonFinite);
  st[0].j = 0.0;
  st[0].d1 = 1.5;  // 56 deg off the lane's heading
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kOutOfRange);
  st[0].d1 = 0.0;
  st[0].d2 = -3.0;
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kOutOfRange);
  st[0].d2 = 0.0;
  st[0].first_knot = std::nan("");
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kNonFinite);
  st[0] = g.data.state(0);
  CHECK(set_states(g.model, g.data, st, 1) == Errc::kInvalidArgument);
  CHECK(set_states(g.model, g.data, nullptr, 2) == Errc::kInvalidArgument);
  CHECK(g.data.trajectory(0, 5).x[40] == x_before);
  // A valid new state re-samples in place.
  st[0] = g.data.state(0);
  st[0].s += 5.0;
  CHECK(set_states(g.model, g.data, st, 2) == Errc::kOk);
  CHECK(g.data.trajectory(0, 5).x[40] != x_before);
  CHECK(g.data.state(0).s == Approx(st[0].s));
}

TEST_CASE("one model serves many workspaces: each data is what a fresh game at its states would be", "[model][data]") {
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kSimultaneousCrossing, 24, 30)).value();
  GameData a = model.create_data(), b = model.create_data();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int round = 0; round < 20; ++round) {
    AgentState sa[2] = {model.agent(0).initial, model.agent(1).initial}, sb[2] = {sa[0], sa[1]};
    for (AgentState* st : {&sa[0], &sa[1], &sb[0], &sb[1]}) {
      st->s += 10.0 * U(rng);
      st->v = 1.0 + 8.0 * U(rng);
      st->a = -1.0 + 2.0 * U(rng);
    }
    REQUIRE(set_states(model, a, sa, 2) == Errc::kOk);
    REQUIRE(set_states(model, b, sb, 2) == Errc::kOk);
    // The reference: a model built with b's states as its initial ones, and its own data.
    ScenarioSpec spec = model.spec();
    spec.agents[0].initial = sb[0];
    spec.agents[1].initial = sb[1];
    const gnep_testing::ModelData ref = make(spec);
    CHECK(b.state(1).v == sb[1].v);
    CHECK(a.state(1).v == sa[1].v);  // a was not touched by b's cycle
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < model.num_strategies(i); k += 7) {
        const TrajectoryView x = b.trajectory(i, k), y = ref.data.trajectory(i, k);
        for (int t = 0; t < x.steps; t += 10) REQUIRE((x.x[t] == y.x[t] && x.v[t] == y.v[t] && x.kappa[t] == y.kappa[t]));
        REQUIRE(b.unary_cost(i, k) == ref.data.unary_cost(i, k));
      }
    double c0, c1, r0, r1;
    for (int k = 0; k < 24; k += 5) {
      const bool ok = pair_costs(model, b, 0, 1, k, 29 - k, &c0, &c1);
      REQUIRE(ok == pair_costs(ref.model, ref.data, 0, 1, k, 29 - k, &r0, &r1));
      if (ok) REQUIRE((c0 == r0 && c1 == r1));
    }
  }
  // A copy is an independent workspace.
  GameData c = a;
  AgentState moved[2] = {a.state(0), a.state(1)};
  moved[0].s += 1.0;
  REQUIRE(set_states(model, c, moved, 2) == Errc::kOk);
  CHECK(c.trajectory(0, 0).x[0] != a.trajectory(0, 0).x[0]);
}

TEST_CASE("set_states with agent flags re-samples only those agents, each as a full set_states would", "[model][data]") {
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 40, 36)).value();
  GameData full = model.create_data(), part = model.create_data();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int round = 0; round < 12; ++round) {
    AgentState st[2] = {model.agent(0).initial, model.agent(1).initial};
    for (AgentState& x : st) {
      x.s += 20.0 * U(rng);
      x.v = 0.5 + 9.0 * U(rng);
      x.a = -2.0 + 3.0 * U(rng);
    }
    const int agent = round % 2;  // re-sampled in `part`; the other keeps its last cycle
    Sampling sample[2] = {Sampling::kNone, Sampling::kNone};
    sample[agent] = round % 4 < 2 ? Sampling::kFull : Sampling::kTrajectories;
    const AgentState kept = part.state(1 - agent);
    const double kept_x = part.trajectory(1 - agent, 3).x[40];
    REQUIRE(set_states(model, full, st, 2) == Errc::kOk);
    REQUIRE(set_states(model, part, st, 2, sample) == Errc::kOk);
    for (int k = 0; k < model.num_strategies(agent); ++k) {
      const TrajectoryView x = part.trajectory(agent, k), y = full.trajectory(agent, k);
      for (int t = 0; t < x.steps; ++t)
        REQUIRE((x.x[t] == y.x[t] && x.y[t] == y.y[t] && x.yaw[t] == y.yaw[t] && x.v[t] == y.v[t] && x.a[t] == y.a[t] &&
                 x.kappa[t] == y.kappa[t] && x.j_lat[t] == y.j_lat[t] && x.progress[t] == y.progress[t] &&
                 x.offset[t] == y.offset[t]));
      REQUIRE(part.unary_cost(agent, k) == full.unary_cost(agent, k));
      REQUIRE(part.unary_feasible(agent, k) == full.unary_feasible(agent, k));
      REQUIRE(part.unary_constraints(agent, k).road == full.unary_constraints(agent, k).road);
    }
    CHECK(part.state(agent).s == st[agent].s);
    CHECK(part.state(1 - agent).s == kept.s);
    CHECK(part.trajectory(1 - agent, 3).x[40] == kept_x);
    // Every state is still checked, sampled or not.
    AgentState bad[2] = {st[0], st[1]};
    bad[1 - agent].v = std::nan("");
    CHECK(set_states(model, part, bad, 2, sample) == Errc::kNonFinite);
    if (sample[agent] == Sampling::kFull) {  // and the interaction data: every pair's costs
      AgentState both[2] = {st[0], st[1]};
      GameData fresh = model.create_data();
      REQUIRE(set_states(model, fresh, both, 2) == Errc::kOk);
      const Sampling all[2] = {Sampling::kFull, Sampling::kFull};
      REQUIRE(set_states(model, part, both, 2, all) == Errc::kOk);
      for (int k0 = 0; k0 < model.num_strategies(0); k0 += 3)
        for (int k1 = 0; k1 < model.num_strategies(1); k1 += 5) {
          double a0, a1, b0, b1;
          const bool ok = pair_costs(model, part, 0, 1, k0, k1, &a0, &a1);
          REQUIRE(ok == pair_costs(model, fresh, 0, 1, k0, k1, &b0, &b1));
          if (ok) REQUIRE((a0 == b0 && a1 == b1));
        }
    }
  }
}

TEST_CASE("a workspace made for another model is refused, not read out of bounds", "[model][data][bad-input]") {
  const GameModel small = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 20, 20)).value();
  const GameModel big = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 30, 20)).value();
  GameData data = small.create_data();
  CHECK(data.fits(small));
  CHECK_FALSE(data.fits(big));
  const AgentState st[2] = {data.state(0), data.state(1)};
  CHECK(set_states(big, data, st, 2) == Errc::kInvalidArgument);
  CHECK_FALSE(evaluate(big, data, Profile{25, 3}).feasible);
  auto table = TableGame::from_game(big, data);
  REQUIRE_FALSE(table.ok());
  CHECK(table.error().code == Errc::kInvalidArgument);
  CHECK_FALSE(GameData{}.fits(small));  // an empty workspace fits nothing
}

// AgentSpec::drivable_only (issue 13): over seeded random states of both paper cases, every
// strategy it keeps feasible passes the planner's sample-by-sample drivability check (the model's
// steering-rate bound is conservative), it only ever removes strategies, and what it removes
// breaks a jerk or steering limit.
TEST_CASE("drivable_only: a feasible strategy is drivable sample by sample, it removes only undrivable ones") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int kept = 0, removed = 0;
  for (PaperCase which : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    ScenarioSpec soft = paper_scenario(which, 60, 60);
    ScenarioSpec hard = soft;
    hard.agents[0].drivable_only = true;
    const GameModel ms = GameModel::create(soft).value(), mh = GameModel::create(hard).value();
    GameData ds = ms.create_data(), dh = mh.create_data();
    const Vehicle& car = hard.agents[0].vehicle;
    for (int trial = 0; trial < 150; ++trial) {
      AgentState st[2] = {AgentState{10.0 + 50.0 * u(rng), 0.0, 0.5 + 7.5 * u(rng), -2.0 + 3.5 * u(rng)},
                          AgentState{10.0 + 40.0 * u(rng), 0.0, 1.0 + 7.0 * u(rng), 0.0}};
      if (trial % 2) {  // continuing a last plan: its jerk, heading and curvature (AgentState::rates)
        st[0].has_jerk = st[0].has_heading = true;
        st[0].j = -2.0 + 4.0 * u(rng);
        st[0].d1 = -0.1 + 0.2 * u(rng);
        st[0].d2 = -0.05 + 0.1 * u(rng);
      }
      REQUIRE(set_states(ms, ds, st, 2) == Errc::kOk);
      REQUIRE(set_states(mh, dh, st, 2) == Errc::kOk);
      for (int k = 0; k < mh.num_strategies(0); ++k) {
        const bool f_soft = ds.unary_feasible(0, k), f_hard = dh.unary_feasible(0, k);
        const UnaryConstraints c = dh.unary_constraints(0, k);
        CAPTURE(trial, k, st[0].s, st[0].v, st[0].a);
        REQUIRE((!f_hard || f_soft));  // only removes
        if (f_hard) {
          ++kept;
          const Drivability d = check_drivable(dh.trajectory(0, k), mh.num_steps(), car, 1e-9);
          CAPTURE(to_string(d.limit), d.sample, d.value, d.bound);
          REQUIRE(d.drivable());
        } else if (f_soft) {
          ++removed;
          REQUIRE(std::max({c.jerk_lon, c.jerk_lat, c.steer, c.steer_rate}) > 1e-9);
          const Drivability d = check_drivable(dh.trajectory(0, k), mh.num_steps(), car, 1e-9);
          // The steering-rate bound may remove a strategy the exact check keeps; nothing else.
          if (d.drivable()) REQUIRE(std::max({c.jerk_lon, c.jerk_lat, c.steer}) <= 1e-9);
        }
      }
    }
  }
  CHECK(kept > 1000);
  CHECK(removed > 1000);
}

namespace {

// Row k of agent i in two data, every sampled value compared bit for bit (the 13 per-step arrays,
// every perspective's ellipse and radius, the window boxes). Both rows are sampled first.
bool same_row(const GameModel& model, const GameData& a, const GameData& b, int i, int k) {
  a.sample_row(i, k);
  b.sample_row(i, k);
  const detail::TrajectoryBank& A = a.bank(i);
  const detail::TrajectoryBank& B = b.bank(i);
  const int T = model.num_steps(), W = model.num_windows(), K = A.strategies;
  const std::size_t o = static_cast<std::size_t>(k) * T;
  auto same = [](const void* x, const void* y, std::size_t bytes) { return std::memcmp(x, y, bytes) == 0; };
  const std::size_t row = T * sizeof(double);
  for (auto v : {&detail::TrajectoryBank::x, &detail::TrajectoryBank::y, &detail::TrajectoryBank::yaw,
                        &detail::TrajectoryBank::c, &detail::TrajectoryBank::s, &detail::TrajectoryBank::v,
                        &detail::TrajectoryBank::a, &detail::TrajectoryBank::j_lon, &detail::TrajectoryBank::kappa,
                        &detail::TrajectoryBank::a_lat, &detail::TrajectoryBank::j_lat,
                        &detail::TrajectoryBank::progress, &detail::TrajectoryBank::offset})
    if (!same(&(A.*v)[o], &(B.*v)[o], row)) return false;
  for (int g = 0; g < model.num_groups(); ++g) {
    const std::size_t go = (static_cast<std::size_t>(g) * K + k) * T;
    if (!same(&A.shape[go], &B.shape[go], T * sizeof(EllipseShape)) || !same(&A.radius[go], &B.radius[go], row))
      return false;
  }
  const std::size_t wo = static_cast<std::size_t>(k) * W * 4;
  return same(&A.window_box[wo], &B.window_box[wo], W * 4 * sizeof(double));
}

bool same_unary(const GameData& a, const GameData& b, int i, int k) {
  const UnaryTerms &x = a.unary_terms(i, k), &y = b.unary_terms(i, k);
  const UnaryConstraints &p = a.unary_constraints(i, k), &q = b.unary_constraints(i, k);
  const double u = a.unary_cost(i, k), v = b.unary_cost(i, k);
  return std::memcmp(&x, &y, sizeof x) == 0 && std::memcmp(&p, &q, sizeof p) == 0 && std::memcmp(&u, &v, sizeof u) == 0 &&
         a.unary_feasible(i, k) == b.unary_feasible(i, k);
}

}  // namespace

TEST_CASE("rows sampled on first read are the full sampling's, bit for bit, whatever was read before", "[model][data][lazy]") {
  // A reused workspace read in random order over 300 seeded cycles (some agents kept, stale rows
  // read before the new states, copies made mid-cycle) against a reference sampled in full right
  // after each set_states: every value of every row, every unary term, random pairs' costs.
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 36, 30)).value();
  GameData lazy = model.create_data(), full = model.create_data();
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int T = model.num_steps();
  int compared_rows = 0, compared_pairs = 0;
  for (int cycle = 0; cycle < 300; ++cycle) {
    // Stale rows read before the new states (they must be re-sampled after set_states).
    for (int r = 0; r < 5; ++r) {
      const int i = static_cast<int>(rng() % 2);
      (void)lazy.trajectory(i, static_cast<int>(rng() % model.num_strategies(i))).x[0];
    }
    AgentState st[2] = {model.agent(0).initial, model.agent(1).initial};
    for (AgentState& x : st) {
      x.s += 25.0 * U(rng) - 5.0;
      x.v = 9.0 * U(rng);
      x.a = -2.5 + 4.0 * U(rng);
      x.d = 0.4 * (U(rng) - 0.5);
    }
    Sampling levels[2] = {Sampling::kFull, Sampling::kFull};
    if (cycle % 5 == 3) levels[cycle % 2] = Sampling::kNone;  // that agent keeps its last cycle
    if (cycle % 7 == 2) levels[(cycle + 1) % 2] = Sampling::kTrajectories;
    REQUIRE(set_states(model, lazy, st, 2, levels) == Errc::kOk);
    const AgentState held[2] = {lazy.state(0), lazy.state(1)};
    REQUIRE(set_states(model, full, held, 2) == Errc::kOk);
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < model.num_strategies(i); ++k) full.sample_row(i, k);  // the full sampling
    // Part of the rows read the way the solver reads them (pairs), in random order.
    double c0, c1, r0, r1;
    for (int p = 0; p < 40; ++p) {
      const int k0 = static_cast<int>(rng() % model.num_strategies(0)), k1 = static_cast<int>(rng() % model.num_strategies(1));
      const bool ok = pair_costs(model, lazy, 0, 1, k0, k1, &c0, &c1);
      REQUIRE(ok == pair_costs(model, full, 0, 1, k0, k1, &r0, &r1));
      if (ok) REQUIRE((std::memcmp(&c0, &r0, sizeof c0) == 0 && std::memcmp(&c1, &r1, sizeof c1) == 0));
      ++compared_pairs;
    }
    const GameData* check = &lazy;
    GameData copy;
    if (cycle % 11 == 5) {  // a copy made mid-cycle is the same workspace
      copy = lazy;
      check = &copy;
    }
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < model.num_strategies(i); ++k) {
        REQUIRE(same_unary(*check, full, i, k));
        REQUIRE(same_row(model, *check, full, i, k));
        ++compared_rows;
        // The unary terms are those of the row's own samples.
        const TrajectoryView tr = check->trajectory(i, k);
        UnaryTerms u;
        for (int t = 0; t < T; ++t)
          add_sample(u, model.agent(i).vehicle.limits, (t == 0 || t == T - 1) ? 0.5 * model.dt() : model.dt(), tr.j_lon[t],
                     tr.j_lat[t], tr.offset[t]);
        const UnaryTerms& w = check->unary_terms(i, k);
        REQUIRE((u.jerk_lon == w.jerk_lon && u.jerk_lat == w.jerk_lat && u.jerk_limit == w.jerk_limit && u.offset == w.offset));
        REQUIRE(check->progress(i, k, T - 1) == tr.progress[T - 1]);
      }
  }
  CHECK(compared_rows == 300 * (36 + 30));
  CHECK(compared_pairs == 300 * 40);
}

TEST_CASE("Sampling::kOnDemand: each strategy asked for is the full sampling's, bit for bit", "[model][data][lazy]") {
  // 200 seeded cycles: agent 1 set on demand, a random subset of its strategies asked for (some
  // twice), each compared (unary values, every sampled value) with a workspace sampled in full.
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kSimultaneousCrossing, 30, 40)).value();
  GameData part = model.create_data(), full = model.create_data();
  std::mt19937_64 rng(1412);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int asked = 0;
  for (int cycle = 0; cycle < 200; ++cycle) {
    AgentState st[2] = {model.agent(0).initial, model.agent(1).initial};
    for (AgentState& x : st) {
      x.s += 30.0 * U(rng) - 5.0;
      x.v = 10.0 * U(rng);
      x.a = -3.0 + 4.5 * U(rng);
    }
    const Sampling levels[2] = {Sampling::kNone, Sampling::kOnDemand};
    REQUIRE(set_states(model, part, st, 2, levels) == Errc::kOk);
    const AgentState held[2] = {part.state(0), st[1]};
    REQUIRE(set_states(model, full, held, 2) == Errc::kOk);
    CHECK(part.state(1).s == st[1].s);
    for (int n = 0; n < 12; ++n) {
      const int k = static_cast<int>(rng() % model.num_strategies(1));
      sample_unary(model, part, 1, k);
      REQUIRE(same_unary(part, full, 1, k));
      REQUIRE(same_row(model, part, full, 1, k));
      REQUIRE(part.progress(1, k, model.num_steps() - 1) == full.progress(1, k, model.num_steps() - 1));
      ++asked;
    }
    sample_unary(model, part, 0, 0);  // an agent sampled in full (or kept): a no-op
    REQUIRE(same_unary(part, full, 0, 0));
  }
  CHECK(asked == 2400);
}
