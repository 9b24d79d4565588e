// A country's marking rules on layouts read from real tag sets: which lines turn yellow or wide.
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/paint_rules.hpp"

#include <gtest/gtest.h>

using namespace lanemap;
using namespace lanemap::gen;

namespace {

LaneLayout painted(std::initializer_list<std::pair<std::string, std::string>> kv, const char* country) {
    Tags t;
    for (const auto& [k, v] : kv) t.set(k, v);
    const auto rules = paint_rules(country);
    EXPECT_TRUE(rules.has_value());
    Warnings w;
    LaneLayout l = interpret_lanes(t, rules->side, w);
    apply_paint_rules(l, *rules, std::string(t.get("highway").value_or("")));
    return l;
}

} // namespace

TEST(PaintRules, Codes) {
    EXPECT_FALSE(paint_rules("").has_value());
    EXPECT_FALSE(paint_rules("USA").has_value());
    EXPECT_FALSE(paint_rules("1A").has_value());
    const auto us = paint_rules("us");
    ASSERT_TRUE(us);
    EXPECT_EQ(us->country, "US");
    EXPECT_TRUE(us->known);
    EXPECT_EQ(us->side, DrivingSide::right);
    EXPECT_EQ(paint_rules("GB")->side, DrivingSide::left);
    EXPECT_EQ(paint_rules("JP")->side, DrivingSide::left);
    EXPECT_EQ(paint_rules("ZA")->side, DrivingSide::left);
    // A country without rules written down: white lines of the default width, its traffic's side.
    const auto fr = paint_rules("FR");
    EXPECT_FALSE(fr->known);
    EXPECT_DOUBLE_EQ(fr->bus_line_width, kDefaultLineWidth);
}

TEST(PaintRules, NorthAmericaYellowBetweenDirectionsAndOnTheLeftEdge) {
    // A US two-way primary: the centre line yellow, the edges and the lane line white, 4 in.
    const auto two_way = painted({{"highway", "primary"}, {"lanes", "3"}, {"lanes:forward", "2"}}, "US");
    ASSERT_EQ(two_way.markings.size(), 4u);
    EXPECT_EQ(two_way.markings[0].colour, PaintColour::white);
    EXPECT_EQ(two_way.markings[1].colour, PaintColour::yellow);
    EXPECT_EQ(two_way.markings[2].colour, PaintColour::white);
    EXPECT_EQ(two_way.markings[3].colour, PaintColour::white);
    EXPECT_DOUBLE_EQ(two_way.markings[2].width, 0.10);
    // A one-way motorway: the left edge yellow, 6 in lines.
    const auto mw = painted({{"highway", "motorway"}, {"lanes", "3"}}, "US");
    EXPECT_EQ(mw.markings.front().colour, PaintColour::yellow);
    EXPECT_EQ(mw.markings.back().colour, PaintColour::white);
    EXPECT_DOUBLE_EQ(mw.markings[1].width, 0.15);
    // Drawn against its direction (oneway=-1): the left edge is the layout's last line.
    const auto rev = painted({{"highway", "primary"}, {"oneway", "-1"}, {"lanes", "2"}}, "CA");
    EXPECT_EQ(rev.markings.back().colour, PaintColour::yellow);
    EXPECT_EQ(rev.markings.front().colour, PaintColour::white);
    // A shared centre turn lane's lines are yellow on both sides.
    const auto twltl = painted({{"highway", "secondary"}, {"lanes", "3"}, {"lanes:both_ways", "1"}, {"lanes:forward", "1"}, {"lanes:backward", "1"}}, "US");
    ASSERT_EQ(twltl.markings.size(), 4u);
    EXPECT_EQ(twltl.markings[1].colour, PaintColour::yellow);
    EXPECT_EQ(twltl.markings[2].colour, PaintColour::yellow);
}

TEST(PaintRules, BusAndCycleLanesByCountry) {
    const std::initializer_list<std::pair<std::string, std::string>> bus{{"highway", "primary"}, {"oneway", "yes"}, {"lanes", "2"}, {"busway:right", "lane"}};
    const std::initializer_list<std::pair<std::string, std::string>> cycle{{"highway", "secondary"}, {"cycleway:right", "lane"}};
    // Germany: a broad line (0.25 m) beside the bus lane and the cycle lane, white.
    auto de = painted(bus, "DE");
    ASSERT_EQ(de.lanes.size(), 2u);
    ASSERT_EQ(de.lanes[1].type, LaneType::bus);
    EXPECT_DOUBLE_EQ(de.markings[1].width, 0.25);
    EXPECT_EQ(de.markings[1].colour, PaintColour::white);
    EXPECT_DOUBLE_EQ(de.markings[0].width, 0.12);
    auto de_cycle = painted(cycle, "DE");
    int broad = 0;
    for (const auto& m : de_cycle.markings) broad += m.width == 0.25;
    EXPECT_EQ(broad, 1);
    // An advisory cycle lane (Schutzstreifen): the narrow dashed line.
    auto de_advisory = painted({{"highway", "secondary"}, {"cycleway:right", "lane"}, {"cycleway:right:lane", "advisory"}}, "DE");
    for (std::size_t k = 1; k + 1 < de_advisory.markings.size(); ++k)
        if (de_advisory.lanes[k].type == LaneType::bicycle || de_advisory.lanes[k - 1].type == LaneType::bicycle) {
            EXPECT_EQ(de_advisory.markings[k].style, MarkingStyle::dashed);
            EXPECT_DOUBLE_EQ(de_advisory.markings[k].width, 0.12);
        }
    // Switzerland and Liechtenstein: the bus and cycle lanes' lines yellow.
    for (const char* cc : {"CH", "LI"}) {
        auto ch = painted(bus, cc);
        EXPECT_EQ(ch.markings[1].colour, PaintColour::yellow) << cc;
        EXPECT_EQ(ch.markings[0].colour, PaintColour::white) << cc;
        int yellow = 0;
        for (const auto& m : painted(cycle, cc).markings) yellow += m.colour == PaintColour::yellow;
        EXPECT_EQ(yellow, 1) << cc;
    }
    // Great Britain: the bus lane's line 250 mm; no rules: the default.
    EXPECT_DOUBLE_EQ(painted(bus, "GB").markings[1].width, 0.25);
    EXPECT_DOUBLE_EQ(painted(bus, "FR").markings[1].width, kDefaultLineWidth);
    EXPECT_EQ(painted(bus, "FR").markings[1].colour, PaintColour::white);
}
