# The benchmarks, beside the product: kbc bench's measurement (src/bench*.cpp; `kbc bench` is the command
# over it, tools/kbc/cmd_bench.cpp) and the allocation counter the real-time tests count with.

# The allocation hook (replaced operator new and malloc, alloc_counter.hpp): an object library, so that a
# program that links it always gets the replacement, whatever it references. The kbc executable and the test
# binary link it; run_bench counts with it.
add_library(kbc_alloc_counter OBJECT alloc_counter/alloc_counter.cpp)
target_include_directories(kbc_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/alloc_counter)
target_include_directories(kbc_alloc_counter PRIVATE ${PROJECT_SOURCE_DIR}/engine/src/sim)  # address_sanitizer.hpp
target_link_libraries(kbc_alloc_counter PRIVATE kbc_warnings)

# kbc bench's measurement: run by the CLI and by the count tests (tests/unit/test_counts*.cpp).
add_library(kbc_bench STATIC src/bench.cpp src/bench_measure.cpp src/bench_stats.cpp src/bench_replicated.cpp
  src/bench_irrelevant.cpp src/bench_report.cpp src/bench_hand.cpp src/bench_realtime.cpp)
target_include_directories(kbc_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/alloc_counter)
target_link_libraries(kbc_bench PUBLIC kbc_sim PRIVATE kbc_warnings)
