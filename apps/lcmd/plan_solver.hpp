// The two-player equilibrium solve of one planning cycle, by the library's gnep::Solver: pso
// (gnep's, the default), pso-paper, ibr or exhaustive.
#pragma once

#include "snapshot.hpp"

#include <gnep/model/game.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace gnep::lcmd {

enum class DuelStatus : std::uint8_t { kCertified, kApproximate, kDeadline, kInfeasible, kInvalid };

struct DuelResult {
  DuelStatus status = DuelStatus::kInvalid;
  Profile profile{};
  double j_exact = 0.0;          // exact criterion J at profile (+inf unknown)
  std::int64_t evaluations = 0;  // pair evaluations
  double time_ms = 0.0;
};

class DuelSolver {
 public:
  // Sizes everything for games shaped like `game` (2 agents; setup: allocates).
  static std::unique_ptr<DuelSolver> create(const GameModel& game, const std::string& kind, int threads,
                                            std::string* error);
  virtual ~DuelSolver() = default;
  // Never allocates; returns by `deadline` with the best profile found.
  virtual DuelResult solve(const GameModel& game, const GameData& data, std::uint64_t seed,
                           MonoClock::time_point deadline, const Profile* warm_start) noexcept = 0;
  virtual const char* name() const noexcept = 0;
};

// The ego's own optimum in a one-agent game: its min-cost unary-feasible strategy (-1: none).
int best_solo_strategy(const GameModel& solo, const GameData& data) noexcept;

}  // namespace gnep::lcmd
