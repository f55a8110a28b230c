# Tests of gnep-lcmd, gnep-sim-car and the gnep_lcm types. Unit tests run on memq://; the
# integration tests run real udpm inside a network namespace they make (needs root; skipped
# otherwise).
include(Catch)

add_library(gnep_lcm_catch_main OBJECT catch_main.cpp)
target_link_libraries(gnep_lcm_catch_main PUBLIC Catch2::Catch2)

add_executable(gnep_lcm_tests
  test_inbound.cpp
  test_fallback.cpp
  test_planner.cpp
  test_config.cpp
  test_daemon_memq.cpp
  test_handoff.cpp
)
target_link_libraries(gnep_lcm_tests PRIVATE gnep_lcm_catch_main gnep_lcmd_core Catch2::Catch2 gnep_internal_options)
catch_discover_tests(gnep_lcm_tests TEST_PREFIX "lcm: " PROPERTIES LABELS lcm TIMEOUT 120)

# Car = simulator: gnep-sim's closed-loop object lists through the daemon's planning path.
add_executable(gnep_lcm_car_sim test_car_equals_sim.cpp)
target_link_libraries(gnep_lcm_car_sim PRIVATE gnep_lcm_catch_main gnep_lcmd_core gnep_sim Catch2::Catch2
                      gnep_internal_options)
target_include_directories(gnep_lcm_car_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME "lcm: car = simulator, plans bit for bit (both paper cases, one Monte Carlo draw, N cars as gnep-lcmd is configured)" COMMAND gnep_lcm_car_sim)
set_tests_properties("lcm: car = simulator, plans bit for bit (both paper cases, one Monte Carlo draw, N cars as gnep-lcmd is configured)" PROPERTIES
                     LABELS lcm TIMEOUT 300)

add_executable(gnep_lcm_fuzz test_fuzz.cpp)
target_link_libraries(gnep_lcm_fuzz PRIVATE gnep_lcm_catch_main gnep_lcmd_core Catch2::Catch2 gnep_internal_options)
add_test(NAME "lcm: fuzz decode-and-check, 1e6 seeded inputs" COMMAND gnep_lcm_fuzz)
set_tests_properties("lcm: fuzz decode-and-check, 1e6 seeded inputs" PROPERTIES LABELS lcm TIMEOUT 600)

add_executable(gnep_lcm_alloc test_alloc.cpp)
target_link_libraries(gnep_lcm_alloc PRIVATE gnep_lcm_catch_main gnep_lcmd_core gnep_counting_allocator Catch2::Catch2
                      gnep_internal_options)
add_test(NAME "lcm: no allocation per cycle after warm-up" COMMAND gnep_lcm_alloc)
set_tests_properties("lcm: no allocation per cycle after warm-up" PROPERTIES LABELS lcm TIMEOUT 300)

# --- Integration over real udpm, each inside its own network namespace (scripts/lcm-netns.sh) ---
set(gnep_lcm_netns "${PROJECT_SOURCE_DIR}/scripts/lcm-netns.sh")
set(gnep_lcm_bin "$<TARGET_FILE_DIR:gnep-lcmd>")
set(gnep_lcm_work "${CMAKE_CURRENT_BINARY_DIR}/work")

add_test(NAME "lcm: udpm closed loop, 1000 lists, paper-case1"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_closed_loop.sh ${gnep_lcm_bin} ${gnep_lcm_work}
                 paper-case1 1000)
# Case 2 collided while the daemon had its own policy (a stop where gnep-sim's planner evades);
# with the library planner it has none (docs/lcm.md), and the test requires none.
add_test(NAME "lcm: udpm closed loop, one paper-case2 scenario"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_closed_loop.sh ${gnep_lcm_bin} ${gnep_lcm_work}
                 paper-case2 0)

# Four cars through the daemon with gnep-sim-car: every other car in every list, each driven by
# gnep-sim's human model, every pair's footprints checked (one scenario at 20 Hz, ~25 s).
add_test(NAME "lcm: udpm closed loop, one four-cars scenario, gnep-sim-car"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_closed_loop.sh ${gnep_lcm_bin} ${gnep_lcm_work}
                 four-cars 0)

