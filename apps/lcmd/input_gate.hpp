// Time and order checks of decoded object lists: stale (older than the stale age), from the
// future (ahead of our clock by more than the stale age), repeated or out-of-order seq.
#pragma once

#include "snapshot.hpp"

#include <cstdint>

namespace gnep::lcmd {

struct GateOptions {
  double stale_age_ms = 250.0;   // a list older than this at reception is stale [ms]
  double seq_reset_ms = 2000.0;  // after this long without an accepted list, any seq is accepted
                                 // again (a restarted sender) [ms]
};

class InputGate {
 public:
  explicit InputGate(const GateOptions& options) : options_(options) {}

  // Sets in.code to ERR_STALE / ERR_FUTURE / ERR_REPEATED_SEQ / ERR_OUT_OF_ORDER, or keeps OK and
  // remembers the seq. now_utime: wall clock [us]; `in` must have passed decode_and_check.
  void check(InputSnapshot& in, std::int64_t now_utime) noexcept;

  std::int64_t last_seq() const noexcept { return last_seq_; }

 private:
  GateOptions options_;
  bool have_seq_ = false;
  std::int64_t last_seq_ = -1;
  std::int64_t last_accept_utime_ = 0;  // our clock when the last list passed [us]
};

}  // namespace gnep::lcmd
