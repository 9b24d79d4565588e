#include "road_handler.hpp"

#include "lanemap/generator/clip.hpp"
#include "lanemap/generator/highway_defaults.hpp"
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/way_repeats.hpp"

#include <osmium/io/any_input.hpp>
#include <osmium/memory/buffer.hpp>

#include <algorithm>
#include <memory>
#include <string>
#include <string_view>

namespace lanemap::gen {

bool is_road_way(const osmium::Way& way, bool include_service) {
    const char* highway = way.tags()["highway"];
    if (!highway || !is_drivable(highway, include_service)) return false;
    // Areas drawn as highways are squares, not roads.
    const char* area = way.tags()["area"];
    return !(area && std::string_view(area) == "yes");
}

std::unique_ptr<osmium::io::Reader> open_reader(const osmium::io::File& file, osmium::osm_entity_bits::type entities, osmium::thread::Pool* pool) {
    return pool ? std::make_unique<osmium::io::Reader>(file, *pool, entities, osmium::io::read_meta::no)
                : std::make_unique<osmium::io::Reader>(file, entities, osmium::io::read_meta::no);
}

std::vector<osmium::object_id_type> road_node_ids(const std::string& file, bool include_service, osmium::thread::Pool* pool) {
    const auto reader = open_reader(osmium::io::File(file), osmium::osm_entity_bits::way, pool);
    std::vector<osmium::object_id_type> ids;
    while (osmium::memory::Buffer buffer = reader->read()) {
        for (const auto& w : buffer.select<osmium::Way>()) {
            if (!is_road_way(w, include_service)) continue;
            for (const auto& n : w.nodes()) ids.push_back(n.ref());
        }
    }
    reader->close();
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    ids.shrink_to_fit();
    return ids;
}

void RoadNodeLocations::node(const osmium::Node& n) {
    const auto id = n.id();
    // Sorted files: walk on; otherwise (or after a step back) search.
    if (cursor_ > 0 && cursor_ <= ids_.size() && ids_[cursor_ - 1] >= id) cursor_ = static_cast<std::size_t>(std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
    while (cursor_ < ids_.size() && ids_[cursor_] < id) ++cursor_;
    if (cursor_ < ids_.size() && ids_[cursor_] == id) locations_[cursor_++] = n.location();
}

void RoadNodeLocations::way(osmium::Way& w) const {
    if (!is_road_way(w, include_service_)) return;
    for (auto& n : w.nodes()) {
        const auto it = std::lower_bound(ids_.begin(), ids_.end(), n.ref());
        if (it != ids_.end() && *it == n.ref()) n.set_location(locations_[static_cast<std::size_t>(it - ids_.begin())]);
    }
}

void RoadHandler::way(const osmium::Way& way) {
    ++sum_.ways_read;
    if (!is_road_way(way, opt_.include_service)) return;
    const char* highway = way.tags()["highway"];
    ++sum_.highways;

    ids_.clear();
    coords_.clear();
    for (const auto& n : way.nodes()) {
        if (!n.location().valid()) {
            sum_.warnings.add("way: missing nodes",
                              "way " + std::to_string(way.id()) + " refers to node " + std::to_string(n.ref()));
            return;
        }
        ids_.push_back(n.ref());
        coords_.push_back({n.location().lon(), n.location().lat()});
    }
    Tags tags;
    for (const auto& t : way.tags()) tags.set(t.key(), t.value());
    WayInput in;
    in.proto.osm_way_id = way.id();
    in.proto.highway = highway;
    if (const char* name = way.tags()["name"]) in.proto.name = name;
    in.proto.tags_json = tags.to_json();
    in.proto.layout = interpret_lanes(tags, opt_.driving_side, sum_.warnings);
    if (opt_.paint) apply_paint_rules(in.proto.layout, *opt_.paint, highway);
    in.roundabout = tags.is("junction", "roundabout") || tags.is("junction", "circular");
    if (coords_.size() < 2) {
        sum_.warnings.add("way: degenerate geometry", "way " + std::to_string(way.id()) + " has fewer than 2 nodes");
        return;
    }
    auto once = drop_repeated_segments(ids_, coords_);
    if (once.dropped > 0) {
        sum_.warnings.add("way: segment twice",
                          "way " + std::to_string(way.id()) + " passes the segment " + std::to_string(once.first_from) +
                              "-" + std::to_string(once.first_to) + " again (" + std::to_string(once.dropped) +
                              " passes left out)");
    }
    bool kept = false;
    for (std::size_t i = 0; i < once.pieces.size(); ++i) {
        // The last piece takes the way itself: nearly every way is one piece, and is not copied.
        WayInput w = i + 1 == once.pieces.size() ? std::move(in) : in;
        w.nodes = std::move(once.pieces[i].nodes);
        w.coords = std::move(once.pieces[i].coords);
        kept = add_piece(std::move(w)) || kept;
    }
    if (!kept) ++sum_.outside_bounds;
}

bool RoadHandler::add_piece(WayInput in) {
    if (!clip_) {
        ways_.push_back(std::move(in));
        return true;
    }
    // Miter joins reach at most miter_limit times the offset from the centreline.
    const double margin = 2.0 * in.proto.layout.max_abs_offset() + 0.5;
    auto pieces = clip_way(in.nodes, in.coords, *clip_, margin, next_cut_id_);
    for (auto& piece : pieces) {
        WayInput w = in;
        w.nodes = std::move(piece.nodes);
        w.coords = std::move(piece.coords);
        ways_.push_back(std::move(w));
    }
    return !pieces.empty();
}

} // namespace lanemap::gen
