#pragma once
// `lanemap tiles`: the markings as Mapbox Vector Tiles in an MBTiles file, for in-car use.
#include <cstdint>
#include <string>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

struct TilesOptions {
    std::string output;
    /// Zoom 15: tiles of about 1.2 km at the equator, 0.8 km at 47 degrees north.
    int zoom = 15;
    /// 2^17 units a tile: 0.9 cm at the equator, rounding error under half of that.
    std::uint32_t extent = 131072;
};

struct TilesSummary {
    std::int64_t tiles = 0;
    std::int64_t features = 0; ///< line pieces (a line crossing tile borders gives several)
    std::int64_t bytes = 0;    ///< tile data, compressed
    double road_km = 0.0;      ///< length of the roads carrying markings
};

/// Throws InputError for a zoom outside 10..20; writes atomically.
TilesSummary export_tiles(const Store& store, const TilesOptions& options);

} // namespace lanemap::gen
