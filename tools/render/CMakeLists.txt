# The camera spec (view.h) never needs OpenGL: the harness parses manifests' views without the
# renderer.
add_library(meshdenoise_view STATIC src/view.cpp)
target_include_directories(meshdenoise_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(meshdenoise_view PUBLIC meshdenoise_toolkit)
target_compile_options(meshdenoise_view PRIVATE -Wall -Wextra)

# The renderer: offscreen OpenGL (OSMesa exports the GL entry points itself, so libGL's GLX
# dispatch is not linked), PNG output and FreeType labels. On by default when all three exist.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET GLOBAL osmesa)
  pkg_check_modules(LIBPNG QUIET IMPORTED_TARGET GLOBAL libpng)
endif()
find_package(Freetype QUIET)
set(missing "")
if(NOT OSMESA_FOUND)
  list(APPEND missing "OSMesa (pkg-config osmesa; Debian libosmesa6-dev)")
endif()
if(NOT LIBPNG_FOUND)
  list(APPEND missing "libpng (pkg-config libpng; Debian libpng-dev)")
endif()
if(NOT FREETYPE_FOUND)
  list(APPEND missing "FreeType (Debian libfreetype-dev)")
endif()
if(missing)
  set(render_default OFF)
else()
  set(render_default ON)
endif()
option(MESHDENOISE_BUILD_RENDER
  "Build the OSMesa renderer (meshdenoise render, comparison sheets of meshdenoise bench)"
  ${render_default})
if(MESHDENOISE_BUILD_RENDER AND missing)
  list(JOIN missing ", " missing)
  message(FATAL_ERROR "MESHDENOISE_BUILD_RENDER=ON, but the renderer's dependencies are missing: "
    "${missing}. Install them (scripts/install-deps.sh) or configure with "
    "-DMESHDENOISE_BUILD_RENDER=OFF.")
endif()
message(STATUS "meshdenoise renderer: ${MESHDENOISE_BUILD_RENDER}")

if(MESHDENOISE_BUILD_RENDER)
  add_library(meshdenoise_render STATIC src/render_gl.cpp src/render_image.cpp)
  # OSMesa is opened at the first render (render_gl.cpp), not linked: only its headers here, and
  # the path and soname of the library found, for dlopen.
  find_library(MESHDENOISE_OSMESA_LIBRARY NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS})
  get_filename_component(osmesa_real "${MESHDENOISE_OSMESA_LIBRARY}" REALPATH)
  get_filename_component(osmesa_name "${osmesa_real}" NAME)
  string(REGEX REPLACE "^(lib[^.]+\\.so\\.[0-9]+).*$" "\\1" osmesa_soname "${osmesa_name}")
  target_compile_definitions(meshdenoise_render PRIVATE
    MESHDENOISE_OSMESA_PATH="${osmesa_real}" MESHDENOISE_OSMESA_SONAME="${osmesa_soname}")
  target_include_directories(meshdenoise_render PRIVATE ${OSMESA_INCLUDE_DIRS})
  target_link_libraries(meshdenoise_render PUBLIC meshdenoise_view meshdenoise
    PRIVATE PkgConfig::LIBPNG Freetype::Freetype ${CMAKE_DL_LIBS})
  target_compile_options(meshdenoise_render PRIVATE -Wall -Wextra)
endif()
