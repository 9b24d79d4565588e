// Turn arrows and lane symbols on synthetic networks with known answers: which lanes get an arrow,
// where it stands before the stop line or the lines' end, its bearing, and where bus and cycle lane
// symbols begin and repeat.
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/network.hpp"
#include "lanemap/generator/symbols.hpp"
#include "lanemap/generator/transverse.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "synthetic_ways.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace lanemap;
using namespace lanemap::gen;

namespace {

const test::Synthetic S{LocalProjection({8.43, 49.01})};

struct Result {
    BuiltNetwork net;
    std::vector<PlacedTransverse> lines;
    std::vector<PlacedSymbol> symbols;
    SymbolSummary sum;
};

Result place(const std::vector<WayInput>& ways, const std::vector<FeatureNode>& nodes = {}) {
    Result r;
    Warnings w;
    r.net = build_network(ways, {}, w);
    TransverseSummary ts;
    r.lines = place_transverse(ways, r.net, nodes, {}, ts);
    r.symbols = place_symbols(r.net, r.lines, {}, r.sum);
    return r;
}

/// The middle of lane i of a layout, as an offset from the centreline.
double lane_middle(const LaneLayout& lay, int i) {
    return (lay.markings[static_cast<std::size_t>(i)].offset + lay.markings[static_cast<std::size_t>(i) + 1].offset) / 2.0;
}

/// How far the lines of road piece r stop short of its end (its trim there).
double trim_end(const Result& r, std::size_t road) { return r.net.roads[road].trim_end; }

/// A crossroads at (0,0): way 1 west to east, way 2 south to north with `north` tags.
std::vector<WayInput> crossroads(Tags south_north, Tags west_east = {{"highway", "residential"}}) {
    return {S.way(1, {11, 10, 14}, {{-60, 0}, {0, 0}, {60, 0}}, west_east),
            S.way(2, {20, 21, 10, 23}, {{0, -60}, {0, -30}, {0, 0}, {0, 60}}, south_north)};
}

} // namespace

TEST(Symbols, TurnArrowsStandBeforeTheStopLine) {
    const Tags tags{{"highway", "residential"}, {"lanes", "3"}, {"lanes:forward", "2"}, {"lanes:backward", "1"},
                    {"turn:lanes:forward", "left|through;right"}};
    const auto r = place(crossroads(tags), {{21, S.at({0, -30}), Tags{{"highway", "stop"}}}});
    ASSERT_EQ(r.lines.size(), 1u);
    ASSERT_EQ(r.symbols.size(), 2u);
    EXPECT_EQ(r.sum.arrows, 2);
    const auto& lay = r.net.roads[r.symbols[0].road].road.layout;
    const char* want[] = {"left", "through;right"};
    for (int k = 0; k < 2; ++k) {
        const auto& y = r.symbols[static_cast<std::size_t>(k)].symbol;
        EXPECT_EQ(y.kind, SymbolKind::arrow);
        EXPECT_EQ(y.value, want[k]);
        EXPECT_EQ(y.direction, Direction::forward);
        EXPECT_NEAR(std::fmod(y.bearing + 180.0, 360.0) - 180.0, 0.0, 0.1); // north
        EXPECT_DOUBLE_EQ(y.length, 5.0);
        const Point2 at = S.local(y.at);
        // 3 m gap before the stop line (0.5 m deep, its middle at the node), the arrow 5 m long.
        EXPECT_NEAR(at.y, -30.0 - 0.25 - 3.0 - 2.5, 0.05) << k;
        EXPECT_NEAR(at.x, lane_middle(lay, y.lane), 0.05) << k;
        EXPECT_EQ(lay.lanes[static_cast<std::size_t>(y.lane)].direction, Direction::forward);
    }
    EXPECT_LT(S.local(r.symbols[0].symbol.at).x, S.local(r.symbols[1].symbol.at).x); // left lane left
}

TEST(Symbols, WithoutAStopLineArrowsStandBeforeTheLinesEnd) {
    const Tags tags{{"highway", "residential"}, {"oneway", "yes"}, {"lanes", "2"}, {"turn:lanes", "left|right"}};
    const auto r = place(crossroads(tags));
    ASSERT_EQ(r.symbols.size(), 2u);
    const std::size_t road = r.symbols[0].road;
    EXPECT_EQ(r.net.roads[road].road.to_node, 10); // the piece entering the junction
    const double end = -trim_end(r, road);
    for (const auto& s : r.symbols) EXPECT_NEAR(S.local(s.symbol.at).y, end - 1.0 - 3.0 - 2.5, 0.05);
    EXPECT_EQ(r.symbols[0].symbol.value, "left");
    EXPECT_EQ(r.symbols[1].symbol.value, "right");
}

TEST(Symbols, BackwardLanesPointTheOtherWay) {
    // Way 1 east of the junction: its backward lanes drive west into it; west of it they drive away.
    const Tags we{{"highway", "residential"}, {"lanes", "3"}, {"lanes:forward", "1"}, {"lanes:backward", "2"},
                  {"turn:lanes:backward", "left|through"}};
    const auto r = place(crossroads({{"highway", "residential"}}, we));
    ASSERT_EQ(r.symbols.size(), 2u);
    for (const auto& s : r.symbols) {
        EXPECT_EQ(s.symbol.direction, Direction::backward);
        EXPECT_NEAR(s.symbol.bearing, 270.0, 0.1);
        EXPECT_GT(S.local(s.symbol.at).x, 0.0); // the east piece
        EXPECT_GE(S.local(s.symbol.at).y, -0.01); // westbound lanes: the way's left, north with right-hand traffic
    }
    // Listed left to right for the westbound driver: "left" is the lane nearer the centre line.
    const auto& left = r.symbols[0].symbol.value == "left" ? r.symbols[0] : r.symbols[1];
    const auto& through = &left == &r.symbols[0] ? r.symbols[1] : r.symbols[0];
    EXPECT_EQ(through.symbol.value, "through");
    EXPECT_LT(S.local(left.symbol.at).y, S.local(through.symbol.at).y);
}

