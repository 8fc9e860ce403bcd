# The meshdenoise command-line tool: one file per subcommand on top of the tools libraries.
find_package(CLI11 REQUIRED)
file(GLOB MESHDENOISE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(meshdenoise_cli ${MESHDENOISE_APP_SOURCES})
# build/meshdenoise, where the scripts and docs expect it.
set_target_properties(meshdenoise_cli PROPERTIES OUTPUT_NAME meshdenoise
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(meshdenoise_cli PRIVATE meshdenoise meshdenoise_toolkit meshdenoise_bench
  CLI11::CLI11)
if(TARGET meshdenoise_render)
  target_link_libraries(meshdenoise_cli PRIVATE meshdenoise_render)
  target_compile_definitions(meshdenoise_cli PRIVATE MESHDENOISE_HAVE_RENDER)
endif()
target_compile_options(meshdenoise_cli PRIVATE -Wall -Wextra)
