# libFuzzer targets (clang only; configured by scripts/fuzz.sh with -DLANEMAP_FUZZ=ON): the readers
# of everything lanemap takes from outside. Each target's regression inputs are in regressions/NAME.
foreach(target fuzz_tags fuzz_blob fuzz_tile fuzz_log fuzz_osm fuzz_lanelet2)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_tags PRIVATE lanemap::generator)
target_link_libraries(fuzz_blob PRIVATE lanemap::map)
target_include_directories(fuzz_blob PRIVATE ${PROJECT_SOURCE_DIR}/schema/src) # the blob parser is the store's own
target_link_libraries(fuzz_tile PRIVATE lanemap::map)
target_link_libraries(fuzz_log PRIVATE lanemap::localizer_tools)
target_link_libraries(fuzz_osm PRIVATE lanemap::generator Osmium::Osmium)
target_link_libraries(fuzz_lanelet2 PRIVATE lanemap::generator Osmium::Osmium)
# The road handler and the Lanelet2 reader are the generator's own (private headers).
target_include_directories(fuzz_osm PRIVATE ${PROJECT_SOURCE_DIR}/generator/src)
target_include_directories(fuzz_lanelet2 PRIVATE ${PROJECT_SOURCE_DIR}/generator/src)
