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
)
target_link_libraries(gnep_lcm_tests PRIVATE gnep_lcm_catch_main gnep_lcmd_core Catch2::Catch2 gnep_internal_options)
catch_discover_tests(gnep_lcm_tests TEST_PREFIX "lcm: " PROPERTIES LABELS lcm TIMEOUT 120)

add_executable(gnep_lcm_fuzz test_fuzz.cpp)
target_link_libraries(gnep_lcm_fuzz PRIVATE gnep_lcm_catch_main gnep_lcmd_core Catch2::Catch2 gnep_internal_options)
add_test(NAME "lcm: fuzz decode-and-check, 1e6 seeded inputs" COMMAND gnep_lcm_fuzz)
set_tests_properties("lcm: fuzz decode-and-check, 1e6 seeded inputs" PROPERTIES LABELS lcm TIMEOUT 600)

add_executable(gnep_lcm_alloc test_alloc.cpp)
target_link_libraries(gnep_lcm_alloc PRIVATE gnep_lcm_catch_main gnep_lcmd_core Catch2::Catch2 gnep_internal_options)
add_test(NAME "lcm: no allocation per cycle after warm-up" COMMAND gnep_lcm_alloc)
set_tests_properties("lcm: no allocation per cycle after warm-up" PROPERTIES LABELS lcm TIMEOUT 300)
