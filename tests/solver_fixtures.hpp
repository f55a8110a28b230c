// Shared fixtures of the solver tests: small random intersection games and solver shortcuts.
#pragma once

#include <gnep/gnep.hpp>

#include <random>

namespace fixtures {

// A random 2- to 4-agent intersection scenario with small grids (6 .. 5 + max_size strategies per
// agent, so exhaustive stays cheap). With asymmetric = true the agents' safety zones differ, which
// can remove every pure equilibrium.
inline gnep::ScenarioSpec random_scenario(std::uint64_t seed, int agents = 2, bool asymmetric = false,
                                          int max_size = 14) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  gnep::ScenarioSpec sc = gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing, 10, 10);
  sc.name = "random-" + std::to_string(seed);
  sc.agents.resize(agents, sc.agents[0]);
  const int arms[4] = {gnep::kArmNorthEast, gnep::kArmSouthWest, gnep::kArmNorthWest, gnep::kArmSouthEast};
  for (int i = 0; i < agents; ++i) {
    gnep::AgentSpec& a = sc.agents[i];
    a.name = "agent" + std::to_string(i);
    a.route = {arms[i], static_cast<gnep::Manoeuvre>(static_cast<int>(U(rng) * 2.999))};
    a.initial = {20.0 + 20.0 * U(rng), 0.0, 4.0 + 5.0 * U(rng), 0.0};
    const int n = 6 + static_cast<int>(U(rng) * max_size);
    a.grid = gnep::GridSpec::with_size(n, 0.5, 0.5, 8.0, 1.5, 5.0, 3);
    a.weights.time = 0.5 + U(rng);
    a.weights.proximity = 4.0 + 10.0 * U(rng);
    a.weights.overlap = 10.0 + 30.0 * U(rng);
    if (asymmetric) {
      a.zone.lat_margin = 0.1 + 0.8 * U(rng);
      a.zone.long_headway = 0.2 + 0.8 * U(rng);
    }
  }
  return sc;
}

template <class Model>
gnep::SolveResult solve(const Model& m, const typename Model::Data& d, gnep::SolverKind kind, std::uint64_t seed = 1,
                        int threads = 2, gnep::SolverOptions opt = {}) {
  if (kind == gnep::SolverKind::kPsoPaper) opt = gnep::SolverOptions::paper();
  opt.kind = kind;
  opt.threads = threads;
  auto s = gnep::BasicSolver<Model>::create(m, opt);
  gnep::SolveRequest req;
  req.seed = seed;
  return s->solve(m, d, req);
}
// For models without per-cycle data (TableGame).
template <class Model, std::enable_if_t<std::is_empty<typename Model::Data>::value, int> = 0>
gnep::SolveResult solve(const Model& m, gnep::SolverKind kind, std::uint64_t seed = 1, int threads = 2,
                        gnep::SolverOptions opt = {}) {
  return solve(m, typename Model::Data{}, kind, seed, threads, opt);
}

}  // namespace fixtures
