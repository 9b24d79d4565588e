#pragma once
// Road centrelines from any GDAL vector source (GeoJSON, GeoPackage, Shapefile, ...) as OSM ways, so
// that `lanemap generate` can build lanes for roads that come with imagery rather than from OSM.
// Attribute fields become tags through a mapping: "FIELD=TAG" copies the value,
// "FIELD=TAG:V1=W1,V2=W2" translates values (unlisted values are dropped). Lines that share an end
// point share a node, so the road graph joins them.
#include <map>
#include <string>
#include <vector>

namespace lanemap::gen {

struct FieldMapping {
    std::string field, tag;
    std::map<std::string, std::string> values; ///< empty: copy
};

/// Parses "FIELD=TAG" or "FIELD=TAG:V1=W1,V2=W2"; InputError otherwise.
FieldMapping parse_field_mapping(const std::string& spec);

/// Whether libosmium reads `path` (by extension); anything else is tried as a GDAL vector source.
bool is_osm_file(const std::string& path);

/// Writes the source's line features as OSM XML at `osm_path` (coordinates reprojected to WGS84).
/// `tags` are set on every way unless a mapped field gives them. Returns the number of ways.
/// Throws InputError when GDAL cannot open the source or it has no lines.
long vector_to_osm(const std::string& source, const std::vector<FieldMapping>& fields, const std::map<std::string, std::string>& tags,
                   const std::string& osm_path);

} // namespace lanemap::gen
