// Export of a discretised game in Gambit's strategic-form format (.nfg, payoff version), so that
// researchers can analyse it with Gambit (e.g. gambit-enumpure or pygambit). Payoff = -Q_i for a
// feasible profile; every infeasible profile gets one penalty payoff for every player, below every
// feasible payoff: -(1000 + ceil(max Q over feasible profiles and players)). Contingency order:
// the first player's strategy changes fastest.
#pragma once

#include <gnep/model/game.hpp>

#include <ostream>
#include <string>

namespace gnep::io {

struct NfgSummary {
  double penalty = 0.0;     // the payoff given to infeasible profiles
  long long profiles = 0;
  long long infeasible = 0;
};

// Writes the game (2..8 agents, at most 2e7 profiles). Returns false with a message on failure.
bool write_nfg(const IntersectionGame& game, std::ostream& out, NfgSummary* summary, std::string* error);

}  // namespace gnep::io
