# Two libraries. lanemap::localizer is what runs in the car: the camera model, ground geometry and
# bird's-eye view, the ridge detector (CPU, and CUDA when nvcc is found), the ICP, the localizer, its
# log replay and the map source. lanemap::localizer_tools is the lab on top of it: chessboard and
# ground calibration, the GNSS and odometry error models and their fits, routing, the simulator, the
# KITTI import and the evaluation. Headers of both sit under lanemap/localizer/; each library exposes
# only its own include folder.
add_library(lanemap_localizer
  src/camera_model.cpp
  src/ground.cpp
  src/birdseye.cpp
  src/ridge/ridge_cpu.cpp
  src/ridge/ridge_points.cpp
  src/ridge/ridge_dispatch.cpp
  src/detector.cpp
  src/image_io.cpp
  src/image_codecs.cpp
  src/icp.cpp
  src/map_source.cpp
  src/drive_log.cpp
  src/localizer.cpp
  src/pose_bias.cpp
  src/map_findings.cpp
  src/unmapped_lines.cpp)
add_library(lanemap::localizer ALIAS lanemap_localizer)
target_include_directories(lanemap_localizer PUBLIC include)
target_link_libraries(lanemap_localizer PUBLIC lanemap::map Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE OpenCVParts::OpenCVParts)
# OpenCV's image codecs are opened on first use (src/image_codecs.cpp), not linked.
set_source_files_properties(src/image_codecs.cpp PROPERTIES COMPILE_DEFINITIONS
  "LANEMAP_IMGCODECS_SONAME=\"${LANEMAP_IMGCODECS_SONAME}\";LANEMAP_IMGCODECS_PACKAGE=\"${LANEMAP_IMGCODECS_PACKAGE}\"")
lanemap_warnings(lanemap_localizer)
# sqrtf must not set errno, or the detector's per-pixel loops stay scalar.
target_compile_options(lanemap_localizer PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
# The detector's CUDA twin (src/ridge/ridge_cuda.cu), only when nvcc is found. The per-pixel math is
# the CPU's (src/ridge/ridge_impl.hpp).
if(LANEMAP_HAVE_CUDA)
  target_sources(lanemap_localizer PRIVATE src/ridge/ridge_cuda.cu)
  set_target_properties(lanemap_localizer PROPERTIES CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON POSITION_INDEPENDENT_CODE ON)
  # No fused multiply-add and IEEE division/sqrt: the GPU then computes the CPU's floats bit for bit.
  target_compile_options(lanemap_localizer PRIVATE "$<$<COMPILE_LANGUAGE:CUDA>:--fmad=false;-prec-div=true;-prec-sqrt=true>")
  find_package(CUDAToolkit REQUIRED)
  target_link_libraries(lanemap_localizer PRIVATE CUDA::cudart_static)
  target_compile_definitions(lanemap_localizer PRIVATE LANEMAP_HAVE_CUDA)
endif()

add_library(lanemap_localizer_tools
  tools/src/calibration.cpp
  tools/src/lines.cpp
  tools/src/ground_calibration.cpp
  tools/src/csv_table.cpp
  tools/src/drive_csv.cpp
  tools/src/gnss_model.cpp
  tools/src/odometry_model.cpp
  tools/src/route.cpp
  tools/src/simulator.cpp
  tools/src/sim_paint.cpp
  tools/src/sim_scene.cpp
  tools/src/sim_render.cpp
  tools/src/sim_faults.cpp
  tools/src/sim_given_map.cpp
  tools/src/kitti_import.cpp
  tools/src/ros_messages.cpp
  tools/src/rosbag_import.cpp
  tools/src/evaluate.cpp)
add_library(lanemap::localizer_tools ALIAS lanemap_localizer_tools)
target_include_directories(lanemap_localizer_tools PUBLIC tools/include)
find_package(Threads REQUIRED) # the simulator renders rows in parallel
target_link_libraries(lanemap_localizer_tools PUBLIC lanemap::localizer PRIVATE OpenCVParts::OpenCVParts ${GeographicLib_LIBRARIES} Threads::Threads)
lanemap_warnings(lanemap_localizer_tools)
# ROS 1 bags through ROS's own reader (Debian: librosbag-storage-dev), when it is there.
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h)
# bag.h includes pluginlib, and it class_loader, rcpputils, rcutils and ament_index_cpp, whose headers Debian keeps one
# folder further down (/usr/include/NAME/NAME/...).
set(ROS_NESTED_INCLUDE_DIRS "")
set(ROS_NESTED_FOUND ON)
foreach(pkg pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(ROS_${pkg}_INCLUDE_DIR ${pkg} PATH_SUFFIXES ${pkg} NO_CACHE)
  if(ROS_${pkg}_INCLUDE_DIR)
    list(APPEND ROS_NESTED_INCLUDE_DIRS ${ROS_${pkg}_INCLUDE_DIR})
  else()
    set(ROS_NESTED_FOUND OFF)
  endif()
endforeach()
find_library(ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_library(ROSTIME_LIBRARY rostime)
find_library(ROS_CPP_COMMON_LIBRARY cpp_common)
find_library(ROS_CONSOLE_BRIDGE_LIBRARY console_bridge)
set(LANEMAP_HAVE_ROSBAG OFF)
if(ROSBAG_INCLUDE_DIR AND ROS_NESTED_FOUND AND ROSBAG_STORAGE_LIBRARY AND ROSTIME_LIBRARY AND ROS_CPP_COMMON_LIBRARY)
  set(LANEMAP_HAVE_ROSBAG ON)
  # ROS's libraries in a plugin (rosbag_api.hpp) that import-rosbag opens: linked into lanemap, they
  # were loaded, with Boost's and their own, by every start (13 ms).
  add_library(lanemap_rosbag MODULE tools/src/rosbag_plugin.cpp)
  set_target_properties(lanemap_rosbag PROPERTIES OUTPUT_NAME lanemap_rosbag PREFIX lib LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}"
                                                  CXX_VISIBILITY_PRESET hidden)
  target_include_directories(lanemap_rosbag SYSTEM PRIVATE ${ROSBAG_INCLUDE_DIR} ${ROS_NESTED_INCLUDE_DIRS})
  target_link_libraries(lanemap_rosbag PRIVATE ${ROSBAG_STORAGE_LIBRARY} ${ROSTIME_LIBRARY} ${ROS_CPP_COMMON_LIBRARY} ${ROS_CONSOLE_BRIDGE_LIBRARY})
  include(GNUInstallDirs)
  install(TARGETS lanemap_rosbag LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lanemap)
  file(RELATIVE_PATH rosbag_plugin_reldir "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}/lanemap")
  lanemap_debian_package(rosbag_package "${ROSBAG_STORAGE_LIBRARY}")
  if(rosbag_package STREQUAL "")
    set(rosbag_package "ROS's rosbag_storage library")
  endif()
  set_source_files_properties(tools/src/rosbag_import.cpp PROPERTIES COMPILE_DEFINITIONS
    "LANEMAP_HAVE_ROSBAG=1;LANEMAP_ROSBAG_PLUGIN_RELDIR=\"${rosbag_plugin_reldir}\";LANEMAP_ROSBAG_PACKAGE=\"${rosbag_package}\"")
endif()
message(STATUS "lanemap: ROS bag import ${LANEMAP_HAVE_ROSBAG}")
