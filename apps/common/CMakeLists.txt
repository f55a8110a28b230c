# Shared pieces of the apps: the strict JSON reader, scenario files and the Gambit export. Not part of the core
# library, which depends on Eigen and FCL only.
add_library(gnep_io STATIC json_reader.cpp scenario_json.cpp nfg.cpp)
add_library(gnep::io ALIAS gnep_io)
target_include_directories(gnep_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_io PUBLIC gnep::gnep nlohmann_json::nlohmann_json PRIVATE gnep_cli gnep_internal_options)

# The one statistics helper (percentile definition, run summaries) of the apps and benchmarks.
add_library(gnep_stats STATIC statistics.cpp)
add_library(gnep::stats ALIAS gnep_stats)
target_include_directories(gnep_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_stats PRIVATE gnep_internal_options)
target_compile_features(gnep_stats PUBLIC cxx_std_17)

# The command-line convention of every app (docs/cli.md): exit codes, parsing, validators, files.
add_library(gnep_cli STATIC cli.cpp)
add_library(gnep::cli ALIAS gnep_cli)
target_include_directories(gnep_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_cli PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE gnep_internal_options)
target_compile_features(gnep_cli PUBLIC cxx_std_17)
