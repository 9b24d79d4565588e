// Paint across the road on synthetic networks with known answers: where a stop line, a give-way line
// or a crossing lies, which lanes it spans, and which nodes give none.
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/network.hpp"
#include "lanemap/generator/transverse.hpp"
#include "lanemap/map/projection.hpp"
#include "synthetic_ways.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace lanemap;
using namespace lanemap::gen;

namespace {

const test::Synthetic S{LocalProjection({8.43, 49.01})};

FeatureNode node(std::int64_t id, Point2 at, Tags tags) { return {id, S.at(at), std::move(tags)}; }

void expect_at(const LonLat& got, Point2 want, const char* what) {
    const Point2 g = S.local(got);
    EXPECT_NEAR(g.x, want.x, 0.02) << what;
    EXPECT_NEAR(g.y, want.y, 0.02) << what;
}

struct Result {
    std::vector<PlacedTransverse> placed;
    TransverseSummary sum;
    BuiltNetwork net;
};

Result place(const std::vector<WayInput>& ways, const std::vector<FeatureNode>& nodes) {
    Result r;
    Warnings w;
    r.net = build_network(ways, {}, w);
    r.placed = place_transverse(ways, r.net, nodes, {}, r.sum);
    return r;
}

const Tags kResidential{{"highway", "residential"}};

/// A crossroads of two two-way residential streets at (0,0): way 1 west to east, way 2 south to north.
std::vector<WayInput> crossroads() {
    return {S.way(1, {11, 10, 13, 14}, {{-50, 0}, {0, 0}, {25, 0}, {50, 0}}, kResidential),
            S.way(2, {20, 21, 10, 23}, {{0, -50}, {0, -20}, {0, 0}, {0, 50}}, kResidential)};
}

} // namespace

TEST(Transverse, StopSignFacesTheNearerJunctionAcrossItsLanes) {
    const auto r = place(crossroads(), {node(21, {0, -20}, {{"highway", "stop"}})});
    ASSERT_EQ(r.placed.size(), 1u);
    const auto& m = r.placed[0].marking;
    EXPECT_EQ(m.kind, TransverseKind::stop_line);
    EXPECT_EQ(m.style, TransverseStyle::solid);
    EXPECT_EQ(m.direction, Direction::forward); // northbound, towards the junction
    EXPECT_EQ(m.osm_node_id, 21);
    EXPECT_EQ(m.source, "highway=stop");
    ASSERT_EQ(m.geometry.size(), 2u);
    // Across the northbound lane only: from the centre line to the right border, left to right.
    expect_at(m.geometry[0], {0, -20}, "centre end");
    expect_at(m.geometry[1], {3, -20}, "kerb end");
}

TEST(Transverse, TaggedDirectionWins) {
    const auto r = place(crossroads(), {node(21, {0, -20}, {{"highway", "give_way"}, {"direction", "backward"}})});
    ASSERT_EQ(r.placed.size(), 1u);
    const auto& m = r.placed[0].marking;
    EXPECT_EQ(m.kind, TransverseKind::give_way_line);
    EXPECT_EQ(m.style, TransverseStyle::dashed);
    EXPECT_EQ(m.direction, Direction::backward);
    expect_at(m.geometry[0], {-3, -20}, "kerb end (southbound's right is west)");
    expect_at(m.geometry[1], {0, -20}, "centre end");
}

