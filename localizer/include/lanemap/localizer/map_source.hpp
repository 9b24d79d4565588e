#pragma once
// Where the localizer gets its map: the SpatiaLite database or the MBTiles export, opened by content,
// and a cache of the segments around the car in the localizer's metric frame.
#include "lanemap/localizer/icp.hpp"
#include "lanemap/map/accuracy.hpp"
#include "lanemap/map/model.hpp"
#include "lanemap/map/projection.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lanemap::loc {

class MapSource {
public:
    virtual ~MapSource() = default;
    /// Marking segments with a point within radius_m of p; with `across`, also the lines seen of paint
    /// across the road (stop and give-way lines, signalled crossings' edges). Throws lanemap::Error
    /// (TileError for a corrupt tile).
    virtual std::vector<MapSegment> segments_near(LonLat p, double radius_m, bool across = false) = 0;
    virtual std::string kind() const = 0; ///< "spatialite" or "mbtiles"
    /// How far the map's lines may lie from the paint, from its meta; nullopt for a map that does not
    /// say (made before lanemap wrote it).
    virtual std::optional<LineAccuracy> accuracy() const = 0;
    /// The credit line of the map's source (its attribution meta), for what is derived from it.
    virtual std::string attribution() const = 0;
};

/// Opens MAP.sqlite or MAP.mbtiles (told apart by their tables). Throws InputError.
std::unique_ptr<MapSource> open_map_source(const std::string& path);

/// The segments around the car, in the local frame, refreshed when it has moved.
class LocalMap {
public:
    /// @param radius_m query radius, metres (covers the bird's-eye view from any point between refreshes)
    /// @param refresh_m distance the car may move before the next query, metres
    /// @param across with the lines across the road (they fix the position along it)
    LocalMap(MapSource& source, const LocalProjection& projection, double radius_m = 70.0, double refresh_m = 20.0,
             bool across = false);

    /// Segments around local point p. A map error (a corrupt tile) keeps the last good segments,
    /// counts the error and remembers its message: the localizer goes on with the GNSS prior.
    const std::vector<IcpSegment>& around(const Point2& p);
    int queries() const { return queries_; }
    int errors() const { return errors_; }
    const std::string& last_error() const { return last_error_; }

private:
    MapSource& source_;
    const LocalProjection& projection_;
    double radius_, refresh_;
    bool across_ = false;
    bool have_ = false;
    Point2 centre_;
    std::vector<IcpSegment> segments_;
    int queries_ = 0, errors_ = 0;
    std::string last_error_;
};

} // namespace lanemap::loc
