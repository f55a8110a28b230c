// The README's example, built and run by ctest (tests/CMakeLists.txt): keep the two identical.
#include <gnep/gnep.hpp>

#include <cstdio>

int main() {
  // README-BEGIN
  // Setup (allocates): the immutable model, validated (errors name the field), and one workspace.
  auto model = gnep::GameModel::create(gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing, 160, 160));
  if (!model) { std::fprintf(stderr, "%s\n", model.error().message.c_str()); return 1; }
  gnep::GameData data = model->create_data();                          // sampled at the spec's states
  auto solver = gnep::Solver::create(*model, gnep::SolverOptions{});  // sizes every buffer once
  if (!solver) { std::fprintf(stderr, "%s\n", solver.error().message.c_str()); return 1; }
  gnep::SolveRequest req;
  req.deadline = gnep::Clock::now() + std::chrono::milliseconds(20);
  gnep::SolveResult r = solver->solve(*model, data, req);  // no allocation, no exception
  // r.status == SolveStatus::kCertified, r.profile = {ego strategy, opp strategy}, r.j_exact == 0

  // Next planning cycle: new states, same memory; warm-start from the last equilibrium.
  gnep::AgentState states[2] = {data.state(0), data.state(1)};
  for (gnep::AgentState& s : states) s.s += s.v * 0.1;  // 0.1 s later [m]
  if (gnep::set_states(*model, data, states, 2) != gnep::Errc::kOk) return 1;
  const gnep::Profile last = r.profile;
  req.warm_start = &last;
  req.deadline = gnep::Clock::now() + std::chrono::milliseconds(20);
  r = solver->solve(*model, data, req);
  // README-END
  std::printf("quickstart: %s, profile (%d, %d), J = %g\n", gnep::to_string(r.status), r.profile[0], r.profile[1],
              r.j_exact);
  return r.status == gnep::SolveStatus::kCertified ? 0 : 1;
}
