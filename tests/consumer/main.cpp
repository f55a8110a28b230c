// Solves the paper's case 1 through the installed package and checks the certificate.
#include <gnep/gnep.hpp>

#include <cstdio>

int main() {
  auto model = gnep::GameModel::create(gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing, 50, 50));
  if (!model) return 1;
  const gnep::GameData data = model->create_data();
  auto solver = gnep::Solver::create(*model, gnep::SolverOptions{});
  if (!solver) return 1;
  const gnep::SolveResult r = solver->solve(*model, data, gnep::SolveRequest{});
  std::printf("consumer: gnep %s, %s, profile (%d, %d), J = %g\n", gnep::kVersion, gnep::to_string(r.status),
              r.profile[0], r.profile[1], r.j_exact);
  return r.status == gnep::SolveStatus::kCertified ? 0 : 1;
}
