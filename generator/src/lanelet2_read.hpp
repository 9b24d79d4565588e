#pragma once
// Reading a Lanelet2 map (OSM XML) apart from writing it, so that the fuzz target drives the reader
// and the lane geometry without a database. Private to the generator.
#include "lanemap/map/model.hpp"

#include <osmium/handler.hpp>
#include <osmium/io/file.hpp>
#include <osmium/osm/relation.hpp>
#include <osmium/osm/way.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lanemap::gen::lanelet2 {

struct LineString {
    std::string type, subtype;
    double width = 0; ///< its `width` tag, metres; 0 when untagged or not a number
    std::string color; ///< its `color` tag (Lanelet2's, e.g. white, yellow); empty when untagged
    std::vector<LonLat> geometry;
    std::int64_t first = 0, last = 0; ///< end node ids
};

struct Lanelet {
    std::int64_t id = 0, left = 0, right = 0;
    std::string subtype;
};

/// What the importer takes from the file: every way as a line string, the lanelets with both bounds.
class Collect : public osmium::handler::Handler {
public:
    std::map<std::int64_t, LineString> ways;
    std::map<std::int64_t, int> bounds; ///< way id -> lanelets it bounds
    std::vector<Lanelet> lanelet_list;
    std::int64_t lanelets = 0;

    void way(const osmium::Way& w);
    void relation(const osmium::Relation& r);
};

/// The file read through libosmium (node locations of negative ids too). Throws InputError naming
/// `name` on a file that does not parse or a way that refers to a missing node.
Collect read(const osmium::io::File& file, const std::string& name);

/// The drivable lanelets (subtype road, highway or none) as one-lane roads along their centrelines,
/// in a local frame whose origin is the first line string with two nodes; successors share the end
/// nodes of their bounds. Nothing when no line string has two nodes.
std::vector<Road> lane_roads(const Collect& c);

} // namespace lanemap::gen::lanelet2
