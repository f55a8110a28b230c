// A game model and one workspace for it, as most tests hold them.
#pragma once

#include <gnep/model/game.hpp>

#include <utility>

namespace gnep_testing {

struct ModelData {
  gnep::GameModel model;
  gnep::GameData data;
};

inline gnep::Expected<ModelData> make_game(const gnep::ScenarioSpec& spec, const gnep::GameCapacity& capacity = {}) {
  auto model = gnep::GameModel::create(spec, capacity);
  if (!model) return model.error();
  ModelData g{std::move(model.value()), gnep::GameData{}};
  g.data = g.model.create_data();
  return g;
}

}  // namespace gnep_testing
