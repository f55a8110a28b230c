// Planner: the library's receding-horizon planner (gnep/planner) for a two-agent scenario (agent 0
// the ego, agent 1 the model of every other road user), one plan() per call: a snapshot dict in,
// a dict with the status, the reason and the plans as arrays out.
#include "convert.hpp"
#include "model.hpp"

#include <gnep/planner/planner.hpp>

#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <functional>
#include <set>

namespace gnep_py {

namespace {

struct Planner {
  gnep::PlannerModel model;
  gnep::PlannerWorkspace workspace;
  gnep::PlanResult result;
  std::vector<gnep::WorldObject> objects;
};

// The numbers of a dict; refuses unknown keys and non-numbers, naming the field.
void read_fields(nb::handle obj, const std::string& where, const std::set<std::string>& required,
                 const std::set<std::string>& optional, const std::function<void(const std::string&, nb::handle)>& set) {
  if (!nb::isinstance<nb::dict>(obj)) raise_value_error(where + ": expected a dict");
  nb::dict d = nb::borrow<nb::dict>(obj);
  for (auto [k, v] : d) {
    const std::string key = nb::cast<std::string>(nb::str(k));
    if (!required.count(key) && !optional.count(key)) raise_value_error(where + "." + key + ": unknown key");
    set(key, v);
  }
  for (const std::string& key : required)
    if (!d.contains(key.c_str())) raise_value_error(where + "." + key + ": missing");
}

double number(nb::handle v, const std::string& where) {
  try {
    return nb::cast<double>(v);
  } catch (const nb::cast_error&) {
    raise_value_error(where + ": expected a number");
  }
}

gnep::Intent intent_of(nb::handle v, const std::string& where) {
  const std::string s = nb::cast<std::string>(nb::str(v));
  if (s == "unknown") return gnep::Intent::kUnknown;
  if (s == "left") return gnep::Intent::kLeft;
  if (s == "straight") return gnep::Intent::kStraight;
  if (s == "right") return gnep::Intent::kRight;
  raise_value_error(where + ": unknown intent '" + s + "' (unknown, left, straight, right)");
}

gnep::WorldSnapshot snapshot_of(nb::dict snap, std::vector<gnep::WorldObject>* objects) {
  gnep::WorldSnapshot out;
  objects->clear();
  read_fields(snap, "snapshot", {"time"}, {"ego", "objects"}, [&](const std::string& key, nb::handle v) {
    if (key == "time") out.time = number(v, "snapshot.time");
    if (key == "ego" && !v.is_none()) {
      out.ego.known = true;
      read_fields(v, "snapshot.ego", {"x", "y", "yaw", "v"}, {"a"}, [&](const std::string& k, nb::handle x) {
        const double val = number(x, "snapshot.ego." + k);
        if (k == "x") out.ego.x = val;
        if (k == "y") out.ego.y = val;
        if (k == "yaw") out.ego.yaw = val;
        if (k == "v") out.ego.v = val;
        if (k == "a") out.ego.a = val;
      });
    }
    if (key == "objects") {
      int q = 0;
      for (nb::handle o : v) {
        const std::string where = "snapshot.objects[" + std::to_string(q++) + "]";
        gnep::WorldObject w;
        read_fields(o, where, {"id", "x", "y", "yaw", "v"}, {"a", "intent"}, [&](const std::string& k, nb::handle x) {
          if (k == "intent") { w.intent = intent_of(x, where + ".intent"); return; }
          if (k == "id") { w.id = nb::cast<std::int64_t>(x); return; }
          const double val = number(x, where + "." + k);
          if (k == "x") w.x = val;
          if (k == "y") w.y = val;
          if (k == "yaw") w.yaw = val;
          if (k == "v") w.v = val;
          if (k == "a") w.a = val;
        });
        objects->push_back(w);
      }
    }
  });
  out.objects = objects->data();
  out.num_objects = static_cast<int>(objects->size());
  return out;
}

// Points as rows of (t, x, y, yaw, v, a, kappa, s).
nb::object points_of(const gnep::PlannedTrajectory& p) {
  std::vector<double> v;
  for (int q = 0; q < p.num_points; ++q) {
    const gnep::TrajectoryPoint& t = p.points[q];
    v.insert(v.end(), {t.t, t.x, t.y, t.yaw, t.v, t.a, t.kappa, t.s});
  }
  return to_numpy(std::move(v), static_cast<std::size_t>(p.num_points), 8);
}

nb::dict result_dict(const gnep::PlanResult& r) {
  nb::dict out;
  out["status"] = gnep::to_string(r.status);
  out["reason"] = gnep::to_string(r.reason);
  out["solved"] = r.solved;
  out["solve_status"] = gnep::to_string(r.solve_status);
  out["state_error"] = gnep::to_string(r.state_error);
  out["j_exact"] = r.j_exact;
  out["evaluations"] = r.evaluations;
  out["time_ms"] = r.time_ms;
  out["ego_matched"] = r.ego_matched;
  out["ego_s"] = r.ego_s;
  out["ego_d"] = r.ego_d;
  out["objects_matched"] = r.objects_matched;
  out["objects_ignored"] = r.objects_ignored;
  out["objects_bad"] = r.objects_bad;
  out["objects_over_capacity"] = r.objects_over_capacity;
  out["hypotheses"] = r.hypotheses;
  out["opponent_id"] = r.opponent_id;
  out["opponent_route"] = r.opponent_route;
  out["leader_id"] = r.leader_id;  // the car ahead on the ego's path (-1: none), its bumper gap [m]
  out["leader_gap"] = r.leader_gap;
  out["ego_strategy"] = r.ego_strategy;
  out["opponent_strategy"] = r.opponent_strategy;
  nb::list players;  // the road users played in the game, most urgent first
  for (int q = 0; q < r.num_players; ++q) {
    nb::dict u;
    u["id"] = r.players[static_cast<std::size_t>(q)].id;
    u["route"] = r.players[static_cast<std::size_t>(q)].route;
    u["strategy"] = r.players[static_cast<std::size_t>(q)].strategy;
    u["order"] = to_string(r.players[static_cast<std::size_t>(q)].order);
    players.append(u);
  }
  out["players"] = players;
  out["checked"] = r.checked;
  out["safety_gap"] = r.safety_gap;
  out["has_ego_plan"] = r.has_ego_plan;
  out["ego"] = points_of(r.ego);
  nb::list preds;
  for (int q = 0; q < r.num_predictions; ++q) {
    nb::dict p;
    p["object_id"] = r.predictions[q].object_id;
    p["route"] = r.predictions[q].route;
    p["strategy"] = r.predictions[q].strategy;
    p["points"] = points_of(r.predictions[q]);
    preds.append(p);
  }
  out["predictions"] = preds;
  return out;
}

gnep::SolverOptions planner_solver(const std::string& name, int threads) {
  gnep::SolverKind kind;
  if (!gnep::parse_solver_kind(name.c_str(), &kind))
    raise_value_error("solver: unknown solver '" + name + "' (pso, pso-paper, ibr, exhaustive)");
  gnep::SolverOptions o = gnep::SolverOptions::of(kind);
  o.threads = threads;
  return o;
}

}  // namespace

void bind_planner(nb::module_& m) {
  nb::class_<Planner>(m, "Planner",
                      "The library's planner for a two-agent scenario: agent 0 is the ego, agent 1 the model of "
                      "every other road user (docs/planner.md)")
      .def("__init__", [](Planner* self, const Scenario& sc, const std::string& solver, int threads, std::uint64_t seed,
                          int max_objects, int max_players) {
            auto planned = gnep::planner_spec(sc.spec);  // agent 1 through the library's human model
            if (!planned) raise_value_error(planned.error().message);
            gnep::PlannerSpec spec = planned.value();
            spec.solver = planner_solver(solver, threads);
            spec.max_objects = max_objects;
            spec.max_players = max_players;
            auto model = gnep::PlannerModel::create(spec);
            if (!model) raise_value_error(model.error().message);
            auto ws = model->create_workspace(seed);
            if (!ws) raise_value_error(ws.error().message);
            gnep::PlanResult result = model->create_result();
            new (self) Planner{std::move(model.value()), std::move(ws.value()), std::move(result), {}};
          }, nb::arg("scenario"), nb::arg("solver") = "pso", nb::arg("threads") = 1, nb::arg("seed") = 1,
          nb::arg("max_objects") = 64, nb::arg("max_players") = gnep::kMaxPlayers)
      .def("plan", [](Planner& p, nb::dict snapshot, std::optional<double> deadline_ms) {
            const gnep::WorldSnapshot snap = snapshot_of(snapshot, &p.objects);
            gnep::Clock::time_point deadline = gnep::Clock::time_point::max();
            if (deadline_ms) {
              if (!(*deadline_ms >= 0.0) || *deadline_ms > 1e7) raise_value_error("deadline_ms: expected 0..1e7 ms");
              deadline = gnep::Clock::now() + std::chrono::duration_cast<gnep::Clock::duration>(
                                                  std::chrono::duration<double, std::milli>(*deadline_ms));
            }
            {
              nb::gil_scoped_release unlocked;
              gnep::plan(p.model, p.workspace, snap, deadline, &p.result);
            }
            return result_dict(p.result);
          }, nb::arg("snapshot"), nb::arg("deadline_ms") = nb::none(),
          "One planning cycle. snapshot: {'time': s, 'ego': {x, y, yaw, v[, a]} or None, 'objects': [{id, x, y, yaw, "
          "v[, a, intent]}]}. Returns status, reason, ... and 'ego' / predictions' 'points' as arrays of rows (t, x, "
          "y, yaw, v, a, kappa, s).")
      .def_prop_ro("num_routes", [](const Planner& p) { return p.model.num_routes(); });
}

}  // namespace gnep_py
