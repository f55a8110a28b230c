// The memory a planning configuration holds once its setup is done (docs/embedded.md,
// "Footprint"): for each configuration, the game's data (GameData::memory_bytes), the solver's
// workspace (Solver::workspace_bytes) and, for the planner, PlannerWorkspace::memory_bytes and a
// PlanResult. Prints one JSON object per line; exit 0 if every configuration was built.
// Usage: footprint
#include <gnep/gnep.hpp>
#include <gnep/planner/planner.hpp>

#include <cstdio>

namespace {

// The paper's case 1 at n x n, extended to `agents` cars: the others go straight from the two
// remaining arms, 30 m from the centre at the paper's opponent speed.
gnep::ScenarioSpec configuration(int agents, int n) {
  gnep::ScenarioSpec sc = gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing, n, n);
  const int arms[2] = {gnep::kArmNorthWest, gnep::kArmSouthEast};
  for (int k = 0; sc.agents.size() < static_cast<std::size_t>(agents) && k < 2; ++k) {
    gnep::AgentSpec a = sc.agents[1];
    a.name = k == 0 ? "car-nw" : "car-se";
    a.route = gnep::Route{arms[k], gnep::Manoeuvre::kStraight};
    a.initial.s = 30.0;
    sc.agents.push_back(a);
  }
  return sc;
}

bool game_row(int agents, int n) {
  auto model = gnep::GameModel::create(configuration(agents, n));
  if (!model) return false;
  const gnep::GameData data = model->create_data();
  gnep::SolverOptions o;
  o.threads = 2;
  auto solver = gnep::Solver::create(*model, o);
  if (!solver) return false;
  const gnep::SolveResult r = solver->solve(*model, data, gnep::SolveRequest{});
  std::printf("{\"kind\": \"game\", \"agents\": %d, \"strategies\": %d, \"game_data_bytes\": %zu, "
              "\"solver_workspace_bytes\": %zu, \"status\": \"%s\"}\n",
              agents, n, data.memory_bytes(), solver->workspace_bytes(), gnep::to_string(r.status));
  return true;
}

bool planner_row(int n) {
  gnep::ScenarioSpec paper = gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing);
  for (gnep::AgentSpec& a : paper.agents) a.grid = gnep::planner_grid(n);
  gnep::PlannerSpec spec = gnep::planner_spec(paper).value();
  spec.max_objects = 64;
  auto model = gnep::PlannerModel::create(spec);
  if (!model) return false;
  auto ws = model->create_workspace(1);
  if (!ws) return false;
  const gnep::PlanResult result = model->create_result();
  const std::size_t result_bytes = sizeof(gnep::PlanResult) + result.predictions.capacity() * sizeof(gnep::PlannedTrajectory);
  std::printf("{\"kind\": \"planner\", \"strategies\": %d, \"routes\": %d, \"max_objects\": %d, "
              "\"workspace_bytes\": %zu, \"result_bytes\": %zu}\n",
              n, model->num_routes(), spec.max_objects, ws->memory_bytes(), result_bytes);
  return true;
}

}  // namespace

int main() {
  bool ok = game_row(2, 160) && game_row(4, 80);
  ok = planner_row(gnep::kValidatedGrid) && planner_row(gnep::kPaperExperimentGrid) && ok;
  return ok ? 0 : 1;
}
