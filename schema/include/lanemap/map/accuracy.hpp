#pragma once
// How far a map's lines may lie from the paint on the road: one error shared by the lines of a
// stretch (a map drawn off the paint, a lane width the tags do not give), which a localizer must not
// take for the car's own error. Written into the map's meta by what made it, carried into the tiles.
#include <map>
#include <optional>
#include <string>

namespace lanemap {

class Store;

struct LineAccuracy {
    double across_m = 0.10;   ///< 1-sigma across the road, metres, > 0
    double along_m = 0.5;     ///< 1-sigma along the road (stop lines, dash ends), metres, > 0
    double heading_deg = 0.3; ///< 1-sigma of the lines' direction, degrees, > 0

    /// A map derived from OpenStreetMap: ways drawn decimetres off the paint and bending away from
    /// it by tenths of a degree over tens of metres, lane widths from defaults (KITTI 0001: 0.36 m).
    static LineAccuracy osm() { return {0.10, 0.5, 0.3}; }
    /// A surveyed HD map (Lanelet2 from mobile mapping): centimetres.
    static LineAccuracy surveyed() { return {0.02, 0.02, 0.02}; }
};

/// The meta (or MBTiles metadata) keys: accuracy_across_m, accuracy_along_m, accuracy_heading_deg.
void write_accuracy(const LineAccuracy& a, std::map<std::string, std::string>& meta);
/// The same into a map's meta table.
void write_accuracy(const LineAccuracy& a, Store& store);
/// From meta; nullopt when a key is missing or not a positive number (an older map).
std::optional<LineAccuracy> read_accuracy(const std::map<std::string, std::string>& meta);

} // namespace lanemap
