#pragma once
// The lines a camera sees of paint across the road, shared by the map's readers (the localizer's
// segments) and the simulator's paint: a stop or give-way line is its centre line; a crossing at
// signals (style lines) its two edge lines, half its band either side along the road; a zebra's
// stripes run along the road and are left out (they would pass for short lane lines).
#include "lanemap/map/model.hpp"

#include <vector>

namespace lanemap {

/// The lines seen of `t`, each left to right across the road like t.geometry; none for a zebra or a
/// geometry of fewer than two points.
std::vector<std::vector<LonLat>> seen_lines(const TransverseMarking& t);

} // namespace lanemap
