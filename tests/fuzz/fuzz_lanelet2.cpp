// libFuzzer: a Lanelet2 map (OSM XML) through what `lanemap import-lanelet2` reads before it writes:
// libosmium's reader with node locations of negative ids, the line strings and lanelets, and the
// lanelets' centrelines. Any bytes: lanes, or one InputError.
#include "lanelet2_read.hpp"

#include "lanemap/map/error.hpp"

#include <osmium/io/xml_input.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lanemap::gen;
    try {
        const lanelet2::Collect c = lanelet2::read(osmium::io::File(reinterpret_cast<const char*>(data), size, "osm"), "fuzz");
        for (const auto& road : lanelet2::lane_roads(c)) {
            // A centreline from finite bounds is finite.
            for (const auto& p : road.geometry)
                if (!std::isfinite(p.lon) || !std::isfinite(p.lat)) std::abort();
        }
    } catch (const lanemap::InputError&) {
    }
    return 0;
}
