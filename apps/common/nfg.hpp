// Export of a discretised game in Gambit's strategic-form format (.nfg, payoff version), so that
// researchers can analyse it with Gambit (gambit-enumpure, pygambit). The encoding (docs/nfg.md
// proves the rule below):
//   - payoff = -Q_i on every feasible profile (Gambit maximises);
//   - every infeasible profile pays one penalty P to every player, P below every feasible payoff;
//   - strategies outside their own agent's limits (unary-infeasible) are left out: they can never
//     be part of a GNE nor a feasible deviation (an agent with none keeps its strategy 0, so the
//     file stays a game; then no profile is feasible);
//   - each strategy's label starts with its index in the agent's grid: "<k>: <label>" ("<k>:"
//     without a label);
//   - contingency order: the first player's strategy changes fastest.
#pragma once

#include <gnep/model/game.hpp>
#include <gnep/model/table_game.hpp>

#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace gnep::io {

// How to read Gambit's answer (printed by gnep-solve --export-nfg and written into the file).
inline constexpr const char* kNfgRule =
    "the pure Nash equilibria of this game whose payoffs are all above the penalty P are exactly the pure GNE of "
    "the grid (exact, i.e. with tolerance 0); an equilibrium paying P is an infeasible profile that no single "
    "player can repair, not a GNE";

struct NfgSummary {
  double penalty = 0.0;     // P, the payoff of every player in an infeasible profile
  long long profiles = 0;   // exported profiles (product of the exported strategy counts)
  long long infeasible = 0; // exported profiles that are infeasible
  std::array<int, kMaxAgents> exported{};  // strategies written per agent
  std::array<int, kMaxAgents> left_out{};  // strategies left out per agent (outside its own limits)
};

struct NfgNames {
  std::string title;
  std::vector<std::string> players;
  std::vector<std::vector<std::string>> labels;  // per agent, per grid index (may be empty: "<k>")
};

// Writes the game (2..8 agents, at most 2e7 exported profiles). Returns false with a message on
// failure (nothing is promised about what was written then).
bool write_nfg(const TableGame& game, const NfgNames& names, std::ostream& out, NfgSummary* summary,
               std::string* error);
bool write_nfg(const GameModel& model, const GameData& data, std::ostream& out, NfgSummary* summary,
               std::string* error);

}  // namespace gnep::io
