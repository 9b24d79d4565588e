#pragma once
// Vector tiles of the markings (Mapbox Vector Tile 2.1 in MBTiles): the tile grid, decoding, and a
// reader with a small cache that the in-car localizer uses instead of the SpatiaLite map.
#include "lanemap/map/error.hpp"
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace lanemap {

/// A web-Mercator tile (XYZ scheme: y grows southward).
struct TileId {
    int z = 0, x = 0, y = 0;
    auto operator<=>(const TileId&) const = default;
};

/// Fractional tile coordinates of a position at zoom z.
void tile_coords(LonLat p, int z, double& x, double& y);
/// The position of fractional tile coordinates.
LonLat tile_lonlat(double x, double y, int z);
TileId tile_of(LonLat p, int z);

/// Distances near a query point: metres on the plane tangent there (ellipsoidal radii), enough for
/// the tens of metres a map query spans.
struct NearFrame {
    explicit NearFrame(LonLat p);
    /// Metres from the origin to segment ab.
    double distance(LonLat a, LonLat b) const;
    /// The box of the circle of radius_m metres around the origin.
    Box box(double radius_m) const;
    LonLat origin;
    double kx = 0, ky = 0; ///< metres per degree of longitude, latitude
};

/// Error in a tile's data, naming the tile: bad input (one error line, exit 1), not an internal error.
class TileError : public InputError {
public:
    using InputError::InputError;
};

/// One marking line (or the part of it inside one tile) with its attributes.
struct TileLine {
    std::int64_t marking_id = 0;
    std::int64_t osm_way_id = 0;
    MarkingKind kind = MarkingKind::border;
    MarkingStyle style = MarkingStyle::solid;
    int position = 0;
    PaintColour colour = PaintColour::white;
    double width = kDefaultLineWidth; ///< metres (the tile carries whole centimetres)
    bool across = false; ///< a line seen of paint across the road (layer "transverse"; marking_id its id)
    std::vector<LonLat> geometry;
    Box box; ///< of geometry
};

/// Decodes an (uncompressed) MVT tile's "markings" layer, and the lines seen of its "transverse" one. Throws TileError on malformed data.
std::vector<TileLine> decode_tile(const std::string& pbf, TileId id);

/// gunzip/inflate; the input may also be uncompressed protobuf (returned as is). Throws TileError.
std::string inflate_tile(const std::string& data, TileId id);

/// Writes an MBTiles file (SQLite: metadata, tiles) tile by tile, so that the tiles need not all be
/// held: `path` must not exist; tile data as given (compressed by the caller), rows in the TMS scheme
/// MBTiles uses; the metadata at the end (finish), which commits. Destroyed unfinished, the file is
/// left incomplete (the caller writes to a temporary, atomic_file.hpp). Throws DatabaseError.
class MbtilesWriter {
public:
    explicit MbtilesWriter(const std::string& path);
    MbtilesWriter(const MbtilesWriter&) = delete;
    MbtilesWriter& operator=(const MbtilesWriter&) = delete;
    ~MbtilesWriter();
    void add(const TileId& id, const std::string& data);
    void finish(const std::map<std::string, std::string>& metadata);

private:
    void exec(const char* sql);
    [[noreturn]] void fail(const std::string& what);
    sqlite3* db_ = nullptr;
    sqlite3_stmt* insert_ = nullptr;
};

/// Writes an MBTiles file (SQLite: metadata, tiles) at `path`, which must not exist (MbtilesWriter).
void write_mbtiles(const std::string& path, const std::map<std::string, std::string>& metadata,
                   const std::map<TileId, std::string>& tiles);

/// Whether the SQLite file at `path` is an MBTiles file (it has a `tiles` table); false when it cannot
/// be opened or is some other database, such as a SpatiaLite map.
bool is_mbtiles(const std::string& path);

/// Reads an MBTiles file written by `lanemap tiles`, tiles decoded on demand and kept in an LRU cache.
class TileReader {
public:
    /// Throws InputError when the file is not an MBTiles file of lanemap markings.
    explicit TileReader(const std::string& path, std::size_t cache_tiles = 64);
    ~TileReader();
    TileReader(const TileReader&) = delete;
    TileReader& operator=(const TileReader&) = delete;

    int zoom() const { return zoom_; }
    std::map<std::string, std::string> metadata() const;
    /// The tiles of the zoom it reads (maxzoom); the pyramid below is for web maps.
    std::vector<TileId> tiles() const;

    /// The lines of one tile (empty when the file has no such tile). Throws TileError naming the tile
    /// when its data is corrupt.
    const std::vector<TileLine>& tile(TileId id);

    /// Segments with any point within `radius_m` metres of p, from the tiles around p.
    std::vector<MapSegment> segments_near(LonLat p, double radius_m, bool across = false);

private:
    sqlite3* db_ = nullptr;
    int zoom_ = 0;
    std::size_t cache_tiles_;
    std::list<std::pair<TileId, std::vector<TileLine>>> lru_;
    std::map<TileId, std::list<std::pair<TileId, std::vector<TileLine>>>::iterator> index_;
};

} // namespace lanemap
