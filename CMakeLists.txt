cmake_minimum_required(VERSION 3.22)
project(gnep VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Generalized Nash equilibria of intersection trajectory games, solved in real time")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(GNEP_IS_TOP_LEVEL ON)
else()
  set(GNEP_IS_TOP_LEVEL OFF)
endif()

option(GNEP_BUILD_TESTS "Build gnep's tests" ${GNEP_IS_TOP_LEVEL})
option(GNEP_BUILD_APPS "Build gnep's apps (gnep-solve, ...)" ${GNEP_IS_TOP_LEVEL})
option(GNEP_BUILD_BENCH "Build gnep's benchmarks" ${GNEP_IS_TOP_LEVEL})
option(GNEP_BUILD_LCM "Build the LCM daemon and its tests (needs liblcm-dev)" OFF)
option(GNEP_INSTALL "Generate gnep's install rules" ${GNEP_IS_TOP_LEVEL})
option(GNEP_EMBEDDED "The embedded profile: the library alone, built with -fno-exceptions -fno-rtti, without FCL (verify/), printf or iostream (docs/embedded.md)" OFF)
option(GNEP_WARNINGS_AS_ERRORS "Treat warnings in gnep's own targets as errors" OFF)
set(GNEP_SANITIZE "" CACHE STRING "Sanitizers for gnep's own targets: '', 'address,undefined' or 'thread'")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GnepWarnings)

if(GNEP_EMBEDDED)  # the library alone: tests, apps and benches need FCL, CLI11 and exceptions
  set(GNEP_BUILD_TESTS OFF)
  set(GNEP_BUILD_APPS OFF)
  set(GNEP_BUILD_BENCH OFF)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(NOT GNEP_EMBEDDED)
  find_package(fcl 0.6 REQUIRED)
endif()
find_package(Threads REQUIRED)

add_subdirectory(src)

if(GNEP_BUILD_APPS OR GNEP_BUILD_BENCH OR GNEP_BUILD_TESTS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3.2 REQUIRED)
  add_subdirectory(apps)
endif()
if(GNEP_BUILD_BENCH OR GNEP_BUILD_TESTS)
  add_subdirectory(tests/support)  # the counting allocator of both
endif()
if(GNEP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GNEP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GNEP_INSTALL)
  include(GnepInstall)
endif()
