// Tag interpretation: counts, directions, widths, placement, styles, malformed values.
#include "lanemap/generator/lanes.hpp"

#include <gtest/gtest.h>

using namespace lanemap;
using namespace lanemap::gen;

namespace {

LaneLayout read(Tags t, DrivingSide side = DrivingSide::right, Warnings* w = nullptr) {
    Warnings local;
    return interpret_lanes(t, side, w ? *w : local);
}

std::string dirs(const LaneLayout& l) {
    std::string s;
    for (const auto& lane : l.lanes) s += to_string(lane.direction).substr(0, 1);
    return s;
}

std::string styles(const LaneLayout& l) {
    std::string s;
    for (const auto& m : l.markings) s += std::string(s.empty() ? "" : " ") + std::string(to_string(m.style));
    return s;
}

} // namespace

TEST(Lanes, MarkingsAreLanesPlusOneBordersOutside) {
    for (const char* hw : {"motorway", "primary", "residential", "service", "living_street", "unknown_type"}) {
        const auto l = read({{"highway", hw}});
        ASSERT_EQ(l.markings.size(), l.lanes.size() + 1) << hw;
        EXPECT_EQ(l.markings.front().kind, MarkingKind::border);
        EXPECT_EQ(l.markings.back().kind, MarkingKind::border);
        for (std::size_t i = 1; i + 1 < l.markings.size(); ++i) EXPECT_EQ(l.markings[i].kind, MarkingKind::middle);
    }
}

TEST(Lanes, TwoWayDefaultIsCentredWithSolidCentre) {
    const auto l = read({{"highway", "primary"}});
    EXPECT_EQ(dirs(l), "bf");
    EXPECT_DOUBLE_EQ(l.markings[0].offset, -3.5);
    EXPECT_DOUBLE_EQ(l.markings[1].offset, 0.0);
    EXPECT_DOUBLE_EQ(l.markings[2].offset, 3.5);
    EXPECT_EQ(styles(l), "solid solid solid");
}

TEST(Lanes, DrivingSideLeftMirrors) {
    const auto l = read({{"highway", "primary"}, {"lanes", "4"}}, DrivingSide::left);
    EXPECT_EQ(dirs(l), "ffbb");
    EXPECT_EQ(styles(l), "solid dashed solid dashed solid");
}

TEST(Lanes, DirectionalCounts) {
    const auto l = read({{"highway", "primary"}, {"lanes", "5"}, {"lanes:forward", "3"}, {"lanes:backward", "2"}});
    EXPECT_EQ(dirs(l), "bbfff");
    EXPECT_EQ(l.forward, 3);
    EXPECT_EQ(l.backward, 2);
    EXPECT_DOUBLE_EQ(l.markings.front().offset, -8.75);
}

TEST(Lanes, OnlyOneDirectionalCountGiven) {
    EXPECT_EQ(dirs(read({{"highway", "primary"}, {"lanes", "4"}, {"lanes:backward", "1"}})), "bfff");
    EXPECT_EQ(dirs(read({{"highway", "primary"}, {"lanes", "3"}, {"lanes:forward", "1"}})), "bbf");
}

TEST(Lanes, BothWaysCentreLane) {
    const auto l = read({{"highway", "secondary"}, {"lanes", "3"}, {"lanes:both_ways", "1"}});
    EXPECT_EQ(dirs(l), "bbf");
    ASSERT_EQ(l.lanes[1].direction, Direction::both);
    EXPECT_EQ(styles(l), "solid solid_dashed dashed_solid solid");
}

TEST(Lanes, OnewayForms) {
    for (const char* v : {"yes", "true", "1"}) EXPECT_EQ(read({{"highway", "primary"}, {"oneway", v}}).oneway, 1) << v;
    for (const char* v : {"-1", "reverse"}) {
        const auto l = read({{"highway", "primary"}, {"oneway", v}});
        EXPECT_EQ(l.oneway, -1);
        EXPECT_EQ(dirs(l), "b");
    }
    for (const char* v : {"no", "false", "0"}) EXPECT_EQ(read({{"highway", "primary"}, {"oneway", v}}).oneway, 0) << v;
}

