find_package(benchmark REQUIRED)
file(GLOB MESHDENOISE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${MESHDENOISE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE meshdenoise meshdenoise_toolkit benchmark::benchmark)
  get_filename_component(MESHDENOISE_BENCH_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
  target_compile_definitions(${name} PRIVATE MESHDENOISE_DATA_DIR="${MESHDENOISE_BENCH_DATA}")
endforeach()

# Accuracy table of estimate() (docs/methods/estimate.md): estimate_accuracy DATA_DIR.
add_executable(estimate_accuracy ${CMAKE_CURRENT_SOURCE_DIR}/estimate_accuracy.cpp)
target_link_libraries(estimate_accuracy PRIVATE meshdenoise)

# Training corpus of the auto preset (docs/methods/auto.md; scripts/fit-auto.sh runs it).
add_executable(auto_corpus ${CMAKE_CURRENT_SOURCE_DIR}/auto_corpus.cpp)
target_link_libraries(auto_corpus PRIVATE meshdenoise)

# Held-out evaluation of the auto preset (docs/results/auto; scripts/auto-results.sh runs it).
add_executable(auto_eval ${CMAKE_CURRENT_SOURCE_DIR}/auto_eval.cpp)
target_link_libraries(auto_eval PRIVATE meshdenoise)

# Experiments behind the auto preset's selection stage (docs/methods/auto.md).
add_executable(auto_select ${CMAKE_CURRENT_SOURCE_DIR}/auto_select.cpp)
target_link_libraries(auto_select PRIVATE meshdenoise)

# Time, phases, MSAE and result digests of chosen methods on the shared pairs
# (docs/results/performance.md): method_timing [--pairs ...] [--methods ...] [--repeat N].
add_executable(method_timing ${CMAKE_CURRENT_SOURCE_DIR}/method_timing.cpp)
target_link_libraries(method_timing PRIVATE meshdenoise)
get_filename_component(MESHDENOISE_TIMING_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(method_timing PRIVATE MESHDENOISE_DATA_DIR="${MESHDENOISE_TIMING_DATA}")

# The thread guard's signal beside a run, and the cost of one read (src/thread_budget.h):
# contention_signal MESH [--preset P] [--window-ms W] [--guard].
add_executable(contention_signal ${CMAKE_CURRENT_SOURCE_DIR}/contention_signal.cpp)
target_link_libraries(contention_signal PRIVATE meshdenoise)
