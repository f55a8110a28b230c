add_library(gnep
  common.cpp
  geometry/ellipse.cpp
  geometry/intersection.cpp
  geometry/reference_path.cpp
  model/cost.cpp
  model/game_data.cpp
  model/game_model.cpp
  model/scenarios.cpp
  model/strategy.cpp
  model/table_game.cpp
  model/trajectory.cpp
  planner/fallback.cpp
  planner/matching.cpp
  planner/model.cpp
  planner/plan.cpp
  planner/safety.cpp
  solver/pair_memo.cpp
  solver/solver.cpp
  solver/worker.cpp
  model/vehicle.cpp
  verify/fcl_check.cpp
)
add_library(gnep::gnep ALIAS gnep)
target_compile_features(gnep PUBLIC cxx_std_17)
set_target_properties(gnep PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_include_directories(gnep PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(gnep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep PUBLIC Eigen3::Eigen fcl Threads::Threads PRIVATE $<BUILD_INTERFACE:gnep_internal_options>)
