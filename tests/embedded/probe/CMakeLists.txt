# The stack probe and the footprint report, built against an installed gnep (the embedded profile in tests/embedded/run.sh).
cmake_minimum_required(VERSION 3.22)
project(gnep_stack_probe LANGUAGES CXX)
find_package(gnep 0.1 CONFIG REQUIRED)
add_executable(stack_probe stack_probe.cpp)
target_link_libraries(stack_probe PRIVATE gnep::gnep)
add_executable(footprint footprint.cpp)
target_link_libraries(footprint PRIVATE gnep::gnep)
