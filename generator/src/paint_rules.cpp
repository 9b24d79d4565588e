#include "lanemap/generator/paint_rules.hpp"

#include <algorithm>
#include <iterator>
#include <cctype>

namespace lanemap::gen {
namespace {

// Where traffic keeps left (ISO 3166-1 alpha-2).
constexpr std::string_view kLeftHand[] = {
    "AG", "AI", "AU", "BB", "BD", "BM", "BN", "BS", "BT", "BW", "CC", "CX", "CY", "DM", "FJ", "FK", "GB", "GD",
    "GG", "GY", "HK", "IE", "IM", "IN", "IO", "JE", "JM", "JP", "KE", "KI", "KN", "KY", "LC", "LK", "LS", "MO",
    "MS", "MT", "MU", "MV", "MW", "MY", "MZ", "NA", "NF", "NP", "NR", "NZ", "PG", "PK", "PN", "SB", "SC", "SG",
    "SH", "SR", "SZ", "TC", "TH", "TL", "TO", "TT", "TV", "TZ", "UG", "VC", "VG", "VI", "WS", "ZA", "ZM", "ZW"};

PaintRules written(std::string_view cc) {
    PaintRules r;
    if (cc == "US" || cc == "CA") {
        // MUTCD (US) and MUTCDC (Canada): yellow lines separate opposing traffic and mark the left
        // edge of one-way roadways (divided highways, ramps, one-way streets); normal lines 4 in,
        // 6 in on freeways; a bike lane line 6 in; a preferential (bus) lane's line wide (8 in).
        r.known = true;
        r.line_width = 0.10, r.motorway_line_width = 0.15;
        r.cycle_line_width = 0.15, r.advisory_cycle_line_width = 0.10, r.bus_line_width = 0.20;
        r.yellow_between_directions = r.yellow_left_edge = true;
    } else if (cc == "DE") {
        // StVO and RMS: narrow lines 0.12 m, 0.15 m on motorways; bus lanes (Sonderfahrstreifen) and
        // cycle lanes (Radfahrstreifen) bounded by a broad line (Breitstrich) of 0.25 m; an advisory
        // cycle lane (Schutzstreifen) by a narrow dashed line.
        r.known = true;
        r.line_width = 0.12, r.motorway_line_width = 0.15;
        r.bus_line_width = r.cycle_line_width = 0.25, r.advisory_cycle_line_width = 0.12;
    } else if (cc == "CH" || cc == "LI") {
        // SSV (Switzerland, and Liechtenstein, which follows it): lines 0.15 m; cycle lanes
        // (Radstreifen) and bus lanes are marked in yellow.
        r.known = true;
        r.line_width = r.motorway_line_width = r.bus_line_width = r.cycle_line_width = r.advisory_cycle_line_width = 0.15;
        r.bus_colour = r.cycle_colour = PaintColour::yellow;
    } else if (cc == "GB") {
        // TSRGD: lane lines 100 mm (diagram 1005), 150 mm on motorways; a bus lane's solid line
        // 250 mm (diagram 1049); a mandatory cycle lane's 150 mm (1049B), an advisory one's dashed
        // 100 mm (1004).
        r.known = true;
        r.line_width = 0.10, r.motorway_line_width = 0.15;
        r.bus_line_width = 0.25, r.cycle_line_width = 0.15, r.advisory_cycle_line_width = 0.10;
    }
    return r;
}

} // namespace

std::optional<PaintRules> paint_rules(std::string_view country) {
    if (country.size() != 2 || !std::isalpha(static_cast<unsigned char>(country[0])) || !std::isalpha(static_cast<unsigned char>(country[1])))
        return std::nullopt;
    std::string cc(country);
    for (auto& ch : cc) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    PaintRules r = written(cc);
    r.country = cc;
    const bool left = std::find(std::begin(kLeftHand), std::end(kLeftHand), cc) != std::end(kLeftHand);
    r.side = left ? DrivingSide::left : DrivingSide::right;
    return r;
}

void apply_paint_rules(LaneLayout& layout, const PaintRules& rules, std::string_view highway) {
    const bool motorway = highway == "motorway" || highway == "motorway_link";
    const double base = motorway ? rules.motorway_line_width : rules.line_width;
    const auto& lanes = layout.lanes;
    for (std::size_t k = 0; k < layout.markings.size(); ++k) {
        MarkingLine& line = layout.markings[k];
        line.colour = PaintColour::white;
        line.width = base;
        if (k == 0 || k == lanes.size() || lanes.empty()) {
            // The left edge, seen along the traffic of a one-way road.
            const bool left_edge = (layout.oneway == 1 && k == 0) || (layout.oneway == -1 && k == layout.markings.size() - 1);
            if (left_edge && rules.yellow_left_edge) line.colour = PaintColour::yellow;
            continue;
        }
        const Lane& a = lanes[k - 1];
        const Lane& b = lanes[k];
        const bool opposing = is_motor(a.type) && is_motor(b.type) && (a.direction != b.direction || a.direction == Direction::both);
        if (a.type == LaneType::bicycle || b.type == LaneType::bicycle) {
            line.width = line.style == MarkingStyle::dashed ? rules.advisory_cycle_line_width : rules.cycle_line_width;
            line.colour = rules.cycle_colour;
        } else if ((a.type == LaneType::bus) != (b.type == LaneType::bus) && is_motor(a.type) && is_motor(b.type)) {
            line.width = rules.bus_line_width;
            line.colour = opposing && rules.yellow_between_directions ? PaintColour::yellow : rules.bus_colour;
        } else if (opposing && rules.yellow_between_directions) {
            line.colour = PaintColour::yellow;
        }
    }
}

} // namespace lanemap::gen
