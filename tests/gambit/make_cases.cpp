// Writes the Gambit oracle's cases into a folder: for each game, case_N.nfg (the export) and
// case_N.json with the library's exhaustive set of pure GNE (tolerance 0, no cap), the penalty and
// the agent count. tests/gambit/check.py compares them with pygambit's enumpure.
#include "nfg.hpp"

#include "../solver_fixtures.hpp"
#include "../support/game_fixture.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>

using namespace gnep;

namespace {

template <class Game>
bool write_case(const std::string& dir, int n, const std::string& name, const Game& game,
                const typename Game::Data& data, const io::NfgNames* names) {
  const std::string base = dir + "/case_" + std::to_string(n);
  std::ofstream nfg(base + ".nfg");
  io::NfgSummary sum;
  std::string err;
  bool ok;
  if constexpr (std::is_same_v<Game, TableGame>) ok = io::write_nfg(game, *names, nfg, &sum, &err);
  else ok = io::write_nfg(game, data, nfg, &sum, &err);
  if (!ok || !nfg) {
    std::fprintf(stderr, "make_cases: %s: %s\n", name.c_str(), err.c_str());
    return false;
  }
  SolverOptions o;
  o.kind = SolverKind::kExhaustive;
  o.tolerance = 0.0;  // Gambit compares exactly
  o.max_equilibria = 1000000;
  auto solver = BasicSolver<Game>::create(game, o);
  if (!solver) {
    std::fprintf(stderr, "make_cases: %s: %s\n", name.c_str(), solver.error().message.c_str());
    return false;
  }
  const SolveResult r = solver->solve(game, data, SolveRequest{});
  nlohmann::json eq = nlohmann::json::array();
  for (int e = 0; e < solver->num_equilibria(); ++e) {
    nlohmann::json p = nlohmann::json::array();
    for (int i = 0; i < game.num_agents(); ++i) p.push_back(solver->equilibrium(e)[i]);
    eq.push_back(p);
  }
  const nlohmann::json j = {{"name", name},
                            {"agents", game.num_agents()},
                            {"penalty", sum.penalty},
                            {"profiles", sum.profiles},
                            {"status", to_string(r.status)},
                            {"complete", !r.cut_short && r.num_equilibria == solver->num_equilibria()},
                            {"equilibria", eq}};
  std::ofstream(base + ".json") << j.dump() << '\n';
  std::printf("case %d %-34s %lld profiles, %d GNE (%s)\n", n, name.c_str(), sum.profiles, solver->num_equilibria(),
              to_string(r.status));
  return true;
}

io::NfgNames table_names(const TableGame& g, const std::string& title) {
  io::NfgNames names;
  names.title = title;
  for (int i = 0; i < g.num_agents(); ++i) names.players.push_back("p" + std::to_string(i));
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_cases DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  int n = 0;
  bool ok = true;
  auto scenario = [&](const std::string& name, const ScenarioSpec& sc) {
    auto g = gnep_testing::make_game(sc);
    if (!g) {
      std::fprintf(stderr, "make_cases: %s: %s\n", name.c_str(), g.error().message.c_str());
      ok = false;
      return;
    }
    ok = write_case(dir, n++, name, g->model, g->data, static_cast<const io::NfgNames*>(nullptr)) && ok;
  };
  auto table = [&](const std::string& name, const TableGame& g) {
    const io::NfgNames names = table_names(g, name);
    ok = write_case(dir, n++, name, g, TableData{}, &names) && ok;
  };
  scenario("paper-case1 20x20", paper_scenario(PaperCase::kSimultaneousCrossing, 20, 20));
  scenario("paper-case1 80x80", paper_scenario(PaperCase::kSimultaneousCrossing, 80, 80));
  scenario("paper-case2 10x10", paper_scenario(PaperCase::kEarlyCrossing, 10, 10));
  scenario("paper-case2 60x40", paper_scenario(PaperCase::kEarlyCrossing, 60, 40));
  for (std::uint64_t seed : {3u, 4u, 5u}) scenario("random 2 agents " + std::to_string(seed), fixtures::random_scenario(seed, 2, seed % 2 == 1));
  for (std::uint64_t seed : {41u, 42u}) scenario("random 3 agents " + std::to_string(seed), fixtures::random_scenario(seed, 3, false, 10));
  for (std::uint64_t seed : {51u, 52u}) scenario("random 4 agents " + std::to_string(seed), fixtures::random_scenario(seed, 4, false, 8));
  RandomGameSpec spec;
  spec.sizes = {{15, 12}};
  spec.potential = false;
  spec.pair_density = 1.0;
  spec.unary_scale = 0.05;
  for (std::uint64_t seed : {7u, 8u}) table("non-potential table " + std::to_string(seed), TableGame::random(spec, seed));
  RandomGameSpec many = spec;
  many.agents = 3;
  many.sizes = {{7, 6, 8}};
  many.potential = true;
  table("3-agent potential table", TableGame::random(many, 9));
  RandomGameSpec crowded = spec;
  crowded.infeasible_pair = 0.6;  // infeasible profiles no single player can repair, beside GNE
  for (std::uint64_t seed : {12u, 13u, 14u}) table("crowded table " + std::to_string(seed), TableGame::random(crowded, seed));
  RandomGameSpec none = spec;
  none.infeasible_pair = 1.0;  // every pair collides: no feasible profile, no GNE
  table("infeasible table", TableGame::random(none, 10));
  RandomGameSpec empty = spec;
  empty.infeasible_unary = 1.0;  // no strategy within its own limits
  table("no strategy within its limits", TableGame::random(empty, 11));
  std::printf("%d cases\n", n);
  return ok ? 0 : 1;
}