TEST(Lanes, ImpliedOneway) {
    EXPECT_EQ(read({{"highway", "motorway"}}).oneway, 1);
    EXPECT_EQ(dirs(read({{"highway", "motorway"}})), "ff");
    EXPECT_EQ(read({{"highway", "motorway_link"}}).oneway, 1);
    EXPECT_EQ(read({{"highway", "secondary"}, {"junction", "roundabout"}}).oneway, 1);
    EXPECT_EQ(read({{"highway", "motorway"}, {"oneway", "no"}}).oneway, 0);
}

TEST(Lanes, OnewayForOtherModesIgnored) {
    const auto l = read({{"highway", "residential"}, {"oneway:bicycle", "no"}, {"oneway:bus", "yes"}});
    EXPECT_EQ(l.oneway, 0);
    EXPECT_EQ(dirs(l), "bf");
}

TEST(Lanes, UnknownOnewayValueWarns) {
    Warnings w;
    const auto l = read({{"highway", "primary"}, {"oneway", "perhaps"}}, DrivingSide::right, &w);
    EXPECT_EQ(l.oneway, 0);
    EXPECT_EQ(w.by_kind["oneway: unknown value"], 1);
}

TEST(Lanes, MalformedCountsWarnAndFallBack) {
    for (const char* v : {"abc", "-1", "2;3", "0", "1.5"}) {
        Warnings w;
        const auto l = read({{"highway", "primary"}, {"lanes", v}}, DrivingSide::right, &w);
        EXPECT_EQ(dirs(l), "bf") << v;
        EXPECT_EQ(w.total(), 1) << v;
    }
}

TEST(Lanes, WidthTagScalesTravelLanes) {
    const auto l = read({{"highway", "residential"}, {"width", "5,5"}});
    EXPECT_DOUBLE_EQ(l.width, 5.5);
    EXPECT_DOUBLE_EQ(l.lanes[0].width, 2.75);
    EXPECT_DOUBLE_EQ(l.markings.front().offset, -2.75);
}

TEST(Lanes, WidthInFeet) {
    const auto l = read({{"highway", "residential"}, {"width", "24'"}});
    EXPECT_NEAR(l.width, 7.3152, 1e-9);
}

TEST(Lanes, EstWidthUsedWithoutWidth) {
    EXPECT_DOUBLE_EQ(read({{"highway", "residential"}, {"est_width", "8"}}).width, 8.0);
    EXPECT_DOUBLE_EQ(read({{"highway", "residential"}, {"est_width", "8"}, {"width", "6"}}).width, 6.0);
}

TEST(Lanes, MalformedWidthWarnsAndKeepsDefault) {
    Warnings w;
    const auto l = read({{"highway", "residential"}, {"width", "wide"}}, DrivingSide::right, &w);
    EXPECT_DOUBLE_EQ(l.width, 6.0);
    EXPECT_EQ(w.by_kind["width: malformed value"], 1);
}

TEST(Lanes, WidthLanes) {
    const auto l = read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "3"}, {"width:lanes", "3|3|3.75"}});
    ASSERT_EQ(l.lanes.size(), 3u);
    EXPECT_DOUBLE_EQ(l.lanes[2].width, 3.75);
    EXPECT_DOUBLE_EQ(l.width, 9.75);
}

TEST(Lanes, WidthLanesBackwardIsListedAgainstTheWay) {
    const auto l = read({{"highway", "primary"}, {"lanes:forward", "1"}, {"lanes:backward", "2"},
                         {"width:lanes:backward", "3|4"}});
    // Backward lanes read left to right in their own direction: "3|4" puts the 4 m lane at the frame's left.
    EXPECT_DOUBLE_EQ(l.lanes[0].width, 4.0);
    EXPECT_DOUBLE_EQ(l.lanes[1].width, 3.0);
}

