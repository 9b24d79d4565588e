#pragma once
// The empty map (SpatiaLite's metadata, every migration, the layer styles), made once at build time
// by schema/tools/make_empty_map.cpp and carried deflated in the programs that link
// lanemap::map_template (the lanemap CLI): a new map is that file written out instead of 60-150 ms
// of DDL on every generate (SQLite checks the whole schema again on each ALTER TABLE, and
// SpatiaLite's metadata alone is 66 triggers). Programs without it (the tool itself, the tests that
// do not link it) build the empty map from scratch, as Store::create always did.
#include <cstddef>
#include <string>

namespace lanemap::detail {

struct EmptyMapTemplate {
    const unsigned char* deflated; ///< zlib stream of the file
    std::size_t deflated_size;     ///< bytes of `deflated`
    std::size_t size;              ///< bytes of the file
    int schema_version;            ///< its PRAGMA user_version
};

/// Set before main by the generated template's translation unit; nullptr: none (from scratch).
void register_empty_map_template(const EmptyMapTemplate* t);
const EmptyMapTemplate* empty_map_template();

/// Writes the registered template to `path`, which must not exist (O_EXCL); false (and nothing left
/// at `path`) when there is none, it is for another schema version or the write fails: the caller
/// then builds the map from scratch, which reports a full disk and other failures in its own words.
bool write_empty_map_template(const std::string& path, int schema_version);

} // namespace lanemap::detail
