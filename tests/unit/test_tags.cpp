#include "lanemap/generator/tags.hpp"

#include <gtest/gtest.h>

using namespace lanemap::gen;

TEST(ParseCount, AcceptsPlainCounts) {
    EXPECT_EQ(parse_count("2"), 2);
    EXPECT_EQ(parse_count(" 3 "), 3);
    EXPECT_EQ(parse_count("0"), 0);
}

TEST(ParseCount, RejectsMalformed) {
    for (const char* bad : {"abc", "-1", "2;3", "1.5", "", "100", "2 lanes", "+2"}) {
        EXPECT_FALSE(parse_count(bad).has_value()) << bad;
    }
}

TEST(ParseWidth, MetricForms) {
    EXPECT_DOUBLE_EQ(*parse_width("3.5"), 3.5);
    EXPECT_DOUBLE_EQ(*parse_width("3,5"), 3.5);
    EXPECT_DOUBLE_EQ(*parse_width("3.5 m"), 3.5);
    EXPECT_DOUBLE_EQ(*parse_width("3.5m"), 3.5);
    EXPECT_DOUBLE_EQ(*parse_width("7 metres"), 7.0);
    EXPECT_DOUBLE_EQ(*parse_width("350 cm"), 3.5);
}

TEST(ParseWidth, ImperialForms) {
    EXPECT_NEAR(*parse_width("12'"), 3.6576, 1e-9);
    EXPECT_NEAR(*parse_width("12 ft"), 3.6576, 1e-9);
    EXPECT_NEAR(*parse_width("12'6\""), 3.81, 1e-9);
    EXPECT_NEAR(*parse_width("12' 6\""), 3.81, 1e-9);
    EXPECT_NEAR(*parse_width("12 ft 6 in"), 3.81, 1e-9);
    EXPECT_NEAR(*parse_width("14 in"), 0.3556, 1e-9);
}

TEST(ParseWidth, RejectsMalformed) {
    for (const char* bad : {"wide", "", "0", "-3", "3.5 km", "3.5.1", "narrow 3", "1e400", "3 m wide"}) {
        EXPECT_FALSE(parse_width(bad).has_value()) << bad;
    }
}

TEST(SplitLanes, KeepsEmptyEntries) {
    const auto v = split_lanes("designated||yes ");
    ASSERT_EQ(v.size(), 3u);
    EXPECT_EQ(v[0], "designated");
    EXPECT_EQ(v[1], "");
    EXPECT_EQ(v[2], "yes");
}

TEST(Tags, JsonEscapesAndKeepsOrder) {
    Tags t{{"highway", "primary"}, {"name", "Rue \"A\""}};
    EXPECT_EQ(t.to_json(), R"({"highway":"primary","name":"Rue \"A\""})");
}

TEST(Warnings, CountsByKind) {
    Warnings w;
    w.add("lanes: malformed value", "x");
    w.add("lanes: malformed value", "y");
    w.add("width: malformed value", "z");
    EXPECT_EQ(w.by_kind["lanes: malformed value"], 2);
    EXPECT_EQ(w.total(), 3);
    EXPECT_TRUE(w.messages.empty());
}

// The one layer rule of generate and validate: negative layers are read, garbage is no layer, and
// bridge/tunnel stand in only where `layer` does not parse.
TEST(Tags, RoadLayer) {
    EXPECT_EQ(lanemap::gen::parse_layer("-1"), -1);
    EXPECT_EQ(lanemap::gen::parse_layer(" 2 "), 2);
    EXPECT_EQ(lanemap::gen::parse_layer("+3"), 3);
    EXPECT_FALSE(lanemap::gen::parse_layer("1;2"));
    EXPECT_FALSE(lanemap::gen::parse_layer("1.5"));
    EXPECT_FALSE(lanemap::gen::parse_layer("-"));
    EXPECT_FALSE(lanemap::gen::parse_layer(""));
    EXPECT_EQ(lanemap::gen::road_layer("-2", "yes", ""), -2);
    EXPECT_EQ(lanemap::gen::road_layer("", "yes", ""), 1);
    EXPECT_EQ(lanemap::gen::road_layer("", "viaduct", ""), 1);
    EXPECT_EQ(lanemap::gen::road_layer("abc", "", "yes"), -1);
    EXPECT_EQ(lanemap::gen::road_layer("", "no", "no"), 0);
}
