#pragma once
// A country's road-marking conventions: which lines are yellow and which wide (generator/README.md,
// "Paint by country"). Pure: a layout in, its lines' colours and widths out.
#include "lanemap/map/model.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace lanemap::gen {

/// The marking rules of one country. Widths in metres of paint across the line, in (0, 1].
struct PaintRules {
    std::string country;                 ///< ISO 3166-1 alpha-2, upper case; empty: no country given
    bool known = false;                  ///< rules for this country are written down (else the defaults)
    DrivingSide side = DrivingSide::right; ///< the side its traffic keeps to
    double line_width = kDefaultLineWidth;          ///< ordinary lane and edge lines
    double motorway_line_width = kDefaultLineWidth; ///< the same on motorways and their links
    double bus_line_width = kDefaultLineWidth;      ///< between a bus lane and a lane beside it
    double cycle_line_width = kDefaultLineWidth;    ///< a cycle lane's line (one not to be crossed)
    double advisory_cycle_line_width = kDefaultLineWidth; ///< an advisory cycle lane's dashed line
    PaintColour bus_colour = PaintColour::white;
    PaintColour cycle_colour = PaintColour::white;
    bool yellow_between_directions = false; ///< lines between opposing traffic (and a shared centre lane's) are yellow
    bool yellow_left_edge = false;          ///< a one-way roadway's left edge line is yellow
};

/// The rules for `country` (ISO 3166-1 alpha-2, either case): those written down, or the defaults
/// with the side traffic keeps to there. nullopt when `country` is not two letters.
std::optional<PaintRules> paint_rules(std::string_view country);

/// Sets each line's colour and width by the rules: the line between a bus or cycle lane and its
/// neighbour, lines between opposite directions, a one-way road's left edge, the rest by the road's
/// class (`highway`: motorway and motorway_link lines may be wider).
void apply_paint_rules(LaneLayout& layout, const PaintRules& rules, std::string_view highway);

} // namespace lanemap::gen
