#pragma once
// SpatiaLite, opened on first use (dlopen) rather than linked: loading it and what it links (PROJ,
// GEOS, librttopo, curl, ...) took 30 ms of every command's start, also of those that never open a
// map. The first map opened loads it; generate opens its map on the other core while the file is read.
#include <sqlite3.h>

namespace lanemap::detail {

/// The three calls the store makes, from the library lanemap was built against.
struct SpatialiteApi {
    void* (*alloc_connection)();                        ///< a connection's SpatiaLite cache
    void (*init_ex)(sqlite3* db, const void* cache, int verbose); ///< SpatiaLite's SQL functions on `db`
    void (*cleanup_ex)(const void* cache);              ///< frees the cache, after the connection closes
};

/// Loads SpatiaLite once for the process (thread-safe); throws lanemap::Error naming the library and
/// its Debian package when it cannot be loaded.
const SpatialiteApi& spatialite();

} // namespace lanemap::detail
