# Synthetic coupled-robot sessions for tests and benchmarks (no gtest dependency).
add_library(kinecal_synthetic STATIC synthetic_session.cc)
target_include_directories(kinecal_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinecal_synthetic PUBLIC kinecal::core PRIVATE kinecal_warnings)

# Counting global operator new / delete for memory-growth tests and benchmarks (heap_counter.h).
add_library(kinecal_heap_counter STATIC heap_counter.cc)
target_include_directories(kinecal_heap_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinecal_heap_counter PRIVATE kinecal_warnings)
