#pragma once
// The road network: ways split into a graph at shared nodes, junction areas where three or more road
// ends meet, marking lines trimmed at junctions, joined without gaps across way splits and tapered
// where the layout changes. Pure geometry, no I/O.
#include "lanemap/generator/tags.hpp"
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <vector>

namespace lanemap::gen {

struct BuiltRoad {
    /// id unset; tags_json empty: the tags stay with the way (`way`), once for all its pieces, until
    /// the road is written; layout_json empty (the store writes `layout`)
    Road road;
    std::size_t way = 0;           ///< index into the ways the network was built from
    std::vector<Marking> markings; ///< road_id unset; lanes+1 lines, positions 0..lanes
    /// Metres of road.geometry (the whole piece) at its start and end that the lines leave to the
    /// junction areas there.
    double trim_start = 0.0, trim_end = 0.0;
};

/// One drivable way as read, before the graph.
struct WayInput {
    std::vector<std::int64_t> nodes; ///< node ids; negative ids are cuts made by the bounds
    std::vector<LonLat> coords;
    Road proto;            ///< osm_way_id, highway, name, tags, layout
    bool roundabout = false;
};

struct NetworkOptions {
    /// false: every way on its own, as the seed work drew them (no graph, no trims): the baseline
    /// bench/generate compares against.
    bool junctions = true;
    /// Threads for the per-node and per-piece work: 0 the machine's cores (at most 4), else that many
    /// (1: all on the calling thread). The network is the same for any count.
    int threads = 0;
    double miter_limit = 2.0;
    /// A junction trims each road end to where its carriageway edges meet its neighbours'. Roads meeting
    /// at a fine angle (a slip road merging) meet far out and the area then covers the gore, but never
    /// further than max_trim metres; corners beyond it count as missing.
    double max_trim = 150.0;
    /// A trim longer than long_trim_factor x the widest road there adds to the junction's complexity.
    double long_trim_factor = 3.0;
    /// Complexity at or above which a junction starts as needs_fix.
    double needs_fix_score = 10.0;
};

struct BuiltNetwork {
    std::vector<BuiltRoad> roads;    ///< one per graph edge (a way's piece between graph nodes)
    std::vector<int> road_junction;  ///< per road: index into junctions when the road lies inside one, else -1
    std::vector<Junction> junctions;
    std::int64_t tapers = 0;         ///< layout changes at way splits bridged by a taper
    std::int64_t smooth_joins = 0;   ///< way splits joined without a break
    std::int64_t through_borders = 0; ///< T junctions, merges and diverges whose through road keeps its far border
    std::int64_t gores = 0;          ///< merges and diverges whose facing borders meet at a gore nose
    std::int64_t carriageway_splits = 0; ///< two-way roads going on as two one-way carriageways, without a junction
    std::int64_t lane_splits = 0; ///< one-way roads whose lanes go on as two one-way roads, without a junction
};

BuiltNetwork build_network(const std::vector<WayInput>& ways, const NetworkOptions& options, Warnings& warnings);

/// Taper length for a lateral shift of `shift` metres: 10 m per metre, within [10, 60] m.
double taper_length(double shift);

} // namespace lanemap::gen
