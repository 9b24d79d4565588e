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

include(LanemapWarnings)

add_subdirectory(schema)
add_subdirectory(generator)
add_subdirectory(localizer)
add_subdirectory(app)
add_subdirectory(bench)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
