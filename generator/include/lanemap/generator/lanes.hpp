#pragma once
// Tag interpretation: the lanes of a road and its marking lines, from OSM tags. Pure, no I/O.
#include "lanemap/generator/tags.hpp"
#include "lanemap/map/model.hpp"

namespace lanemap::gen {

/// Reads the cross-section of the road tagged `tags`, looking along the way.
/// Lanes come out left to right, markings (lanes+1) left to right with offsets in metres from the OSM
/// centreline (negative left). Malformed values never throw: each adds to `warnings` and falls back
/// as documented in generator/README.md.
LaneLayout interpret_lanes(const Tags& tags, DrivingSide side, Warnings& warnings);

} // namespace lanemap::gen