TEST(Lanes, WrongNumberOfPerLaneEntriesWarns) {
    Warnings w;
    read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"width:lanes", "3|3|3"}}, DrivingSide::right, &w);
    EXPECT_EQ(w.by_kind["width:lanes: wrong number of lanes"], 1);
}

TEST(Lanes, PlacementOnOneway) {
    const Tags base{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}};
    auto with = [&](const char* v) {
        Tags t = base;
        t.set("placement", v);
        return read(t);
    };
    EXPECT_DOUBLE_EQ(with("left_of:1").markings.front().offset, 0.0);
    EXPECT_DOUBLE_EQ(with("middle_of:1").markings.front().offset, -1.75);
    EXPECT_DOUBLE_EQ(with("right_of:1").markings.front().offset, -3.5);
    EXPECT_DOUBLE_EQ(with("right_of:2").markings.back().offset, 0.0);
    EXPECT_EQ(with("right_of:1").placement, "placement=right_of:1");
}

TEST(Lanes, PlacementForwardAndBackward) {
    const Tags base{{"highway", "primary"}, {"lanes", "3"}, {"lanes:forward", "2"}, {"lanes:backward", "1"}};
    Tags f = base;
    f.set("placement:forward", "left_of:1");
    // bff: the OSM line lies at the left edge of the first forward lane, the centre line.
    EXPECT_DOUBLE_EQ(read(f).markings[1].offset, 0.0);
    Tags b = base;
    b.set("placement:backward", "left_of:1");
    // A backward lane's left is the frame's right: the same centre line.
    EXPECT_DOUBLE_EQ(read(b).markings[1].offset, 0.0);
    Tags b2 = base;
    b2.set("placement:backward", "right_of:1");
    EXPECT_DOUBLE_EQ(read(b2).markings[0].offset, 0.0);
}

TEST(Lanes, PlacementMalformedOrMissingLaneWarns) {
    for (const char* v : {"left_of", "left_of:x", "over:1", "right_of:5"}) {
        Warnings w;
        const auto l = read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"placement", v}},
                            DrivingSide::right, &w);
        EXPECT_DOUBLE_EQ(l.markings.front().offset, -3.5) << v;
        EXPECT_EQ(w.total(), 1) << v;
    }
}

TEST(Lanes, BusLanesFromBusway) {
    const auto l = read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "3"}, {"busway:right", "lane"}});
    EXPECT_EQ(l.lanes.back().type, LaneType::bus);
    EXPECT_EQ(styles(l), "solid dashed solid solid");
}

TEST(Lanes, BusLaneAddedWhenLanesUntagged) {
    const auto l = read({{"highway", "primary"}, {"busway", "lane"}});
    ASSERT_EQ(l.lanes.size(), 4u);
    EXPECT_EQ(l.lanes.front().type, LaneType::bus);
    EXPECT_EQ(l.lanes.back().type, LaneType::bus);
}

TEST(Lanes, ContraflowBusLane) {
    const auto l = read({{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "3"}, {"lanes:forward", "2"},
                         {"lanes:backward", "1"}, {"lanes:bus:backward", "1"}});
    EXPECT_EQ(dirs(l), "bff");
    EXPECT_EQ(l.lanes[0].type, LaneType::bus);
}

TEST(Lanes, BicycleParkingShoulderOccupyTheCarriageway) {
    const auto l = read({{"highway", "secondary"}, {"cycleway:right", "lane"}, {"parking:lane:right", "parallel"},
                         {"shoulder:left", "yes"}});
    ASSERT_EQ(l.lanes.size(), 5u);
    EXPECT_EQ(l.lanes[0].type, LaneType::shoulder);
    EXPECT_EQ(l.lanes[3].type, LaneType::bicycle);
    EXPECT_EQ(l.lanes[4].type, LaneType::parking);
    // Unpainted edges beyond shoulder and parking; a solid line between bicycle and travel lanes.
    EXPECT_EQ(styles(l), "none solid solid solid solid none");
}

