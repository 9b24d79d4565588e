// The road network on synthetic ways with known answers: joins across way splits, tapers, junction
// areas and their kinds.
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/network.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "synthetic_ways.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace lanemap;
using namespace lanemap::gen;

namespace {

const LocalProjection kFrame({9.5, 47.1});

WayInput way(std::int64_t id, std::vector<std::int64_t> nodes, std::vector<Point2> pts, Tags tags) {
    return test::make_way(kFrame, id, std::move(nodes), pts, tags);
}

Point2 local(const LonLat& p) { return kFrame.forward(p); }
double dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

const BuiltRoad& road_of(const BuiltNetwork& n, std::int64_t way, std::size_t piece = 0) {
    std::size_t k = 0;
    for (const auto& r : n.roads) {
        if (r.road.osm_way_id == way && k++ == piece) return r;
    }
    throw std::runtime_error("no road for way " + std::to_string(way));
}

double area(const std::vector<LonLat>& ring) {
    double a = 0;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        const auto p = local(ring[i]), q = local(ring[i + 1]);
        a += p.x * q.y - q.x * p.y;
    }
    return std::abs(a) / 2;
}

} // namespace

TEST(Network, WaySplitJoinsWithoutGap) {
    const Tags t{{"highway", "primary"}, {"lanes", "2"}};
    std::vector<WayInput> ways{way(1, {1, 2, 3}, {{0, 0}, {50, 0}, {100, 10}}, t),
                               way(2, {3, 4, 5}, {{100, 10}, {150, 40}, {200, 40}}, t)};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    ASSERT_EQ(net.roads.size(), 2u);
    EXPECT_EQ(net.junctions.size(), 0u);
    EXPECT_EQ(net.smooth_joins, 1);
    const auto& a = road_of(net, 1).markings;
    const auto& b = road_of(net, 2).markings;
    ASSERT_EQ(a.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_LT(dist(local(a[k].geometry.back()), local(b[k].geometry.front())), 0.01) << k;
    }
}

TEST(Network, WaySplitAgainstTheDrawingDirection) {
    // The second way is drawn backwards: its layout is mirrored, the lines still meet.
    const Tags t{{"highway", "primary"}, {"lanes", "3"}, {"lanes:forward", "2"}, {"lanes:backward", "1"}};
    const Tags r{{"highway", "primary"}, {"lanes", "3"}, {"lanes:forward", "1"}, {"lanes:backward", "2"}};
    std::vector<WayInput> ways{way(1, {1, 2, 3}, {{0, 0}, {50, 0}, {100, 10}}, t),
                               way(2, {5, 4, 3}, {{200, 40}, {150, 40}, {100, 10}}, r)};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.smooth_joins, 1);
    const auto& a = road_of(net, 1).markings;
    const auto& b = road_of(net, 2).markings;
    for (const auto& m : a) {
        double best = 1e9;
        for (const auto& n : b) best = std::min(best, dist(local(m.geometry.back()), local(n.geometry.back())));
        EXPECT_LT(best, 0.01);
    }
}

