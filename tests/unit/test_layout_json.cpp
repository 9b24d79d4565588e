// The lane layout's JSON (the roads.layout column, written once a road; pretty for people) against what
// nlohmann::ordered_json dumps for the same layout: the same bytes, numbers, escapes and all.
#include "lanemap/map/layout_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>

using namespace lanemap;

namespace {

double cm(double v) {
    const double r = std::round(v * 100.0) / 100.0;
    return r == 0.0 ? 0.0 : r;
}

/// The reference, independent of the writer: the layout built as an nlohmann::ordered_json and dumped
/// (how layout_to_json wrote it before it wrote the bytes itself).
nlohmann::ordered_json reference_json(const LaneLayout& layout) {
    nlohmann::ordered_json j;
    j["lanes"] = nlohmann::ordered_json::array();
    for (const auto& lane : layout.lanes) {
        j["lanes"].push_back({{"type", to_string(lane.type)}, {"direction", to_string(lane.direction)}, {"width", cm(lane.width)}});
        if (!lane.turn.empty()) j["lanes"].back()["turn"] = lane.turn;
    }
    j["markings"] = nlohmann::ordered_json::array();
    for (const auto& m : layout.markings) {
        nlohmann::ordered_json line{{"marking", to_string(m.kind)}, {"style", to_string(m.style)}, {"offset", cm(m.offset)}};
        if (m.colour != PaintColour::white) line["colour"] = to_string(m.colour);
        if (m.width != kDefaultLineWidth) line["line_width"] = cm(m.width);
        j["markings"].push_back(line);
    }
    j["oneway"] = layout.oneway;
    j["forward"] = layout.forward;
    j["backward"] = layout.backward;
    j["both_ways"] = layout.both_ways;
    j["width"] = cm(layout.width);
    j["centre_offset"] = cm(layout.centre_offset);
    j["placement"] = layout.placement;
    if (layout.centre_offset_start != layout.centre_offset || layout.centre_offset_end != layout.centre_offset) {
        j["centre_offset_start"] = cm(layout.centre_offset_start);
        j["centre_offset_end"] = cm(layout.centre_offset_end);
    }
    return j;
}
std::string reference(const LaneLayout& layout) { return reference_json(layout).dump(); }

} // namespace

TEST(LayoutJson, CompactFormIsNlohmannsDumpByteForByte) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<std::string> turns = {"", "left", "through;right", "slight_left|merge_to_right", "quote\"and\\back", "tab\there", "ünïcode", "\x7f"};
    const std::vector<double> odd = {0.0, -0.0, 0.004, -0.004, 0.005, 0.01, -0.01, 0.1, 0.3, 1.0, 3.0, 3.35, 10.0, 99.99, 100.0, 1234.56, -17.25, 999999.99, 1e6, 3e7, 1e15, 1e16, -2.5e20};
    for (int n = 0; n < 4000; ++n) {
        LaneLayout l;
        const int lanes = static_cast<int>(u(rng) * 7);
        for (int i = 0; i < lanes; ++i) {
            Lane lane;
            lane.type = static_cast<LaneType>(static_cast<int>(u(rng) * 5));
            lane.direction = static_cast<Direction>(static_cast<int>(u(rng) * 3));
            lane.width = n % 5 == 0 ? odd[static_cast<std::size_t>(u(rng) * static_cast<double>(odd.size()))] : 1.0 + 4.0 * u(rng);
            lane.turn = turns[static_cast<std::size_t>(u(rng) * static_cast<double>(turns.size()))];
            l.lanes.push_back(lane);
        }
        for (int i = 0; i <= lanes; ++i) {
            MarkingLine m;
            m.kind = static_cast<MarkingKind>(static_cast<int>(u(rng) * 2));
            m.style = static_cast<MarkingStyle>(static_cast<int>(u(rng) * 6));
            m.offset = n % 7 == 0 ? odd[static_cast<std::size_t>(u(rng) * static_cast<double>(odd.size()))] : -10.0 + 20.0 * u(rng);
            if (u(rng) < 0.3) m.colour = PaintColour::yellow;
            if (u(rng) < 0.3) m.width = 0.05 + 0.5 * u(rng);
            l.markings.push_back(m);
        }
        l.oneway = static_cast<int>(u(rng) * 3) - 1;
        l.forward = static_cast<int>(u(rng) * 5), l.backward = static_cast<int>(u(rng) * 5), l.both_ways = static_cast<int>(u(rng) * 2);
        l.width = n % 3 == 0 ? odd[static_cast<std::size_t>(u(rng) * static_cast<double>(odd.size()))] : 20.0 * u(rng);
        l.centre_offset = l.width * u(rng);
        l.centre_offset_start = l.centre_offset_end = l.centre_offset;
        if (n % 4 == 0) l.centre_offset_start = l.centre_offset + u(rng), l.centre_offset_end = l.centre_offset - u(rng);
        l.placement = n % 6 == 0 ? "right_of:2" : "";
        ASSERT_EQ(layout_to_json(l), reference(l)) << "layout " << n;
        ASSERT_EQ(layout_to_json(l, 2), reference_json(l).dump(2)) << "layout " << n << ", pretty";
    }
}

TEST(LayoutJson, InvalidUtf8IsRefusedAsBefore) {
    LaneLayout l;
    Lane lane;
    lane.turn = "\xff\xfe";
    l.lanes.push_back(lane);
    EXPECT_THROW(reference(l), nlohmann::json::exception);
    EXPECT_THROW(layout_to_json(l), nlohmann::json::exception);
    EXPECT_THROW(layout_to_json(l, 2), nlohmann::json::exception);
}

TEST(LayoutJson, RoundTrip) {
    LaneLayout l;
    l.lanes.push_back({LaneType::travel, Direction::forward, 3.25, "left"});
    l.markings.push_back({MarkingKind::border, MarkingStyle::solid, -1.63});
    l.width = 3.25, l.centre_offset = 1.625, l.centre_offset_start = l.centre_offset_end = 1.625;
    const LaneLayout back = layout_from_json(layout_to_json(l));
    ASSERT_EQ(back.lanes.size(), 1u);
    EXPECT_EQ(back.lanes[0].turn, "left");
    EXPECT_DOUBLE_EQ(back.lanes[0].width, 3.25);
    EXPECT_DOUBLE_EQ(back.markings[0].offset, -1.63);
    EXPECT_DOUBLE_EQ(back.centre_offset, 1.63);
}
