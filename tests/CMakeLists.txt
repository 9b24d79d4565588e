# Unit tests (GoogleTest), data-driven tests over ../shared/data (skipped when absent) and CLI tests.
find_package(GTest REQUIRED)
find_package(yaml-cpp REQUIRED)
include(GoogleTest)

# Where the shared data lives: ../shared/data beside the checkout, or LANEMAP_DATA.
set(LANEMAP_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for tests")

function(lanemap_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lanemap::generator lanemap::map GTest::gtest GTest::gtest_main PkgConfig::SQLITE3)
  target_compile_definitions(${name} PRIVATE
    LANEMAP_DATA_DIR="${LANEMAP_DATA_DIR}"
    LANEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  lanemap_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

lanemap_unit_test(test_tags unit/test_tags.cpp)
lanemap_unit_test(test_lanes unit/test_lanes.cpp)
lanemap_unit_test(test_paint_rules unit/test_paint_rules.cpp)
lanemap_unit_test(test_geometry unit/test_geometry.cpp)
lanemap_unit_test(test_store unit/test_store.cpp)
lanemap_unit_test(test_merge unit/test_merge.cpp)
lanemap_unit_test(test_empty_map unit/test_empty_map.cpp)
# The template lanemap carries, and the private header that registers it.
target_link_libraries(test_empty_map PRIVATE lanemap::map_template ZLIB::ZLIB)
target_include_directories(test_empty_map PRIVATE ${PROJECT_SOURCE_DIR}/schema/src)
lanemap_unit_test(test_rtree_bulk unit/test_rtree_bulk.cpp)
lanemap_unit_test(test_layout_json unit/test_layout_json.cpp)
target_link_libraries(test_layout_json PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(test_rtree_bulk PRIVATE ${PROJECT_SOURCE_DIR}/schema/src)
lanemap_unit_test(test_network unit/test_network.cpp)
lanemap_unit_test(test_transverse unit/test_transverse.cpp)
lanemap_unit_test(test_symbols unit/test_symbols.cpp)
lanemap_unit_test(test_way_repeats unit/test_way_repeats.cpp)
lanemap_unit_test(test_validate unit/test_validate.cpp)
lanemap_unit_test(test_tiles unit/test_tiles.cpp)
lanemap_unit_test(test_calibration unit/test_calibration.cpp)
target_link_libraries(test_calibration PRIVATE lanemap::localizer_tools)
lanemap_unit_test(test_ridge unit/test_ridge.cpp)
target_link_libraries(test_ridge PRIVATE lanemap::localizer)
# The per-pixel math is private to the localizer; its unit tests read it directly.
target_include_directories(test_ridge PRIVATE ${PROJECT_SOURCE_DIR}/localizer/src)
lanemap_unit_test(test_ground unit/test_ground.cpp)
target_link_libraries(test_ground PRIVATE lanemap::localizer_tools)
target_include_directories(test_ground PRIVATE ${PROJECT_SOURCE_DIR}/localizer/src)
lanemap_unit_test(test_device_parity unit/test_device_parity.cpp)
target_link_libraries(test_device_parity PRIVATE lanemap::localizer)
lanemap_unit_test(test_icp unit/test_icp.cpp)
target_link_libraries(test_icp PRIVATE lanemap::localizer)
lanemap_unit_test(test_pose_bias unit/test_pose_bias.cpp)
target_link_libraries(test_pose_bias PRIVATE lanemap::localizer)
lanemap_unit_test(test_gnss unit/test_gnss.cpp)
target_link_libraries(test_gnss PRIVATE lanemap::localizer_tools)
lanemap_unit_test(test_sim unit/test_sim.cpp)
target_link_libraries(test_sim PRIVATE lanemap::localizer_tools)
# The simulator's scene is private to the tools library; its unit tests read it directly.
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/localizer/tools/src)
lanemap_unit_test(test_faults unit/test_faults.cpp)
target_link_libraries(test_faults PRIVATE lanemap::localizer_tools)
lanemap_unit_test(test_ros_messages unit/test_ros_messages.cpp)
target_link_libraries(test_ros_messages PRIVATE lanemap::localizer_tools)
lanemap_unit_test(test_osm2lanes unit/test_osm2lanes.cpp)
target_link_libraries(test_osm2lanes PRIVATE yaml-cpp)
lanemap_unit_test(test_osm2streets unit/test_osm2streets.cpp)
target_link_libraries(test_osm2streets PRIVATE PkgConfig::GEOS nlohmann_json::nlohmann_json)

# CLI tests: shell scripts run against the built binary, real files, real SpatiaLite.
function(lanemap_cli_test name script)
  add_test(NAME cli.${name}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}" $<TARGET_FILE:lanemap> "${LANEMAP_DATA_DIR}" "${PROJECT_SOURCE_DIR}" ${ARGN})
  # Exit code 77 means "skipped: data missing".
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endfunction()

lanemap_cli_test(usage usage.sh)
lanemap_cli_test(lanes_golden lanes_golden.sh)
lanemap_cli_test(sample_town extract.sh samples/town.osm)
lanemap_cli_test(liechtenstein extract.sh osm/liechtenstein-2022-07.osm.pbf)
lanemap_cli_test(monaco extract.sh osm/monaco-2016.osm.pbf)
lanemap_cli_test(baltimore extract.sh osm/baltimore.osm.pbf)
lanemap_cli_test(bad_input bad_input.sh)
lanemap_cli_test(export export.sh)
lanemap_cli_test(transverse transverse.sh)
lanemap_cli_test(forks forks.sh)
lanemap_cli_test(paint paint.sh)
lanemap_cli_test(symbols symbols.sh)
lanemap_cli_test(index index.sh)
# Regions: Liechtenstein in four regions (deploy/regions.sh, lanemap merge) equals the map of one run.
lanemap_cli_test(regions regions.sh)
# deploy/: the Dockerfile, the Kubernetes Indexed Job and the Slurm array parse and call the region step.
lanemap_cli_test(deploy deploy.sh)
# The map as a GeoPackage, read by every command as the SpatiaLite map is.
lanemap_cli_test(geopackage geopackage.sh)
# A ROS 1 bag written from the KITTI drive by python3-rosbag, imported and replayed (skipped without them).
lanemap_cli_test(rosbag rosbag.sh)
# The Debian package from this build (CPack), unpacked and run.
lanemap_cli_test(package package.sh)
# The tiles decoded by @mapbox/vector-tile under Node.js (skipped without node or tests/js/node_modules).
lanemap_cli_test(tiles_web tiles_web.sh)
# The map in QGIS with its default styles (python3-qgis; skipped without it).
lanemap_cli_test(qgis qgis.sh)
lanemap_cli_test(atomic atomic.sh)
lanemap_cli_test(data_loss data_loss.sh)
lanemap_cli_test(damaged_map damaged_map.sh)
lanemap_cli_test(reliability reliability.sh)
lanemap_cli_test(full_disk full_disk.sh)
lanemap_cli_test(sample_derived sample_derived.sh)
lanemap_cli_test(formats formats.sh)
lanemap_cli_test(validate validate.sh)
lanemap_cli_test(tiles tiles.sh)
lanemap_cli_test(detect detect.sh)
lanemap_cli_test(loop loop.sh)
lanemap_cli_test(hdmap hdmap.sh)
lanemap_cli_test(kitti kitti.sh)

# The ridge detector on real frames.
lanemap_unit_test(test_tusimple data/test_tusimple.cpp)
target_link_libraries(test_tusimple PRIVATE lanemap::localizer OpenCVParts::OpenCVParts)

# The editor's document model (when Qt 6 is there).
if(TARGET lanemap_editor_model)
  lanemap_unit_test(test_editor_model unit/test_editor_model.cpp)
  target_link_libraries(test_editor_model PRIVATE lanemap::editor_model)
  # The editor's save killed at random moments (a helper that saves again and again).
  add_executable(editor_save_loop tools/editor_save_loop.cpp)
  target_link_libraries(editor_save_loop PRIVATE lanemap::editor_model)
  lanemap_warnings(editor_save_loop)
  lanemap_cli_test(editor_kill editor_kill.sh $<TARGET_FILE:editor_save_loop>)
endif()
# Tests with their own main (a Qt application, offscreen), linked with the given libraries.
function(lanemap_qt_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} lanemap::generator GTest::gtest)
  target_compile_definitions(${name} PRIVATE LANEMAP_DATA_DIR="${LANEMAP_DATA_DIR}" LANEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  lanemap_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen)
endfunction()

# The localizer under faults (with the editor drawing a drive's findings where it is built): two drives
# rendered (45 s each) and a dozen replays, about 5 minutes on two cores.
if(TARGET lanemap_editor_view)
  lanemap_cli_test(faults faults.sh $<TARGET_FILE:lanemap-editor>)
else()
  lanemap_cli_test(faults faults.sh)
endif()
set_tests_properties(cli.faults PROPERTIES TIMEOUT 1200)
# A 60 s drive with 30 % of its paint (about 1.5 minutes).
lanemap_cli_test(faults_paint faults_paint.sh)
if(TARGET lanemap_editor_view)
  lanemap_qt_test(test_editor_render unit/test_editor_render.cpp lanemap_editor_view)
  lanemap_cli_test(editor editor.sh $<TARGET_FILE:lanemap-editor>)
  # The editor in a real X window (Xvfb, openbox) driven by xdotool; skipped without them.
  lanemap_cli_test(editor_x11 editor_x11.sh $<TARGET_FILE:lanemap-editor>)
  set_tests_properties(cli.editor_x11 PROPERTIES RUN_SERIAL TRUE)
  find_package(Qt6 COMPONENTS Test QUIET)
  if(Qt6Test_FOUND)
    lanemap_qt_test(test_editor_window unit/test_editor_window.cpp lanemap_editor_window Qt6::Test)
  endif()
endif()
