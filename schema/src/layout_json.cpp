#include "lanemap/map/layout_json.hpp"

#include "lanemap/map/error.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace lanemap {
namespace {

/// Centimetre rounding: the JSON is read by people and golden tests, not only by programs.
double cm(double v) {
    const double r = std::round(v * 100.0) / 100.0;
    return r == 0.0 ? 0.0 : r; // no "-0.0"
}

template <typename E>
E parse_enum(std::optional<E> v, const std::string& what, const std::string& s) {
    if (!v) throw InputError("layout JSON: unknown " + what + " '" + s + "'");
    return *v;
}

} // namespace

std::string layout_to_json(const LaneLayout& layout, int indent) {
    nlohmann::ordered_json j;
    j["lanes"] = nlohmann::ordered_json::array();
    for (const auto& lane : layout.lanes) {
        j["lanes"].push_back({{"type", to_string(lane.type)},
                              {"direction", to_string(lane.direction)},
                              {"width", cm(lane.width)}});
        if (!lane.turn.empty()) j["lanes"].back()["turn"] = lane.turn;
    }
    j["markings"] = nlohmann::ordered_json::array();
    for (const auto& m : layout.markings) {
        j["markings"].push_back(
            {{"marking", to_string(m.kind)}, {"style", to_string(m.style)}, {"offset", cm(m.offset)}});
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
    return j.dump(indent);
}

LaneLayout layout_from_json(const std::string& text) {
    LaneLayout out;
    try {
        const auto j = nlohmann::json::parse(text);
        for (const auto& l : j.at("lanes")) {
            Lane lane;
            const auto t = l.at("type").get<std::string>();
            const auto d = l.at("direction").get<std::string>();
            lane.type = parse_enum(lane_type_from(t), "lane type", t);
            lane.direction = parse_enum(direction_from(d), "direction", d);
            lane.width = l.at("width").get<double>();
            lane.turn = l.value("turn", std::string{});
            out.lanes.push_back(lane);
        }
        for (const auto& m : j.at("markings")) {
            MarkingLine line;
            const auto k = m.at("marking").get<std::string>();
            const auto s = m.at("style").get<std::string>();
            line.kind = parse_enum(marking_kind_from(k), "marking", k);
            line.style = parse_enum(marking_style_from(s), "style", s);
            line.offset = m.at("offset").get<double>();
            out.markings.push_back(line);
        }
        out.oneway = j.value("oneway", 0);
        out.forward = j.value("forward", 0);
        out.backward = j.value("backward", 0);
        out.both_ways = j.value("both_ways", 0);
        out.width = j.value("width", 0.0);
        out.centre_offset = j.value("centre_offset", 0.0);
        out.placement = j.value("placement", std::string{});
        out.centre_offset_start = j.value("centre_offset_start", out.centre_offset);
        out.centre_offset_end = j.value("centre_offset_end", out.centre_offset);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(std::string("layout JSON: ") + e.what());
    }
    return out;
}

} // namespace lanemap
