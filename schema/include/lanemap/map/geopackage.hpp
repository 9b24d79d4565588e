#pragma once
// A lane map as a GeoPackage (GDAL's default vector format), written and read through GDAL/OGR: the
// layers roads, markings (lines) and junctions (polygons) with every column, each feature's FID its
// row id, and the tables meta, edits and marking_successors as GeoPackage attribute tables. lanemap
// works on SpatiaLite: `generate -o MAP.gpkg` writes its map through write_geopackage, and
// Store::open reads a GeoPackage map through read_geopackage into a temporary SpatiaLite file (read
// only: a GeoPackage is saved as .sqlite to edit it).
#include <string>

namespace lanemap {

class Store;

/// Whether `path` is a GeoPackage (an SQLite file whose application id is 'GPKG').
bool is_geopackage(const std::string& path);

/// Writes `store`'s map as a new GeoPackage at `path` (which must not exist). Throws lanemap::Error.
void write_geopackage(const Store& store, const std::string& path);

/// Reads the lanemap map in the GeoPackage `gpkg` into a new SpatiaLite map at `sqlite_path`. Throws
/// InputError "not a lanemap map (a GeoPackage without lanemap's meta)" for another GeoPackage, and
/// for one whose layers lack lanemap's columns.
void read_geopackage(const std::string& gpkg, const std::string& sqlite_path);

} // namespace lanemap
