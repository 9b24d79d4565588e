# Finds the header-only libosmium and the libraries its PBF/XML/bz2 readers need.
# Defines the imported target Osmium::Osmium.
find_path(Osmium_INCLUDE_DIR osmium/osm.hpp)
find_path(Protozero_INCLUDE_DIR protozero/pbf_reader.hpp)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(EXPAT REQUIRED)
find_package(Threads REQUIRED)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Osmium DEFAULT_MSG Osmium_INCLUDE_DIR Protozero_INCLUDE_DIR)

if(Osmium_FOUND AND NOT TARGET Osmium::Osmium)
  add_library(Osmium::Osmium INTERFACE IMPORTED)
  target_include_directories(Osmium::Osmium INTERFACE ${Osmium_INCLUDE_DIR} ${Protozero_INCLUDE_DIR})
  target_link_libraries(Osmium::Osmium INTERFACE ZLIB::ZLIB BZip2::BZip2 EXPAT::EXPAT Threads::Threads)
endif()
