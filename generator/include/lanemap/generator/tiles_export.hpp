#pragma once
// `lanemap tiles`: the markings as Mapbox Vector Tiles in an MBTiles file, for in-car use.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

struct TilesOptions {
    std::string output;
    /// Zoom 15: tiles of about 1.2 km at the equator, 0.8 km at 47 degrees north.
    int zoom = 15;
    /// The pyramid's lowest zoom, 0..zoom: below `zoom` the tiles have 4096 units, lines simplified
    /// to half a unit and pieces under 8 units (a pixel) dropped, for a web map; the car reads `zoom`.
    int min_zoom = 12;
    /// 2^17 units a tile at `zoom`: 0.9 cm at the equator, rounding error under half of that.
    std::uint32_t extent = 131072;
    /// Compressed bytes a tile below `zoom` may take (Mapbox's and MapLibre's limit is 500 KB); a
    /// larger one is simplified further.
    std::size_t max_tile_bytes = 500 * 1024;
    /// The layers to write, of markings, transverse (stop lines, crossings), symbols (arrows, lane
    /// symbols), roads, junctions (the car needs markings and transverse).
    bool markings = true, transverse = true, symbols = true, roads = true, junctions = true;
};

struct ZoomSummary {
    std::int64_t tiles = 0, features = 0, bytes = 0;
    std::int64_t largest = 0;    ///< compressed bytes of the largest tile
    std::int64_t over_limit = 0; ///< tiles still over max_tile_bytes
};

struct TilesSummary {
    std::int64_t tiles = 0;
    std::int64_t features = 0; ///< pieces of lines and areas (a line crossing tile borders gives several)
    std::int64_t bytes = 0;    ///< tile data, compressed
    double road_km = 0.0;      ///< length of the roads carrying markings
    std::map<int, ZoomSummary> zooms;
};

/// Throws InputError for a zoom outside 10..20; writes atomically.
TilesSummary export_tiles(const Store& store, const TilesOptions& options);

} // namespace lanemap::gen
