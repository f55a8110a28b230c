// Memo of pairwise interaction costs, one entry per strategy pair per agent pair, sized once and
// filled lazily by either thread. An entry is valid for one generation (one solve), so starting a
// solve costs nothing. "Evaluations" counts the entries computed: unique pair evaluations.
#pragma once

#include "gnep/common.hpp"

#include <atomic>
#include <cstdint>
#include <vector>

namespace gnep::detail {

struct PairValue {
  double cost_i = 0.0, cost_j = 0.0;  // P_i(ki, kj), P_j(kj, ki) for the pair (i < j)
  bool feasible = false;
};

class PairMemo {
 public:
  PairMemo() = default;
  // sizes[i]: strategies of agent i. Allocates sum_{i<j} K_i K_j entries.
  void reset_shape(int agents, const int* sizes);
  void begin_generation() noexcept;  // invalidates every entry (wraps safely)
  std::size_t bytes() const noexcept { return entries_.size() * sizeof(Entry); }
  std::int64_t entries() const noexcept { return static_cast<std::int64_t>(entries_.size()); }

  // The pair (i < j, ki, kj), computed with game.pair_costs on a miss. counter: per-thread count
  // of entries this thread computed.
  template <class Game>
  PairValue get(const Game& game, int i, int j, int ki, int kj, std::int64_t* counter) noexcept {
    Entry& e = entries_[static_cast<std::size_t>(offset_[i][j]) + static_cast<std::size_t>(ki) * stride_[i][j] + kj];
    std::uint32_t tag = e.tag.load(std::memory_order_acquire);
    if (tag == done_) return {e.cost_i, e.cost_j, e.feasible != 0};
    PairValue v;
    v.feasible = game.pair_costs(i, j, ki, kj, &v.cost_i, &v.cost_j);
    // Publish it unless the other thread is computing the same entry (then both computed it; the
    // value is a pure function of the pair, so either is right).
    if (tag != busy_ && e.tag.compare_exchange_strong(tag, busy_, std::memory_order_acq_rel)) {
      e.cost_i = v.cost_i;
      e.cost_j = v.cost_j;
      e.feasible = v.feasible ? 1u : 0u;
      e.tag.store(done_, std::memory_order_release);
      ++*counter;
    }
    return v;
  }

 private:
  struct Entry {
    std::atomic<std::uint32_t> tag{0};
    std::uint32_t feasible = 0;
    double cost_i = 0.0, cost_j = 0.0;
    Entry() = default;
    Entry(const Entry&) : Entry() {}
    Entry& operator=(const Entry&) { return *this; }
  };
  std::vector<Entry> entries_;
  std::int64_t offset_[kMaxAgents][kMaxAgents]{};
  std::int64_t stride_[kMaxAgents][kMaxAgents]{};
  std::uint32_t generation_ = 0, done_ = 1, busy_ = 0;
};

}  // namespace gnep::detail
