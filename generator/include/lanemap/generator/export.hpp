#pragma once
// `lanemap export`: a map as OSM XML (for JOSM) or RFC 7946 GeoJSON, written atomically.
#include <cstdint>
#include <string>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

enum class ExportFormat { osm_xml, geojson, lanelet2 };

struct ExportOptions {
    std::string output;
    ExportFormat format = ExportFormat::geojson;
    bool roads = false;    ///< also the OSM centrelines
    bool junctions = false; ///< also the junction areas
    bool markings = true;
};

struct ExportSummary {
    std::int64_t markings = 0;
    std::int64_t transverse = 0; ///< stop lines, give-way lines, crossings (with the markings)
    std::int64_t symbols = 0;    ///< turn arrows, bus and cycle lane symbols (with the markings)
    std::int64_t regulatory_elements = 0; ///< Lanelet2 only: traffic lights and signs with their stop lines
    std::int64_t roads = 0;
    std::int64_t junctions = 0;
    std::int64_t nodes = 0; ///< OSM XML only
    std::int64_t lanelets = 0; ///< Lanelet2 only
};

/// Format from the file name: .lanelet2.osm -> Lanelet2, .osm -> OSM XML, .geojson/.json -> GeoJSON;
/// InputError otherwise.
ExportFormat export_format_for(const std::string& path);

ExportSummary export_map(const Store& store, const ExportOptions& options);

} // namespace lanemap::gen
