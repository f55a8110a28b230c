// No false certificate, ever: every solver, cut by a deadline anywhere in its run or by a work
// budget (the replayable cut), only certifies profiles whose exact J (the oracle: exact_criterion,
// no memo, no pruning) is within tolerance, never reports a j_exact other than the true J, and
// lists only true equilibria. Deadlines are spread over each solve's own undisturbed duration.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"
#include "support/test_scale.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace gnep;

namespace {

constexpr SolverKind kKinds[] = {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive};

SolverOptions options_for(SolverKind kind, int threads) {
  SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
  o.kind = kind;
  o.threads = threads;
  return o;
}

// Exact J of profiles, computed once each.
class Oracle {
 public:
  explicit Oracle(const gnep_testing::ModelData& g) : g_(g) {}
  double J(const Profile& s) {
    auto it = cache_.find(s);
    if (it != cache_.end()) return it->second;
    return cache_[s] = exact_criterion(g_.model, g_.data, s);
  }

 private:
  const gnep_testing::ModelData& g_;
  std::map<Profile, double> cache_;
};

struct Tally {
  long runs = 0, cut = 0, certified = 0, certified_when_cut = 0;
  long false_certificates = 0, wrong_j = 0, false_listed = 0, deadline_not_cut = 0, invalid = 0;
  std::string first_failure;
  long failures() const { return false_certificates + wrong_j + false_listed + deadline_not_cut + invalid; }
};

std::string describe(const char* what, const SolveResult& r, double J) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: status %s profile (%d, %d, ...) j_exact %.17g true J %.17g", what,
                to_string(r.status), r.profile[0], r.profile[1], r.j_exact, J);
  return buf;
}

// Every promise a result makes, checked against the oracle.
void verify(const Solver& s, const SolveResult& r, double tol, Oracle& oracle, Tally* t) {
  ++t->runs;
  if (r.cut_short) ++t->cut;
  auto fail = [&](long* counter, const char* what, double J) {
    ++*counter;
    if (t->first_failure.empty()) t->first_failure = describe(what, r, J);
  };
  if (r.status == SolveStatus::kInvalidInput) fail(&t->invalid, "invalid input on a valid game", 0.0);
  if (r.status == SolveStatus::kDeadline && !r.cut_short) fail(&t->deadline_not_cut, "deadline status, not cut", 0.0);
  if (r.status == SolveStatus::kCertified) {
    ++t->certified;
    if (r.cut_short) ++t->certified_when_cut;
    const double J = oracle.J(r.profile);
    if (!(J <= tol)) fail(&t->false_certificates, "false certificate", J);
  }
  if (std::isfinite(r.j_exact)) {  // a reported J is the true J (the same sums: equal to rounding)
    const double J = oracle.J(r.profile);
    if (!(std::fabs(r.j_exact - J) <= 1e-12 * (1.0 + std::fabs(J)))) fail(&t->wrong_j, "reported J is not the true J", J);
  }
  for (int e = 0; e < s.num_equilibria(); ++e) {
    const double J = oracle.J(s.equilibrium(e));
    if (!(J <= tol)) fail(&t->false_listed, "listed equilibrium is not one", J);
  }
}

struct Case {
  std::string name;
  ScenarioSpec spec;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"paper-case1 100x100", paper_scenario(PaperCase::kSimultaneousCrossing, 100, 100)});
  c.push_back({"paper-case2 100x100", paper_scenario(PaperCase::kEarlyCrossing, 100, 100)});
  for (std::uint64_t seed : {11u, 12u}) c.push_back({"random 2 agents", fixtures::random_scenario(seed, 2, seed % 2 == 1)});
  for (std::uint64_t seed : {21u, 22u}) c.push_back({"random 3 agents", fixtures::random_scenario(seed, 3, false, 8)});
  for (std::uint64_t seed : {31u, 32u}) c.push_back({"random 4 agents", fixtures::random_scenario(seed, 4, false, 4)});
  return c;
}

double undisturbed_ms(Solver& s, const gnep_testing::ModelData& g, SolveResult* full) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    *full = s.solve(g.model, g.data, SolveRequest{});
    best = std::min(best, full->time_ms);
  }
  return best;
}

