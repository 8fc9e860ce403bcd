find_package(benchmark REQUIRED)
file(GLOB MESHDENOISE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${MESHDENOISE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE meshdenoise benchmark::benchmark)
  get_filename_component(MESHDENOISE_BENCH_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
  target_compile_definitions(${name} PRIVATE MESHDENOISE_DATA_DIR="${MESHDENOISE_BENCH_DATA}")
endforeach()

# Accuracy table of estimate() (docs/methods/estimate.md): estimate_accuracy DATA_DIR.
add_executable(estimate_accuracy ${CMAKE_CURRENT_SOURCE_DIR}/estimate_accuracy.cpp)
target_link_libraries(estimate_accuracy PRIVATE meshdenoise)
