#include "lanemap/map/gdal_api.hpp"

#include "lanemap/map/lazy_library.hpp"

#ifndef LANEMAP_GDAL_SONAME
#error "LANEMAP_GDAL_SONAME (the GDAL library's SONAME) is set by schema/CMakeLists.txt"
#endif

namespace lanemap::gdal {

namespace {
Api load() {
    void* h = open_library(LANEMAP_GDAL_SONAME, "GeoPackages and vector files", LANEMAP_GDAL_PACKAGE);
    Api a;
#define LANEMAP_GDAL_RESOLVE(f) a.f = reinterpret_cast<decltype(a.f)>(library_symbol(h, LANEMAP_GDAL_SONAME, #f, #f));
    LANEMAP_GDAL_FUNCTIONS(LANEMAP_GDAL_RESOLVE)
#undef LANEMAP_GDAL_RESOLVE
    return a;
}
} // namespace

const Api& api() {
    static const Api a = load();
    return a;
}

} // namespace lanemap::gdal
