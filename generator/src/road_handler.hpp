#pragma once
// What `lanemap generate` takes from an extract: the drivable ways with their node locations, their
// lanes interpreted, passes over their own segments left out, cut to the bounds. A libosmium handler
// of its own so that the fuzz target drives exactly what generate reads. Private to the generator.
#include "lanemap/generator/generate.hpp"
#include "lanemap/generator/network.hpp"

#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/reader.hpp>
#include <osmium/osm/node.hpp>
#include <osmium/thread/pool.hpp>
#include <osmium/osm/way.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lanemap::gen {

// flex_mem keeps a sparse index for extracts and switches to a dense array once the node ids are
// dense enough (country and planet files): the right choice for any size that fits in memory.
using LocationIndex = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;
using LocationHandler = osmium::handler::NodeLocationsForWays<LocationIndex>;

/// Whether `generate` draws the way: a drivable highway that is not an area (a square).
bool is_road_way(const osmium::Way& way, bool include_service);

/// --index road_nodes: the locations of the roads' nodes only (a few per cent of an extract's nodes),
/// for an input whose every node would not fit. The ids come from a first pass over the ways
/// (road_node_ids); the second pass stores those nodes' locations as they go by and gives them to
/// the roads. Other ways get none (nothing else needs them).
class RoadNodeLocations : public osmium::handler::Handler {
public:
    /// `ids`: sorted, unique.
    RoadNodeLocations(std::vector<osmium::object_id_type> ids, bool include_service)
        : ids_(std::move(ids)), locations_(ids_.size()), include_service_(include_service) {}
    void node(const osmium::Node& n);
    void way(osmium::Way& w) const;
    /// As NodeLocationsForWays after ignore_errors(): a missing node leaves its location invalid
    /// (the road handler warns); this index never throws for one.
    void ignore_errors() {}

private:
    std::vector<osmium::object_id_type> ids_;
    std::vector<osmium::Location> locations_;
    std::size_t cursor_ = 0; ///< nodes come in id order: the next id to look at
    bool include_service_;
};

/// A reader of `file`'s `entities`, without metadata (lanemap never uses it, and skipping it halves
/// decoding), decoding on `pool` (libosmium's default pool when null).
std::unique_ptr<osmium::io::Reader> open_reader(const osmium::io::File& file, osmium::osm_entity_bits::type entities, osmium::thread::Pool* pool);

/// The first pass of --index road_nodes: the sorted node ids of every road way in `file`.
/// `pool`: the decoding threads (libosmium's default pool when null).
std::vector<osmium::object_id_type> road_node_ids(const std::string& file, bool include_service, osmium::thread::Pool* pool = nullptr);

/// Collects the drivable ways with their node locations, cut to the bounds.
class RoadHandler : public osmium::handler::Handler {
public:
    /// `clip`: the bounds to cut to, or none; `sum` counts ways and collects warnings; `ways` receives
    /// the roads. All three must outlive the handler.
    RoadHandler(const GenerateOptions& opt, const std::optional<Box>& clip, GenerateSummary& sum,
                std::vector<WayInput>& ways)
        : opt_(opt), clip_(clip), sum_(sum), ways_(ways) {}

    void way(const osmium::Way& way);

private:
    /// The piece cut to the bounds and kept; false when nothing of it is inside.
    bool add_piece(WayInput piece);

    const GenerateOptions& opt_;
    const std::optional<Box>& clip_;
    GenerateSummary& sum_;
    std::vector<WayInput>& ways_;
    std::vector<std::int64_t> ids_;
    std::vector<LonLat> coords_;
    std::int64_t next_cut_id_ = -1;
};

} // namespace lanemap::gen
