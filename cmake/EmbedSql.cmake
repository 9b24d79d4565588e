# lanemap_embed_sql(OUT_CPP SQL_FILES...): writes a .cpp defining lanemap::detail::kMigrations, the
# migration scripts in file-name order, so the library carries its schema and needs no files at run time.
function(lanemap_embed_sql out_cpp)
  set(body "")
  set(files ${ARGN})
  list(SORT files)
  foreach(f IN LISTS files)
    get_filename_component(name "${f}" NAME)
    string(REGEX MATCH "^[0-9]+" version "${name}")
    if(NOT version)
      message(FATAL_ERROR "migration ${name} must start with its version number")
    endif()
    math(EXPR version "${version}")
    file(READ "${f}" sql)
    string(APPEND body "    {${version}, \"${name}\", R\"lanemap_sql(${sql})lanemap_sql\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${f}")
  endforeach()
  file(CONFIGURE OUTPUT "${out_cpp}" CONTENT "// Generated from schema/sql by cmake/EmbedSql.cmake. Do not edit.
#include \"migrations.hpp\"

namespace lanemap::detail {
const std::vector<Migration> kMigrations = {
${body}};
} // namespace lanemap::detail
" @ONLY)
endfunction()
