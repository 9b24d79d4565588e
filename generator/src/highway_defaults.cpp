#include "lanemap/generator/highway_defaults.hpp"

#include <array>
#include <optional>
#include <utility>

namespace lanemap::gen {
namespace {

// Lane widths: typical values of the German RAA 2008 / RASt 06 cross-sections and the AASHTO
// Green Book (motorways 3.50-3.75 m, rural main roads 3.25-3.50 m, urban streets 2.75-3.25 m).
// Lane counts: the OSM wiki's Key:lanes assumptions (2 for two-way roads, motorway 2 per carriageway,
// links 1), service roads taken as a single shared lane.
constexpr std::array<std::pair<std::string_view, HighwayDefaults>, 18> kTable{{
    {"motorway", {3.75, 4, 2, true, 2.5}},
    {"motorway_link", {3.5, 2, 1, true, 2.0}},
    {"trunk", {3.5, 2, 2, false, 2.0}},
    {"trunk_link", {3.5, 2, 1, false, 1.5}},
    {"primary", {3.5, 2, 1, false, 1.5}},
    {"primary_link", {3.25, 2, 1, false, 1.0}},
    {"secondary", {3.25, 2, 1, false, 1.0}},
    {"secondary_link", {3.25, 2, 1, false, 1.0}},
    {"tertiary", {3.0, 2, 1, false, 1.0}},
    {"tertiary_link", {3.0, 2, 1, false, 1.0}},
    {"unclassified", {3.0, 2, 1, false, 1.0}},
    {"residential", {3.0, 2, 1, false, 1.0}},
    {"living_street", {2.75, 2, 1, false, 0.5}},
    {"service", {3.5, 1, 1, false, 0.5}},
    {"road", {3.0, 2, 1, false, 1.0}},
    {"busway", {3.25, 2, 1, false, 0.5}},
    {"bus_guideway", {3.25, 2, 1, false, 0.5}},
    {"track", {3.0, 1, 1, false, 0.5}},
}};

} // namespace

const HighwayDefaults& highway_defaults(std::string_view highway) {
    for (const auto& [name, d] : kTable) {
        if (name == highway) return d;
    }
    static const HighwayDefaults road = kTable[14].second;
    return road;
}

std::optional<std::string_view> road_highway(std::string_view highway, std::string_view construction,
                                             bool lanes_tagged) {
    // Ways for people on foot, on bicycles or horses, and buildings' insides: no carriageway to paint.
    static constexpr std::array<std::string_view, 17> kNotRoads{
        "footway", "path", "steps", "cycleway", "bridleway", "corridor", "elevator", "platform",
        "bus_stop", "via_ferrata", "ladder", "proposed", "abandoned", "disused", "razed", "planned",
        "no"};
    if (highway.empty()) return std::string_view("road");
    for (auto t : kNotRoads) {
        if (t == highway) return std::nullopt;
    }
    // A pedestrian street or square carries traffic lanes only where a mapper gave it some.
    if (highway == "pedestrian") return lanes_tagged ? std::optional<std::string_view>(highway) : std::nullopt;
    // A road being built is read as the road it will be (osm2lanes does the same).
    if (highway == "construction") {
        if (construction.empty() || construction == "yes") return std::string_view("road");
        return road_highway(construction == "construction" ? "road" : construction, "", lanes_tagged);
    }
    return highway;
}

bool is_drivable(std::string_view h, bool include_service) {
    static constexpr std::array<std::string_view, 13> kTypes{
        "motorway", "motorway_link", "trunk", "trunk_link", "primary", "primary_link", "secondary",
        "secondary_link", "tertiary", "tertiary_link", "unclassified", "residential", "living_street"};
    for (auto t : kTypes) {
        if (t == h) return true;
    }
    return include_service && h == "service";
}

} // namespace lanemap::gen