TEST(Lanes, NewParkingScheme) {
    const auto l = read({{"highway", "residential"}, {"parking:both", "lane"}, {"parking:both:orientation", "diagonal"}});
    ASSERT_EQ(l.lanes.size(), 4u);
    EXPECT_DOUBLE_EQ(l.lanes[0].width, 4.5);
}

TEST(Lanes, ContraflowCycleLaneOnOneway) {
    const auto l = read({{"highway", "residential"}, {"oneway", "yes"}, {"oneway:bicycle", "no"}, {"cycleway:left", "lane"}});
    ASSERT_EQ(l.lanes.size(), 2u);
    EXPECT_EQ(l.lanes[0].type, LaneType::bicycle);
    EXPECT_EQ(l.lanes[0].direction, Direction::backward);
}

TEST(Lanes, OvertakingAndChangeLanes) {
    EXPECT_EQ(styles(read({{"highway", "primary"}, {"overtaking", "yes"}})), "solid dashed solid");
    // Right-hand traffic: the centre line's left half faces backward traffic.
    EXPECT_EQ(styles(read({{"highway", "primary"}, {"overtaking:forward", "yes"}})), "solid solid_dashed solid");
    EXPECT_EQ(styles(read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "3"}, {"change:lanes", "no|not_right|yes"}})),
              "solid solid_dashed solid_dashed solid");
    EXPECT_EQ(styles(read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"change:lanes", "not_right|yes"}})),
              "solid solid_dashed solid");
    EXPECT_EQ(styles(read({{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "3"}, {"change:lanes", "no|not_left|yes"}})),
              "solid solid dashed solid");
}

TEST(Lanes, LaneMarkingsNo) {
    EXPECT_EQ(styles(read({{"highway", "residential"}, {"lane_markings", "no"}})), "none none none");
    EXPECT_EQ(styles(read({{"highway", "living_street"}})), "none none none");
}

TEST(Lanes, SingleLaneServiceRoad) {
    const auto l = read({{"highway", "service"}});
    EXPECT_EQ(dirs(l), "b");
    EXPECT_EQ(l.lanes[0].direction, Direction::both);
    EXPECT_EQ(l.both_ways, 1);
}

// Untagged, the way lies on the middle of the traffic lanes, not of the whole width: parking, cycle
// lanes and shoulders on one side widen the road outward (the real KITTI drive's Haid-und-Neu-Strasse,
// lanes=4 with parking:lane:left, has its way on the painted centre line).
TEST(Lanes, WayLiesInTheMiddleOfTheTrafficLanes) {
    const auto l = read({{"highway", "secondary"}, {"lanes", "4"}, {"parking:lane:left", "parallel"}});
    ASSERT_EQ(l.markings.size(), 6u);
    // The centre line (between the directions) is at offset 0; the parking strip is beyond the left border of traffic.
    EXPECT_NEAR(l.markings[3].offset, 0.0, 1e-9);
    EXPECT_NEAR(-l.markings[1].offset, l.markings[5].offset, 1e-9);
    EXPECT_LT(l.markings[0].offset, l.markings[1].offset - 1.5); // offsets grow to the right
    // Both sides alike: the middle of the whole width, as before.
    const auto both = read({{"highway", "secondary"}, {"lanes", "2"}, {"cycleway", "lane"}});
    EXPECT_NEAR(both.markings.front().offset, -both.markings.back().offset, 1e-9);
}

namespace {

std::string types(const LaneLayout& l) {
    std::string s;
    for (const auto& lane : l.lanes) s += std::string(s.empty() ? "" : " ") + std::string(to_string(lane.type));
    return s;
}

} // namespace

