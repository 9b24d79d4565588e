# lanemap_soname(<var> <library>): the SONAME of a shared library (the name dlopen is given for a
# library loaded on first use rather than linked: GDAL, OpenCV's image codecs).
function(lanemap_soname var lib)
  file(REAL_PATH "${lib}" real)
  set(name "")
  if(CMAKE_OBJDUMP)
    execute_process(COMMAND "${CMAKE_OBJDUMP}" -p "${real}" OUTPUT_VARIABLE dump ERROR_QUIET)
    string(REGEX MATCH "SONAME +([^ \r\n]+)" found "${dump}")
    set(name "${CMAKE_MATCH_1}")
  endif()
  if(name STREQUAL "")
    # No objdump: the real file's name up to its first version number (libgdal.so.32.3.6.2 -> libgdal.so.32).
    get_filename_component(file "${real}" NAME)
    string(REGEX REPLACE "^(.*\\.so\\.[0-9]+).*$" "\\1" name "${file}")
  endif()
  set(${var} "${name}" PARENT_SCOPE)
endfunction()

# lanemap_debian_package(<var> <library>): the Debian package that holds a library ("" off Debian), for
# the .deb's Depends where dpkg-shlibdeps cannot see the library (loaded with dlopen).
function(lanemap_debian_package var lib)
  file(REAL_PATH "${lib}" real)
  set(pkg "")
  find_program(LANEMAP_DPKG_QUERY dpkg-query)
  if(LANEMAP_DPKG_QUERY)
    execute_process(COMMAND "${LANEMAP_DPKG_QUERY}" -S "${real}" OUTPUT_VARIABLE out ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0)
      string(REGEX MATCH "^([^:,]+)" found "${out}")
      set(pkg "${CMAKE_MATCH_1}")
    endif()
  endif()
  set(${var} "${pkg}" PARENT_SCOPE)
endfunction()

# lanemap_lazy_library(<PREFIX> <library> <name>): for a library opened on first use, <PREFIX>_SONAME
# (what dlopen is given), <PREFIX>_DEBIAN_PACKAGE (its Debian package, "" off Debian: for the .deb's
# Depends) and <PREFIX>_PACKAGE (what the error tells the user to install: the Debian package, else
# <name>), in the caller's scope.
function(lanemap_lazy_library prefix lib name)
  lanemap_soname(soname "${lib}")
  lanemap_debian_package(pkg "${lib}")
  set(${prefix}_SONAME "${soname}" PARENT_SCOPE)
  set(${prefix}_DEBIAN_PACKAGE "${pkg}" PARENT_SCOPE)
  if(pkg)
    set(${prefix}_PACKAGE "${pkg}" PARENT_SCOPE)
  else()
    set(${prefix}_PACKAGE "${name}" PARENT_SCOPE)
  endif()
endfunction()
