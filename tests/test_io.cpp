// Scenario files and the Gambit export.
#include <gnep/gnep.hpp>

#include "json_reader.hpp"
#include "nfg.hpp"
#include "support/game_fixture.hpp"
#include "scenario_json.hpp"

#include <catch2/catch.hpp>

#include <sstream>

using namespace gnep;
using nlohmann::json;

TEST_CASE("a scenario round-trips through JSON", "[io]") {
  const ScenarioSpec a = paper_scenario(PaperCase::kEarlyCrossing, 12, 18);
  auto b = io::scenario_from_json(io::scenario_to_json(a));
  REQUIRE(b.ok());
  auto ga = gnep_testing::make_game(a), gb = gnep_testing::make_game(b.value());
  REQUIRE(gb.ok());
  REQUIRE(gb->model.num_strategies(1) == 18);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < ga->model.num_strategies(i); ++k) CHECK(ga->data.unary_cost(i, k) == Approx(gb->data.unary_cost(i, k)));
}

TEST_CASE("the speed ramp's shape is read, written and changes the game", "[io]") {
  auto quintic = io::scenario_from_json(json::parse(
      R"({"base": "paper-case1", "agents": [{"grid": {"size": 12, "speed_shape": "quintic"}},
                                            {"grid": {"strategies": [{"offsets": [0, 0, 0], "v_target": 3, "t_reach": 2,
                                                                      "speed_shape": "quintic"}]}}]})"));
  REQUIRE(quintic.ok());
  CHECK(quintic->agents[0].grid.speed_shape == SpeedShape::kQuintic);
  CHECK(quintic->agents[1].grid.explicit_strategies[0].speed.shape == SpeedShape::kQuintic);
  auto back = io::scenario_from_json(io::scenario_to_json(quintic.value()));
  REQUIRE(back.ok());
  CHECK(back->agents[0].grid.speed_shape == SpeedShape::kQuintic);
  CHECK(back->agents[1].grid.explicit_strategies[0].speed.shape == SpeedShape::kQuintic);
  // The default is quartic, and the two shapes give different trajectories (and costs).
  auto quartic = io::scenario_from_json(json::parse(R"({"base": "paper-case1", "agents": [{"grid": {"size": 12}}]})"));
  REQUIRE(quartic.ok());
  CHECK(quartic->agents[0].grid.speed_shape == SpeedShape::kQuartic);
  auto g4 = gnep_testing::make_game(quartic.value()), g5 = gnep_testing::make_game(quintic.value());
  REQUIRE(g4.ok());
  REQUIRE(g5.ok());
  int differ = 0;
  for (int k = 0; k < 12; ++k) differ += g4->data.trajectory(0, k).v[5] != g5->data.trajectory(0, k).v[5];
  CHECK(differ > 0);
  auto bad = io::scenario_from_json(json::parse(R"({"base": "paper-case1", "agents": [{"grid": {"speed_shape": "cubic"}}]})"));
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("agents[0].grid.speed_shape") != std::string::npos);
}

TEST_CASE("malformed scenario files get an error naming the field", "[io][bad-input]") {
  auto err = [](const std::string& text) {
    auto sc = io::scenario_from_json(json::parse(text));
    REQUIRE_FALSE(sc.ok());
    return sc.error().message;
  };
  CHECK(err(R"({"base": "paper-case1", "agents": [{"initial": {"v": "fast"}}]})").find("agents[0].initial.v") != std::string::npos);
  CHECK(err(R"({"base": "paper-case1", "horizon": {"dt": -0.1, "durashun": 8}})").find("horizon.durashun") != std::string::npos);
  CHECK(err(R"({"base": "paper-case9"})").find("base") != std::string::npos);
  CHECK(err(R"({"agents": []})").find("agents") != std::string::npos);
  CHECK(err(R"({"base": "paper-case2", "agents": [{}, {"route": {"manoeuvre": "u-turn"}}]})").find("agents[1].route.manoeuvre") != std::string::npos);
  CHECK(err(R"({"base": "paper-case2", "agents": [{"grid": {"strategies": [{"offsets": [0, 0], "v_target": 3, "t_reach": 2}]}}]})").find("agents[0].grid.strategies[0].offsets") != std::string::npos);
  CHECK(err(R"({"base": "paper-case2", "intersection": {"arms": [{}, {}]}})").find("intersection.arms") != std::string::npos);
  CHECK(err(R"([1, 2, 3])").find("expected an object") != std::string::npos);
  // Parsed but invalid values are then refused by the model, by field.
  auto sc = io::scenario_from_json(json::parse(R"({"base": "paper-case1", "agents": [{"vehicle": {"width": -1}}]})"));
  REQUIRE(sc.ok());
  auto g = GameModel::create(sc.value());
  REQUIRE_FALSE(g.ok());
  CHECK(g.error().message.find("agents[0].vehicle") != std::string::npos);
}