TEST(Lanes, WaysWithoutACarriagewayHaveNoLanes) {
    for (const char* hw : {"footway", "path", "steps", "cycleway", "bridleway", "corridor", "platform", "proposed",
                           "pedestrian"}) {
        const auto l = read({{"highway", hw}});
        EXPECT_TRUE(l.lanes.empty()) << hw;
        EXPECT_TRUE(l.markings.empty()) << hw;
    }
    // A pedestrian street mapped with lanes has them (a bus or delivery lane through a precinct).
    const auto p = read({{"highway", "pedestrian"}, {"lanes", "1"}, {"oneway", "yes"}});
    EXPECT_EQ(dirs(p), "f");
    ASSERT_EQ(p.markings.size(), 2u);
}

TEST(Lanes, ConstructionIsReadAsTheRoadBeingBuilt) {
    const auto l = read({{"highway", "construction"}, {"construction", "motorway"}});
    EXPECT_EQ(dirs(l), "ff"); // motorway: implied one-way, two lanes
    EXPECT_DOUBLE_EQ(l.lanes[0].width, 3.75);
    const auto r = read({{"highway", "construction"}, {"lanes", "1"}, {"oneway", "yes"}});
    EXPECT_EQ(dirs(r), "f");
    EXPECT_TRUE(read({{"highway", "construction"}, {"construction", "footway"}}).lanes.empty());
}

TEST(Lanes, DeprecatedOppositeBusway) {
    // osm2lanes "busway=opposite_lane, deprecated": on a two-way road the bus lane is the oncoming one.
    const auto l = read({{"highway", "road"}, {"lanes", "2"}, {"busway", "opposite_lane"}}, DrivingSide::left);
    EXPECT_EQ(dirs(l), "fb");
    EXPECT_EQ(types(l), "travel bus");
    // On a one-way road it is a contraflow bus lane, counted in `lanes`.
    const auto o = read({{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "3"}, {"busway", "opposite_lane"}});
    EXPECT_EQ(dirs(o), "bff");
    EXPECT_EQ(types(o), "bus travel travel");
    EXPECT_EQ(o.forward, 2);
    EXPECT_EQ(o.backward, 1);
    // The sided form, and untagged lanes: the road's one lane plus the bus lane.
    const auto s = read({{"highway", "residential"}, {"oneway", "yes"}, {"busway:left", "opposite_lane"}});
    EXPECT_EQ(dirs(s), "bf");
    EXPECT_EQ(types(s), "bus travel");
    // Against the way (oneway=-1) the contraflow lane lies on the other side.
    const auto r = read({{"highway", "residential"}, {"oneway", "-1"}, {"busway", "opposite_lane"}});
    EXPECT_EQ(dirs(r), "bf");
    EXPECT_EQ(types(r), "travel bus");
}

TEST(Lanes, BusLaneCountsDoNotAddToNamedLanes) {
    // osm2lanes way 490351863 (Kurfuerstendamm): psv:lanes names the middle lane; lanes:psv=1 says
    // there is one, so the kerb lane stays a travel lane.
    const auto l = read({{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "3"}, {"lanes:psv", "1"},
                         {"psv:lanes", "yes|designated|yes"}, {"vehicle:lanes", "yes|no|yes"}});
    EXPECT_EQ(types(l), "travel bus travel");
    // A count with no lane named still takes the kerb lane.
    const auto k = read({{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "3"}, {"lanes:psv", "1"}});
    EXPECT_EQ(types(k), "travel travel bus");
}

TEST(Lanes, LaneClosedToTrafficButOpenToBusesIsABusLane) {
    // access:lanes=no with bus:lanes=yes (the form of osm2lanes way 679636490, without its lanes:bus).
    const auto l = read({{"highway", "secondary"}, {"lanes", "3"}, {"lanes:forward", "2"}, {"lanes:backward", "1"},
                         {"access:lanes:backward", "no"}, {"bus:lanes:backward", "yes"}});
    EXPECT_EQ(types(l), "bus travel travel");
    // Closed to everything: not a bus lane.
    const auto c = read({{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "2"}, {"motor_vehicle:lanes", "yes|no"}});
    EXPECT_EQ(types(c), "travel travel");
}

