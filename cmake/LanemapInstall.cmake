# cmake --install: the programs, the JOSM paint style and a manual page per command (written from the
# programs' --help texts at build time) where Debian expects them; CPack builds a .deb whose
# dependencies dpkg-shlibdeps reads off the binaries (and the libraries opened on first use).
include(GNUInstallDirs)
# Installing (and cpack) takes what the build made, never builds: a package made beside a running
# test suite must not replace the binaries the tests run.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
install(TARGETS lanemap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(lanemap_editor_exe "")
set(lanemap_man_deps lanemap)
if(TARGET lanemap-editor)
  install(TARGETS lanemap-editor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(lanemap_editor_exe $<TARGET_FILE:lanemap-editor>)
  list(APPEND lanemap_man_deps lanemap-editor)
endif()
install(FILES share/lanemap/lanemap.mapcss DESTINATION ${CMAKE_INSTALL_DATADIR}/lanemap)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(lanemap_man_dir ${PROJECT_BINARY_DIR}/man)
add_custom_command(
  OUTPUT ${lanemap_man_dir}/lanemap.1.gz
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${lanemap_man_dir}
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/make-man.sh $<TARGET_FILE:lanemap> ${lanemap_editor_exe} ${lanemap_man_dir} ${PROJECT_VERSION}
  COMMAND sh -c "gzip -9nf '${lanemap_man_dir}'/*.1"
  DEPENDS ${lanemap_man_deps} ${PROJECT_SOURCE_DIR}/scripts/make-man.sh
  COMMENT "Manual pages from the --help texts"
  VERBATIM)
add_custom_target(lanemap_man ALL DEPENDS ${lanemap_man_dir}/lanemap.1.gz)
install(DIRECTORY ${lanemap_man_dir}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1.gz")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lanemap)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "lanemap")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "lane-marking maps from OpenStreetMap, and a camera localizer on them")
set(CPACK_PACKAGE_DESCRIPTION "lanemap turns OpenStreetMap extracts into lane-marking maps (SpatiaLite, vector tiles,\nOSM XML, Lanelet2), hand-corrects their junctions over aerial imagery (lanemap-editor) and\nlocalizes a car from a monocular camera against them.")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "lanemap developers <lanemap@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# GDAL, SpatiaLite and OpenCV's image codecs are opened on first use (dlopen), so dpkg-shlibdeps does not see them
# in the binaries: their packages are named here (CPack adds what it reads off the binaries).
set(lanemap_dlopen_packages ${LANEMAP_GDAL_DEBIAN_PACKAGE} ${LANEMAP_SPATIALITE_DEBIAN_PACKAGE} ${LANEMAP_IMGCODECS_DEBIAN_PACKAGE})
list(JOIN lanemap_dlopen_packages ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)
