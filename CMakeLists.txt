cmake_minimum_required(VERSION 3.25)
project(lanemap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake" "/usr/share/cmake/geographiclib")

option(BUILD_TESTING "Build the tests" ON)
option(LANEMAP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# libFuzzer targets in tests/fuzz (clang; scripts/fuzz.sh configures it): everything built with the
# fuzzer's coverage and AddressSanitizer + UndefinedBehaviorSanitizer.
option(LANEMAP_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(LANEMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LANEMAP_FUZZ needs clang (CXX=clang++)")
  endif()
  # Two UBSan checks stay recoverable so that scripts/ubsan.supp can silence their reports inside
  # libosmium's headers alone; with halt_on_error=1 every other report of them still halts.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fsanitize-recover=signed-integer-overflow,nonnull-attribute -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Dependencies are found once, here.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(Osmium REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(SPATIALITE REQUIRED IMPORTED_TARGET spatialite)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(GEOS REQUIRED IMPORTED_TARGET geos)
find_package(OpenCVParts REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GDAL REQUIRED)

include(LanemapWarnings)
include(LanemapSoname)
# GDAL, SpatiaLite and OpenCV's image codecs are opened on first use (schema/src/gdal_api.cpp,
# schema/src/spatialite_api.cpp, localizer/src/image_codecs.cpp), not linked: their SONAMEs and
# packages, once for the build and the .deb.
set(_gdal_lib "${GDAL_LIBRARY}")
if(NOT _gdal_lib)
  get_target_property(_gdal_lib GDAL::GDAL LOCATION)
endif()
lanemap_lazy_library(LANEMAP_GDAL "${_gdal_lib}" "GDAL")
lanemap_lazy_library(LANEMAP_SPATIALITE "${pkgcfg_lib_SPATIALITE_spatialite}" "SpatiaLite")
lanemap_lazy_library(LANEMAP_IMGCODECS "${OpenCVParts_imgcodecs_LIBRARY}" "OpenCV's imgcodecs")

add_subdirectory(schema)
add_subdirectory(generator)
# The CUDA detector: built when nvcc is found, unless LANEMAP_CUDA=OFF. Without it every command
# still works on the CPU and `--device cuda` is a clear error.
option(LANEMAP_CUDA "Build the CUDA detector when nvcc is present" ON)
set(LANEMAP_HAVE_CUDA OFF)
if(LANEMAP_CUDA)
  if(NOT CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 80 90)
    endif()
    enable_language(CUDA)
    set(LANEMAP_HAVE_CUDA ON)
  endif()
endif()
message(STATUS "lanemap: CUDA detector ${LANEMAP_HAVE_CUDA}")
add_subdirectory(localizer)
add_subdirectory(editor)
add_subdirectory(app)
add_subdirectory(bench)
if(LANEMAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(LanemapInstall)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
