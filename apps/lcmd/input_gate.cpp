#include "input_gate.hpp"

#include <gnep_lcm/planner_status_t.hpp>

namespace gnep::lcmd {

using Status = gnep_lcm::planner_status_t;

void InputGate::check(InputSnapshot& in, std::int64_t now_utime) noexcept {
  if (in.code != Status::OK) return;
  // In double: a hostile utime (e.g. INT64_MIN) must not overflow the subtraction.
  const double age_ms = (static_cast<double>(now_utime) - static_cast<double>(in.utime)) * 1e-3;
  if (age_ms > options_.stale_age_ms) {
    in.code = Status::ERR_STALE;
    in.detail = "utime older than --stale-ms";
    return;
  }
  if (-age_ms > options_.stale_age_ms) {
    in.code = Status::ERR_FUTURE;
    in.detail = "utime ahead of the daemon's clock by more than --stale-ms";
    return;
  }
  const bool reset = have_seq_ && (static_cast<double>(now_utime) - static_cast<double>(last_accept_utime_)) * 1e-3 >
                                      options_.seq_reset_ms;
  if (have_seq_ && !reset) {
    if (in.seq == last_seq_) {
      in.code = Status::ERR_REPEATED_SEQ;
      in.detail = "seq equals the last accepted seq";
      return;
    }
    if (in.seq < last_seq_) {
      in.code = Status::ERR_OUT_OF_ORDER;
      in.detail = "seq lower than the last accepted seq";
      return;
    }
  }
  have_seq_ = true;
  last_seq_ = in.seq;
  last_accept_utime_ = now_utime;
}

}  // namespace gnep::lcmd
