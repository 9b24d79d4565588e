# lanemap::localizer: camera model, calibration, ground geometry and the ridge detector.
add_library(lanemap_localizer
  src/camera_model.cpp
  src/calibration.cpp
  src/ground.cpp
  src/birdseye.cpp
  src/ridge.cpp
  src/detector.cpp
  src/image_io.cpp
  src/lines.cpp
  src/ground_calibration.cpp
  src/ridge_engine.cpp
  src/icp.cpp
  src/map_source.cpp
  src/drive_csv.cpp
  src/gnss_model.cpp
  src/odometry_model.cpp
  src/route.cpp
  src/drive_log.cpp
  src/simulator.cpp
  src/kitti_import.cpp
  src/localizer.cpp
  src/evaluate.cpp)
add_library(lanemap::localizer ALIAS lanemap_localizer)
target_include_directories(lanemap_localizer PUBLIC include)
target_link_libraries(lanemap_localizer PUBLIC lanemap::map Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE OpenCVParts::OpenCVParts PkgConfig::SQLITE3 ${GeographicLib_LIBRARIES})
lanemap_warnings(lanemap_localizer)
# sqrtf must not set errno, or the detector's per-pixel loops stay scalar.
target_compile_options(lanemap_localizer PRIVATE -fno-math-errno)
if(LANEMAP_HAVE_CUDA)
  target_link_libraries(lanemap_localizer PRIVATE lanemap::cuda)
  target_compile_definitions(lanemap_localizer PUBLIC LANEMAP_HAVE_CUDA)
endif()
