# The junction editor: a document model library (QtCore/QtGui only, driven by the tests) and the
# lanemap-editor program (widgets, GDAL imagery). Built when Qt 6 is found.
find_package(Qt6 COMPONENTS Core Gui Widgets QUIET)
if(NOT Qt6_FOUND)
  message(STATUS "lanemap: Qt 6 not found, the editor is not built")
  return()
endif()
find_package(GDAL QUIET)
set(CMAKE_AUTOMOC ON)
add_library(lanemap_editor_model
  model/src/document.cpp
  model/src/findings.cpp
  model/include/lanemap/editor/document.hpp
  model/include/lanemap/editor/findings.hpp)
add_library(lanemap::editor_model ALIAS lanemap_editor_model)
target_include_directories(lanemap_editor_model PUBLIC model/include)
target_link_libraries(lanemap_editor_model PUBLIC lanemap::map Qt6::Core Qt6::Gui)
lanemap_warnings(lanemap_editor_model)
set(LANEMAP_HAVE_EDITOR ON PARENT_SCOPE)

if(GDAL_FOUND)
  # Rendering (map and imagery into any QPainter): the window and --screenshot, and the tests.
  add_library(lanemap_editor_view app/renderer.cpp app/imagery.cpp)
  target_include_directories(lanemap_editor_view PUBLIC app)
  target_link_libraries(lanemap_editor_view PUBLIC lanemap::editor_model Qt6::Gui PRIVATE GDAL::GDAL)
  lanemap_warnings(lanemap_editor_view)
  add_library(lanemap_editor_window app/main_window.cpp app/main_window.hpp)
  target_link_libraries(lanemap_editor_window PUBLIC lanemap_editor_view Qt6::Widgets)
  lanemap_warnings(lanemap_editor_window)
  add_executable(lanemap-editor app/main.cpp)
  target_link_libraries(lanemap-editor PRIVATE lanemap_editor_window)
  set_target_properties(lanemap-editor PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
  lanemap_warnings(lanemap-editor)
endif()
