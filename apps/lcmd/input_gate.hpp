// Time and order checks of decoded object lists: stale (older than the stale age), from the
// future (ahead of our clock by more than the stale age), repeated or out-of-order seq; and a
// second stream on the channel (refusals interleaved with accepted lists).
#pragma once

#include "snapshot.hpp"

#include <cstdint>

namespace gnep::lcmd {

struct GateOptions {
  double stale_age_ms = 250.0;   // a list older than this at reception is stale [ms]
  double seq_reset_ms = 2000.0;  // after this long without an accepted list, any seq is accepted
                                 // again (a restarted sender) [ms]
  double interleave_ms = 1000.0; // gate refusals of one kind (time, or seq) this close together, with
                                 // accepted lists between them, are a second publisher [ms]
};

class InputGate {
 public:
  explicit InputGate(const GateOptions& options) : options_(options) {}

  // Sets in.code to ERR_STALE / ERR_FUTURE / ERR_REPEATED_SEQ / ERR_OUT_OF_ORDER (or
  // ERR_SECOND_PUBLISHER instead of them while another stream is being accepted), or keeps OK
  // and remembers the seq. Sets in.age_ms. now_utime: wall clock [us]; in.received: our
  // monotonic clock; `in` must have passed decode_and_check.
  void check(InputSnapshot& in, std::int64_t now_utime) noexcept;

  std::int64_t last_seq() const noexcept { return last_seq_; }
  bool second_publisher() const noexcept { return alternations_ >= kAlternations; }

 private:
  static constexpr int kAlternations = 2;  // refusal, accepted, refusal, accepted, refusal
  void refuse(InputSnapshot& in, std::int16_t code, const char* detail, const char* foreign_detail) noexcept;

  GateOptions options_;
  bool have_seq_ = false;
  std::int64_t last_seq_ = -1;
  std::int64_t last_accept_utime_ = 0;  // our clock when the last list passed [us]
  // Second-publisher detection (our monotonic clock).
  bool have_refusal_ = false, accepted_since_refusal_ = false;
  MonoClock::time_point last_refusal_{};
  int alternations_ = 0;
  int last_family_ = -1;  // of the last refusal: 0 stale, 1 future, 2 seq
};

}  // namespace gnep::lcmd
