// lanemap validate's checks, one test each on a map built by hand in memory: each finds its own kind
// of fault and nothing else, and a clean map gives no finding.
#include "lanemap/generator/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace lanemap;
using namespace lanemap::gen;

// Metres east and north of (8.5, 47.0) as degrees.
LonLat at(double x, double y) {
    constexpr double m = 111319.49;
    return {8.5 + x / (m * std::cos(47.0 * 3.14159265358979 / 180.0)), 47.0 + y / m};
}

Road road(std::int64_t id, std::int64_t from, std::int64_t to, std::vector<LonLat> g) {
    Road r;
    r.id = id, r.osm_way_id = 1000 + id, r.from_node = from, r.to_node = to, r.geometry = std::move(g);
    r.tags_json = "{}";
    return r;
}

Marking line(std::int64_t id, std::int64_t road, double offset, std::vector<LonLat> g, MarkingKind kind = MarkingKind::middle) {
    Marking m;
    m.id = id, m.road_id = road, m.osm_way_id = 1000 + road, m.offset = offset, m.kind = kind, m.geometry = std::move(g);
    return m;
}

const Box kBox{8.49, 46.99, 8.51, 47.01};

// A way split at node 7: road 1 ends there, road 2 starts; one line each, meeting exactly.
MapContent way_split() {
    MapContent map;
    map.roads = {road(1, 1, 7, {at(0, 0), at(50, 0)}), road(2, 7, 3, {at(50, 0), at(100, 0)})};
    map.markings = {line(1, 1, 0, {at(0, 0), at(50, 0)}), line(2, 2, 0, {at(50, 0), at(100, 0)})};
    return map;
}

std::int64_t count(const ValidationReport& r, const std::string& kind) {
    std::int64_t n = 0;
    for (const auto& f : r.findings) n += f.kind == kind;
    return n;
}

TEST(Validate, CleanMapHasNoFinding) {
    const auto rep = validate(way_split(), {}, kBox);
    EXPECT_TRUE(rep.findings.empty());
    EXPECT_EQ(rep.markings, 2);
}

TEST(Validate, InvalidGeometry) {
    MapContent map = way_split();
    map.markings.push_back(line(3, 1, 1.5, {at(10, 1.5)}));
    Junction j;
    j.id = 4, j.polygon = {at(0, 0), at(1, 0), at(0, 0)};
    map.junctions.push_back(j);
    const auto rep = validate(map, {}, kBox);
    EXPECT_EQ(count(rep, "invalid_geometry"), 2);
    EXPECT_EQ(rep.findings.size(), 2u);
    EXPECT_EQ(rep.error_count(), 2);
}

TEST(Validate, SelfIntersection) {
    MapContent map = way_split();
    // A road of its own (nodes no other road has), whose one line folds across itself.
    map.roads.push_back(road(6, 30, 31, {at(0, 40), at(40, 40)}));
    map.markings.push_back(line(3, 6, 0, {at(0, 40), at(20, 40), at(20, 50), at(10, 35)}));
    const auto rep = validate(map, {}, kBox);
    ASSERT_EQ(rep.findings.size(), 1u);
    EXPECT_EQ(rep.findings[0].kind, "self_intersection");
    EXPECT_EQ(rep.findings[0].level, Level::error);
}

TEST(Validate, CrossingLinesOfOneRoadAreAnError) {
    MapContent map = way_split();
    map.roads.push_back(road(6, 30, 31, {at(0, 40), at(40, 40)}));
    map.markings.push_back(line(3, 6, 1.5, {at(0, 41.5), at(40, 41.5)}));
    map.markings.push_back(line(4, 6, -1.5, {at(0, 38.5), at(20, 38.5), at(40, 43)}));
    const auto rep = validate(map, {}, kBox);
    ASSERT_EQ(rep.findings.size(), 1u);
    EXPECT_EQ(rep.findings[0].kind, "crossing");
    EXPECT_EQ(rep.findings[0].level, Level::error);
    EXPECT_NE(rep.findings[0].detail.find("two lines of one road"), std::string::npos) << rep.findings[0].detail;
}

TEST(Validate, RoadsCrossingWithoutASharedNodeAreAWarningOrOnAnotherLayer) {
    MapContent map = way_split();
    map.roads.push_back(road(5, 20, 21, {at(25, -30), at(25, 30)}));
    map.markings.push_back(line(5, 5, 0, {at(25, -30), at(25, 30)}));
    auto rep = validate(map, {}, kBox);
    ASSERT_EQ(rep.findings.size(), 1u);
    EXPECT_EQ(rep.findings[0].kind, "crossing");
    EXPECT_EQ(rep.findings[0].level, Level::warning);
    map.roads.back().tags_json = R"({"bridge":"yes"})";
    rep = validate(map, {}, kBox);
    EXPECT_TRUE(rep.findings.empty());
}

TEST(Validate, InsideJunction) {
    MapContent map = way_split();
    Junction j;
    j.id = 9, j.osm_node_ids = {3};
    j.polygon = {at(95, -10), at(115, -10), at(115, 10), at(95, 10), at(95, -10)};
    map.junctions.push_back(j);
    // Road 2 ends at node 3 and its line runs 5 m into the area (beyond the 0.5 m tolerance).
    const auto rep = validate(map, {}, kBox);
    ASSERT_EQ(rep.findings.size(), 1u);
    EXPECT_EQ(rep.findings[0].kind, "inside_junction");
    EXPECT_EQ(rep.findings[0].level, Level::error);
    EXPECT_NE(rep.findings[0].detail.find("5.00 m inside junction 9"), std::string::npos) << rep.findings[0].detail;
}

TEST(Validate, GapAtSplit) {
    MapContent map = way_split();
    map.markings[1].geometry = {at(50, 0.3), at(100, 0.3)};
    const auto rep = validate(map, {}, kBox);
    EXPECT_EQ(count(rep, "gap_at_split"), 2); // each end misses the other
    EXPECT_EQ(rep.findings.size(), 2u);
    EXPECT_NE(rep.findings[0].detail.find("0.300 m gap at node 7"), std::string::npos) << rep.findings[0].detail;
}

} // namespace
