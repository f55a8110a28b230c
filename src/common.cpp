#include "gnep/common.hpp"

namespace gnep {

const char* to_string(Errc code) noexcept {
  switch (code) {
    case Errc::kOk: return "ok";
    case Errc::kNonFinite: return "non-finite";
    case Errc::kNonPositive: return "non-positive";
    case Errc::kOutOfRange: return "out-of-range";
    case Errc::kCapacityExceeded: return "capacity-exceeded";
    case Errc::kEmptyGrid: return "empty-grid";
    case Errc::kOffRoad: return "off-road";
    case Errc::kInvalidArgument: return "invalid-argument";
    case Errc::kNotPermitted: return "not-permitted";
  }
  return "?";
}

}  // namespace gnep
