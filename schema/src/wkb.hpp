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
/// SpatiaLite's own BLOB geometry (what GeomFromWKB would store), built directly: saves the parse.
std::string spatialite_linestring(const std::vector<LonLat>& points, int srid);
std::string spatialite_polygon(const std::vector<LonLat>& ring, int srid);
std::string spatialite_point(LonLat p, int srid);

/// SpatiaLite's BLOB geometry read here, every byte checked, so that no SpatiaLite code walks a damaged
/// blob (a bad disk, a bad copy, a tool that wrote it wrongly): the start, end and MBR markers, either
/// byte order, the class (LINESTRING or POLYGON in XY, XYZ, XYM or XYZM; Z and M dropped), counts that
/// fit the blob's size exactly, finite coordinates within the geographic range. Throws DatabaseError
/// saying what is wrong.
std::vector<LonLat> parse_spatialite_linestring(const void* data, std::size_t size);
/// A POINT blob's point, checked the same way.
LonLat parse_spatialite_point(const void* data, std::size_t size);
/// The outer ring of a POLYGON blob, checked the same way.
std::vector<LonLat> parse_spatialite_polygon(const void* data, std::size_t size);

} // namespace lanemap::detail
