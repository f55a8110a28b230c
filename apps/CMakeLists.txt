# Apps. gnep_io (apps/common) holds what they share: scenario files and the Gambit export.
add_subdirectory(common)
add_subdirectory(solve)
# The LCM daemon lives in its own folder and needs liblcm-dev.
if(GNEP_BUILD_LCM)
  add_subdirectory(lcmd)
endif()
# The closed-loop simulator (gnep-sim) and its library live in apps/sim.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