TEST(Transverse, SignalsOnTheJunctionNodeStopEveryEntryAtTheAreaEdge) {
    // With a stop sign already on the south approach: that approach keeps the sign's line.
    const auto r = place(crossroads(), {node(10, {0, 0}, {{"highway", "traffic_signals"}}),
                                        node(21, {0, -20}, {{"highway", "stop"}})});
    ASSERT_EQ(r.placed.size(), 4u);
    EXPECT_EQ(r.sum.stop_lines, 4);
    EXPECT_EQ(r.sum.merged, 1);
    ASSERT_EQ(r.net.junctions.size(), 1u);
    for (const auto& p : r.placed) {
        if (p.marking.osm_node_id != 10) continue;
        // Where the road's lines end, a metre back, and outside the junction area.
        const auto& road = r.net.roads[p.road];
        const Point2 a = S.local(p.marking.geometry[0]), b = S.local(p.marking.geometry[1]);
        const double from_centre = std::max(std::hypot(a.x, a.y), std::hypot(b.x, b.y));
        EXPECT_GT(from_centre, 3.0) << "way " << road.road.osm_way_id;
        EXPECT_LT(from_centre, 20.0) << "way " << road.road.osm_way_id;
        EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 3.0, 0.05) << "one lane wide";
    }
}

TEST(Transverse, ZebraAcrossTheWholeCarriageway) {
    const auto r = place(crossroads(), {node(13, {25, 0}, {{"highway", "crossing"}, {"crossing", "zebra"}})});
    ASSERT_EQ(r.placed.size(), 1u);
    const auto& m = r.placed[0].marking;
    EXPECT_EQ(m.kind, TransverseKind::crossing);
    EXPECT_EQ(m.style, TransverseStyle::zebra);
    EXPECT_EQ(m.direction, Direction::both);
    EXPECT_DOUBLE_EQ(m.depth, 3.0);
    expect_at(m.geometry[0], {25, 3}, "left (north) edge");
    expect_at(m.geometry[1], {25, -3}, "right (south) edge");
}

TEST(Transverse, CrossingKindsFromTheirTags) {
    auto style_of = [](Tags t) -> std::optional<TransverseStyle> {
        const auto r = place(crossroads(), {node(13, {25, 0}, std::move(t))});
        if (r.placed.empty()) return std::nullopt;
        return r.placed[0].marking.style;
    };
    EXPECT_EQ(style_of({{"highway", "crossing"}, {"crossing", "uncontrolled"}}), TransverseStyle::zebra);
    EXPECT_EQ(style_of({{"highway", "crossing"}, {"crossing", "marked"}}), TransverseStyle::zebra);
    EXPECT_EQ(style_of({{"highway", "crossing"}, {"crossing", "traffic_signals"}, {"crossing_ref", "zebra"}}), TransverseStyle::zebra);
    EXPECT_EQ(style_of({{"highway", "crossing"}, {"crossing:markings", "lines"}}), TransverseStyle::lines);
    EXPECT_EQ(style_of({{"highway", "crossing"}, {"crossing", "unmarked"}}), std::nullopt);
    EXPECT_EQ(style_of({{"highway", "crossing"}, {"crossing", "zebra"}, {"crossing:markings", "no"}}), std::nullopt);
    EXPECT_EQ(style_of({{"highway", "crossing"}}), std::nullopt) << "nothing says it is painted";
    const auto r = place(crossroads(), {node(13, {25, 0}, {{"highway", "crossing"}, {"crossing", "unmarked"}})});
    EXPECT_EQ(r.sum.unmarked_crossings, 1);
}

TEST(Transverse, SignalledCrossingOnAOneWayRoadHasItsStopLineBeforeTheBand) {
    const std::vector<WayInput> ways{S.way(5, {50, 51, 52}, {{0, 100}, {40, 100}, {80, 100}},
                                         {{"highway", "tertiary"}, {"oneway", "yes"}, {"lanes", "2"}})};
    const auto r = place(ways, {node(51, {40, 100}, {{"highway", "traffic_signals"}, {"crossing", "traffic_signals"}})});
    ASSERT_EQ(r.placed.size(), 2u);
    const auto& c = r.placed[0].marking;
    EXPECT_EQ(c.kind, TransverseKind::crossing);
    EXPECT_EQ(c.style, TransverseStyle::lines);
    const auto& s = r.placed[1].marking;
    EXPECT_EQ(s.kind, TransverseKind::stop_line);
    EXPECT_EQ(s.direction, Direction::forward);
    // Half the 3 m band and a metre before the node, across both lanes (6 m).
    expect_at(s.geometry[0], {37.5, 103}, "left end");
    expect_at(s.geometry[1], {37.5, 97}, "right end");
}

