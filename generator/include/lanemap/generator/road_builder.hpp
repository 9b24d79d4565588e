#pragma once
// From one OSM way (centreline and layout) to stored roads and marking lines. Pure geometry, no I/O.
#include "lanemap/generator/tags.hpp"
#include "lanemap/map/model.hpp"

#include <optional>
#include <vector>

namespace lanemap::gen {

struct BuiltRoad {
    Road road;                     ///< id unset
    std::vector<Marking> markings; ///< road_id unset; lanes+1 lines, positions 0..lanes
};

struct BuildOptions {
    /// Keep only what lies inside this box: the centreline is cut back far enough that every marking
    /// stays inside too. nullopt keeps everything.
    std::optional<Box> clip;
    double miter_limit = 2.0; ///< see OffsetOptions
};

/// Builds the road (one per piece the clip box leaves) and its markings. Degenerate geometry (fewer
/// than two distinct points) gives no road and a warning.
std::vector<BuiltRoad> build_road(std::int64_t way_id, const std::vector<LonLat>& nodes, const Road& proto,
                                  const BuildOptions& options, Warnings& warnings);

} // namespace lanemap::gen
