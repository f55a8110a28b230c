#include "nfg.hpp"

#include <gnep/model/table_game.hpp>

#include <cmath>
#include <iomanip>
#include <vector>

namespace gnep::io {

namespace {

// Q_i of a profile from the tabulated game; false if the profile is infeasible.
bool profile_costs(const TableGame& t, const Profile& s, double* q) {
  const int n = t.num_agents();
  for (int i = 0; i < n; ++i) {
    if (!t.unary_feasible(i, s[i])) return false;
    q[i] = t.unary_cost(i, s[i]);
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double ci, cj;
      if (!t.pair_costs(i, j, s[i], s[j], &ci, &cj)) return false;
      q[i] += ci;
      q[j] += cj;
    }
  return true;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool write_nfg(const IntersectionGame& game, std::ostream& out, NfgSummary* summary, std::string* error) {
  const int n = game.num_agents();
  long long total = 1;
  for (int i = 0; i < n; ++i) total *= game.num_strategies(i);
  if (n < 2 || total > 20'000'000) {
    *error = "export-nfg: needs 2..8 agents and at most 2e7 profiles";
    return false;
  }
  const TableGame t = TableGame::from_game(game);
  // First pass: the largest feasible cost, for the penalty.
  double worst = 0.0;
  long long infeasible = 0;
  Profile s{};
  double q[kMaxAgents];
  for (long long idx = 0; idx < total; ++idx) {
    if (profile_costs(t, s, q)) {
      for (int i = 0; i < n; ++i) worst = std::max(worst, q[i]);
    } else {
      ++infeasible;
    }
    for (int i = 0; i < n; ++i) {
      if (++s[i] < game.num_strategies(i)) break;
      s[i] = 0;
    }
  }
  const double penalty = -(1000.0 + std::ceil(worst));
  out << "NFG 1 R " << quoted(game.spec().name + ": payoff = -Q_i; infeasible profiles pay " +
                              std::to_string(static_cast<long long>(penalty)))
      << " {";
  for (int i = 0; i < n; ++i) out << ' ' << quoted(game.agent(i).name);
  out << " }\n{ ";
  for (int i = 0; i < n; ++i) {
    out << "{ ";
    for (int k = 0; k < game.num_strategies(i); ++k) out << quoted(std::to_string(k) + ": " + game.grid(i).label(k)) << ' ';
    out << "}\n  ";
  }
  out << "}\n\n";
  out << std::setprecision(17);
  s = Profile{};
  for (long long idx = 0; idx < total; ++idx) {
    const bool ok = profile_costs(t, s, q);
    for (int i = 0; i < n; ++i) out << (ok ? -q[i] : penalty) << ' ';
    out << '\n';
    for (int i = 0; i < n; ++i) {
      if (++s[i] < game.num_strategies(i)) break;
      s[i] = 0;
    }
  }
  if (summary != nullptr) *summary = {penalty, total, infeasible};
  if (!out) {
    *error = "export-nfg: write failed";
    return false;
  }
  return true;
}

}  // namespace gnep::io
