# lanemap::map: the shared map library (model, projection, geometry, SpatiaLite store).
include(EmbedSql)
file(GLOB LANEMAP_SQL CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sql/*.sql")
lanemap_embed_sql("${CMAKE_CURRENT_BINARY_DIR}/migrations_sql.cpp" ${LANEMAP_SQL})

add_library(lanemap_map
  src/accuracy.cpp
  src/credit.cpp
  src/model.cpp
  src/projection.cpp
  src/geometry.cpp
  src/transverse_lines.cpp
  src/wkb.cpp
  src/layout_json.cpp
  src/store.cpp
  src/merge.cpp
  src/meta_values.cpp
  src/layer_styles.cpp
  src/geopackage.cpp
  src/atomic_file.cpp
  src/output_guard.cpp
  src/temp_registry.cpp
  src/tiles.cpp
  src/gdal_api.cpp
  src/spatialite_api.cpp
  src/lazy_library.cpp
  src/rtree_bulk.cpp
  src/empty_map_template.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/migrations_sql.cpp")
add_library(lanemap::map ALIAS lanemap_map)
target_include_directories(lanemap_map
  PUBLIC include
  PRIVATE src)
target_link_libraries(lanemap_map
  PUBLIC ${GeographicLib_LIBRARIES}
  PRIVATE PkgConfig::SQLITE3 nlohmann_json::nlohmann_json ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_include_directories(lanemap_map PRIVATE ${Protozero_INCLUDE_DIR})
target_include_directories(lanemap_map PUBLIC ${GeographicLib_INCLUDE_DIRS})
# GDAL's headers only: the library is opened on first use (src/gdal_api.cpp), not linked.
target_include_directories(lanemap_map PUBLIC $<TARGET_PROPERTY:GDAL::GDAL,INTERFACE_INCLUDE_DIRECTORIES>)
# SpatiaLite's headers only, likewise (src/spatialite_api.cpp): its load (PROJ, GEOS, curl, ...) is
# 30 ms that every command paid at start; now the first map opened pays it (generate: beside the read).
target_include_directories(lanemap_map PRIVATE $<TARGET_PROPERTY:PkgConfig::SPATIALITE,INTERFACE_INCLUDE_DIRECTORIES>)
set_source_files_properties(src/spatialite_api.cpp PROPERTIES COMPILE_DEFINITIONS
  "LANEMAP_SPATIALITE_SONAME=\"${LANEMAP_SPATIALITE_SONAME}\";LANEMAP_SPATIALITE_PACKAGE=\"${LANEMAP_SPATIALITE_PACKAGE}\"")
set_source_files_properties(src/gdal_api.cpp PROPERTIES COMPILE_DEFINITIONS
  "LANEMAP_GDAL_SONAME=\"${LANEMAP_GDAL_SONAME}\";LANEMAP_GDAL_PACKAGE=\"${LANEMAP_GDAL_PACKAGE}\"")
target_compile_definitions(lanemap_map PRIVATE LANEMAP_VERSION="${PROJECT_VERSION}")
lanemap_warnings(lanemap_map)

# The empty map made once at build time and carried by the programs that link lanemap::map_template
# (src/empty_map_template.hpp): the tool builds it from scratch with this library and writes it,
# deflated, as a source file; it is made again whenever the library (its migrations) changes.
add_executable(lanemap_make_empty_map tools/make_empty_map.cpp)
target_link_libraries(lanemap_make_empty_map PRIVATE lanemap_map ZLIB::ZLIB)
lanemap_warnings(lanemap_make_empty_map)
add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/empty_map_template.cpp"
  COMMAND lanemap_make_empty_map "${CMAKE_CURRENT_BINARY_DIR}/empty_map_template.cpp"
  DEPENDS lanemap_make_empty_map
  COMMENT "Making the empty map template"
  VERBATIM)
add_library(lanemap_map_template OBJECT "${CMAKE_CURRENT_BINARY_DIR}/empty_map_template.cpp")
target_include_directories(lanemap_map_template PRIVATE src)
add_library(lanemap::map_template ALIAS lanemap_map_template)
