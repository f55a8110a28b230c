#include "gnep/model/composite_game.hpp"

namespace gnep {

namespace {

// The same horizon and perspective groups: pairs across the two games read the same steps,
// windows and zones.
bool compatible(const GameModel& a, const GameModel& b) noexcept {
  if (&a == &b) return true;
  if (a.num_steps() != b.num_steps() || a.num_windows() != b.num_windows() || a.dt() != b.dt() ||
      a.num_groups() != b.num_groups())
    return false;
  for (int g = 0; g < a.num_groups(); ++g)
    if (!(a.group_zone(g) == b.group_zone(g))) return false;
  return true;
}

}  // namespace

Errc CompositeGame::assign(const AgentRef* sources, int count) noexcept {
  if (sources == nullptr || count < 1 || count > kMaxAgents) return Errc::kInvalidArgument;
  for (int i = 0; i < count; ++i) {
    const AgentRef& s = sources[i];
    if (s.model == nullptr || s.data == nullptr || s.agent < 0 || s.agent >= s.model->num_agents() ||
        !s.data->fits(*s.model) || !compatible(*sources[0].model, *s.model))
      return Errc::kInvalidArgument;
  }
  for (int i = 0; i < count; ++i) src_[static_cast<std::size_t>(i)] = sources[i];
  n_ = count;
  return Errc::kOk;
}

}  // namespace gnep
