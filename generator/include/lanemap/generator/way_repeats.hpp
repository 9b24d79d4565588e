#pragma once
// A way that passes one of its own segments again (OSM's "way contains segment twice": a mapper's
// slip, or a way drawn back and forth over the same nodes). Every graph step after it assumes a
// segment is travelled once; drawn twice, each pass is a road on top of the other, and a way that
// zig-zags over ten nodes thousands of times makes every node a junction of thousands of arms.
// Pure function, no I/O.
#include "lanemap/generator/clip.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lanemap::gen {

struct RepeatedSegments {
    /// The way without the passes again: runs of consecutive segments each travelled the first time
    /// (one piece when nothing repeats; pieces of fewer than 2 nodes are left out).
    std::vector<WayPiece> pieces;
    std::size_t dropped = 0; ///< segments left out because an earlier one joined the same two nodes
    std::int64_t first_from = 0, first_to = 0; ///< the node ids of the first segment left out
};

/// `nodes` and `coords` are a way's node ids and locations (the same length). A segment repeats when
/// an earlier segment of the same way joins the same two node ids, in either direction. A closed ring
/// (last node = first) travels each segment once and is kept whole; a segment from a node to itself
/// (the same id twice in a row) is not a segment and is left out without counting.
RepeatedSegments drop_repeated_segments(const std::vector<std::int64_t>& nodes, const std::vector<LonLat>& coords);

} // namespace lanemap::gen
