#pragma once
// Paint across the road, read from OSM nodes and placed on the built network: stop lines
// (highway=stop, highway=traffic_signals, crossings at signals), give-way lines (highway=give_way) and
// pedestrian crossings (highway=crossing nodes, the road nodes of footway=crossing ways). Pure
// geometry, no I/O; the rules are in generator/README.md.
#include "lanemap/generator/network.hpp"
#include "lanemap/generator/tags.hpp"
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <cstddef>
#include <string>
#include <vector>

namespace lanemap::gen {

/// A node that may put paint across a road, as read (its tags, all of them).
struct FeatureNode {
    std::int64_t id = 0;
    LonLat at;
    Tags tags;
};

/// Whether a stop or give-way line for the traffic in `d` (`both`: all of it) stops the traffic of
/// `lane`: the travel, bus and cycle lanes of that direction and the shared ones, never parking or a
/// shoulder. The line spans the first to the last of them (place_transverse); the Lanelet2 export's
/// regulatory element is theirs.
bool stopped_by(const Lane& lane, Direction d);

/// Whether a node's tags can make paint across a road (what the reader keeps).
bool is_transverse_feature(const Tags& tags);

struct TransverseOptions {
    double setback = 1.0;        ///< metres from where the lane lines end at a junction area back to its stop line
    double line_depth = 0.5;     ///< metres along the road of a stop or give-way line (German RMS: 0.50 m)
    double crossing_depth = 3.0; ///< metres along the road of a crossing whose node has no width (RASt: >= 3 m)
    double gap_before_crossing = 1.0; ///< metres between a crossing's band and the stop line before it
    double match_tolerance = 0.05;    ///< metres: a node lies on a road piece when this close to its line
    double signal_reach = 40.0; ///< metres: untold signals this close to a junction are for the traffic heading for it
    double same_line = 10.0;     ///< metres: two stop lines of one road and direction closer than this are one
};

struct TransverseSummary {
    std::int64_t stop_lines = 0, give_way_lines = 0, crossings = 0;
    std::int64_t unmarked_crossings = 0; ///< crossing=unmarked|no, crossing:markings=no, or untold (skipped)
    std::int64_t off_road = 0;           ///< feature nodes on no drawn road
    std::int64_t no_room = 0;            ///< lines with no room between the junction areas of their road
    std::int64_t merged = 0;             ///< stop lines that another node's line already drew
};

struct PlacedTransverse {
    std::size_t road = 0; ///< index into BuiltNetwork::roads
    TransverseMarking marking; ///< road_id unset
};

/// Places the paint of `nodes` on the roads of `net` (built from `ways`). Directions are the road
/// piece's (the way's): `forward` stops traffic running from the piece's first point to its last.
std::vector<PlacedTransverse> place_transverse(const std::vector<WayInput>& ways, const BuiltNetwork& net,
                                               const std::vector<FeatureNode>& nodes,
                                               const TransverseOptions& options, TransverseSummary& summary);

} // namespace lanemap::gen
