#pragma once
// Polygon union through GEOS (the engine SpatiaLite itself uses), for junction areas.
#include "lanemap/map/geometry.hpp"

#include <vector>

namespace lanemap::gen {

/// The outer ring (counter-clockwise, closed) of the union of the given rings, each made valid first.
/// Where the union falls apart into several pieces, the largest is kept and the rest reported in
/// `pieces`. Empty when nothing has area.
Polyline union_outline(const std::vector<Polyline>& rings, int* pieces = nullptr);

/// GEOS' validity of the ring as a polygon (closed, simple, no spikes or pinches).
bool is_valid_polygon(const Polyline& ring);

} // namespace lanemap::gen
