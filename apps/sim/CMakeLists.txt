# gnep_sim: the closed-loop simulation (human driver model, kinematic vehicles, rule-based and
# gnep planners, runner, traces and summaries); gnep-sim: its command line.
# gnep_sim_world: the simulated world (map matching, the kinematic car, the human driver, the
# footprint check); gnep-sim-car links all of gnep_sim (its scenarios and traffic too).
add_library(gnep_sim_world STATIC
  gnep_sim/frenet.cpp
  gnep_sim/kinematic_car.cpp
  gnep_sim/human_driver.cpp
)
target_include_directories(gnep_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_sim_world PUBLIC gnep::gnep PRIVATE gnep_internal_options)
target_compile_features(gnep_sim_world PUBLIC cxx_std_17)

add_library(gnep_sim STATIC
  gnep_sim/plan.cpp
  gnep_sim/rule_planners.cpp
  gnep_sim/gnep_planner.cpp
  gnep_sim/scenario.cpp
  gnep_sim/setup_cache.cpp
  gnep_sim/traffic.cpp
  gnep_sim/traffic_metrics.cpp
  gnep_sim/scenario_json.cpp
  gnep_sim/closed_loop.cpp
  gnep_sim/summary.cpp
  gnep_sim/monte_carlo.cpp
  gnep_sim/trace.cpp
  gnep_sim/snapshot_log.cpp
)
target_include_directories(gnep_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_sim PUBLIC gnep_sim_world gnep::gnep nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE gnep_cli gnep_io gnep_stats gnep_internal_options)
target_compile_features(gnep_sim PUBLIC cxx_std_17)

add_executable(gnep-sim main.cpp)
target_link_libraries(gnep-sim PRIVATE gnep_sim gnep::cli gnep_internal_options)
