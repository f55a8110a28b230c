#include "gnep_sim/setup_cache.hpp"

#include <scenario_json.hpp>  // apps/common's scenario writer (not gnep_sim/scenario_json.hpp)

#include <map>
#include <stdexcept>

namespace gnep_sim {

namespace {
constexpr std::size_t kMaxEntries = 16;  // per thread; cleared when full
}  // namespace

std::string model_key(const gnep::ScenarioSpec& spec) {
  gnep::ScenarioSpec s = spec;
  for (gnep::AgentSpec& a : s.agents) a.initial = gnep::AgentState{};
  return gnep::io::scenario_to_json(s).dump();
}

std::shared_ptr<const gnep::GameModel> cached_model(const gnep::ScenarioSpec& spec) {
  thread_local std::map<std::string, std::shared_ptr<const gnep::GameModel>> cache;
  const std::string key = model_key(spec);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto m = gnep::GameModel::create(spec);
  if (!m) throw std::runtime_error(spec.name + ": " + m.error().message);
  if (cache.size() >= kMaxEntries) cache.clear();
  auto shared = std::make_shared<const gnep::GameModel>(std::move(m.value()));
  cache.emplace(key, shared);
  return shared;
}

}  // namespace gnep_sim
