// Configuration: defaults, --help, a JSON config file, flags over the file, the map file.
#include "config.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <vector>

using namespace gnep;
using namespace gnep::lcmd;

namespace {
int parse(std::vector<const char*> args, DaemonConfig& c, std::string& msg) {
  args.insert(args.begin(), "gnep-lcmd");
  return parse_daemon_config(static_cast<int>(args.size()), args.data(), c, msg);
}
std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/" + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("no arguments: the paper's intersection, default channels, LCM_DEFAULT_URL", "[lcm][config]") {
  DaemonConfig c;
  std::string msg;
  REQUIRE(parse({}, c, msg) == 0);
  REQUIRE(finalize_daemon_config(c, msg));
  CHECK(c.lcm_url.empty());
  CHECK(c.object_list_channel == "GNEP_OBJECT_LIST");
  CHECK(c.trajectory_channel == "GNEP_TRAJECTORY");
  CHECK(c.prediction_channel == "GNEP_PREDICTION");
  CHECK(c.status_channel == "GNEP_STATUS");
  CHECK(c.planner.ego_route.from_arm == 0);
  CHECK(c.planner.ego_route.manoeuvre == Manoeuvre::kLeft);
  CHECK(c.planner.map.lane_width == 3.15);
  CHECK(c.stop.decel == 2.5);
  CHECK(c.stop.jerk == 1.5);
}

TEST_CASE("--help documents channels, URL, map, route, deadline, stale age, watchdog, caps", "[lcm][config]") {
  DaemonConfig c;
  std::string msg;
  CHECK(parse({"--help"}, c, msg) == 1);  // print and exit 0
  for (const char* word : {"--lcm-url", "LCM_DEFAULT_URL", "--object-list-channel", "--trajectory-channel",
                           "--prediction-channel", "--status-channel", "--map", "--ego-arm", "--ego-manoeuvre",
                           "--deadline-ms", "--stale-ms", "--watchdog-ms", "--max-bytes", "--max-objects",
                           "--config", "GNEP_OBJECT_LIST"})
    CHECK_THAT(msg, Catch::Contains(word));
}

TEST_CASE("a JSON config file sets values and flags override it", "[lcm][config]") {
  const std::string file = temp_file("gnep_lcmd_test_config.json",
                                     R"({"deadline-ms": 25, "status-channel": "S2", "ego-arm": 2,
                                        "ego-manoeuvre": "straight", "max-objects": 16})");
  DaemonConfig c;
  std::string msg;
  REQUIRE(parse({"--config", file.c_str(), "--deadline-ms", "30"}, c, msg) == 0);
  REQUIRE(finalize_daemon_config(c, msg));
  CHECK(c.deadline_ms == 30.0);
  CHECK(c.status_channel == "S2");
  CHECK(c.caps.max_objects == 16);
  CHECK(c.planner.ego_route.from_arm == 2);
  CHECK(c.planner.ego_route.manoeuvre == Manoeuvre::kStraight);
  // The effective configuration round-trips through JSON.
  DaemonConfig d;
  from_json_into(to_json(c), d);
  CHECK(to_json(d) == to_json(c));
}

TEST_CASE("bad options and files are refused with a message", "[lcm][config]") {
  DaemonConfig c;
  std::string msg;
  CHECK(parse({"--ego-arm", "7"}, c, msg) > 1);
  CHECK(parse({"--ego-manoeuvre", "u-turn"}, c, msg) > 1);
  CHECK(parse({"--no-such-flag"}, c, msg) > 1);
  CHECK(parse({"--config", "/nonexistent/x.json"}, c, msg) == 2);
  const std::string bad = temp_file("gnep_lcmd_bad.json", "{not json");
  CHECK(parse({"--config", bad.c_str()}, c, msg) == 2);
  DaemonConfig e;
  e.map_file = "/nonexistent/map.json";
  CHECK_FALSE(finalize_daemon_config(e, msg));
}

TEST_CASE("a map file replaces the paper's intersection", "[lcm][config]") {
  const std::string file = temp_file("gnep_lcmd_map.json",
                                     R"({"lane_width": 3.5, "arms": [{"heading_deg": 0}, {"heading_deg": 90},
                                        {"heading_deg": 180}, {"heading_deg": 270}]})");
  DaemonConfig c;
  std::string msg;
  REQUIRE(parse({"--map", file.c_str()}, c, msg) == 0);
  REQUIRE(finalize_daemon_config(c, msg));
  CHECK(c.planner.map.lane_width == 3.5);
  CHECK(c.planner.map.arms[1].heading == Approx(1.5707963));
  CHECK(c.planner.map.arms[1].length == 60.0);  // default kept
  // Radians under the old key are refused, with the file and field named.
  const std::string radians = temp_file("gnep_lcmd_map_rad.json", R"({"arms": [{"heading": 1.57}, {}, {}, {}]})");
  DaemonConfig r;
  REQUIRE(parse({"--map", radians.c_str()}, r, msg) == 0);
  CHECK_FALSE(finalize_daemon_config(r, msg));
  CHECK(msg.find(radians + ": map.arms[0].heading: unknown key") != std::string::npos);
}

TEST_CASE("config files: unknown keys, wrong types and bad values named with the file", "[lcm][config][bad-input]") {
  DaemonConfig c;
  std::string msg;
  const std::string unknown = temp_file("gnep_lcmd_unknown.json", R"({"deadline-ms": 20, "dedline-ms": 20})");
  CHECK(parse({"--config", unknown.c_str()}, c, msg) == 2);
  CHECK(msg.find(unknown + ": dedline-ms: unknown key") != std::string::npos);
  const std::string type = temp_file("gnep_lcmd_type.json", R"({"deadline-ms": [20]})");
  CHECK(parse({"--config", type.c_str()}, c, msg) == 2);
  CHECK(msg.find(type + ": deadline-ms: expected a number, a string or true/false, got array") != std::string::npos);
  const std::string value = temp_file("gnep_lcmd_value.json", R"({"deadline-ms": 0.5})");
  CHECK(parse({"--config", value.c_str()}, c, msg) == 2);
  CHECK(msg.find(value) != std::string::npos);
  CHECK(msg.find("deadline-ms") != std::string::npos);
  // Round trip: --print-config's JSON read back as a config gives the same JSON.
  DaemonConfig a;
  REQUIRE(parse({"--deadline-ms", "25", "--solver", "ibr", "--verbose"}, a, msg) == 0);
  const std::string printed = temp_file("gnep_lcmd_printed.json", to_json(a).dump());
  DaemonConfig b;
  REQUIRE(parse({"--config", printed.c_str()}, b, msg) == 0);
  CHECK(to_json(b) == to_json(a));
}
