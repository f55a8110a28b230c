# gnep._gnep: the Python extension (nanobind), over the library (gnep::gnep), the apps' scenario
# files (gnep_io) and the closed-loop simulator (gnep_sim). Built by `pip install .` (pyproject.toml).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_gnep NB_STATIC
  src/module.cpp
  src/convert.cpp
  src/model.cpp
  src/solver.cpp
  src/planner.cpp
  src/sim.cpp
)
target_link_libraries(_gnep PRIVATE gnep::gnep gnep_io gnep_sim)
install(TARGETS _gnep LIBRARY DESTINATION gnep COMPONENT python)

# The type stubs, made from the built module by nanobind's stubgen and shipped in the package.
nanobind_add_stub(_gnep_stub MODULE _gnep OUTPUT _gnep.pyi PYTHON_PATH $<TARGET_FILE_DIR:_gnep> DEPENDS _gnep)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_gnep.pyi DESTINATION gnep COMPONENT python)
