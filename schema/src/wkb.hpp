#pragma once
// WKB LINESTRING encoding and decoding (little endian, 2D), the bridge to SpatiaLite's
// GeomFromWKB()/AsBinary().
#include "lanemap/map/model.hpp"

#include <string>
#include <vector>

namespace lanemap::detail {

std::string linestring_wkb(const std::vector<LonLat>& points);
/// Throws DatabaseError on anything but a 2D LINESTRING.
std::vector<LonLat> parse_linestring_wkb(const void* data, std::size_t size);

} // namespace lanemap::detail
