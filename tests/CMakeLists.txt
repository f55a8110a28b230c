find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(gnep_test_main OBJECT test_main.cpp)
target_link_libraries(gnep_test_main PUBLIC Catch2::Catch2)

# gnep_test(NAME SOURCES...): a Catch2 executable whose test cases ctest discovers one by one.
function(gnep_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:gnep_test_main>)
  target_link_libraries(${name} PRIVATE gnep::gnep gnep::io Catch2::Catch2 gnep_internal_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES TIMEOUT 600)
endfunction()

gnep_test(test_geometry test_geometry.cpp)
gnep_test(test_model test_model.cpp test_expected.cpp)
gnep_test(test_solver test_solver.cpp test_solver_random.cpp test_solver_deadline.cpp
          test_solver_preconditions.cpp test_solver_threads.cpp
          test_solver_crowded.cpp test_composite_game.cpp)
gnep_test(test_alloc test_alloc.cpp)
target_link_libraries(test_alloc PRIVATE gnep_counting_allocator)
gnep_test(test_io test_io.cpp)
# What an embedded target runs (natively here; on aarch64 under qemu: scripts/cross-aarch64.sh).
gnep_test(test_embedded embedded/test_embedded.cpp)
target_link_libraries(test_embedded PRIVATE gnep_counting_allocator)
gnep_test(test_statistics test_statistics.cpp)
target_link_libraries(test_statistics PRIVATE gnep_stats)
gnep_test(test_planner planner/test_planner.cpp planner/test_planner_players.cpp planner/test_planner_leader.cpp
          planner/test_planner_stop_sign.cpp planner/test_planner_give_way.cpp planner/test_planner_yield.cpp)
target_link_libraries(test_planner PRIVATE gnep_counting_allocator)

# No ';' in a Catch2 test name: catch_discover_tests would split it and ctest would run nothing.
add_test(NAME test_names COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.py ${CMAKE_CURRENT_SOURCE_DIR})

# The README's example, compiled, run, and compared with the README's text.
add_executable(example_quickstart ${PROJECT_SOURCE_DIR}/docs/examples/quickstart.cpp)
target_link_libraries(example_quickstart PRIVATE gnep::gnep gnep_internal_options)
add_test(NAME architecture_layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_layers_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME readme_example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_example_test.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:example_quickstart>)

# The .nfg export against Gambit (pygambit's enumpure) on >= 10 games, 2 to 4 agents.
add_executable(nfg_oracle_cases gambit/make_cases.cpp)
target_link_libraries(nfg_oracle_cases PRIVATE gnep::gnep gnep::io gnep_internal_options)
add_test(NAME gambit_oracle COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gambit/run.sh $<TARGET_FILE:nfg_oracle_cases>
         ${CMAKE_CURRENT_BINARY_DIR}/gambit)
# COST: started first (pip builds pygambit from source, ~7 min of one core on a fresh machine), so
# that it runs beside the others instead of holding back the serial tests at the end.
set_tests_properties(gambit_oracle PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77 COST 10000 LABELS python)

