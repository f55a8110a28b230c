// The hand-off between the LCM thread (producer) and the planner thread (consumer): a ring of
// snapshots allocated once, guarded by a mutex (lock and wait never allocate). When the ring is
// full the newest input is dropped and counted; the planner reports drops as ERR_OVERLOAD.
#pragma once

#include "snapshot.hpp"

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace gnep::lcmd {

// Copies the header and the used objects only.
inline void copy_snapshot(const InputSnapshot& from, InputSnapshot& to) noexcept {
  to.code = from.code;
  to.detail = from.detail;
  to.seq = from.seq;
  to.utime = from.utime;
  to.received = from.received;
  to.has_ego = from.has_ego;
  to.ego = from.ego;
  to.num_objects = from.num_objects;
  for (int i = 0; i < from.num_objects; ++i) to.objects[static_cast<std::size_t>(i)] = from.objects[static_cast<std::size_t>(i)];
}

class HandoffQueue {
 public:
  explicit HandoffQueue(int slots) : slots_(static_cast<std::size_t>(slots < 1 ? 1 : slots)) {
    for (auto& s : slots_) s = std::make_unique<InputSnapshot>();
  }

  // Producer. False (and counted) when full.
  bool push(const InputSnapshot& in) noexcept {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (count_ == slots_.size()) {
        ++dropped_;
        last_dropped_seq_ = in.seq;
        return false;
      }
      copy_snapshot(in, *slots_[(head_ + count_) % slots_.size()]);
      ++count_;
    }
    ready_.notify_one();
    return true;
  }

  // Consumer: waits until `until` for an input; true when `out` got one.
  bool pop_until(InputSnapshot& out, MonoClock::time_point until) noexcept {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_until(lock, until, [&] { return count_ > 0 || stopping_; })) return false;
    if (count_ == 0) return false;
    copy_snapshot(*slots_[head_], out);
    head_ = (head_ + 1) % slots_.size();
    --count_;
    return true;
  }

  // Drops since the last call (and the seq of the last one dropped).
  std::int64_t take_dropped(std::int64_t* last_seq) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t d = dropped_;
    dropped_ = 0;
    if (last_seq != nullptr) *last_seq = last_dropped_seq_;
    return d;
  }

  void stop() noexcept {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::unique_ptr<InputSnapshot>> slots_;
  std::size_t head_ = 0, count_ = 0;
  std::int64_t dropped_ = 0, last_dropped_seq_ = -1;
  bool stopping_ = false;
};

}  // namespace gnep::lcmd
