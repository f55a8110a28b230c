# The planning path (common, geometry, model, solver, planner): every profile.
set(gnep_sources
  common.cpp
  geometry/ellipse.cpp
  geometry/intersection.cpp
  geometry/reference_path.cpp
  model/composite_game.cpp
  model/cost.cpp
  model/game_data.cpp
  model/game_model.cpp
  model/scenarios.cpp
  model/strategy.cpp
  model/table_game.cpp
  model/trajectory.cpp
  planner/continuity.cpp
  planner/drivability.cpp
  planner/fallback.cpp
  planner/leader.cpp
  planner/stop_sign.cpp
  planner/give_way.cpp
  planner/matching.cpp
  planner/model.cpp
  planner/passage.cpp
  planner/plan.cpp
  planner/solve.cpp
  planner/safety.cpp
  solver/pair_memo.cpp
  solver/solver.cpp
  solver/worker.cpp
  model/vehicle.cpp
)
if(GNEP_EMBEDDED)
  add_library(gnep ${gnep_sources})
  target_compile_options(gnep PRIVATE -fno-exceptions -fno-rtti)
  target_compile_definitions(gnep PUBLIC GNEP_EMBEDDED=1)
else()  # reports (printf-formatted labels) and FCL, the reference
  add_library(gnep ${gnep_sources} model/strategy_label.cpp verify/fcl_check.cpp)
endif()
add_library(gnep::gnep ALIAS gnep)
# No FMA contraction: a*b+c rounds the same on every target, so results are bit-identical across
# platforms (aarch64 = x86-64, tests/embedded; with contraction they differ at ~1e-14 relative).
target_compile_options(gnep PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
target_compile_features(gnep PUBLIC cxx_std_17)
set_target_properties(gnep PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
# gnep/version.hpp is generated from project()'s version, the one place it is written.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/gnep/version.hpp @ONLY)
target_include_directories(gnep PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(gnep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep PUBLIC Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:gnep_internal_options>)
if(NOT GNEP_EMBEDDED)
  target_link_libraries(gnep PUBLIC fcl)
endif()
