// Strategy labels for reports (printf-formatted): not part of the embedded profile.
#include "gnep/model/strategy.hpp"

#include <cstdio>

namespace gnep {

std::string StrategyGrid::label(int k) const {
  const Strategy& s = strategies[k];
  char buf[96];
  std::snprintf(buf, sizeof buf, "d=%+.2f/%+.2f/%+.2f v=%.2f T=%.2f", s.path.offsets[0], s.path.offsets[1],
                s.path.offsets[2], s.speed.v_target, s.speed.t_reach);
  return buf;
}

}  // namespace gnep
