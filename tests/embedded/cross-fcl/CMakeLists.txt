# The geometry's FCL oracle on a cross target: gnep's full library (with verify/, against the arm64
# FCL and ccd of the sysroot scripts/install-cross-aarch64.sh makes), gnep-solve, and tests/test_geometry.cpp,
# dynamically linked (FCL ships shared libraries only; the test starts no thread, so qemu-user runs
# it), run by ctest under qemu with the sysroot's libraries on the guest's LD_LIBRARY_PATH.
# Configure with cmake/toolchains/aarch64-linux-gnu.cmake (scripts/cross-aarch64.sh does it).
cmake_minimum_required(VERSION 3.22)
project(gnep_cross_fcl LANGUAGES CXX)
foreach(opt GNEP_EMBEDDED GNEP_BUILD_TESTS GNEP_BUILD_APPS GNEP_BUILD_BENCH GNEP_BUILD_LCM GNEP_INSTALL)
  set(${opt} OFF CACHE BOOL "" FORCE)
endforeach()
get_filename_component(GNEP_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
add_subdirectory(${GNEP_SOURCE_DIR} gnep)
find_package(Catch2 2 REQUIRED)
# gnep-solve for the target (its answers are compared with x86-64's by scripts/cross-aarch64.sh);
# header-only CLI11 and nlohmann/json from /usr.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
add_subdirectory(${GNEP_SOURCE_DIR}/apps/common common)
add_subdirectory(${GNEP_SOURCE_DIR}/apps/solve solve)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu
    -E LD_LIBRARY_PATH=${GNEP_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu)
set(tests ${GNEP_SOURCE_DIR}/tests)
add_executable(test_geometry ${tests}/test_geometry.cpp ${tests}/test_main.cpp)
target_include_directories(test_geometry PRIVATE ${tests} ${tests}/support)
target_link_libraries(test_geometry PRIVATE gnep::gnep Catch2::Catch2)
enable_testing()
add_test(NAME test_geometry COMMAND test_geometry)
set_tests_properties(test_geometry PROPERTIES TIMEOUT 1200)
