# Static libraries the CLI and the tests build on; not installed (the package exports only the
# core library).
add_subdirectory(common)
add_subdirectory(render)
add_subdirectory(bench)
