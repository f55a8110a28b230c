#include "gnep/solver/detail/solver_impl.hpp"

#include "gnep/model/composite_game.hpp"
#include "gnep/model/game.hpp"
#include "gnep/model/table_game.hpp"

#include <cstring>

namespace gnep {

const char* to_string(SolveStatus s) noexcept {
  switch (s) {
    case SolveStatus::kCertified: return "certified";
    case SolveStatus::kApproximate: return "approximate";
    case SolveStatus::kDeadline: return "deadline";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kInvalidInput: return "invalid-input";
  }
  return "?";
}

const char* to_string(SolverKind k) noexcept {
  switch (k) {
    case SolverKind::kPso: return "pso";
    case SolverKind::kPsoPaper: return "pso-paper";
    case SolverKind::kIbr: return "ibr";
    case SolverKind::kExhaustive: return "exhaustive";
  }
  return "?";
}

bool parse_solver_kind(const char* name, SolverKind* out) noexcept {
  for (SolverKind k : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive}) {
    if (name != nullptr && std::strcmp(name, to_string(k)) == 0) {
      *out = k;
      return true;
    }
  }
  return false;
}

SolverOptions SolverOptions::of(SolverKind kind) {
  SolverOptions o = kind == SolverKind::kPsoPaper ? paper() : SolverOptions{};
  o.kind = kind;
  return o;
}

SolverOptions SolverOptions::paper() {
  SolverOptions o;
  o.kind = SolverKind::kPsoPaper;
  o.particles = 30;
  o.max_iterations = 200;
  o.sample_size = 20;
  o.elite_size = 0;
  o.c_dev = 0.0;
  return o;
}

template class BasicSolver<GameModel>;
template class BasicSolver<TableGame>;
template class BasicSolver<CompositeGame>;
template double exact_criterion<GameModel>(const GameModel&, const GameData&, const Profile&) noexcept;
template double exact_criterion<CompositeGame>(const CompositeGame&, const CompositeGame::Data&, const Profile&) noexcept;
template double exact_criterion<TableGame>(const TableGame&, const TableData&, const Profile&) noexcept;

}  // namespace gnep