TEST(Lanes, BicycleLanesListedAmongTheMotorLanes) {
    // osm2lanes "Neukoelln Cycle Path" (way 276795234): the backward lists have three entries for two
    // motor lanes, the middle one a bicycle lane; cycleway:both=lane's left lane is that one.
    Warnings w;
    const auto l = read({{"highway", "secondary"}, {"lanes", "3"}, {"lanes:backward", "2"}, {"lanes:forward", "1"},
                         {"bicycle:lanes:backward", "yes|designated|yes"}, {"cycleway:both", "lane"},
                         {"cycleway:lanes:backward", "no|lane|no"}, {"vehicle:lanes:backward", "yes|no|yes"},
                         {"width:lanes:backward", "3|1.5|3"}, {"width:lanes:forward", "6"}},
                        DrivingSide::right, &w);
    EXPECT_EQ(types(l), "travel bicycle travel travel bicycle");
    EXPECT_EQ(dirs(l), "bbbff");
    EXPECT_EQ(l.backward, 2);
    EXPECT_EQ(l.forward, 1);
    EXPECT_DOUBLE_EQ(l.lanes[0].width, 3.0);
    EXPECT_DOUBLE_EQ(l.lanes[1].width, 1.5);
    EXPECT_DOUBLE_EQ(l.lanes[3].width, 6.0);
    EXPECT_EQ(w.total(), 0) << "the lists fit once the bicycle lane is in";
    // The bicycle lane between motor lanes is bounded by solid lines.
    EXPECT_EQ(l.markings[1].style, MarkingStyle::solid);
    EXPECT_EQ(l.markings[2].style, MarkingStyle::solid);
    // A list one entry longer with no lane it could be: ignored, with a warning.
    Warnings w2;
    const auto bad = read({{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "2"}, {"bicycle:lanes", "yes|yes|yes"}},
                          DrivingSide::right, &w2);
    EXPECT_EQ(types(bad), "travel travel");
    EXPECT_EQ(w2.by_kind.count("bicycle:lanes: wrong number of lanes"), 1u);
}

