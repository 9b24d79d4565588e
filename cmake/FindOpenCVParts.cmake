# Finds the OpenCV modules lanemap uses (core, imgproc, imgcodecs, calib3d) from Debian's split
# packages, which ship no CMake config of their own. Defines OpenCVParts::OpenCVParts (core, imgproc,
# calib3d; imgcodecs is found, OpenCVParts_imgcodecs_LIBRARY, but not linked: lanemap opens it on first
# use, localizer/src/image_codecs.cpp).
find_path(OpenCVParts_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_libs "")
foreach(m core imgproc imgcodecs calib3d)
  find_library(OpenCVParts_${m}_LIBRARY opencv_${m})
  list(APPEND _libs OpenCVParts_${m}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVParts DEFAULT_MSG OpenCVParts_INCLUDE_DIR ${_libs})
if(OpenCVParts_FOUND AND NOT TARGET OpenCVParts::OpenCVParts)
  add_library(OpenCVParts::OpenCVParts INTERFACE IMPORTED)
  target_include_directories(OpenCVParts::OpenCVParts INTERFACE ${OpenCVParts_INCLUDE_DIR})
  foreach(m core imgproc calib3d)
    target_link_libraries(OpenCVParts::OpenCVParts INTERFACE ${OpenCVParts_${m}_LIBRARY})
  endforeach()
endif()