TEST(Transverse, GiveWayOnATJunctionNodeIsTheMinorRoads) {
    const std::vector<WayInput> ways{
        S.way(6, {60, 61, 62}, {{0, 200}, {50, 200}, {100, 200}}, {{"highway", "primary"}}),
        S.way(7, {63, 61}, {{50, 150}, {50, 200}}, kResidential)};
    const auto r = place(ways, {node(61, {50, 200}, {{"highway", "give_way"}})});
    ASSERT_EQ(r.placed.size(), 1u);
    EXPECT_EQ(r.net.roads[r.placed[0].road].road.osm_way_id, 7);
    EXPECT_EQ(r.placed[0].marking.direction, Direction::forward);
    // stop=all: every entry.
    const auto all = place(ways, {node(61, {50, 200}, {{"highway", "stop"}, {"stop", "all"}})});
    EXPECT_EQ(all.placed.size(), 3u);
}

TEST(Transverse, NodesOffTheRoadsGiveNothing) {
    const auto r = place(crossroads(), {node(99, {10, 10}, {{"highway", "stop"}})});
    EXPECT_TRUE(r.placed.empty());
    EXPECT_EQ(r.sum.off_road, 1);
    EXPECT_TRUE(is_transverse_feature({{"highway", "traffic_signals"}}));
    EXPECT_TRUE(is_transverse_feature({{"crossing", "zebra"}}));
    EXPECT_FALSE(is_transverse_feature({{"railway", "level_crossing"}, {"crossing", "barrier"}}));
    EXPECT_FALSE(is_transverse_feature({{"highway", "bus_stop"}}));
}

TEST(Transverse, AtABendTheLineStandsSquareToBoth) {
    // A stop sign on the corner node of a street that turns 90 degrees: the line bisects the bend.
    const std::vector<WayInput> ways{S.way(8, {80, 81, 82}, {{0, 300}, {30, 300}, {30, 330}}, kResidential)};
    const auto r = place(ways, {node(81, {30, 300}, {{"highway", "stop"}, {"direction", "forward"}})});
    ASSERT_EQ(r.placed.size(), 1u);
    const auto& g = r.placed[0].marking.geometry;
    expect_at(g[0], {30, 300}, "centre end");
    expect_at(g[1], {30 + 3 / std::sqrt(2.0), 300 - 3 / std::sqrt(2.0)}, "kerb end, on the bisector's normal");
}

TEST(Transverse, BeforeACrossingAtAWaySplitIsOnThePieceThatEndsThere) {
    // A signalled crossing on the node where a one-way street's two ways meet: the stop line goes 2.5 m
    // before it, on the first way, not onto the crossing.
    const Tags t{{"highway", "tertiary"}, {"oneway", "yes"}, {"lanes", "2"}};
    const std::vector<WayInput> ways{S.way(9, {90, 91}, {{0, 400}, {40, 400}}, t), S.way(10, {91, 92}, {{40, 400}, {80, 400}}, t)};
    for (const auto& order : {std::vector<std::int64_t>{9, 10}, std::vector<std::int64_t>{10, 9}}) {
        std::vector<WayInput> w;
        for (const auto id : order) w.push_back(ways[id == 9 ? 0 : 1]);
        const auto r = place(w, {node(91, {40, 400}, {{"highway", "traffic_signals"}, {"crossing", "traffic_signals"}})});
        ASSERT_EQ(r.placed.size(), 2u);
        const auto& stop = r.placed[1].marking;
        EXPECT_EQ(stop.kind, TransverseKind::stop_line);
        EXPECT_EQ(r.net.roads[r.placed[1].road].road.osm_way_id, 9);
        expect_at(stop.geometry[0], {37.5, 403}, "left end");
        expect_at(stop.geometry[1], {37.5, 397}, "right end");
    }
}
