# Benchmark programs (the scripts in bench/ run them).
add_executable(bench_tiles tiles_bench.cpp)
target_link_libraries(bench_tiles PRIVATE lanemap::map)
set_target_properties(bench_tiles PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
lanemap_warnings(bench_tiles)

add_executable(bench_detect detect_bench.cpp)
target_link_libraries(bench_detect PRIVATE lanemap::localizer_tools OpenCVParts::OpenCVParts)
set_target_properties(bench_detect PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
lanemap_warnings(bench_detect)

add_executable(bench_localize localize_bench.cpp)
target_link_libraries(bench_localize PRIVATE lanemap::localizer)
set_target_properties(bench_localize PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
lanemap_warnings(bench_localize)

if(TARGET lanemap_editor_view)
  add_executable(bench_editor editor_bench.cpp)
  target_link_libraries(bench_editor PRIVATE lanemap_editor_view)
  set_target_properties(bench_editor PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
  lanemap_warnings(bench_editor)
endif()

# bench/scale's input: an extract N times over (offset ids, shifted coordinates).
add_executable(bench_osm_repeat osm_repeat.cpp)
target_link_libraries(bench_osm_repeat PRIVATE Osmium::Osmium ZLIB::ZLIB Threads::Threads)
set_target_properties(bench_osm_repeat PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
lanemap_warnings(bench_osm_repeat)
