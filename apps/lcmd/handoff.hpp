// The hand-off between the LCM thread (producer) and the planner thread (consumer), allocated once,
// guarded by a mutex (lock and wait never allocate):
//  * a latest-value slot for valid lists: a valid list that the planner has not taken yet is
//    replaced by a newer one (the planner always plans on the newest list), and the replaced
//    one's header becomes a note "superseded";
//  * a ring of notes (headers only): superseded lists and refused inputs, each answered by its own
//    status after the plan. A refused input never replaces a waiting valid list. When the ring is
//    full the oldest notes are overwritten and counted as unreported.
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
  to.age_ms = from.age_ms;
  to.has_ego = from.has_ego;
  to.ego = from.ego;
  to.num_objects = from.num_objects;
  for (int i = 0; i < from.num_objects; ++i) to.objects[static_cast<std::size_t>(i)] = from.objects[static_cast<std::size_t>(i)];
}

// What a status needs about an input that gets no plan.
struct InputNote {
  std::int16_t code = 0;
  const char* detail = "";
  std::int64_t seq = -1, utime = 0;
  MonoClock::time_point received{};
  int num_objects = 0;
  bool superseded = false;  // a valid list replaced by a newer one before the planner took it
};

inline InputNote note_of(const InputSnapshot& s, bool superseded) noexcept {
  return InputNote{s.code, s.detail, s.seq, s.utime, s.received, s.num_objects, superseded};
}

class HandoffQueue {
 public:
  explicit HandoffQueue(int note_slots) : notes_(static_cast<std::size_t>(note_slots < 1 ? 1 : note_slots)) {}

  // Producer: a valid list goes to the slot (superseding a waiting one), anything else to the notes.
  void push(const InputSnapshot& in, bool valid) noexcept {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (valid) {
        if (have_latest_) add_note(note_of(*latest_, true));
        copy_snapshot(in, *latest_);
        have_latest_ = true;
      } else {
        add_note(note_of(in, false));
      }
    }
    ready_.notify_one();
  }

  // Consumer: waits until `until` for something to do. Returns true when `out` got the newest
  // valid list; `notes`/`num_notes` get the pending notes either way (oldest first), `unreported`
  // the notes overwritten since the last call.
  bool pop_until(InputSnapshot& out, std::vector<InputNote>& notes, int& num_notes, std::int64_t& unreported,
                 MonoClock::time_point until) noexcept {
    num_notes = 0;
    unreported = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait_until(lock, until, [&] { return have_latest_ || count_ > 0 || lost_ > 0 || stopping_; });
    const bool got = have_latest_;
    if (got) copy_snapshot(*latest_, out);
    have_latest_ = false;
    const std::size_t n = std::min(count_, notes.size());
    for (std::size_t i = 0; i < n; ++i) notes[i] = notes_[(head_ + i) % notes_.size()];
    head_ = (head_ + n) % notes_.size();
    count_ -= n;
    num_notes = static_cast<int>(n);
    unreported = lost_;
    lost_ = 0;
    return got;
  }

  // Consumer, without waiting: the newest valid list, if one came (notes stay).
  bool take_latest(InputSnapshot& out) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_latest_) return false;
    copy_snapshot(*latest_, out);
    have_latest_ = false;
    return true;
  }

  std::size_t note_capacity() const noexcept { return notes_.size(); }

  void stop() noexcept {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
  }

 private:
  void add_note(const InputNote& n) noexcept {
    if (count_ == notes_.size()) {  // full: overwrite the oldest
      head_ = (head_ + 1) % notes_.size();
      --count_;
      ++lost_;
    }
    notes_[(head_ + count_) % notes_.size()] = n;
    ++count_;
  }

  std::mutex mutex_;
  std::condition_variable ready_;
  std::unique_ptr<InputSnapshot> latest_ = std::make_unique<InputSnapshot>();
  bool have_latest_ = false;
  std::vector<InputNote> notes_;
  std::size_t head_ = 0, count_ = 0;
  std::int64_t lost_ = 0;
  bool stopping_ = false;
};

}  // namespace gnep::lcmd
