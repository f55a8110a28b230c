# gnep-lcmd (the LCM planning daemon), gnep-sim-car, and the LCM message types they speak.
# Debian's LCM 1.3.1 ships no CMake package: lcm-gen and liblcm are found by hand.
find_program(GNEP_LCM_GEN lcm-gen REQUIRED)
find_library(GNEP_LCM_LIBRARY lcm REQUIRED)
find_path(GNEP_LCM_INCLUDE_DIR lcm/lcm.h REQUIRED)

set(GNEP_LCM_TYPE_NAMES object_t object_list_t trajectory_point_t trajectory_t planner_status_t)
set(gnep_lcm_type_files "")
foreach(t IN LISTS GNEP_LCM_TYPE_NAMES)
  list(APPEND gnep_lcm_type_files "${PROJECT_SOURCE_DIR}/lcmtypes/${t}.lcm")
endforeach()

# --- C++ and Python types (generated into the build tree at build time) ---
set(gnep_lcm_out "${PROJECT_BINARY_DIR}/lcmtypes")
set(gnep_lcm_cpp_headers "")
set(gnep_lcm_py_files "${gnep_lcm_out}/python/gnep_lcm/__init__.py")
foreach(t IN LISTS GNEP_LCM_TYPE_NAMES)
  list(APPEND gnep_lcm_cpp_headers "${gnep_lcm_out}/cpp/gnep_lcm/${t}.hpp")
  list(APPEND gnep_lcm_py_files "${gnep_lcm_out}/python/gnep_lcm/${t}.py")
endforeach()
add_custom_command(
  OUTPUT ${gnep_lcm_cpp_headers} ${gnep_lcm_py_files}
  COMMAND ${CMAKE_COMMAND} -E rm -rf "${gnep_lcm_out}/cpp" "${gnep_lcm_out}/python"
  COMMAND ${GNEP_LCM_GEN} --cpp --cpp-hpath "${gnep_lcm_out}/cpp" ${gnep_lcm_type_files}
  COMMAND ${GNEP_LCM_GEN} --python --ppath "${gnep_lcm_out}/python" ${gnep_lcm_type_files}
  DEPENDS ${gnep_lcm_type_files}
  COMMENT "lcm-gen: C++ and Python types of package gnep_lcm"
  VERBATIM)
add_custom_target(gnep_lcm_types_gen DEPENDS ${gnep_lcm_cpp_headers} ${gnep_lcm_py_files})

add_library(gnep_lcm_types INTERFACE)
add_dependencies(gnep_lcm_types gnep_lcm_types_gen)
# SYSTEM: the generated code is not ours to keep warning-free (old-style casts, shadowing).
target_include_directories(gnep_lcm_types SYSTEM INTERFACE "${gnep_lcm_out}/cpp" "${GNEP_LCM_INCLUDE_DIR}")
target_link_libraries(gnep_lcm_types INTERFACE "${GNEP_LCM_LIBRARY}")
set(GNEP_LCM_PYTHON_DIR "${gnep_lcm_out}/python" CACHE INTERNAL "Generated Python gnep_lcm types")

# --- Java types: a jar so that lcm-spy decodes the channels (optional: needs a JDK and lcm.jar) ---
find_file(GNEP_LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java NO_DEFAULT_PATH)
find_package(Java COMPONENTS Development QUIET)
option(GNEP_LCM_JAVA "Build gnep_lcmtypes.jar for lcm-spy (needs a JDK and liblcm-java)" ON)
if(GNEP_LCM_JAVA AND Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND GNEP_LCM_JAR)
  set(gnep_lcm_jar "${gnep_lcm_out}/gnep_lcmtypes.jar")
  add_custom_command(
    OUTPUT "${gnep_lcm_jar}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${gnep_lcm_out}/java" "${gnep_lcm_out}/java-classes"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${gnep_lcm_out}/java-classes"
    COMMAND ${GNEP_LCM_GEN} --java --jpath "${gnep_lcm_out}/java" ${gnep_lcm_type_files}
    COMMAND ${CMAKE_COMMAND} -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCLASSPATH=${GNEP_LCM_JAR}
            -DSRC=${gnep_lcm_out}/java -DOUT=${gnep_lcm_out}/java-classes
            -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_java_types.cmake"
    COMMAND ${Java_JAR_EXECUTABLE} cf "${gnep_lcm_jar}" -C "${gnep_lcm_out}/java-classes" .
    DEPENDS ${gnep_lcm_type_files} "${CMAKE_CURRENT_SOURCE_DIR}/compile_java_types.cmake"
    COMMENT "lcm-gen + javac: gnep_lcmtypes.jar (for lcm-spy)"
    VERBATIM)
  add_custom_target(gnep_lcm_types_jar ALL DEPENDS "${gnep_lcm_jar}")
  set(GNEP_LCM_TYPES_JAR "${gnep_lcm_jar}" CACHE INTERNAL "Jar of the gnep_lcm Java types")
else()
  message(STATUS "gnep: gnep_lcmtypes.jar not built (needs GNEP_LCM_JAVA, javac, jar and lcm.jar)")
  set(GNEP_LCM_TYPES_JAR "" CACHE INTERNAL "Jar of the gnep_lcm Java types")
endif()

# --- The daemon's and the car's code, as a library that the tests link too ---
add_library(gnep_lcmd_core STATIC
  lcm_constants.cpp
  inbound.cpp
  input_gate.cpp
  fallback.cpp
  planner.cpp
  outbound.cpp
  config.cpp
  daemon.cpp
)
target_include_directories(gnep_lcmd_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(gnep_lcmd_core
  PUBLIC gnep::gnep gnep::cli gnep::io gnep_lcm_types Threads::Threads
  PRIVATE gnep_stats gnep_internal_options)
add_executable(gnep-lcmd lcmd_main.cpp)
target_link_libraries(gnep-lcmd PRIVATE gnep_lcmd_core gnep_internal_options)
# gnep-sim-car: gnep-sim's scenarios, human drivers and footprint check (gnep_sim) over LCM.
add_executable(gnep-sim-car sim_car_main.cpp sim_car.cpp)
target_link_libraries(gnep-sim-car PRIVATE gnep_lcmd_core gnep_sim gnep_stats gnep_internal_options)
if(GNEP_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS gnep-lcmd gnep-sim-car RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
