#include "lanemap/map/layout_json.hpp"

#include "lanemap/map/error.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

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

/// A number as nlohmann::json's dump() writes it: the shortest digits that read back, in fixed notation
/// with ".0" when whole; the rare number outside a road's range goes through nlohmann itself.
void put_number(std::string& out, double v) {
    if (!(std::fabs(v) < 1e6) || (v == 0.0 && std::signbit(v))) {
        out += nlohmann::json(v).dump();
        return;
    }
    if (v == 0.0) {
        out += "0.0";
        return;
    }
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
    // d.ddde[+-]XX: the digits and the exponent of the first.
    const char* e = static_cast<const char*>(std::memchr(buf, 'e', static_cast<std::size_t>(r.ptr - buf)));
    int exp10 = 0;
    std::from_chars(e + 1 + (e[1] == '+'), r.ptr, exp10);
    std::string digits;
    for (const char* p = buf; p < e; ++p)
        if (*p >= '0' && *p <= '9') digits += *p;
    if (v < 0) out += '-';
    const int k = static_cast<int>(digits.size()), n = exp10 + 1; // the decimal point after n digits
    if (k <= n) {
        out += digits, out.append(static_cast<std::size_t>(n - k), '0'), out += ".0";
    } else if (n > 0) {
        out.append(digits, 0, static_cast<std::size_t>(n)), out += '.', out.append(digits, static_cast<std::size_t>(n));
    } else if (n > -4) {
        out += "0.", out.append(static_cast<std::size_t>(-n), '0'), out += digits;
    } else {
        out += nlohmann::json(v).dump(); // below 1e-4: nlohmann's exponent form
    }
}

void put_key(std::string& out, const char* key) {
    out += '"', out += key, out += "\":";
}

/// A string as nlohmann writes it (escapes; invalid UTF-8 refused as it refuses it).
void put_string(std::string& out, std::string_view s) {
    bool plain = true;
    for (const unsigned char c : s) plain = plain && c >= 0x20 && c < 0x80 && c != '"' && c != '\\';
    if (plain) out += '"', out += s, out += '"';
    else out += nlohmann::json(std::string(s)).dump();
}

} // namespace

std::string layout_to_json(const LaneLayout& layout, int indent) {
    // Written directly (generate writes one a road, on the one thread that writes the map: a sixth of
    // the time nlohmann::ordered_json took to build and dump the same bytes); the pretty form is that,
    // read back and dumped with the indent (its numbers read back exactly).
    std::string out;
    out.reserve(96 + 80 * layout.lanes.size() + 64 * layout.markings.size());
    out += "{\"lanes\":[";
    for (std::size_t i = 0; i < layout.lanes.size(); ++i) {
        const auto& lane = layout.lanes[i];
        if (i) out += ',';
        out += '{';
        put_key(out, "type"), put_string(out, to_string(lane.type)), out += ',';
        put_key(out, "direction"), put_string(out, to_string(lane.direction)), out += ',';
        put_key(out, "width"), put_number(out, cm(lane.width));
        if (!lane.turn.empty()) out += ',', put_key(out, "turn"), put_string(out, lane.turn);
        out += '}';
    }
    out += "],\"markings\":[";
    for (std::size_t i = 0; i < layout.markings.size(); ++i) {
        const auto& m = layout.markings[i];
        if (i) out += ',';
        out += '{';
        put_key(out, "marking"), put_string(out, to_string(m.kind)), out += ',';
        put_key(out, "style"), put_string(out, to_string(m.style)), out += ',';
        put_key(out, "offset"), put_number(out, cm(m.offset));
        // Paint other than a white line of the default width (a country's rules; see generator/README.md).
        if (m.colour != PaintColour::white) out += ',', put_key(out, "colour"), put_string(out, to_string(m.colour));
        if (m.width != kDefaultLineWidth) out += ',', put_key(out, "line_width"), put_number(out, cm(m.width));
        out += '}';
    }
    out += "],";
    put_key(out, "oneway"), out += std::to_string(layout.oneway), out += ',';
    put_key(out, "forward"), out += std::to_string(layout.forward), out += ',';
    put_key(out, "backward"), out += std::to_string(layout.backward), out += ',';
    put_key(out, "both_ways"), out += std::to_string(layout.both_ways), out += ',';
    put_key(out, "width"), put_number(out, cm(layout.width)), out += ',';
    put_key(out, "centre_offset"), put_number(out, cm(layout.centre_offset)), out += ',';
    put_key(out, "placement"), put_string(out, layout.placement);
    if (layout.centre_offset_start != layout.centre_offset || layout.centre_offset_end != layout.centre_offset) {
        out += ',', put_key(out, "centre_offset_start"), put_number(out, cm(layout.centre_offset_start));
        out += ',', put_key(out, "centre_offset_end"), put_number(out, cm(layout.centre_offset_end));
    }
    out += '}';
    return indent < 0 ? out : nlohmann::ordered_json::parse(out).dump(indent);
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
            const auto c = m.value("colour", std::string("white"));
            line.colour = parse_enum(paint_colour_from(c), "colour", c);
            line.width = m.value("line_width", kDefaultLineWidth);
            if (!(line.width > 0.0 && line.width <= 1.0)) throw InputError("layout JSON: a line_width of " + std::to_string(line.width) + " m");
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
