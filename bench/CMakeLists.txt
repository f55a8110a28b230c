# Benchmarks: gnep-bench (Table I, and --cycle: the planning cycle), gnep-microbench (the parts
# that set the speed) and gnep-deadline-bench (how late a call returns after its deadline).
add_executable(gnep-bench gnep_bench.cpp cycle.cpp under_load.cpp scaling.cpp)
add_executable(gnep-microbench microbench.cpp)
add_executable(gnep-deadline-bench deadline_bench.cpp)
foreach(t gnep-bench gnep-microbench gnep-deadline-bench)
  target_link_libraries(${t} PRIVATE gnep::gnep gnep_counting_allocator gnep::cli gnep::stats gnep_internal_options)
  target_compile_definitions(${t} PRIVATE GNEP_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
endforeach()
# gnep-bench --cycle replays gnep-sim's recordings through the library planner (gnep_sim builds its spec).
target_link_libraries(gnep-bench PRIVATE gnep_sim)
target_compile_definitions(gnep-bench PRIVATE GNEP_BENCH_DATA="${PROJECT_SOURCE_DIR}/bench/data")
