#pragma once
// Cutting ways to the map's bounds. Pure geometry, no I/O.
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <vector>

namespace lanemap::gen {

/// A run of a way's nodes, with their ids (negative for points where the bounds cut the way).
struct WayPiece {
    std::vector<std::int64_t> nodes;
    std::vector<LonLat> coords;
};

/// The parts of a way inside `box` shrunk by `margin_m` metres on every side (so that lines offset
/// up to the margin stay inside `box`). `next_cut_id` hands out the negative ids of cut points.
std::vector<WayPiece> clip_way(const std::vector<std::int64_t>& nodes, const std::vector<LonLat>& coords,
                               const Box& box, double margin_m, std::int64_t& next_cut_id);

} // namespace lanemap::gen
