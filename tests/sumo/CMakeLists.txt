# The SUMO co-simulation (tools/sumo/, docs/sumo.md): a short seeded run, 5 seeds per junction
# type, gnep-lcmd over udpm and SUMO's own ego as the baseline. Its venv (SUMO 1.28.0, lcm 1.5.3
# from PyPI) is made once in the source tree's build/sumo-venv by scripts/sumo-venv.sh.
add_test(NAME "sumo: co-simulation, 5 seeds per junction type"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_sumo_cosim.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cosim 5)
set_tests_properties("sumo: co-simulation, 5 seeds per junction type" PROPERTIES
                     LABELS "sumo;lcm;udpm" SKIP_RETURN_CODE 77 TIMEOUT 600)
