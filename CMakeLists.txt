cmake_minimum_required(VERSION 3.20)
project(meshdenoise VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MESHDENOISE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MESHDENOISE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MESHDENOISE_BUILD_APPS "Build the meshdenoise command-line tool" ON)
option(MESHDENOISE_BUILD_FUZZ
  "Build only the libFuzzer targets of the mesh readers (tests/fuzz; needs clang)" OFF)
# MESHDENOISE_BUILD_RENDER (tools/render/CMakeLists.txt): the OSMesa renderer, ON when OSMesa,
# libpng and FreeType are found. MESHDENOISE_BUILD_PYTHON (python/CMakeLists.txt): the Python
# module, ON when pybind11 and /usr/bin/python3's development files are found.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(MESHDENOISE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# CHOLMOD (SuiteSparse) for the factorisations: its ordering halves the vertex-update solves
# against Eigen's SimplicialLDLT on bunny (0.12 s vs 0.28 s for 30 solves).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

# The library. One source per public header.
file(GLOB MESHDENOISE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(meshdenoise ${MESHDENOISE_SOURCES})
add_library(meshdenoise::meshdenoise ALIAS meshdenoise)
target_include_directories(meshdenoise PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(meshdenoise PRIVATE ${CHOLMOD_INCLUDE_DIR})
# Installed, CHOLMOD is named for the linker's search path (-lcholmod), not by this machine's
# path to it, so that the package moves to a system that keeps it elsewhere.
target_link_libraries(meshdenoise PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL Threads::Threads OpenMP::OpenMP_CXX
          $<BUILD_INTERFACE:${CHOLMOD_LIBRARY}> $<INSTALL_INTERFACE:cholmod>)
# The public headers use C++20 (designated initialisers): consumers get it from the target.
target_compile_features(meshdenoise PUBLIC cxx_std_20)
target_compile_options(meshdenoise PRIVATE -Wall -Wextra)
# Eigen's own OpenMP kernels are too fine-grained here (per CG product); the library
# parallelises coarser loops itself.
target_compile_definitions(meshdenoise PRIVATE EIGEN_DONT_PARALLELIZE)
set_target_properties(meshdenoise PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The subtree solve must round as CHOLMOD's own kernels: no fused multiply-adds.
set_source_files_properties(src/ldl_solve.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# tools/: the shared CLI pieces, the renderer (MESHDENOISE_BUILD_RENDER) and the benchmark
# harness, as static libraries for the CLI and the tests.
if(MESHDENOISE_BUILD_APPS OR MESHDENOISE_BUILD_TESTS)
  add_subdirectory(tools)
endif()

if(MESHDENOISE_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(MESHDENOISE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MESHDENOISE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The Python package (MESHDENOISE_BUILD_PYTHON, on when pybind11 and Python 3 dev are found).
add_subdirectory(python)

include(cmake/install.cmake)