TEST_CASE("the one JSON reader: unknown keys, wrong types and non-finite values refused, by field", "[io][bad-input]") {
  auto read = [](const std::string& text, std::string* message) {
    Error err;
    const json doc = json::parse(text);
    io::JsonReader f(doc, "agents[1]", &err);
    double x = 7.0;
    int n = 3;
    bool b = false;
    std::string s = "keep";
    std::vector<double> xs{1.0};
    f.number("x", &x);
    f.integer("n", &n);
    f.boolean("b", &b);
    f.text("s", &s);
    f.numbers("xs", &xs);
    if (const json* v = f.object("vehicle"); v != nullptr) {
      io::JsonReader fv(*v, f.at("vehicle"), &err);
      double width = 0.0;
      fv.number("width", &width);
      fv.finish();
    }
    f.finish();
    *message = err.message;
    return err.code == Errc::kOk && x == 7.0 && n == 3 && !b && s == "keep" && xs.size() == 1;
  };
  std::string m;
  CHECK(read("{}", &m));  // absent keys keep their defaults
  CHECK(m.empty());
  for (const auto& [text, want] : std::vector<std::pair<std::string, std::string>>{
           {R"({"x": "3"})", "agents[1].x: expected a number, got string"},
           {R"({"n": 2.5})", "agents[1].n: expected an integer, got number"},
           {R"({"n": 12345678})", "agents[1].n: out of range"},
           {R"({"b": 1})", "agents[1].b: expected true or false, got number"},
           {R"({"s": null})", "agents[1].s: expected a string, got null"},
           {R"({"xs": [1, "2"]})", "agents[1].xs[1]: expected a number, got string"},
           {R"({"xs": 4})", "agents[1].xs: expected an array of numbers, got number"},
           {R"({"vehicle": []})", "agents[1].vehicle: expected an object, got array"},
           {R"({"vehicle": {"width": true}})", "agents[1].vehicle.width: expected a number, got boolean"},
           {R"({"vehicle": {"widht": 2}})", "agents[1].vehicle.widht: unknown key"},
           {R"({"x": 1, "y": 2})", "agents[1].y: unknown key"},
       }) {
    CAPTURE(text);
    CHECK_FALSE(read(text, &m));
    CHECK(m == want);
  }
  Error err;
  const json arr = json::parse("[1]");
  io::JsonReader root(arr, "", &err);
  CHECK(err.message == "document: expected an object, got array");
}

TEST_CASE("the intersection object (scenario files and gnep-lcmd's --map): degrees, round trip, bad input", "[io][bad-input]") {
  IntersectionSpec spec;
  Error err;
  io::parse_intersection(json::parse(R"({"lane_width": 3.5, "arms": [{"heading_deg": 0}, {"heading_deg": 90},
                                        {"heading_deg": 180}, {"heading_deg": 270, "length": 70}]})"),
                         "map", &spec, &err);
  REQUIRE(err.code == Errc::kOk);
  CHECK(spec.lane_width == 3.5);
  CHECK(spec.arms[1].heading == Approx(3.141592653589793 / 2));
  CHECK(spec.arms[3].length == 70.0);
  CHECK(spec.arms[0].length == IntersectionSpec{}.arms[0].length);  // default kept
  IntersectionSpec back;
  io::parse_intersection(io::intersection_to_json(spec), "map", &back, &err);
  REQUIRE(err.code == Errc::kOk);
  for (int k = 0; k < 4; ++k) {
    CHECK(back.arms[k].heading == Approx(spec.arms[k].heading).margin(1e-15));
    CHECK(back.arms[k].length == spec.arms[k].length);
    CHECK(back.arms[k].turn_start == spec.arms[k].turn_start);
  }
  CHECK(back.lane_width == spec.lane_width);
  CHECK(back.path_ds == spec.path_ds);
  // The junction's rules (docs/planner.md "Stop signs", "Giving way"): read, and round-tripped.
  IntersectionSpec rules;
  io::parse_intersection(json::parse(R"({"right_before_left": true, "arms": [{"give_way": true, "stop_line": 12},
                                        {"stop": true}, {}, {"give_way": true}]})"), "map", &rules, &err);
  REQUIRE(err.code == Errc::kOk);
  CHECK(rules.right_before_left);
  CHECK(rules.arms[0].give_way);
  CHECK(rules.arms[0].stop_line == 12.0);
  CHECK(rules.arms[1].stop);
  CHECK_FALSE(rules.arms[1].give_way);
  CHECK_FALSE(rules.arms[2].give_way);
  IntersectionSpec rules_back;
  io::parse_intersection(io::intersection_to_json(rules), "map", &rules_back, &err);
  REQUIRE(err.code == Errc::kOk);
  CHECK(rules_back.right_before_left);
  for (int k = 0; k < 4; ++k) {
    CHECK(rules_back.arms[k].give_way == rules.arms[k].give_way);
    CHECK(rules_back.arms[k].stop == rules.arms[k].stop);
    CHECK(rules_back.arms[k].stop_line == rules.arms[k].stop_line);
  }
  CHECK_FALSE(back.right_before_left);
  for (const auto& [text, want] : std::vector<std::pair<std::string, std::string>>{
           {R"({"arms": [{"heading": 1.57}, {}, {}, {}]})", "map.arms[0].heading: unknown key"},  // radians: the old key
           {R"({"arms": [{}, {"heading_deg": "north"}, {}, {}]})", "map.arms[1].heading_deg: expected a number, got string"},
           {R"({"arms": [{}, {}]})", "map.arms: expected an array of 4 arms"},
           {R"({"lanes": 2})", "map.lanes: unknown key"},
           {R"({"right_before_left": 1})", "map.right_before_left: expected true or false, got number"},
       }) {
    Error e;
    IntersectionSpec s;
    io::parse_intersection(json::parse(text), "map", &s, &e);
    CAPTURE(text);
    CHECK(e.message == want);
  }
}