// The cases of osm2lanes' full public test set (a-b-street/osm2lanes data/tests.yml) that the shared
// subset (../shared/data/lanes) lacks, on the motor lanes (travel and bus, left to right, with their
// direction), as test_osm2lanes compares them.
TEST(Lanes, Osm2LanesFullSetBeyondTheSharedCases) {
    struct Case {
        const char* name;
        Tags tags;
        DrivingSide side;
        const char* motor; ///< "t:f" travel forward, "b:b" bus backward, ...
    };
    const auto L = DrivingSide::left, R = DrivingSide::right;
    const std::vector<Case> cases{
        {"tertiary road (way 3981656)", {{"highway", "tertiary"}}, L, "t:f t:b"},
        {"steps (way 40297361)", {{"highway", "steps"}}, R, ""},
        {"sidewalk=right (forward)", {{"highway", "road"}, {"lanes", "1"}, {"oneway", "yes"}, {"sidewalk", "right"}}, R, "t:f"},
        {"sidewalk:left=yes", {{"highway", "road"}, {"lanes", "1"}, {"oneway", "yes"}, {"sidewalk:left", "yes"}}, L, "t:f"},
        {"cycleway=lane oneway=yes", {{"highway", "road"}, {"lanes", "2"}, {"oneway", "yes"}, {"cycleway:left", "lane"}}, R, "t:f t:f"},
        {"cycleway:BACKWARD=lane (way 49207928)", {{"highway", "residential"}, {"cycleway:right", "lane"}, {"sidewalk", "both"}}, L, "t:f t:b"},
        {"cycleway=opposite_track", {{"highway", "road"}, {"lanes", "1"}, {"oneway", "yes"}, {"cycleway", "opposite_track"}}, R, "t:f"},
        {"cycleway=opposite_lane, deprecated", {{"highway", "road"}, {"lanes", "1"}, {"oneway", "yes"}, {"cycleway", "opposite_lane"}}, R, "t:f"},
        {"advisory lane, cycleway:left:oneway=yes (way 25745877 modified)",
         {{"highway", "residential"}, {"oneway", "yes"}, {"oneway:bicycle", "no"}, {"cycleway:left", "lane"},
          {"cycleway:left:lane", "advisory"}, {"cycleway:left:oneway", "yes"}, {"cycleway:right", "no"}}, R, "t:f"},
        {"busway:both=lane", {{"highway", "road"}, {"lanes", "4"}, {"busway:both", "lane"}}, R, "b:b t:b t:f b:f"},
        {"busway=opposite_lane, deprecated", {{"highway", "road"}, {"lanes", "2"}, {"busway", "opposite_lane"}}, L, "t:f b:b"},
        {"busway=* and lanes:bus=* (way 988980354)", {{"highway", "primary"}, {"busway", "lane"}, {"lanes:bus", "2"}, {"sidewalk", "both"}}, R, "b:b t:b t:f b:f"},
        {"construction", {{"highway", "construction"}, {"construction", "road"}, {"lanes", "1"}, {"oneway", "yes"}}, L, "t:f"},
        {"oneway=no (way 777565028)", {{"highway", "residential"}, {"oneway", "no"}, {"sidewalk", "both"}}, L, "t:f t:b"},
        {"5 lanes", {{"highway", "road"}, {"lanes", "5"}}, R, "t:b t:b t:f t:f t:f"},
        {"Rue Gabriel Peri (way 13859146)", {{"highway", "secondary"}, {"busway:both", "lane"}, {"lanes", "4"}}, R, "b:b t:b t:f b:f"},
        {"Kurfuerstendamm (way 490351863)",
         {{"highway", "secondary"}, {"cycleway:right", "share_busway"}, {"lanes", "3"}, {"lanes:psv", "1"}, {"oneway", "yes"},
          {"psv:lanes", "yes|designated|yes"}, {"turn:lanes", "left;through|none|right"}, {"vehicle:lanes", "yes|no|yes"}}, R, "t:f b:f t:f"},
        {"maxspeed:lanes, no highway", {{"lanes", "3"}, {"oneway", "yes"}, {"maxspeed:lanes", "100|100|80"}}, R, "t:f t:f t:f"},
        {"Bus lanes wiki: share_busway", {{"highway", "secondary"}, {"oneway", "yes"}, {"lanes", "3"}, {"busway:right", "lane"}, {"cycleway", "share_busway"}}, R, "t:f t:f b:f"},
    };
    for (const auto& c : cases) {
        const auto l = read(c.tags, c.side);
        std::string got;
        for (const auto& lane : l.lanes) {
            if (lane.type != LaneType::travel && lane.type != LaneType::bus) continue;
            got += std::string(got.empty() ? "" : " ") + (lane.type == LaneType::bus ? "b:" : "t:") + std::string(to_string(lane.direction)).substr(0, 1);
        }
        EXPECT_EQ(got, c.motor) << c.name;
    }
}

TEST(Lanes, ContraflowCycleLaneOfAWayOneWayAgainstItsDrawing) {
    // oneway=-1: traffic runs against the way, so its oncoming side (the contraflow lane's) is the
    // way's right with right-hand traffic, as the busway's is.
    const auto l = read({{"highway", "residential"}, {"oneway", "-1"}, {"cycleway", "opposite_lane"}});
    EXPECT_EQ(types(l), "travel bicycle");
    EXPECT_EQ(dirs(l), "bf");
    const auto s = read({{"highway", "residential"}, {"oneway", "-1"}, {"oneway:bicycle", "no"}, {"cycleway:right", "lane"}});
    EXPECT_EQ(types(s), "travel bicycle");
    EXPECT_EQ(s.lanes[1].direction, Direction::forward) << "the contraflow side's lane runs with the way";
    // oneway=yes as before: the contraflow lane on the left.
    EXPECT_EQ(types(read({{"highway", "residential"}, {"oneway", "yes"}, {"cycleway", "opposite_lane"}})), "bicycle travel");
}
