#pragma once
// `lanemap validate`: checks a map for what a generator bug or a bad edit leaves behind.
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

enum class Level { error, warning };

struct Finding {
    Level level = Level::error;
    std::string kind;           ///< crossing, inside_junction, gap_at_split, fold_at_split, self_intersection, invalid_geometry
    std::int64_t marking_id = 0;
    std::int64_t other_id = 0;  ///< the other marking, where there is one
    std::int64_t osm_way_id = 0;
    double lon = 0, lat = 0;    ///< where
    std::string detail;
};

struct ValidationReport {
    std::vector<Finding> findings;
    std::map<std::string, std::int64_t> errors;   ///< by kind
    std::map<std::string, std::int64_t> warnings; ///< by kind
    std::int64_t markings = 0, roads = 0, junctions = 0;
    std::int64_t error_count() const;
};

struct ValidateOptions {
    double gap_tolerance = 0.01;       ///< metres: ends at a way split closer than this meet
    double inside_tolerance = 0.5;     ///< metres of a marking inside a junction area before it counts
};

ValidationReport validate(const Store& store, const ValidateOptions& options = {});

/// What validate() reads of a map, in memory (a test builds one by hand).
struct MapContent {
    std::vector<Road> roads;
    std::vector<Marking> markings;
    std::vector<Junction> junctions;
};

/// The checks, one function each, in this order, each with its own finding kind: invalid_geometry,
/// self_intersection and crossing (one pass over crossing segments), inside_junction, gap_at_split.
/// @param bounds the map's extent (sets the metric plane's scale); an invalid box uses the equator's
ValidationReport validate(const MapContent& map, const ValidateOptions& options, const Box& bounds);

/// The report as JSON: {"counts":{"errors":{...},"warnings":{...}}, "findings":[...]}.
std::string report_json(const ValidationReport& report, int indent = 2);

} // namespace lanemap::gen
