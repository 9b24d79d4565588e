#include "lanemap/map/lazy_library.hpp"

#include "lanemap/map/error.hpp"

#include <dlfcn.h>

namespace lanemap {

void* open_library(const char* soname, const char* needed_for, const char* package) {
    // RTLD_GLOBAL: as if linked, so that the library's plugins (GDAL's drivers) and anything else in
    // the process that links it share this one copy.
    void* h = ::dlopen(soname, RTLD_NOW | RTLD_GLOBAL);
    if (!h) {
        const char* why = ::dlerror();
        throw Error(std::string("cannot load ") + soname + ", which " + needed_for + " need: " + (why ? why : "unknown reason") +
                    " (install " + package + ")");
    }
    return h;
}

void* library_symbol(void* library, const char* soname, const char* symbol, const char* what) {
    void* f = ::dlsym(library, symbol);
    if (!f) throw Error(std::string(soname) + " lacks " + what + ": not the library lanemap was built against");
    return f;
}

} // namespace lanemap
