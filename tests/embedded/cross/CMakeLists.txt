# The embedded tests on a cross target: gnep's embedded profile (no FCL, no exceptions, no RTTI)
# built with the target's compiler, and tests/embedded/test_embedded.cpp linked statically (qemu
# runs static threaded programs). Configure with cmake/toolchains/aarch64-linux-gnu.cmake; ctest
# runs the tests through CMAKE_CROSSCOMPILING_EMULATOR (scripts/cross-aarch64.sh does it all).
cmake_minimum_required(VERSION 3.22)
project(gnep_embedded_cross LANGUAGES CXX)
set(GNEP_EMBEDDED ON CACHE BOOL "" FORCE)
get_filename_component(GNEP_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
add_subdirectory(${GNEP_SOURCE_DIR} gnep)
find_package(Catch2 2 REQUIRED)
set(tests ${GNEP_SOURCE_DIR}/tests)
add_executable(test_embedded ${tests}/embedded/test_embedded.cpp ${tests}/test_main.cpp
                             ${tests}/support/counting_allocator.cpp)
target_include_directories(test_embedded PRIVATE ${tests} ${tests}/support)
target_link_libraries(test_embedded PRIVATE gnep::gnep Catch2::Catch2)
target_link_options(test_embedded PRIVATE -static)
enable_testing()
add_test(NAME test_embedded COMMAND test_embedded)
set_tests_properties(test_embedded PROPERTIES TIMEOUT 1200)
# The stack probe and the footprint report on the target (scripts/cross-aarch64.sh runs them with
# the bounds tools/stack_bound.py computes from this build's call graph).
foreach(probe stack_probe footprint)
  add_executable(${probe} ${tests}/embedded/probe/${probe}.cpp)
  target_link_libraries(${probe} PRIVATE gnep::gnep)
  target_link_options(${probe} PRIVATE -static)
endforeach()
