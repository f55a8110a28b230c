# Shared pieces of the apps: scenario files (JSON) and the Gambit export. Not part of the core
# library, which depends on Eigen and FCL only.
add_library(gnep_io STATIC scenario_json.cpp nfg.cpp)
add_library(gnep::io ALIAS gnep_io)
target_include_directories(gnep_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_io PUBLIC gnep::gnep nlohmann_json::nlohmann_json PRIVATE gnep_internal_options)
