#pragma once
// Synthetic OSM ways in a local metric frame, for the network and transverse tests.
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/network.hpp"
#include "lanemap/map/projection.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lanemap::test {

/// A way through local points (metres in `frame`), node ids given, its lanes read from `tags`
/// (right-hand traffic).
inline gen::WayInput make_way(const LocalProjection& frame, std::int64_t id, std::vector<std::int64_t> nodes,
                              const std::vector<Point2>& pts, const gen::Tags& tags) {
    gen::WayInput w;
    w.nodes = std::move(nodes);
    for (const auto& p : pts) w.coords.push_back(frame.reverse(p));
    gen::Warnings warn;
    w.proto.osm_way_id = id;
    w.proto.highway = std::string(tags.get("highway").value_or("residential"));
    w.proto.layout = gen::interpret_lanes(tags, DrivingSide::right, warn);
    w.roundabout = tags.is("junction", "roundabout");
    return w;
}

/// Ways and points in one local frame: way() as make_way, local() and at() between degrees and metres.
struct Synthetic {
    LocalProjection frame;
    gen::WayInput way(std::int64_t id, std::vector<std::int64_t> nodes, const std::vector<Point2>& pts, const gen::Tags& tags) const {
        return make_way(frame, id, std::move(nodes), pts, tags);
    }
    Point2 local(const LonLat& p) const { return frame.forward(p); }
    LonLat at(Point2 p) const { return frame.reverse(p); }
};

} // namespace lanemap::test