void report(const char* label, SolverKind kind, const Tally& t) {
  std::printf("%s %-10s: %ld runs, %ld cut short, %ld certified (%ld of them cut short); false certificates %ld, "
              "wrong J %ld, false listed %ld\n",
              label, to_string(kind), t.runs, t.cut, t.certified, t.certified_when_cut, t.false_certificates,
              t.wrong_j, t.false_listed);
}

}  // namespace

TEST_CASE("no false certificate under any deadline: every solver, 1 and 2 threads, >= 2000 deadlines each",
          "[solver][deadline][property]") {
  const std::vector<Case> all = cases();
  const int per_thread = gnep_testing::scaled(130, 10);  // x 2 thread counts x 8 cases = 2080 deadlines per solver
  for (SolverKind kind : kKinds) {
    Tally t;
    std::mt19937_64 rng(static_cast<std::uint64_t>(kind) + 1);
    std::uniform_real_distribution<double> U(0.0, 1.15);  // a few deadlines after the solve's own end
    for (const Case& c : all) {
      auto g = gnep_testing::make_game(c.spec);
      REQUIRE(g.ok());
      Oracle oracle(*g);
      for (int threads : {1, 2}) {
        const SolverOptions o = options_for(kind, threads);
        auto s = Solver::create(g->model, o);
        REQUIRE(s.ok());
        SolveResult full;
        const double T = undisturbed_ms(s.value(), *g, &full);
        verify(s.value(), full, o.tolerance, oracle, &t);
        for (int d = 0; d < per_thread; ++d) {
          SolveRequest req;
          req.seed = static_cast<std::uint64_t>(d) + 1;
          const auto offset = std::chrono::duration<double, std::milli>(U(rng) * T);
          req.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(offset);
          const SolveResult r = s->solve(g->model, g->data, req);
          verify(s.value(), r, o.tolerance, oracle, &t);
        }
      }
    }
    report("deadlines", kind, t);
    INFO(to_string(kind) << ": " << t.first_failure);
    CHECK(t.runs >= 16L * per_thread);  // 2080 in a full run (GNEP_TEST_SCALE: tests/support/test_scale.hpp)
    CHECK(t.cut >= t.runs / 5);  // the deadlines did cut many solves (else nothing was tested)
    CHECK(t.failures() == 0);
  }
}

TEST_CASE("no false certificate under any work budget, and a budget's cut replays exactly", "[solver][deadline][property]") {
  const std::vector<Case> all = cases();
  const int budgets = gnep_testing::scaled(60, 8);
  for (SolverKind kind : kKinds) {
    Tally t;
    long replays = 0, replay_mismatch = 0;
    for (const Case& c : all) {
      auto g = gnep_testing::make_game(c.spec);
      REQUIRE(g.ok());
      Oracle oracle(*g);
      auto s1 = Solver::create(g->model, options_for(kind, 1));
      auto s2 = Solver::create(g->model, options_for(kind, 2));
      const SolveResult full = s1->solve(g->model, g->data, SolveRequest{});
      REQUIRE_FALSE(full.cut_short);
      CAPTURE(c.name, to_string(full.status));
      if (full.work == 0) {  // nothing to cut: some agent has no strategy within its own limits
        REQUIRE(full.status == SolveStatus::kInfeasible);
        continue;
      }
      for (int b = 0; b < budgets; ++b) {
        SolveRequest req;
        req.work_budget = 1 + (full.work * b) / budgets;  // cuts spread over the whole run
        const SolveResult r = s1->solve(g->model, g->data, req);
        verify(s1.value(), r, 1e-9, oracle, &t);
        const SolveResult again = s1->solve(g->model, g->data, req);  // the same cut, replayed
        ++replays;
        const bool same = again.status == r.status && again.profile == r.profile &&
                          std::memcmp(&again.j_exact, &r.j_exact, sizeof(double)) == 0 &&
                          again.evaluations == r.evaluations && again.work == r.work &&
                          again.num_equilibria == r.num_equilibria && again.cut_short == r.cut_short;
        if (!same) ++replay_mismatch;
        verify(s2.value(), s2->solve(g->model, g->data, req), 1e-9, oracle, &t);  // two threads: a valid cut too
      }
    }
    report("budgets  ", kind, t);
    INFO(to_string(kind) << ": " << t.first_failure);
    CHECK(t.cut >= t.runs / 2);
    CHECK(t.failures() == 0);
    CHECK(replays >= 6L * budgets);
    CHECK(replay_mismatch == 0);
  }
}
