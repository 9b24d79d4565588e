#pragma once
// `lanemap generate`: an OSM extract in, a SpatiaLite lane-marking map out, atomically.
#include "lanemap/map/credit.hpp"
#include "lanemap/generator/tags.hpp"
#include "lanemap/generator/paint_rules.hpp"
#include "lanemap/generator/symbols.hpp"
#include "lanemap/generator/transverse.hpp"
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace lanemap::gen {

struct GenerateOptions {
    std::string input;  ///< any file libosmium reads (.osm, .osm.pbf, .osm.bz2, .osm.gz, .opl)
    std::string output; ///< the .sqlite map to write
    DrivingSide driving_side = DrivingSide::right;
    /// The country whose marking rules colour and size the lines (paint_rules.hpp); none: white lines
    /// of kDefaultLineWidth. Recorded as meta country.
    std::optional<PaintRules> paint;
    std::optional<Box> bbox;   ///< clip box; default: the file header's bounds
    /// The core box of a region (`lanemap merge` keeps what it owns); recorded as meta region_core.
    std::optional<Box> region;
    bool clip = true;          ///< false: keep whole ways even beyond the bounds
    bool overwrite = false;    ///< replace an existing output (atomically)
    bool include_service = false;
    bool junctions = true;     ///< false: each way on its own, no graph, no trims (the plain generator)
    /// false: the lane lines only, no paint across the road and no symbols in the lanes (--lines-only)
    bool surface = true;
    /// Threads beside the main one (the reader's decoding pool, the network's per-node and per-piece
    /// work, the empty map made while the file is read): 0 the machine's cores, 1 none beyond one
    /// decoding thread and the main thread. The map is byte for byte the same for every count.
    int threads = 0;
    bool progress = false;     ///< draw osmium's progress bar on stderr
    std::string keep_edits;    ///< a map whose recorded hand edits are re-applied (keep_edits.hpp)
    /// libosmium's node-location index: empty or "flex_mem" (in memory, sparse for extracts, dense for
    /// countries and the planet), or another of node_location_indexes(), optionally ",FILE" for the file
    /// ones (a new file, removed afterwards; without it an anonymous temporary file).
    std::string index;
    /// Whose data the roads are: OpenStreetMap's unless they come from another source (a GDAL vector
    /// source read through a temporary OSM file), written into the map's meta.
    SourceCredit credit = SourceCredit::osm();
    std::string source_name;   ///< the source's file name for the meta; empty: the input's
};

struct GenerateSummary {
    std::int64_t ways_read = 0;
    std::int64_t highways = 0;      ///< ways with a drivable highway tag
    std::int64_t roads_used = 0;    ///< of those, ways that gave at least one road
    std::int64_t roads_written = 0; ///< road rows (a way cut by the bounds gives several)
    std::int64_t markings_written = 0;
    std::int64_t successor_links = 0; ///< markings that run on into another (marking_successors rows)
    std::int64_t outside_bounds = 0;
    std::int64_t junctions = 0;
    std::int64_t tapers = 0;
    std::int64_t smooth_joins = 0;
    std::int64_t through_borders = 0; ///< T junctions, merges and diverges whose through road keeps its far border
    std::int64_t gores = 0;           ///< merges and diverges whose facing borders meet at a gore nose
    std::int64_t carriageway_splits = 0; ///< two-way roads going on as two one-way carriageways
    std::int64_t lane_splits = 0;        ///< one-way roads whose lanes go on as two one-way roads
    TransverseSummary transverse;        ///< stop lines, give-way lines, crossings (transverse.hpp)
    SymbolSummary symbols;               ///< turn arrows, bus and cycle lane symbols (symbols.hpp)
    Warnings warnings;
    std::optional<Box> clip;
    int edits_applied = 0;
    std::vector<std::string> edits_unplaced;
    double seconds = 0.0;
};

/// Throws InputError for bad options or input (before or during reading); on any error the output
/// path is left untouched and no temporary file remains.
/// The node-location indexes --index takes (libosmium's map types compiled in), sorted.
std::vector<std::string> node_location_indexes();

GenerateSummary generate(const GenerateOptions& options);

} // namespace lanemap::gen
