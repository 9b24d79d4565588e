# lanemap::localizer: camera model and calibration (more of the localizer follows).
add_library(lanemap_localizer
  src/camera_model.cpp
  src/calibration.cpp)
add_library(lanemap::localizer ALIAS lanemap_localizer)
target_include_directories(lanemap_localizer PUBLIC include)
target_link_libraries(lanemap_localizer PUBLIC lanemap::map PRIVATE OpenCVParts::OpenCVParts)
lanemap_warnings(lanemap_localizer)
