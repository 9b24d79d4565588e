#pragma once
// Lanelet2 maps (OSM XML) in and out.
//
// Import (`lanemap import-lanelet2`): every painted line string of a Lanelet2 map becomes a marking:
// type line_thin / line_thick with subtype solid, dashed, solid_solid, solid_dashed, dashed_solid,
// and stop_line (a solid transverse line: it gives the localizer a longitudinal reference). A line
// that bounds two lanelets is `middle`, one that bounds one lanelet (or none) is `border`. Curbstones,
// road borders, virtual lines, walls and the like are not paint and are left out. Each imported line
// gets a road row of its own (highway=lanelet2, the line string's id) so the map keeps the schema's
// road/marking link; lanes+1 structure is not claimed for imported maps. Each drivable lanelet (subtype
// road or highway) is also kept as a one-lane road along its centreline (highway=lanelet2_lane, no
// markings of its own; successors share the end nodes of their bounds), so that the simulator can
// drive the surveyed map.
//
// Export (`lanemap export MAP.sqlite -o OUT.lanelet2.osm`): per road and lane, a lanelet whose left and
// right bounds are the markings at positions i and i+1 (line_thin, subtype from the style; unpainted
// edges as virtual), with one_way and subtype road; node and way ids negative (JOSM's new objects).
#include <cstdint>
#include <string>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

struct Lanelet2ImportSummary {
    std::int64_t line_strings = 0; ///< ways read
    std::int64_t lanelets = 0;     ///< lanelet relations read
    std::int64_t markings = 0;     ///< markings written
    std::int64_t stop_lines = 0;   ///< stop_line line strings, written as paint across the road
    std::int64_t skipped = 0;      ///< line strings that are not paint
    std::int64_t lanes = 0;        ///< drivable lanelets kept as one-lane roads (for the simulator)
};

/// Reads a Lanelet2 OSM file and writes a new map at `output` (atomically; must not exist unless
/// overwrite). Throws InputError on a bad file or when it holds no painted line.
Lanelet2ImportSummary import_lanelet2(const std::string& input, const std::string& output, bool overwrite);

struct Lanelet2ExportSummary {
    std::int64_t lanelets = 0, ways = 0, nodes = 0;
    std::int64_t transverse = 0; ///< of the ways: stop_line, zebra_marking, pedestrian_marking
    std::int64_t regulatory_elements = 0; ///< traffic_light and traffic_sign, one per stop or give-way line
    std::int64_t symbols = 0;    ///< of the ways: arrow and symbol line strings
};

/// Writes the map's lanes as Lanelet2 OSM XML, atomically.
Lanelet2ExportSummary export_lanelet2(const Store& store, const std::string& output);

} // namespace lanemap::gen
