find_package(GTest REQUIRED)
include(GoogleTest)
# Tests that read ../shared/data skip themselves when it is absent.
get_filename_component(MESHDENOISE_DEFAULT_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
set(MESHDENOISE_DATA_DIR ${MESHDENOISE_DEFAULT_DATA} CACHE PATH "Shared benchmark data folder")

# Libraries beyond the core that a test links (the harness tests call it directly).
set(MESHDENOISE_TEST_LIBS_test_bench_manifest meshdenoise_bench)
set(MESHDENOISE_TEST_LIBS_test_progress_line meshdenoise_toolkit)
set(MESHDENOISE_TEST_LIBS_test_huge_page_malloc meshdenoise_toolkit)
set(MESHDENOISE_TEST_LIBS_test_bench_peers meshdenoise_bench)
set(MESHDENOISE_TEST_LIBS_test_threads OpenMP::OpenMP_CXX)  # omp_set_num_threads
set(MESHDENOISE_TEST_LIBS_test_thread_budget OpenMP::OpenMP_CXX)  # a parallel region
set(MESHDENOISE_TEST_LIBS_test_reorder OpenMP::OpenMP_CXX)  # omp_set_num_threads
set(MESHDENOISE_TEST_LIBS_test_metrics OpenMP::OpenMP_CXX)  # omp_set_num_threads
set(MESHDENOISE_TEST_LIBS_test_spd_solver OpenMP::OpenMP_CXX ${CHOLMOD_LIBRARY})  # private SpdSolver

# One executable per test file: test_foo.cpp -> test_foo.
file(GLOB MESHDENOISE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MESHDENOISE_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE meshdenoise ${MESHDENOISE_TEST_LIBS_${name}}
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MESHDENOISE_DATA_DIR="${MESHDENOISE_DATA_DIR}"
    MESHDENOISE_CLI_PATH="$<$<TARGET_EXISTS:meshdenoise_cli>:$<TARGET_FILE:meshdenoise_cli>>"
    MESHDENOISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The render tests skip, and the bench tests expect no sheets, without the renderer.
  if(TARGET meshdenoise_render)
    target_compile_definitions(${name} PRIVATE MESHDENOISE_HAVE_RENDER)
  endif()
  if(TARGET meshdenoise_cli)
    add_dependencies(${name} meshdenoise_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

target_include_directories(test_spd_solver PRIVATE ${CHOLMOD_INCLUDE_DIR})

# The process test_huge_page_malloc restarts and inspects.
add_executable(huge_page_probe ${CMAKE_CURRENT_SOURCE_DIR}/huge_page_probe.cpp)
target_link_libraries(huge_page_probe PRIVATE meshdenoise_toolkit)
add_dependencies(test_huge_page_malloc huge_page_probe)
target_compile_definitions(test_huge_page_malloc PRIVATE
  MESHDENOISE_PROBE_PATH="$<TARGET_FILE:huge_page_probe>")

# find_package(meshdenoise) + meshdenoise::meshdenoise from an installed tree.
add_test(NAME InstallAndConsume
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(InstallAndConsume PROPERTIES TIMEOUT 600)
