// The Python objects of the game: a scenario (ScenarioSpec), a game (GameModel + its GameData) and
// a table game (TableGame, e.g. for the solver against pygambit).
#pragma once

#include <gnep/model/game.hpp>
#include <gnep/model/table_game.hpp>

namespace gnep_py {

struct Scenario {
  gnep::ScenarioSpec spec;
};

struct Game {
  gnep::GameModel model;
  gnep::GameData data;
};

struct Table {
  gnep::TableGame game;
};

}  // namespace gnep_py
