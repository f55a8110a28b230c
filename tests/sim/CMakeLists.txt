# Tests of gnep-sim: components, the two paper experiments on the fixed seed, a Monte Carlo smoke
# run and the command line. The full Monte Carlo is a separate command (docs/sim.md).
add_executable(test_sim test_components.cpp test_planners.cpp test_paper_cases.cpp test_monte_carlo.cpp
               test_crowded.cpp test_passage_order.cpp test_seeding.cpp
               $<TARGET_OBJECTS:gnep_test_main>)
target_link_libraries(test_sim PRIVATE gnep_sim Catch2::Catch2 gnep_internal_options gnep_counting_allocator)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # planner/planner_fixtures.hpp
catch_discover_tests(test_sim TEST_PREFIX "test_sim: " PROPERTIES TIMEOUT 600)

add_test(NAME sim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gnep-sim>
         ${CMAKE_CURRENT_BINARY_DIR}/cli ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(sim_cli PROPERTIES TIMEOUT 300)