TEST(Network, LaneAddedGetsATaper) {
    std::vector<WayInput> ways{way(1, {1, 2}, {{0, 0}, {200, 0}}, {{"highway", "motorway"}, {"lanes", "2"}}),
                               way(2, {2, 3}, {{200, 0}, {400, 0}}, {{"highway", "motorway"}, {"lanes", "3"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.tapers, 1);
    const auto& a = road_of(net, 1).markings;
    const auto& b = road_of(net, 2).markings;
    // Lateral shift 1.875 m: taper 18.75 m, cut back by half of it on each side.
    EXPECT_NEAR(local(a[0].geometry.back()).x, 200 - 18.75 / 2, 0.05);
    for (const auto& m : b) {
        double best = 1e9;
        for (const auto& n : a) best = std::min(best, dist(local(m.geometry.front()), local(n.geometry.back())));
        EXPECT_LT(best, 0.01); // every new line starts where an old one ended
        EXPECT_NEAR(local(m.geometry[1]).x, 200 + 18.75 / 2, 0.05);
    }
}

TEST(Network, CrossroadsAreaAndTrims) {
    // A primary (7 m) crossing a residential street (6 m) at the origin.
    std::vector<WayInput> ways{way(1, {1, 10, 2}, {{-100, 0}, {0, 0}, {100, 0}}, {{"highway", "primary"}}),
                               way(2, {3, 10, 4}, {{0, -100}, {0, 0}, {0, 100}}, {{"highway", "residential"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    ASSERT_EQ(net.junctions.size(), 1u);
    const auto& j = net.junctions[0];
    EXPECT_EQ(j.kind, JunctionKind::crossroads);
    EXPECT_EQ(j.degree, 4);
    EXPECT_EQ(j.osm_node_ids, std::vector<std::int64_t>{10});
    EXPECT_NEAR(area(j.polygon), 7.0 * 6.0, 2.0);
    ASSERT_EQ(net.roads.size(), 4u);
    // The primary's lines stop at the street's edge (3 m), the street's at the primary's (3.5 m).
    EXPECT_NEAR(local(road_of(net, 1, 0).markings[1].geometry.back()).x, -3.0, 0.05);
    EXPECT_NEAR(local(road_of(net, 1, 1).markings[1].geometry.front()).x, 3.0, 0.05);
    EXPECT_NEAR(local(road_of(net, 2, 0).markings[1].geometry.back()).y, -3.5, 0.05);
}

TEST(Network, TJunctionAndMerge) {
    std::vector<WayInput> t{way(1, {1, 10, 2}, {{-100, 0}, {0, 0}, {100, 0}}, {{"highway", "secondary"}}),
                            way(2, {10, 3}, {{0, 0}, {0, -80}}, {{"highway", "residential"}})};
    Warnings w;
    auto net = build_network(t, {}, w);
    ASSERT_EQ(net.junctions.size(), 1u);
    EXPECT_EQ(net.junctions[0].kind, JunctionKind::T);
    // The side road joins from the south (right of the secondary's drawing direction): the northern
    // border (left, offset -3.25) runs on across the junction to the next piece's border; the middle
    // line and the southern border stop at the area.
    EXPECT_EQ(net.through_borders, 1);
    const auto& west = road_of(net, 1, 0).markings;
    const auto& east = road_of(net, 1, 1).markings;
    ASSERT_EQ(west.size(), 3u);
    EXPECT_LT(dist(local(west[0].geometry.back()), local(east[0].geometry.front())), 0.01);
    EXPECT_NEAR(local(west[0].geometry.back()).y, 3.25, 0.05);
    EXPECT_GT(local(west[0].geometry.back()).x, 2.0);
    EXPECT_LT(local(west[1].geometry.back()).x, -2.0);
    EXPECT_LT(local(west[2].geometry.back()).x, -2.0);
    // A side road at a fine angle (a fork), or a bend in the through road, keeps nothing across.
    std::vector<WayInput> bend{way(1, {1, 10, 2}, {{-100, 0}, {0, 0}, {70, 70}}, {{"highway", "secondary"}}),
                               way(2, {10, 3}, {{0, 0}, {0, -80}}, {{"highway", "residential"}})};
    EXPECT_EQ(build_network(bend, {}, w).through_borders, 0);

    // A slip road joining a two-lane motorway that goes on with three lanes: its lane is the new one,
    // the lines run on (a lane split), no junction.
    std::vector<WayInput> m{way(1, {1, 10}, {{-200, 0}, {0, 0}}, {{"highway", "motorway"}}),
                            way(2, {3, 10}, {{-200, -40}, {-60, -8}, {0, 0}}, {{"highway", "motorway_link"}}),
                            way(3, {10, 4}, {{0, 0}, {200, 0}}, {{"highway", "motorway"}, {"lanes", "3"}})};
    net = build_network(m, {}, w);
    EXPECT_EQ(net.junctions.size(), 0u);
    EXPECT_EQ(net.lane_splits, 1);
    // Joining at a wide angle (45 degrees) it stays a merge.
    m[1] = way(2, {3, 10}, {{-100, -100}, {0, 0}}, {{"highway", "motorway_link"}});
    net = build_network(m, {}, w);
    ASSERT_EQ(net.junctions.size(), 1u);
    EXPECT_EQ(net.junctions[0].kind, JunctionKind::merge);
    EXPECT_EQ(net.lane_splits, 0);
}


TEST(Network, ADrivewayIsItsOwnWidthAlongTheThroughRoad) {
    // A one-lane service road (3.5 m) into a four-lane primary that bends 5 degrees away from its far
    // side: the area is the driveway's width along the primary, not a square of the primary's width
    // (its far side goes nearly straight on: no corner there).
    std::vector<WayInput> t{way(1, {1, 10, 2}, {{-100, 0}, {0, 0}, {100, -8.75}}, {{"highway", "primary"}, {"lanes", "4"}}),
                            way(2, {10, 3}, {{0, 0}, {0, -40}}, {{"highway", "service"}})};
    Warnings w;
    const auto net = build_network(t, {}, w);
    ASSERT_EQ(net.junctions.size(), 1u);
    EXPECT_EQ(net.junctions[0].kind, JunctionKind::T);
    const auto& west = road_of(net, 1, 0).markings;
    const auto& east = road_of(net, 1, 1).markings;
    ASSERT_EQ(west.size(), 5u);
    const double width = west.back().offset - west.front().offset;
    EXPECT_GT(width, 12.0);
    // The middle lines stop at the driveway's edges (1.75 m each side; east a little more, where the
    // bend turns the primary towards the driveway), not at the primary's half width (7 m).
    EXPECT_NEAR(local(west[2].geometry.back()).x, -1.75, 0.1);
    EXPECT_NEAR(local(east[2].geometry.front()).x, 1.75 + 7.0 * std::tan(5.0 * std::numbers::pi / 180.0), 0.1);
    EXPECT_LT(area(net.junctions[0].polygon), 1.25 * 3.5 * width); // 194 m² before
}
TEST(Network, SlipRoadMergeIsAShortAreaAtTheNose) {
    // A one-lane slip road merges into a two-lane motorway that goes on with two lanes, from the right
    // at about 13 degrees. The motorway's lines run on across the node; the slip road's lines stop at
    // the gore's nose, on the motorway's right border, where the area is: a few metres, not the
    // taper back to the node. Its outer border runs on beside the motorway until it meets its edge.
    const Tags mw{{"highway", "motorway"}, {"lanes", "2"}};
    std::vector<WayInput> ways{way(1, {1, 10}, {{-200, 0}, {0, 0}}, mw),
                               way(2, {3, 10}, {{-200, -46}, {0, 0}}, {{"highway", "motorway_link"}}),
                               way(3, {10, 4}, {{0, 0}, {200, 0}}, mw)};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    ASSERT_EQ(net.junctions.size(), 1u);
    EXPECT_EQ(net.junctions[0].kind, JunctionKind::merge);
    EXPECT_EQ(net.gores, 1);
    EXPECT_EQ(net.lane_splits, 0);
    const auto& before = road_of(net, 1).markings;
    const auto& after = road_of(net, 3).markings;
    const auto& slip = road_of(net, 2).markings;
    ASSERT_EQ(before.size(), 3u);
    ASSERT_EQ(after.size(), 3u);
    ASSERT_EQ(slip.size(), 2u);
    // Every motorway line runs on across the node.
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_LT(dist(local(before[k].geometry.back()), {0, before[k].offset > 0 ? -3.75 : before[k].offset < 0 ? 3.75 : 0.0}), 0.01);
        EXPECT_LT(dist(local(before[k].geometry.back()), local(after[k].geometry.front())), 0.01);
    }
    Polyline right_border;
    for (const auto& p : before.back().geometry) right_border.push_back(local(p));
    // The slip road's left border ends at the nose, on the motorway's right border, far from the node
    // (the facing edges meet where the ways are 3.75 + 1.75 m apart: about 24 m out).
    const Point2 nose = local(slip.front().geometry.back());
    EXPECT_LT(distance_to_polyline(right_border, nose), 0.05);
    EXPECT_LT(nose.x, -15.0);
    // Its right border runs on to the motorway's edge, between the nose and the node, without crossing it.
    const Point2 meet = local(slip.back().geometry.back());
    EXPECT_GT(meet.x, nose.x + 5.0);
    EXPECT_LT(meet.x, 0.0);
    EXPECT_NEAR(distance_to_polyline(right_border, meet), 0.02, 0.02);
    for (std::size_t i = 0; i + 1 < slip.back().geometry.size(); ++i)
        for (std::size_t k = 0; k + 1 < right_border.size(); ++k) {
            const auto x = segment_intersection(local(slip.back().geometry[i]), local(slip.back().geometry[i + 1]), right_border[k], right_border[k + 1]);
            EXPECT_FALSE(x.has_value()) << "crosses at " << x->x << ", " << x->y;
        }
    // The area: the slip road's carriageway beside the motorway for the nose's few metres, south of its
    // right border and clear of the node.
    Polyline area;
    for (const auto& p : net.junctions[0].polygon) area.push_back(local(p));
    double perimeter = 0;
    for (std::size_t i = 0; i + 1 < area.size(); ++i) perimeter += dist(area[i], area[i + 1]);
    EXPECT_LT(perimeter, 30.0);
    EXPECT_GT(perimeter, 5.0);
    for (const auto& p : area) {
        EXPECT_LT(p.y, -3.7);
        EXPECT_LT(p.x, nose.x + 11.0);
        EXPECT_GT(p.x, nose.x - 1.0);
    }
}

TEST(Network, MotorwayLanesPartingAreALaneSplit) {
    // A four-lane motorway whose lanes part two and two, the ways 3 degrees apart, drawn inside each
    // other's width for 150 m: no junction; each part's lines start on the motorway's, its inner line on
    // the motorway's middle line (drawn once: the second part's inner line starts where the ways
    // have parted), and beyond the parting they lie where their layouts put them.
    const Tags two{{"highway", "motorway"}, {"lanes", "2"}};
    std::vector<WayInput> ways{way(1, {1, 10}, {{-200, 0}, {0, 0}}, {{"highway", "motorway"}, {"lanes", "4"}}),
                               way(2, {10, 2}, {{0, 0}, {300, 16}}, two), way(3, {10, 3}, {{0, 0}, {300, -16}}, two)};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.junctions.size(), 0u);
    EXPECT_EQ(net.lane_splits, 1);
    const auto& stem = road_of(net, 1).markings;
    ASSERT_EQ(stem.size(), 5u);
    int starting_on_stem = 0;
    for (std::int64_t id : {2, 3}) {
        const auto& part = road_of(net, id).markings;
        ASSERT_EQ(part.size(), 3u);
        for (const auto& m : part) {
            double best = 1e9;
            for (const auto& sm : stem) best = std::min(best, dist(local(m.geometry.front()), local(sm.geometry.back())));
            starting_on_stem += best < 0.001;
            // At the far end the lines lie where the layout puts them.
            const Point2 end = local(m.geometry.back());
            EXPECT_NEAR(dist(end, {300, id == 2 ? 16.0 : -16.0}), std::fabs(m.offset), 0.05);
        }
    }
    EXPECT_EQ(starting_on_stem, 5);
}

TEST(Network, AnExitLaneLeavingIsALaneSplit) {
    // Three lanes: two go on, the right one leaves as an exit at 4 degrees. The parts' inner lines start
    // on the motorway's line between its second and third lane (1.875 m right of its way).
    std::vector<WayInput> ways{way(1, {1, 10}, {{-200, 0}, {0, 0}}, {{"highway", "motorway"}, {"lanes", "3"}}),
                               way(2, {10, 2}, {{0, 0}, {300, 0}}, {{"highway", "motorway"}, {"lanes", "2"}}),
                               way(3, {10, 3}, {{0, 0}, {300, -21}}, {{"highway", "motorway_link"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.junctions.size(), 0u);
    EXPECT_EQ(net.lane_splits, 1);
    const auto& stem = road_of(net, 1).markings;
    const auto& go_on = road_of(net, 2).markings;
    ASSERT_EQ(go_on.size(), 3u);
    for (const auto& m : go_on) {
        double best = 1e9;
        for (const auto& sm : stem) best = std::min(best, dist(local(m.geometry.front()), local(sm.geometry.back())));
        EXPECT_LT(best, 0.001) << "line at " << m.offset;
    }
    EXPECT_NEAR(local(go_on.back().geometry.front()).y, -stem[2].offset, 0.001);
}

TEST(Network, TwoHalvesWideningIntoATollPlazaAreALaneSplit) {
    // Two two-lane halves of a motorway join into eight lanes (the booths): no junction; the halves'
    // lines go on as the plaza's four middle lanes, the two lanes beyond them on each side widen out
    // from the halves' outer borders in a taper.
    const Tags two{{"highway", "motorway"}, {"lanes", "2"}};
    std::vector<WayInput> ways{way(1, {1, 10}, {{-300, 12}, {0, 0}}, two), way(2, {2, 10}, {{-300, -12}, {0, 0}}, two),
                               way(3, {10, 3}, {{0, 0}, {300, 0}}, {{"highway", "motorway"}, {"lanes", "8"}})};
    Warnings w;
    auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.junctions.size(), 0u);
    EXPECT_EQ(net.lane_splits, 1);
    const auto& plaza = road_of(net, 3).markings;
    ASSERT_EQ(plaza.size(), 9u);
    std::vector<double> start_y, offset;
    for (const auto& m : plaza) start_y.push_back(local(m.geometry.front()).y), offset.push_back(m.offset);
    // Offsets run left to right (positive right): lines 2-6 go on from the halves, 0-1 and 7-8 widen.
    for (int i = 2; i <= 6; ++i) EXPECT_NEAR(start_y[i], -offset[i], 0.01) << "line " << i;
    for (int i : {0, 1}) EXPECT_NEAR(start_y[i], start_y[2], 0.01) << "line " << i;
    for (int i : {7, 8}) EXPECT_NEAR(start_y[i], start_y[6], 0.01) << "line " << i;
    // Each widening line reaches its own place within the taper's length (taper_length of its shift).
    const auto& border = plaza[0].geometry;
    const double reach = taper_length(std::fabs(offset[0] - offset[2]));
    bool placed = false;
    for (const auto& p : border)
        if (std::fabs(local(p).x - reach) < 0.5) placed = std::fabs(local(p).y + offset[0]) < 0.01;
    EXPECT_TRUE(placed);
    // A link beside a wider road does not widen this way: it stays a junction (the fork rule's or the area's).
    ways[1] = way(2, {2, 10}, {{-300, -12}, {0, 0}}, {{"highway", "motorway_link"}, {"lanes", "2"}});
    net = build_network(ways, {}, w);
    EXPECT_EQ(net.lane_splits, 0);
}

TEST(Network, RoundaboutEntries) {
    std::vector<Point2> ring;
    std::vector<std::int64_t> ids;
    for (int i = 0; i <= 24; ++i) {
        const double a = 2 * 3.14159265358979 * (i % 24) / 24.0;
        ring.push_back({20 * std::cos(a), 20 * std::sin(a)});
        ids.push_back(100 + i % 24);
    }
    std::vector<WayInput> ways{
        way(1, ids, ring, {{"highway", "secondary"}, {"junction", "roundabout"}, {"lanes", "1"}}),
        way(2, {100, 1}, {{20, 0}, {120, 0}}, {{"highway", "secondary"}}),
        way(3, {112, 2}, {{-20, 0}, {-120, 0}}, {{"highway", "secondary"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    ASSERT_EQ(net.junctions.size(), 2u);
    for (const auto& j : net.junctions) EXPECT_EQ(j.kind, JunctionKind::roundabout);
    // The ring keeps its lines between the entries.
    int ring_lines = 0;
    for (const auto& r : net.roads) {
        if (r.road.osm_way_id == 1) ring_lines += static_cast<int>(r.markings.size());
    }
    EXPECT_EQ(ring_lines, 4);
}

TEST(Network, ShortRoadBetweenJunctionsJoinsThem) {
    // Two crossroads 4 m apart: the 4 m piece lies inside one area.
    std::vector<WayInput> ways{way(1, {1, 10, 11, 2}, {{-100, 0}, {0, 0}, {4, 0}, {100, 0}}, {{"highway", "primary"}}),
                               way(2, {3, 10, 4}, {{0, -100}, {0, 0}, {0, 100}}, {{"highway", "primary"}}),
                               way(3, {5, 11, 6}, {{4, -100}, {4, 0}, {4, 100}}, {{"highway", "primary"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    ASSERT_EQ(net.junctions.size(), 1u);
    EXPECT_EQ(net.junctions[0].osm_node_ids, (std::vector<std::int64_t>{10, 11}));
    EXPECT_EQ(net.junctions[0].degree, 6);
    int inside = 0;
    for (std::size_t i = 0; i < net.roads.size(); ++i) {
        if (net.road_junction[i] >= 0) {
            ++inside;
            EXPECT_TRUE(net.roads[i].markings.empty());
        }
    }
    EXPECT_EQ(inside, 1);
}

TEST(Network, PlainModeKeepsWaysWhole) {
    std::vector<WayInput> ways{way(1, {1, 10, 2}, {{-100, 0}, {0, 0}, {100, 0}}, {{"highway", "primary"}}),
                               way(2, {3, 10, 4}, {{0, -100}, {0, 0}, {0, 100}}, {{"highway", "residential"}})};
    NetworkOptions o;
    o.junctions = false;
    Warnings w;
    const auto net = build_network(ways, o, w);
    EXPECT_EQ(net.roads.size(), 2u);
    EXPECT_TRUE(net.junctions.empty());
}

TEST(Network, PlacementStartAndEndMoveTheLines) {
    // A one-way, two-lane road whose OSM line runs along the left edge at its start and along the
    // right edge at its end.
    std::vector<WayInput> ways{way(1, {1, 2, 3}, {{0, 0}, {50, 0}, {100, 0}},
                                   {{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"},
                                    {"placement:start", "left_of:1"}, {"placement:end", "right_of:2"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    ASSERT_EQ(net.roads.size(), 1u);
    // The lines run parallel to the moved reference line, so where it slants they sit a little off
    // the cross-section: within 3 cm here (3.5 m of shift over 50 m).
    const auto& left = net.roads[0].markings.front().geometry; // position 0, the left border
    EXPECT_NEAR(local(left.front()).y, 0.0, 0.03);   // on the OSM line at the start
    EXPECT_NEAR(local(left.back()).y, 7.0, 0.03);    // 7 m to its left at the end
    const auto& right = net.roads[0].markings.back().geometry;
    EXPECT_NEAR(local(right.front()).y, -7.0, 0.03);
    EXPECT_NEAR(local(right.back()).y, 0.0, 0.03);
    EXPECT_NE(net.roads[0].road.layout.placement.find("placement:start=left_of:1"), std::string::npos);
}

TEST(Network, RightAngleWaySplitWithAShortLastSegment) {
    // Baltimore, node 49504775 (Ward Court into Branchwater Court): a right-angle bend at a way split
    // whose last segment before the node (2.2 m) is shorter than the border's offset (3 m). The inner
    // border's join is folded away; both pieces must still meet at the same point, and neither may
    // run along the other's line.
    const Tags t{{"highway", "residential"}};
    std::vector<WayInput> ways{way(1, {1, 2, 3}, {{-48.08, -2.34}, {-2.24, 0.11}, {0, 0}}, t),
                               way(2, {3, 4}, {{0, 0}, {2.50, -38.18}}, t)};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.smooth_joins, 1);
    const auto& a = road_of(net, 1).markings;
    const auto& b = road_of(net, 2).markings;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        const Point2 end = local(a[k].geometry.back()), start = local(b[k].geometry.front());
        EXPECT_LT(dist(end, start), 0.01) << k;
        // The first way's lines end near the node, not somewhere down the second way.
        EXPECT_GT(end.y, -4.0) << k;
        EXPECT_LT(start.x, 4.0) << k;
    }
}

TEST(Network, TaperAfterASharpBendDoesNotCrossItself) {
    // Monaco, node 268388223 (Avenue Virginie Hériot): a two-way street turns sharply 7 m before it
    // becomes one-way. The taper's lines must not cross the lines they start from.
    std::vector<WayInput> ways{
        way(1, {1, 2, 3, 4}, {{22.76, 62.56}, {15.76, 46.98}, {-3.22, 7.46}, {0, 0}}, {{"highway", "residential"}}),
        way(2, {4, 5, 6, 7, 8}, {{0, 0}, {10.13, -7.24}, {46.0, -30.6}, {53.4, -37.6}, {83.7, -64.0}},
            {{"highway", "residential"}, {"oneway", "yes"}})};
    Warnings w;
    const auto net = build_network(ways, {}, w);
    EXPECT_EQ(net.tapers, 1);
    std::vector<std::vector<Point2>> lines;
    for (const auto& r : net.roads)
        for (const auto& m : r.markings) {
            lines.emplace_back();
            for (const auto& p : m.geometry) lines.back().push_back(local(p));
        }
    for (std::size_t a = 0; a < lines.size(); ++a)
        for (std::size_t b = a + 1; b < lines.size(); ++b)
            for (std::size_t i = 0; i + 1 < lines[a].size(); ++i)
                for (std::size_t k = 0; k + 1 < lines[b].size(); ++k) {
                    const auto x = segment_intersection(lines[a][i], lines[a][i + 1], lines[b][k], lines[b][k + 1]);
                    // Touching at a shared end point is how a taper starts.
                    if (x && std::min({dist(*x, lines[a][i]), dist(*x, lines[a][i + 1])}) > 1e-6 &&
                        std::min({dist(*x, lines[b][k]), dist(*x, lines[b][k + 1])}) > 1e-6) {
                        ADD_FAILURE() << "lines " << a << " and " << b << " cross at " << x->x << ", " << x->y;
                    }
                }
}

// A node where more road ends meet than any real junction has gets a plain area, flagged needs_fix
// with the reason, and a warning; an ordinary crossroads is not flagged.
TEST(Network, ACrowdedNodeIsAPlainAreaFlaggedForReview) {
    std::vector<WayInput> ways;
    Tags t;
    t.set("highway", "residential");
    const int n = 80;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::acos(-1.0) * i / n;
        ways.push_back(way(i + 1, {1, i + 2}, {{0, 0}, {400 * std::cos(a), 400 * std::sin(a)}}, t));
    }
    Warnings warn;
    const auto net = build_network(ways, NetworkOptions{}, warn);
    ASSERT_EQ(net.junctions.size(), 1u);
    const Junction& j = net.junctions[0];
    EXPECT_EQ(j.review_status, ReviewStatus::needs_fix);
    EXPECT_NE(j.review_reason.find("crowded node: 80 road ends"), std::string::npos) << j.review_reason;
    EXPECT_EQ(j.polygon.size(), 33u); // a 32-gon, closed
    EXPECT_EQ(warn.by_kind["junction: crowded node"], 1);
    // Every road still has its lines beyond the area.
    for (int i = 1; i <= n; ++i) EXPECT_FALSE(road_of(net, i).markings.empty());

    std::vector<WayInput> cross;
    for (int i = 0; i < 4; ++i) {
        const double a = std::acos(-1.0) / 2 * i;
        cross.push_back(way(i + 1, {1, i + 2}, {{0, 0}, {100 * std::cos(a), 100 * std::sin(a)}}, t));
    }
    Warnings w2;
    const auto plain = build_network(cross, NetworkOptions{}, w2);
    ASSERT_EQ(plain.junctions.size(), 1u);
    EXPECT_EQ(plain.junctions[0].review_status, ReviewStatus::unreviewed);
    EXPECT_TRUE(plain.junctions[0].review_reason.empty());
}

// A two-way road of four lanes going on as two one-way carriageways of two (a dual carriageway
// begins): no junction at the node; each carriageway's lines start where the two-way road's end,
// its inner line on the two-way road's centre line, and come back to their ways as the ways part.
namespace {
std::vector<WayInput> dual_carriageway_start(int lanes_each_way, int branch_lanes, double part_angle_deg) {
    const Tags two_way{{"highway", "secondary"}, {"lanes", std::to_string(2 * lanes_each_way)}};
    const Tags one_way{{"highway", "secondary"}, {"lanes", std::to_string(branch_lanes)}, {"oneway", "yes"}};
    const double a = part_angle_deg * std::numbers::pi / 180;
    // The two-way road comes from the west; the carriageway for traffic eastbound (the two-way road's
    // right lanes, going on) leaves to the south-east, the westbound one arrives from the north-east.
    return {way(1, {1, 2}, {{-100, 0}, {0, 0}}, two_way),
            way(2, {2, 3}, {{0, 0}, {120 * std::cos(a), -120 * std::sin(a)}}, one_way),
            way(3, {4, 2}, {{120 * std::cos(a), 120 * std::sin(a)}, {0, 0}}, one_way)};
}
} // namespace

TEST(Network, DualCarriagewayStartIsNoJunction) {
    Warnings w;
    const auto net = build_network(dual_carriageway_start(2, 2, 5), {}, w);
    EXPECT_EQ(net.junctions.size(), 0u);
    EXPECT_EQ(net.carriageway_splits, 1);
    const auto& t = road_of(net, 1);
    const auto& east = road_of(net, 2);
    const auto& west = road_of(net, 3);
    ASSERT_EQ(t.markings.size(), 5u);
    ASSERT_EQ(east.markings.size(), 3u);
    // Every line of the eastbound carriageway starts at the end of one of the two-way road's right
    // half (its centre line, lane line and border), to the millimetre.
    for (const auto& m : east.markings) {
        const Point2 start = local(m.geometry.front());
        double best = 1e9;
        for (const auto& tm : t.markings) best = std::min(best, dist(start, local(tm.geometry.back())));
        EXPECT_LT(best, 0.001) << "line at " << m.offset;
    }
    // The westbound carriageway's lines end at the two-way road's left half, but for its inner line,
    // which would lie on the eastbound one's until the ways have parted: it starts there.
    int meeting = 0;
    for (const auto& m : west.markings) {
        const Point2 end = local(m.geometry.back());
        for (const auto& tm : t.markings) meeting += dist(end, local(tm.geometry.back())) < 0.001;
    }
    EXPECT_EQ(meeting, 2);
    // Beyond the parting (the ways as far apart as the two inner lines from them: about 40 m out at 5
    // degrees each) the lines lie where the layout puts them.
    for (const auto& m : east.markings) {
        const Point2 end = local(m.geometry.back());
        const Point2 way_end{120 * std::cos(5 * std::numbers::pi / 180), -120 * std::sin(5 * std::numbers::pi / 180)};
        EXPECT_NEAR(dist(end, way_end), std::fabs(m.offset), 0.01);
    }
}

TEST(Network, ASplitThatChangesTheLaneCountStaysAJunction) {
    Warnings w;
    const auto net = build_network(dual_carriageway_start(2, 3, 5), {}, w);
    EXPECT_EQ(net.carriageway_splits, 0);
    EXPECT_EQ(net.junctions.size(), 1u);
}

TEST(Network, OneWaysLeavingAtAWideAngleAreAJunction) {
    Warnings w;
    const auto net = build_network(dual_carriageway_start(2, 2, 40), {}, w);
    EXPECT_EQ(net.carriageway_splits, 0);
    EXPECT_EQ(net.junctions.size(), 1u);
}
