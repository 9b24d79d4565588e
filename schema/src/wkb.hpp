#pragma once
// WKB LINESTRING encoding and decoding (little endian, 2D), the bridge to SpatiaLite's
// GeomFromWKB()/AsBinary().
#include "lanemap/map/model.hpp"

#include <string>
#include <vector>

namespace lanemap::detail {

std::string linestring_wkb(const std::vector<LonLat>& points);
/// A POLYGON with one (outer) ring.
std::string polygon_wkb(const std::vector<LonLat>& ring);
/// The outer ring of a POLYGON; throws DatabaseError otherwise.
std::vector<LonLat> parse_polygon_wkb(const void* data, std::size_t size);
/// SpatiaLite's own BLOB geometry (what GeomFromWKB would store), built directly: saves the parse.
std::string spatialite_linestring(const std::vector<LonLat>& points, int srid);
std::string spatialite_polygon(const std::vector<LonLat>& ring, int srid);

/// Throws DatabaseError on anything but a 2D LINESTRING.
std::vector<LonLat> parse_linestring_wkb(const void* data, std::size_t size);

} // namespace lanemap::detail
