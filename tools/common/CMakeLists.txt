# What the CLI, the harness and the renderer share: UsageError, JSON writer, fmt, timing, the
# huge-page restart.
add_library(meshdenoise_toolkit STATIC src/common.cpp src/huge_page_malloc.cpp src/json.cpp
  src/method_json.cpp src/progress_line.cpp)
target_include_directories(meshdenoise_toolkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(meshdenoise_toolkit PUBLIC meshdenoise)
target_compile_options(meshdenoise_toolkit PRIVATE -Wall -Wextra)
target_compile_definitions(meshdenoise_toolkit PRIVATE
  MESHDENOISE_VERSION_STRING="${PROJECT_VERSION}")
