# lanemap::localizer: camera model, calibration, ground geometry and the ridge detector.
add_library(lanemap_localizer
  src/camera_model.cpp
  src/calibration.cpp
  src/ground.cpp
  src/birdseye.cpp
  src/ridge/ridge_cpu.cpp
  src/ridge/ridge_points.cpp
  src/ridge/ridge_dispatch.cpp
  src/detector.cpp
  src/image_io.cpp
  src/lines.cpp
  src/ground_calibration.cpp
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