# The Python package (scripts/test-python.sh: venv, pip install ., pytest tests/python), its
# results compared with gnep-solve's and gnep-sim's. Not in the sanitizer builds (the extension is not).
if(NOT GNEP_SANITIZE AND TARGET gnep-sim)
  add_test(NAME python_package COMMAND ${CMAKE_COMMAND} -E env GNEP_JOBS=2
           bash ${PROJECT_SOURCE_DIR}/scripts/test-python.sh ${CMAKE_CURRENT_BINARY_DIR}/python ${PROJECT_BINARY_DIR})
  set_tests_properties(python_package PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# The CLI, end to end.
add_test(NAME cli COMMAND ${CMAKE_COMMAND} -E env GNEP_SOLVE=$<TARGET_FILE:gnep-solve>
         bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(cli PROPERTIES TIMEOUT 300)

# Careless input to every app: the documented exit code and a one-line message (docs/cli.md).
set(gnep_bad_inputs_env GNEP_SOLVE=$<TARGET_FILE:gnep-solve>)
foreach(app IN ITEMS gnep-sim gnep-bench gnep-microbench gnep-lcmd gnep-sim-car)
  if(TARGET ${app})
    string(TOUPPER "${app}" var)
    string(REPLACE "-" "_" var "${var}")
    list(APPEND gnep_bad_inputs_env "${var}=$<TARGET_FILE:${app}>")
  endif()
endforeach()
add_test(NAME cli_bad_inputs COMMAND ${CMAKE_COMMAND} -E env ${gnep_bad_inputs_env}
         bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-bad-inputs)
set_tests_properties(cli_bad_inputs PROPERTIES TIMEOUT 120)
# Every command of README.md, docs/*.md and bench/README.md (docs/cli.md: skip and replace markers).
if(TARGET gnep-sim AND TARGET gnep-bench)
  add_test(NAME docs_commands COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py
           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs-commands)
  set_tests_properties(docs_commands PROPERTIES TIMEOUT 600)
endif()
if(TARGET gnep-sim-car)
  add_test(NAME sim_car_collision_verdict COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_car_verdict.sh
           $<TARGET_FILE:gnep-sim-car> ${CMAKE_CURRENT_BINARY_DIR}/sim-car-verdict)
  set_tests_properties(sim_car_collision_verdict PROPERTIES TIMEOUT 120)
endif()

# A consumer project built against the installed package and via add_subdirectory.
if(GNEP_INSTALL AND NOT GNEP_SANITIZE)
  add_test(NAME consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
           ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer-work)
  set_tests_properties(consumer PROPERTIES TIMEOUT 900)
  # The embedded profile: the library built with -fno-exceptions -fno-rtti and without FCL, its
  # symbols checked, and the consumer built against it the same way.
  add_test(NAME embedded_profile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/embedded/run.sh ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/embedded-work)
  set_tests_properties(embedded_profile PROPERTIES TIMEOUT 900)
endif()

if(GNEP_BUILD_LCM)
  add_subdirectory(lcm)
  add_subdirectory(sumo)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()

# The planning cycle on recorded closed-loop states (gnep-bench --cycle, bench/data): the replay at
# each recording's own grid gives the recorded plans (Ego's strategy every cycle), every cycle has
# a status, the timed loop allocates nothing (release); at 160x160, several passes. No timing.
if(TARGET gnep-bench)
  set(rec ${PROJECT_SOURCE_DIR}/bench/data)
  add_test(NAME bench_cycle_replay COMMAND gnep-bench --cycle --warmup 0 --check-recorded
           --grids 72 --recordings ${rec}/mc-case1.jsonl,${rec}/mc-case2.jsonl)
  add_test(NAME bench_cycle_replay_paper COMMAND gnep-bench --cycle --warmup 0 --check-recorded
           --grids 240 --recordings ${rec}/paper-case1.jsonl,${rec}/paper-case2.jsonl)
  # Three and four cars: the planner plays up to 3 and 4 agents at once (the recordings' plans again).
  add_test(NAME bench_cycle_replay_ncars COMMAND gnep-bench --cycle --warmup 0 --check-recorded
           --grids 72 --recordings ${rec}/mc-three-cars.jsonl,${rec}/mc-four-cars.jsonl)
  add_test(NAME bench_cycle_repeat COMMAND gnep-bench --cycle --warmup 20 --grids 160 --cycles 400
           --recordings ${rec}/mc-case1.jsonl)
  set_tests_properties(bench_cycle_replay bench_cycle_replay_paper bench_cycle_replay_ncars bench_cycle_repeat PROPERTIES TIMEOUT 600)
  # The scaling sweeps' code paths on a few small points (no timing asserted): 0 allocations, no
  # false certificate, both files written.
  add_test(NAME bench_scaling_quick COMMAND gnep-bench --scaling --quick --out ${CMAKE_CURRENT_BINARY_DIR}/scaling-quick)
  # One against two threads with and without the stress loop: identical answers, 0 allocations.
  add_test(NAME bench_under_load_quick COMMAND gnep-bench --under-load --runs 20 --grids 50)
endif()