# gnep-sim's Monte Carlo through the daemon over udpm (a short draw set here; 200+ draws:
# docs/planner.md gives the command).
add_executable(gnep_lcm_mc_client mc_client.cpp)
target_link_libraries(gnep_lcm_mc_client PRIVATE gnep_lcmd_core gnep_sim gnep_internal_options)
target_include_directories(gnep_lcm_mc_client PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME "lcm: udpm gnep-sim Monte Carlo through the daemon, 3 draws per case"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mc_closed_loop.sh ${gnep_lcm_bin}
                 $<TARGET_FILE:gnep_lcm_mc_client> ${gnep_lcm_work}/mc 3 1)
set_tests_properties("lcm: udpm gnep-sim Monte Carlo through the daemon, 3 draws per case" PROPERTIES
                     LABELS "lcm;udpm" TIMEOUT 300 SKIP_RETURN_CODE 77)
# Every car of three-cars and four-cars in the list: the daemon plays up to three road users at once.
add_test(NAME "lcm: udpm gnep-sim Monte Carlo through the daemon, 3 draws of three-cars and four-cars"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mc_closed_loop.sh ${gnep_lcm_bin}
                 $<TARGET_FILE:gnep_lcm_mc_client> ${gnep_lcm_work}/mc-crowded 3 1 "three-cars four-cars")
set_tests_properties("lcm: udpm gnep-sim Monte Carlo through the daemon, 3 draws of three-cars and four-cars"
                     PROPERTIES LABELS "lcm;udpm" TIMEOUT 300 SKIP_RETURN_CODE 77)
# Case 2 with a human who ignores the ego (gnep-sim-car --inattentive-human).
add_test(NAME "lcm: udpm closed loop, one paper-case2 scenario, inattentive human"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_closed_loop.sh ${gnep_lcm_bin} ${gnep_lcm_work}
                 paper-case2 0 no-collision --inattentive-human)

add_executable(gnep_lcm_bad_input_client bad_input_client.cpp)
target_link_libraries(gnep_lcm_bad_input_client PRIVATE gnep_lcmd_core gnep_internal_options)
add_test(NAME "lcm: udpm every bad input to a running daemon"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_inputs.sh ${gnep_lcm_bin}
                 $<TARGET_FILE:gnep_lcm_bad_input_client> ${gnep_lcm_work})

add_executable(gnep_lcm_fault_client fault_client.cpp)
target_link_libraries(gnep_lcm_fault_client PRIVATE gnep_lcmd_core gnep_stats CLI11::CLI11 gnep_internal_options)

# Load and faults (docs/lcm.md, "Under load and faults"). A 1000-list burst needs a socket buffer
# larger than Linux's default: the URL asks for 4 MB (capped by net.core.rmem_max).
set(gnep_lcm_burst_url "GNEP_LCM_URL=udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304")
if(GNEP_SANITIZE)  # slower builds: a shorter soak, and no RSS judgment (the sanitizer's quarantine grows)
  set(gnep_lcm_soak_lists 2000)
  set(gnep_lcm_soak_rss 0)
  set(gnep_lcm_timing_checks 0)  # the fault client reports, not asserts, deadline-bound latencies
else()
  set(gnep_lcm_soak_lists 10000)
  set(gnep_lcm_soak_rss 1)
  set(gnep_lcm_timing_checks 1)
endif()
set(gnep_lcm_soak_test "lcm: udpm soak, ${gnep_lcm_soak_lists} lists at 100 Hz with 8 objects, RSS flat")
add_test(NAME "${gnep_lcm_soak_test}"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_soak.sh ${gnep_lcm_bin} ${gnep_lcm_work}
                 ${gnep_lcm_soak_lists} 100 8 ${gnep_lcm_soak_rss})
set(gnep_lcm_fault_tests "${gnep_lcm_soak_test}")
foreach(mode overload stall clock two-publishers)
  add_test(NAME "lcm: udpm fault: ${mode}"
           COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fault.sh ${gnep_lcm_bin}
                   $<TARGET_FILE:gnep_lcm_fault_client> ${gnep_lcm_work} ${mode} ${gnep_lcm_timing_checks})
  list(APPEND gnep_lcm_fault_tests "lcm: udpm fault: ${mode}")