TEST(Symbols, NoArrowWhereTheApproachIsTooShort) {
    // A 9 m approach: its lines end a few metres from the start, no room for 5 m + 3 m.
    const Tags tags{{"highway", "residential"}, {"oneway", "yes"}, {"turn:lanes", "left"}};
    std::vector<WayInput> ways{S.way(1, {11, 10, 14}, {{-60, 0}, {0, 0}, {60, 0}}, {{"highway", "residential"}}),
                               S.way(2, {20, 10}, {{0, -9}, {0, 0}}, tags)};
    const auto r = place(ways);
    EXPECT_TRUE(r.symbols.empty());
    EXPECT_EQ(r.sum.no_room, 1);
}

TEST(Symbols, CycleLaneSymbolsBeginAndRepeat) {
    const Tags tags{{"highway", "residential"}, {"oneway", "yes"}, {"cycleway:right", "lane"}};
    const auto r = place({S.way(1, {1, 2}, {{0, 0}, {300, 0}}, tags)});
    ASSERT_EQ(r.symbols.size(), 3u);
    const double first = 5.0 + 0.9;
    const auto& lay = r.net.roads[0].road.layout;
    for (std::size_t k = 0; k < 3; ++k) {
        const auto& y = r.symbols[k].symbol;
        EXPECT_EQ(y.kind, SymbolKind::bicycle);
        EXPECT_EQ(lay.lanes[static_cast<std::size_t>(y.lane)].type, LaneType::bicycle);
        EXPECT_NEAR(S.local(y.at).x, first + 100.0 * static_cast<double>(k), 0.05);
        EXPECT_NEAR(S.local(y.at).y, -lane_middle(lay, y.lane), 0.05);
        EXPECT_NEAR(y.bearing, 90.0, 0.1);
    }
    EXPECT_EQ(r.sum.bicycle, 3);
}

TEST(Symbols, ABusLaneGoingOnAcrossAWaySplitIsNotMarkedAgain) {
    const Tags bus{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"busway:right", "lane"}};
    const Tags bike{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"cycleway:right", "lane"}};
    const auto same = place({S.way(1, {1, 2}, {{0, 0}, {80, 0}}, bus), S.way(2, {2, 3}, {{80, 0}, {160, 0}}, bus)});
    ASSERT_EQ(same.symbols.size(), 1u);
    EXPECT_EQ(same.symbols[0].symbol.kind, SymbolKind::bus);
    EXPECT_EQ(same.symbols[0].symbol.value, "BUS");
    EXPECT_NEAR(S.local(same.symbols[0].symbol.at).x, 5.0 + 1.5, 0.05);
    // A cycle lane beginning where the bus lane ends gets its symbol there.
    const auto other = place({S.way(1, {1, 2}, {{0, 0}, {80, 0}}, bus), S.way(2, {2, 3}, {{80, 0}, {160, 0}}, bike)});
    ASSERT_EQ(other.symbols.size(), 2u);
    EXPECT_EQ(other.symbols[1].symbol.kind, SymbolKind::bicycle);
    // Where the cycle lane's lines begin: past the taper from the bus lane's layout.
    const double taper = other.net.roads[other.symbols[1].road].trim_start;
    EXPECT_GT(taper, 0.0);
    EXPECT_NEAR(S.local(other.symbols[1].symbol.at).x, 80.0 + taper + 5.0 + 0.9, 0.05);
}

TEST(Lanes, TurnLanesAreReadPerLane) {
    Warnings w;
    const auto lay = interpret_lanes(Tags{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "3"},
                                          {"turn:lanes", "left| through ;right|none"}},
                                     DrivingSide::right, w);
    ASSERT_EQ(lay.lanes.size(), 3u);
    EXPECT_EQ(lay.lanes[0].turn, "left");
    EXPECT_EQ(lay.lanes[1].turn, "through;right");
    EXPECT_EQ(lay.lanes[2].turn, "");
    EXPECT_EQ(w.total(), 0);
    // Unknown parts are dropped with a warning; a list of the wrong length is ignored with one.
    Warnings w2;
    const auto bad = interpret_lanes(Tags{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"turn:lanes", "left;sideways|through"}},
                                     DrivingSide::right, w2);
    EXPECT_EQ(bad.lanes[0].turn, "left");
    EXPECT_EQ(w2.by_kind.count("turn:lanes: unknown value"), 1u);
    Warnings w3;
    const auto wrong = interpret_lanes(Tags{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"turn:lanes", "left|through|right"}},
                                       DrivingSide::right, w3);
    EXPECT_EQ(wrong.lanes[0].turn, "");
    EXPECT_EQ(w3.by_kind.count("turn:lanes: wrong number of lanes"), 1u);
    // turn: every lane of the way's direction.
    Warnings w4;
    const auto all = interpret_lanes(Tags{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"turn", "through"}}, DrivingSide::right, w4);
    EXPECT_EQ(all.lanes[0].turn, "through");
    EXPECT_EQ(all.lanes[1].turn, "through");
}
