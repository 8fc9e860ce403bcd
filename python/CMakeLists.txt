# The `meshdenoise` Python package: the pybind11 extension `_meshdenoise` plus the pure-Python
# layer in python/meshdenoise/, assembled in ${build}/python/meshdenoise so that
# PYTHONPATH=${build}/python imports it from the build tree; `cmake --install` puts the same
# package under MESHDENOISE_PYTHON_INSTALL_DIR.
#
# Built against Debian's /usr/bin/python3 (not whatever python3 comes first on PATH) and Debian's
# pybind11 (pybind11-dev). MESHDENOISE_BUILD_PYTHON defaults to ON when both are found.

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the meshdenoise module")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(_found OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(_found ON)
endif()
option(MESHDENOISE_BUILD_PYTHON "Build the meshdenoise Python module (needs pybind11 and Python 3 dev)" ${_found})
if(NOT MESHDENOISE_BUILD_PYTHON)
  message(STATUS "meshdenoise: Python module off (Python3 dev found: ${Python3_FOUND}, pybind11 found: ${pybind11_FOUND})")
  return()
endif()
if(NOT _found)
  message(FATAL_ERROR "MESHDENOISE_BUILD_PYTHON is ON but Python3 (Interpreter, Development.Module) "
                      "or pybind11 was not found: apt-get install python3-dev pybind11-dev")
endif()
message(STATUS "meshdenoise: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# Relative to CMAKE_INSTALL_PREFIX unless absolute. The default is where Debian's python3 looks
# for a prefix's packages: /usr/local/lib/python3.11/dist-packages for the default prefix.
set(MESHDENOISE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the meshdenoise package (relative: under the prefix)")

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/meshdenoise)
pybind11_add_module(_meshdenoise MODULE src/module.cpp)
target_link_libraries(_meshdenoise PRIVATE meshdenoise)
target_compile_definitions(_meshdenoise PRIVATE MESHDENOISE_VERSION="${PROJECT_VERSION}")
target_compile_options(_meshdenoise PRIVATE -Wall -Wextra)
set_target_properties(_meshdenoise PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python files and the stub, copied next to the extension on every build.
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/meshdenoise/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/meshdenoise/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/meshdenoise/py.typed)
set(copied)
foreach(src ${python_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${package_dir}/${name}
                     DEPENDS ${src} COMMENT "meshdenoise Python: ${name}")
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(meshdenoise_python ALL DEPENDS ${copied} _meshdenoise)

# The stub generated from the module's parameter tables, in the build tree; the committed
# python/meshdenoise/__init__.pyi must equal it (python/tests/test_stubs.py;
# scripts/update-python-stub.sh rewrites it).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/__init__.pyi
                   COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
                           ${Python3_EXECUTABLE} -m meshdenoise._stubgen
                           --output ${CMAKE_CURRENT_BINARY_DIR}/generated/__init__.pyi
                   DEPENDS _meshdenoise ${copied}
                   COMMENT "meshdenoise Python: generating the type stub")
add_custom_target(meshdenoise_python_stub ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/generated/__init__.pyi)
add_dependencies(meshdenoise_python_stub meshdenoise_python)

install(TARGETS _meshdenoise LIBRARY DESTINATION ${MESHDENOISE_PYTHON_INSTALL_DIR}/meshdenoise)
install(FILES ${python_sources} DESTINATION ${MESHDENOISE_PYTHON_INSTALL_DIR}/meshdenoise)
