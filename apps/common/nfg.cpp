#include "nfg.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>

namespace gnep::io {

namespace {

// Q_i of a profile, summed as the solvers sum it (U_i, then the pairs in agent order); false if
// the profile is infeasible.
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

// Visits every exported profile in contingency order (first agent fastest).
template <class F>
void for_each_profile(const std::vector<std::vector<int>>& kept, F&& f) {
  const int n = static_cast<int>(kept.size());
  std::array<int, kMaxAgents> pos{};
  Profile s{};
  for (;;) {
    for (int i = 0; i < n; ++i) s[i] = kept[i][pos[i]];
    f(s);
    int i = 0;
    for (; i < n; ++i) {
      if (++pos[i] < static_cast<int>(kept[i].size())) break;
      pos[i] = 0;
    }
    if (i == n) return;
  }
}

}  // namespace

bool write_nfg(const TableGame& t, const NfgNames& names, std::ostream& out, NfgSummary* summary,
               std::string* error) {
  const int n = t.num_agents();
  if (n < 2 || n > kMaxAgents) {
    *error = "export-nfg: needs 2.." + std::to_string(kMaxAgents) + " agents";
    return false;
  }
  NfgSummary sum;
  std::vector<std::vector<int>> kept(n);
  long long total = 1;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < t.num_strategies(i); ++k)
      if (t.unary_feasible(i, k)) kept[i].push_back(k);
    if (kept[i].empty()) kept[i].push_back(0);  // no GNE exists; keep the file a game
    sum.exported[i] = static_cast<int>(kept[i].size());
    sum.left_out[i] = t.num_strategies(i) - sum.exported[i];
    total *= sum.exported[i];
    if (total > 20'000'000) {
      *error = "export-nfg: more than 2e7 profiles (after leaving out strategies outside their own limits)";
      return false;
    }
  }
  // First pass: the largest feasible cost and the smallest, for a penalty below every payoff.
  double worst = 0.0;
  double q[kMaxAgents];
  for_each_profile(kept, [&](const Profile& s) {
    if (profile_costs(t, s, q)) {
      for (int i = 0; i < n; ++i) worst = std::max(worst, q[i]);
    } else {
      ++sum.infeasible;
    }
  });
  sum.profiles = total;
  sum.penalty = -(1000.0 + std::ceil(worst));  // < -worst <= every feasible payoff
  const std::string penalty = std::to_string(static_cast<long long>(sum.penalty));
  out << "NFG 1 R " << quoted(names.title) << " {";
  for (int i = 0; i < n; ++i)
    out << ' ' << quoted(i < static_cast<int>(names.players.size()) ? names.players[i] : "agent" + std::to_string(i));
  out << " }\n{ ";
  for (int i = 0; i < n; ++i) {
    out << "{ ";
    for (int k : kept[i]) {
      // Always "<k>:" first: a bare number could clash with Gambit's default labels ("1".."N").
      std::string label = std::to_string(k) + ":";
      if (i < static_cast<int>(names.labels.size()) && k < static_cast<int>(names.labels[i].size()))
        label += " " + names.labels[i][k];
      if (!t.unary_feasible(i, k)) label += " (outside its own limits)";
      out << quoted(label) << ' ';
    }
    out << "}\n  ";
  }
  out << "}\n";
  out << quoted("gnep export. Payoff = -Q_i (cost) on feasible profiles; every infeasible profile pays P = " +
                penalty + " to every player; strategies outside their own agent's limits are left out; labels "
                "start with the strategy's index in its grid. Rule: " + std::string(kNfgRule) + ".")
      << "\n\n";
  out << std::setprecision(17);  // round-trips: Gambit sees the solvers' exact ties and orders
  for_each_profile(kept, [&](const Profile& s) {
    const bool ok = profile_costs(t, s, q);
    for (int i = 0; i < n; ++i) out << (ok ? -q[i] : sum.penalty) << ' ';
    out << '\n';
  });
  if (summary != nullptr) *summary = sum;
  if (!out) {
    *error = "export-nfg: write failed";
    return false;
  }
  return true;
}

bool write_nfg(const GameModel& game, const GameData& data, std::ostream& out, NfgSummary* summary,
               std::string* error) {
  const int n = game.num_agents();
  long long total = 1;
  for (int i = 0; i < n; ++i) total = std::min(total * game.num_strategies(i), 1LL << 40);
  if (n < 2 || total > 200'000'000) {  // the table itself must fit before anything is left out
    *error = "export-nfg: needs 2.." + std::to_string(kMaxAgents) + " agents and at most 2e8 profiles in the grids";
    return false;
  }
  Expected<TableGame> t = TableGame::from_game(game, data);
  if (!t) {
    *error = "export-nfg: " + t.error().message;
    return false;
  }
  NfgNames names;
  names.title = game.spec().name + ": payoff = -Q_i";
  for (int i = 0; i < n; ++i) {
    names.players.push_back(game.agent(i).name);
    std::vector<std::string> labels;
    for (int k = 0; k < game.num_strategies(i); ++k) labels.push_back(game.grid(i).label(k));
    names.labels.push_back(std::move(labels));
  }
  return write_nfg(*t, names, out, summary, error);
}

}  // namespace gnep::io
