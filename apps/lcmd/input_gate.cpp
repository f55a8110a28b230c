#include "input_gate.hpp"

#include <gnep_lcm/planner_status_t.hpp>

#include <chrono>

namespace gnep::lcmd {

using Status = gnep_lcm::planner_status_t;

void InputGate::refuse(InputSnapshot& in, std::int16_t code, const char* detail, const char* foreign_detail) noexcept {
  // A second stream gets refused for the same reason each time: its clock, or its seq counter.
  const int family = code == Status::ERR_STALE ? 0 : code == Status::ERR_FUTURE ? 1 : 2;
  const bool close = have_refusal_ && family == last_family_ &&
                     std::chrono::duration<double, std::milli>(in.received - last_refusal_).count() <= options_.interleave_ms;
  last_family_ = family;
  if (!close) alternations_ = 0;
  else if (accepted_since_refusal_ && alternations_ < kAlternations) ++alternations_;
  have_refusal_ = true;
  accepted_since_refusal_ = false;
  last_refusal_ = in.received;
  if (second_publisher()) {
    in.code = Status::ERR_SECOND_PUBLISHER;
    in.detail = foreign_detail;
  } else {
    in.code = code;
    in.detail = detail;
  }
}

void InputGate::check(InputSnapshot& in, std::int64_t now_utime) noexcept {
  if (in.code != Status::OK) return;
  // In double: a hostile utime (e.g. INT64_MIN) must not overflow the subtraction.
  const double age_ms = (static_cast<double>(now_utime) - static_cast<double>(in.utime)) * 1e-3;
  in.age_ms = age_ms;
  if (age_ms > options_.stale_age_ms)
    return refuse(in, Status::ERR_STALE, "utime older than --stale-ms",
                  "another publisher: utime older than --stale-ms (a replay?) beside the accepted stream");
  if (-age_ms > options_.stale_age_ms)
    return refuse(in, Status::ERR_FUTURE, "utime ahead of the daemon's clock by more than --stale-ms",
                  "another publisher: utime ahead of our clock beside the accepted stream");
  const bool reset = have_seq_ && (static_cast<double>(now_utime) - static_cast<double>(last_accept_utime_)) * 1e-3 >
                                      options_.seq_reset_ms;
  if (have_seq_ && !reset) {
    if (in.seq == last_seq_)
      return refuse(in, Status::ERR_REPEATED_SEQ, "seq equals the last accepted seq",
                    "another publisher: seq equals the accepted stream's last seq");
    if (in.seq < last_seq_)
      return refuse(in, Status::ERR_OUT_OF_ORDER, "seq lower than the last accepted seq",
                    "another publisher: seq behind the accepted stream's");
  }
  have_seq_ = true;
  last_seq_ = in.seq;
  last_accept_utime_ = now_utime;
  accepted_since_refusal_ = true;
}

}  // namespace gnep::lcmd
