# lanemap::generator: tag interpretation, road building, the OSM reader and exporters.
add_library(lanemap_generator
  src/tags.cpp
  src/highway_defaults.cpp
  src/lanes.cpp
  src/paint_rules.cpp
  src/clip.cpp
  src/way_repeats.cpp
  src/network.cpp
  src/network_graph.cpp
  src/network_splits.cpp
  src/network_carriageways.cpp
  src/network_junctions.cpp
  src/network_forks.cpp
  src/network_clusters.cpp
  src/network_markings.cpp
  src/network_geometry.cpp
  src/transverse.cpp
  src/symbols.cpp
  src/through_lines.cpp
  src/polygon_union.cpp
  src/validate.cpp
  src/tiles_export.cpp
  src/lanelet2.cpp
  src/compare.cpp
  src/keep_edits.cpp
  src/vector_import.cpp
  src/road_handler.cpp
  src/generate.cpp
  src/export.cpp
  src/shared_nodes.cpp)
add_library(lanemap::generator ALIAS lanemap_generator)
target_include_directories(lanemap_generator PUBLIC include)
target_link_libraries(lanemap_generator
  PUBLIC lanemap::map
  PRIVATE Osmium::Osmium nlohmann_json::nlohmann_json PkgConfig::GEOS ZLIB::ZLIB)
lanemap_warnings(lanemap_generator)
