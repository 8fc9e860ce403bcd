# The benchmark harness: manifests, runs, aggregates, reports; comparison sheets with the renderer.
set(sources src/manifest.cpp src/run.cpp src/aggregate.cpp src/report.cpp src/tolerances.cpp
  src/peers.cpp src/peer_cgal.cpp src/peer_process.cpp)
if(TARGET meshdenoise_render)
  list(APPEND sources src/sheets.cpp)
else()
  list(APPEND sources src/no_sheets.cpp)
endif()
add_library(meshdenoise_bench STATIC ${sources})
target_include_directories(meshdenoise_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(meshdenoise_bench PUBLIC meshdenoise meshdenoise_toolkit meshdenoise_view
  PRIVATE Threads::Threads OpenMP::OpenMP_CXX)
if(TARGET meshdenoise_render)
  target_link_libraries(meshdenoise_bench PRIVATE meshdenoise_render)
endif()
target_compile_options(meshdenoise_bench PRIVATE -Wall -Wextra)
# The peers (meshdenoise_bench/peers.h): CGAL in-process (smooth_shape needs CGAL's Eigen
# support), the Python driver from the source tree unless $MESHDENOISE_PEERS_DIR says otherwise.
target_link_libraries(meshdenoise_bench PRIVATE CGAL::CGAL)
target_compile_definitions(meshdenoise_bench PRIVATE CGAL_EIGEN3_ENABLED
  MESHDENOISE_BENCH_PEERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/peers")