TEST_CASE("a base's agents stay when the file overrides fewer, grids keep their stated size", "[io][bad-input]") {
  auto one = io::scenario_from_json(json::parse(R"({"base": "paper-case1", "agents": [{"grid": {"size": 12}}]})"));
  REQUIRE(one.ok());
  REQUIRE(one->agents.size() == 2);  // agent 1 is the base's, untouched
  CHECK(one->agents[1].name == paper_scenario(PaperCase::kSimultaneousCrossing, 50, 50).agents[1].name);
  auto err = [](const std::string& text) {
    auto sc = io::scenario_from_json(json::parse(text));
    REQUIRE_FALSE(sc.ok());
    return sc.error().message;
  };
  // "size" is the whole paper grid: an axis next to it would silently change the count.
  CHECK(err(R"({"base": "paper-case1", "agents": [{"grid": {"size": 50, "target_speeds": [1, 2]}}]})")
            .find("agents[0].grid.size: cannot be combined") != std::string::npos);
  CHECK(err(R"({"base": "paper-case1", "agents": [{"grid": {"size": 1025}}]})").find("1..1024") != std::string::npos);
  CHECK(err(R"({"base": "paper-case1", "agents": [{"grid": {"size": 4294967297}}]})").find("agents[0].grid.size") !=
        std::string::npos);
  CHECK(err(R"({"agents": [{"name": "alone"}]})").find("2..8 agents") != std::string::npos);
  // The start's message names the field that is out of range.
  auto sc = io::scenario_from_json(json::parse(R"({"base": "paper-case1", "agents": [{"initial": {"v": -7}}]})"));
  REQUIRE(sc.ok());
  auto g = GameModel::create(sc.value());
  REQUIRE_FALSE(g.ok());
  CHECK(g.error().message.find("agents[0].initial.v") != std::string::npos);
}

TEST_CASE("the .nfg export reads back as the game's payoffs", "[io][nfg]") {
  auto g = gnep_testing::make_game(paper_scenario(PaperCase::kSimultaneousCrossing, 7, 9));
  REQUIRE(g.ok());
  std::stringstream out;
  io::NfgSummary sum;
  std::string error;
  REQUIRE(io::write_nfg(g->model, g->data, out, &sum, &error));
  // Strategies outside their own limits are left out; the others keep their grid index.
  std::vector<int> kept[2];
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < g->model.num_strategies(i); ++k)
      if (g->data.unary_feasible(i, k)) kept[i].push_back(k);
    CHECK(sum.exported[i] == static_cast<int>(kept[i].size()));
    CHECK(sum.left_out[i] == g->model.num_strategies(i) - sum.exported[i]);
  }
  CHECK(sum.left_out[0] + sum.left_out[1] > 0);  // the case does exercise leaving out
  CHECK(sum.profiles == static_cast<long long>(kept[0].size() * kept[1].size()));
  // Header: NFG 1 R "title" { "ego" "opp" }, the strategy labels of each player, the comment.
  std::string text = out.str();
  REQUIRE(text.rfind("NFG 1 R \"", 0) == 0);
  CHECK(text.find("{ \"ego\" \"opp\" }") != std::string::npos);
  for (int i = 0; i < 2; ++i)
    for (int k : kept[i]) CHECK(text.find("\"" + std::to_string(k) + ": " + g->model.grid(i).label(k) + "\"") != std::string::npos);
  CHECK(text.find(io::kNfgRule) != std::string::npos);
  const std::size_t body = text.find("\n\n");
  REQUIRE(body != std::string::npos);
  std::istringstream payoffs(text.substr(body));
  int infeasible = 0;
  for (int b : kept[1])
    for (int a : kept[0]) {  // the first player's strategy changes fastest
      double p0, p1;
      REQUIRE(payoffs >> p0 >> p1);
      const ProfileReport r = evaluate(g->model, g->data, Profile{a, b});
      if (r.feasible) {
        CHECK(p0 == -r.cost[0]);
        CHECK(p1 == -r.cost[1]);
        CHECK(p0 > sum.penalty);
      } else {
        CHECK(p0 == sum.penalty);
        CHECK(p1 == sum.penalty);
        ++infeasible;
      }
    }
  double extra;
  CHECK_FALSE(payoffs >> extra);
  CHECK(infeasible == sum.infeasible);
  // Labels name the path and speed parameters.
  CHECK(text.find("v=") != std::string::npos);
  CHECK(text.find("T=") != std::string::npos);
}
