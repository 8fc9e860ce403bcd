# libFuzzer targets for the mesh readers, one per format: fuzz_obj, fuzz_off, fuzz_ply, fuzz_stl.
# Needs clang (Debian: clang, libclang-rt-14-dev). Built from the I/O sources alone (compiled
# once), with AddressSanitizer and UndefinedBehaviorSanitizer. How to run: tests/fuzz/README.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MESHDENOISE_BUILD_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_library(meshdenoise_fuzz_io OBJECT
  ${PROJECT_SOURCE_DIR}/src/io.cpp ${PROJECT_SOURCE_DIR}/src/io_obj.cpp
  ${PROJECT_SOURCE_DIR}/src/io_off.cpp ${PROJECT_SOURCE_DIR}/src/io_ply.cpp
  ${PROJECT_SOURCE_DIR}/src/io_stl.cpp ${PROJECT_SOURCE_DIR}/src/mesh_data.cpp
  ${PROJECT_SOURCE_DIR}/src/mesh.cpp)
target_include_directories(meshdenoise_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(meshdenoise_fuzz_io PUBLIC Eigen3::Eigen)
target_compile_options(meshdenoise_fuzz_io PUBLIC -g -O1 -fno-omit-frame-pointer ${sanitizers}
  PRIVATE -fsanitize=fuzzer-no-link)
set(formats obj off ply stl)
foreach(i RANGE 3)
  list(GET formats ${i} fmt)
  add_executable(fuzz_${fmt} fuzz_io.cpp)
  target_link_libraries(fuzz_${fmt} PRIVATE meshdenoise_fuzz_io)
  target_compile_definitions(fuzz_${fmt} PRIVATE FUZZ_FORMAT=${i})
  target_compile_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer ${sanitizers})
endforeach()
