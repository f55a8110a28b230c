#include "gnep/solver/detail/pair_memo.hpp"

namespace gnep::detail {

void PairMemo::reset_shape(int agents, const int* sizes) {
  std::int64_t total = 0;
  for (int i = 0; i < agents; ++i)
    for (int j = i + 1; j < agents; ++j) {
      offset_[i][j] = total;
      stride_[i][j] = sizes[j];
      total += static_cast<std::int64_t>(sizes[i]) * sizes[j];
    }
  entries_ = std::vector<Entry>(static_cast<std::size_t>(total));
  generation_ = 0;
  begin_generation();
}

void PairMemo::begin_generation() noexcept {
  if (generation_ >= 0x7ffffff0u) {  // wrap: clear every tag once
    for (Entry& e : entries_) e.tag.store(0, std::memory_order_relaxed);
    generation_ = 0;
  }
  ++generation_;
  done_ = 2 * generation_ + 1;  // odd: never equal to a busy tag or the initial 0
  busy_ = 2 * generation_ + 2;
}

}  // namespace gnep::detail
