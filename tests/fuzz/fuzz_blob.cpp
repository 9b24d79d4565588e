// libFuzzer: SpatiaLite geometry blobs as the store reads them (schema/src/wkb.cpp). Any bytes give
// points or a DatabaseError; never a read past the end or a huge allocation.
#include "lanemap/map/error.hpp"
#include "wkb.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lanemap;
    for (int kind = 0; kind < 2; ++kind) {
        try {
            const auto pts = kind == 0 ? detail::parse_spatialite_linestring(data, size) : detail::parse_spatialite_polygon(data, size);
            for (const auto& p : pts)
                if (!(std::fabs(p.lon) <= 180 && std::fabs(p.lat) <= 90)) std::abort();
        } catch (const DatabaseError&) {
        }
    }
    return 0;
}
