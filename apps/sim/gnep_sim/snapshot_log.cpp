#include "gnep_sim/snapshot_log.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace gnep_sim {

gnep::WorldSnapshot RecordedCycle::snapshot() const noexcept {
  gnep::WorldSnapshot s;
  s.time = time;
  s.ego = ego;
  s.objects = objects.empty() ? nullptr : objects.data();
  s.num_objects = static_cast<int>(objects.size());
  return s;
}

namespace {

using nlohmann::json;

json pose_json(double x, double y, double yaw, double v, double a) {
  return {{"x", x}, {"y", y}, {"yaw", yaw}, {"v", v}, {"a", a}};
}

json cycle_json(const RecordedCycle& c) {
  json objects = json::array();
  for (const gnep::WorldObject& o : c.objects) {
    json j = pose_json(o.x, o.y, o.yaw, o.v, o.a);
    j["id"] = o.id;
    j["intent"] = static_cast<int>(o.intent);
    objects.push_back(j);
  }
  json ego = c.ego.known ? pose_json(c.ego.x, c.ego.y, c.ego.yaw, c.ego.v, c.ego.a) : json(nullptr);
  return {{"time", c.time}, {"ego", ego}, {"objects", objects}, {"status", c.status}, {"ego_strategy", c.ego_strategy}};
}

// A finite number at key of object j; throws naming the key.
double number(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) throw std::runtime_error(std::string("\"") + key + "\": missing or not a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw std::runtime_error(std::string("\"") + key + "\": not finite");
  return v;
}

RecordedCycle cycle_from(const json& j) {
  if (!j.is_object()) throw std::runtime_error("a cycle must be an object");
  RecordedCycle c;
  c.time = number(j, "time");
  const auto ego = j.find("ego");
  if (ego == j.end()) throw std::runtime_error("\"ego\": missing (null for no ego state)");
  if (!ego->is_null()) {
    if (!ego->is_object()) throw std::runtime_error("\"ego\": must be an object or null");
    c.ego = gnep::EgoPose{true, number(*ego, "x"), number(*ego, "y"), number(*ego, "yaw"), number(*ego, "v"), number(*ego, "a")};
  }
  const auto objects = j.find("objects");
  if (objects == j.end() || !objects->is_array()) throw std::runtime_error("\"objects\": missing or not an array");
  for (const json& o : *objects) {
    if (!o.is_object() || !o.contains("id") || !o["id"].is_number_integer())
      throw std::runtime_error("\"objects\": every object needs an integer \"id\"");
    const int intent = o.value("intent", 0);
    if (intent < 0 || intent > 3) throw std::runtime_error("\"objects\": \"intent\" must be 0..3");
    c.objects.push_back(gnep::WorldObject{o["id"].get<std::int64_t>(), number(o, "x"), number(o, "y"), number(o, "yaw"),
                                          number(o, "v"), number(o, "a"), static_cast<gnep::Intent>(intent)});
  }
  c.status = j.value("status", std::string());
  c.ego_strategy = j.value("ego_strategy", -1);
  return c;
}

}  // namespace

std::string snapshot_lines(const SnapshotRun& run) {
  const json header = {{"kind", "gnep-snapshots"}, {"version", 1}, {"run", run.run}, {"seed", run.seed},
                       {"planner_seed", run.planner_seed}, {"planner", run.planner}, {"solver", run.solver},
                       {"scenario", run.scenario}};
  std::string out = header.dump() + "\n";
  for (const RecordedCycle& c : run.cycles) out += cycle_json(c).dump() + "\n";
  return out;
}

std::vector<SnapshotRun> read_snapshot_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<SnapshotRun> runs;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (line.empty()) continue;
    try {
      const json j = json::parse(line);
      if (j.is_object() && j.value("kind", std::string()) == "gnep-snapshots") {
        if (j.value("version", 0) != 1) throw std::runtime_error("\"version\": only 1 is known");
        SnapshotRun r;
        r.run = j.value("run", std::string("nominal"));
        r.seed = j.value("seed", std::uint64_t{1});
        r.planner_seed = j.value("planner_seed", r.seed);  // recorded before 2026-12-25: seeded per run
        r.planner = j.value("planner", std::string("gnep"));
        r.solver = j.value("solver", std::string("pso"));
        if (!j.contains("scenario") || !j["scenario"].is_object()) throw std::runtime_error("\"scenario\": missing");
        r.scenario = j["scenario"];
        runs.push_back(std::move(r));
        continue;
      }
      if (runs.empty()) throw std::runtime_error("a cycle before the first header line");
      runs.back().cycles.push_back(cycle_from(j));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(no) + ": " + e.what());
    }
  }
  if (runs.empty()) throw std::runtime_error(path + ": no run (no header line)");
  for (const SnapshotRun& r : runs)
    if (r.cycles.empty()) throw std::runtime_error(path + ": run \"" + r.run + "\" has no cycle");
  return runs;
}

}  // namespace gnep_sim
