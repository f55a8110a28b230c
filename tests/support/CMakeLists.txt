# The counting global allocator of the allocation-free tests and benchmarks (an OBJECT library:
# its operator new replacement must be linked into each executable, not picked from an archive).
add_library(gnep_counting_allocator OBJECT counting_allocator.cpp)
target_include_directories(gnep_counting_allocator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gnep_counting_allocator PRIVATE gnep_internal_options)
