# The `lanemap` CLI.
add_executable(lanemap
  main.cpp
  cli.cpp
  commands/common.cpp
  commands/registry.cpp
  commands/generate.cpp
  commands/lanes.cpp
  commands/export.cpp
  commands/info.cpp
  commands/validate.cpp
  commands/tiles.cpp
  commands/calibrate.cpp
  commands/detect.cpp
  commands/drive.cpp
  commands/import_lanelet2.cpp
  commands/import_kitti.cpp
  commands/import_rosbag.cpp
  commands/compare.cpp
  commands/merge.cpp)
target_link_libraries(lanemap PRIVATE lanemap::generator lanemap::localizer_tools lanemap::map lanemap::map_template nlohmann_json::nlohmann_json)
set_target_properties(lanemap PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
lanemap_warnings(lanemap)
# import-rosbag's plugin, built with the binary it is opened from (beside it in the build tree).
if(TARGET lanemap_rosbag)
  add_dependencies(lanemap lanemap_rosbag)
endif()