endforeach()
add_test(NAME "lcm: udpm fault: SIGKILL and restart under gnep-sim-car"
         COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_restart.sh ${gnep_lcm_bin} ${gnep_lcm_work})
list(APPEND gnep_lcm_fault_tests "lcm: udpm fault: SIGKILL and restart under gnep-sim-car")
set_tests_properties(${gnep_lcm_fault_tests} PROPERTIES LABELS "lcm;udpm;faults" SKIP_RETURN_CODE 77 TIMEOUT 600
                     RUN_SERIAL ON ENVIRONMENT "${gnep_lcm_burst_url}")

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "lcm: udpm Python lcm client (PyPI lcm 1.5.3 in a venv)"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_python_client.sh ${gnep_lcm_bin} ${Python3_EXECUTABLE}
                   ${GNEP_LCM_PYTHON_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/python_client.py ${gnep_lcm_work})
  set_tests_properties("lcm: udpm Python lcm client (PyPI lcm 1.5.3 in a venv)" PROPERTIES DEPENDS gnep_lcm_types_gen)
endif()

set_tests_properties(
  "lcm: udpm closed loop, 1000 lists, paper-case1" "lcm: udpm closed loop, one paper-case2 scenario"
  "lcm: udpm closed loop, one paper-case2 scenario, inattentive human"
  "lcm: udpm closed loop, one four-cars scenario, gnep-sim-car"
  "lcm: udpm every bad input to a running daemon"
  PROPERTIES LABELS "lcm;udpm" SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL ON)
if(Python3_Interpreter_FOUND)
  set_tests_properties("lcm: udpm Python lcm client (PyPI lcm 1.5.3 in a venv)"
                       PROPERTIES LABELS "lcm;udpm" SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL ON)
endif()

# The Java types (the jar lcm-spy loads) decode the closed loop's log.
find_package(Java COMPONENTS Runtime Development QUIET)
if(GNEP_LCM_TYPES_JAR AND Java_JAVA_EXECUTABLE AND Java_JAVAC_EXECUTABLE)
  set(gnep_lcm_cp "${GNEP_LCM_JAR}:${GNEP_LCM_TYPES_JAR}:${gnep_lcm_work}/java")
  add_test(NAME "lcm: Java types (lcm-spy jar) decode the recorded log"
           COMMAND bash -c "mkdir -p '${gnep_lcm_work}/java' && '${Java_JAVAC_EXECUTABLE}' -nowarn -cp '${gnep_lcm_cp}' -d '${gnep_lcm_work}/java' '${CMAKE_CURRENT_SOURCE_DIR}/DecodeLog.java' && '${Java_JAVA_EXECUTABLE}' -cp '${gnep_lcm_cp}' DecodeLog '${gnep_lcm_work}/closed-loop-paper-case2.lcm'")
  set_tests_properties("lcm: Java types (lcm-spy jar) decode the recorded log" PROPERTIES
                       LABELS lcm FIXTURES_REQUIRED gnep_lcm_log FIXTURES_SETUP gnep_lcm_java TIMEOUT 120)
  add_test(NAME "lcm: udpm lcm-logplayer replay answered list by list"
           COMMAND ${gnep_lcm_netns} bash ${CMAKE_CURRENT_SOURCE_DIR}/run_log_replay.sh ${gnep_lcm_bin} ${gnep_lcm_work}
                   ${Java_JAVA_EXECUTABLE} ${gnep_lcm_cp})
  set_tests_properties("lcm: udpm lcm-logplayer replay answered list by list" PROPERTIES
                       LABELS "lcm;udpm" FIXTURES_REQUIRED "gnep_lcm_log;gnep_lcm_java" SKIP_RETURN_CODE 77
                       TIMEOUT 300 RUN_SERIAL ON)
  set_tests_properties("lcm: udpm closed loop, one paper-case2 scenario" PROPERTIES FIXTURES_SETUP gnep_lcm_log)
endif()
