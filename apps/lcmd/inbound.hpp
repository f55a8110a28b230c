// The safe receive path: size cap, fingerprint, counts checked against the bytes and the caps
// before decoding, the generated decoder run inside try/catch into a reused message, then every
// field checked (finite, in range). Never throws; never allocates once `DecodeWorkspace` exists.
#pragma once

#include "snapshot.hpp"

#include <gnep_lcm/object_list_t.hpp>

#include <cstdint>

namespace gnep::lcmd {

struct InboundCaps {
  int max_bytes = 65536;      // whole message [bytes]
  int max_objects = 64;       // capacity (<= kMaxObjectsHard)
  int max_frame_id = 63;      // characters of frame_id
  double max_abs_coord = 1e5; // |x|, |y| [m]
};

// The reused message the decoder writes into (its vector and string hold capacity).
class DecodeWorkspace {
 public:
  explicit DecodeWorkspace(const InboundCaps& caps);
  const InboundCaps& caps() const noexcept { return caps_; }
  gnep_lcm::object_list_t& message() noexcept { return msg_; }

 private:
  InboundCaps caps_;
  gnep_lcm::object_list_t msg_;
};

// Encoded size of one object_t (fixed: it has no strings or variable arrays) [bytes].
int object_wire_size() noexcept;

// Decodes and checks `data`; fills `out` (code OK, or the ERR_* of the first failed check with
// out.seq / out.utime when the bytes held them). Does not look at time or sequence order.
void decode_and_check(const void* data, int size, DecodeWorkspace& ws, InputSnapshot& out) noexcept;

}  // namespace gnep::lcmd
