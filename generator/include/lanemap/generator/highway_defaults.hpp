#pragma once
// What a road of a given highway type is assumed to have when its tags are silent.
#include <optional>
#include <string_view>

namespace lanemap::gen {

struct HighwayDefaults {
    double lane_width;     ///< metres per travel lane
    int two_way_lanes;     ///< lanes of an untagged two-way road (1 = a single shared lane)
    int oneway_lanes;      ///< lanes of an untagged one-way road
    bool implied_oneway;   ///< motorway, motorway_link
    double shoulder_width; ///< metres, where a shoulder is tagged without a width
};

/// The table is documented in generator/README.md. Unknown types get highway=road's values.
const HighwayDefaults& highway_defaults(std::string_view highway);

/// The highway type whose carriageway a way has, or nullopt for ways that have none: paths, footways,
/// steps, cycleways, bridleways, corridors, platforms, lifecycle prefixes' values (`proposed`,
/// `abandoned`, ...), and `pedestrian` unless `lanes_tagged` (a `lanes` or `lanes:*` tag).
/// `highway=construction` is read as its `construction=*` value (`road` when that is missing); a
/// missing highway (empty) as `road`; any other value as itself (unknown types take `road`'s
/// defaults in highway_defaults()).
std::optional<std::string_view> road_highway(std::string_view highway, std::string_view construction,
                                             bool lanes_tagged);

/// Types the generator draws: motorway..residential and their links, living_street, unclassified;
/// service only with `include_service`.
bool is_drivable(std::string_view highway, bool include_service);

} // namespace lanemap::gen
