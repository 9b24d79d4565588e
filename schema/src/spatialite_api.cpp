#include "spatialite_api.hpp"

#include "lanemap/map/lazy_library.hpp"

// spatialite.h uses sqlite3 types without including sqlite3.h; included for the declarations only,
// so that a changed signature fails here at build time.
#include <spatialite.h>

#ifndef LANEMAP_SPATIALITE_SONAME
#error "LANEMAP_SPATIALITE_SONAME (SpatiaLite's SONAME) is set by schema/CMakeLists.txt"
#endif

namespace lanemap::detail {

namespace {
template <typename F>
F resolve(void* h, const char* name, F) {
    return reinterpret_cast<F>(library_symbol(h, LANEMAP_SPATIALITE_SONAME, name, name));
}

SpatialiteApi load() {
    void* h = open_library(LANEMAP_SPATIALITE_SONAME, "lanemap's maps (SpatiaLite)", LANEMAP_SPATIALITE_PACKAGE);
    SpatialiteApi a;
    a.alloc_connection = resolve(h, "spatialite_alloc_connection", &::spatialite_alloc_connection);
    a.init_ex = resolve(h, "spatialite_init_ex", &::spatialite_init_ex);
    a.cleanup_ex = resolve(h, "spatialite_cleanup_ex", &::spatialite_cleanup_ex);
    return a;
}
} // namespace

const SpatialiteApi& spatialite() {
    static const SpatialiteApi a = load();
    return a;
}

} // namespace lanemap::detail
