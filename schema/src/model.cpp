#include "lanemap/map/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace lanemap {
namespace {

template <typename E, std::size_t N>
std::optional<E> lookup(const std::array<std::pair<E, std::string_view>, N>& table, std::string_view s) {
    for (const auto& [value, name] : table) {
        if (name == s) return value;
    }
    return std::nullopt;
}

template <typename E, std::size_t N>
std::string_view name_of(const std::array<std::pair<E, std::string_view>, N>& table, E v) {
    for (const auto& [value, name] : table) {
        if (value == v) return name;
    }
    return "?";
}

constexpr std::array<std::pair<LaneType, std::string_view>, 5> kLaneTypes{{
    {LaneType::travel, "travel"}, {LaneType::bus, "bus"}, {LaneType::bicycle, "bicycle"},
    {LaneType::parking, "parking"}, {LaneType::shoulder, "shoulder"}}};
constexpr std::array<std::pair<Direction, std::string_view>, 3> kDirections{{
    {Direction::forward, "forward"}, {Direction::backward, "backward"}, {Direction::both, "both"}}};
constexpr std::array<std::pair<MarkingKind, std::string_view>, 2> kKinds{{
    {MarkingKind::middle, "middle"}, {MarkingKind::border, "border"}}};
constexpr std::array<std::pair<MarkingStyle, std::string_view>, 6> kStyles{{
    {MarkingStyle::solid, "solid"}, {MarkingStyle::dashed, "dashed"},
    {MarkingStyle::double_solid, "double_solid"}, {MarkingStyle::solid_dashed, "solid_dashed"},
    {MarkingStyle::dashed_solid, "dashed_solid"}, {MarkingStyle::none, "none"}}};
constexpr std::array<std::pair<DrivingSide, std::string_view>, 2> kSides{{
    {DrivingSide::right, "right"}, {DrivingSide::left, "left"}}};
constexpr std::array<std::pair<PaintColour, std::string_view>, 2> kColours{{
    {PaintColour::white, "white"}, {PaintColour::yellow, "yellow"}}};

constexpr std::array<std::pair<TransverseKind, std::string_view>, 3> kTransverseKinds{{
    {TransverseKind::stop_line, "stop_line"}, {TransverseKind::give_way_line, "give_way_line"},
    {TransverseKind::crossing, "crossing"}}};
constexpr std::array<std::pair<TransverseStyle, std::string_view>, 4> kTransverseStyles{{
    {TransverseStyle::solid, "solid"}, {TransverseStyle::dashed, "dashed"}, {TransverseStyle::zebra, "zebra"},
    {TransverseStyle::lines, "lines"}}};
constexpr std::array<std::pair<SymbolKind, std::string_view>, 3> kSymbolKinds{{
    {SymbolKind::arrow, "arrow"}, {SymbolKind::bus, "bus"}, {SymbolKind::bicycle, "bicycle"}}};

constexpr std::array<std::pair<JunctionKind, std::string_view>, 6> kJunctionKinds{{
    {JunctionKind::crossroads, "crossroads"}, {JunctionKind::T, "T"}, {JunctionKind::roundabout, "roundabout"},
    {JunctionKind::merge, "merge"}, {JunctionKind::diverge, "diverge"}, {JunctionKind::other, "other"}}};
constexpr std::array<std::pair<ReviewStatus, std::string_view>, 3> kReview{{
    {ReviewStatus::unreviewed, "unreviewed"}, {ReviewStatus::reviewed, "reviewed"},
    {ReviewStatus::needs_fix, "needs_fix"}}};

} // namespace

std::string_view to_string(TransverseKind v) { return name_of(kTransverseKinds, v); }
std::string_view to_string(TransverseStyle v) { return name_of(kTransverseStyles, v); }
std::optional<TransverseKind> transverse_kind_from(std::string_view s) { return lookup(kTransverseKinds, s); }
std::optional<TransverseStyle> transverse_style_from(std::string_view s) { return lookup(kTransverseStyles, s); }
std::string_view to_string(SymbolKind v) { return name_of(kSymbolKinds, v); }
std::optional<SymbolKind> symbol_kind_from(std::string_view s) { return lookup(kSymbolKinds, s); }
std::string_view to_string(JunctionKind v) { return name_of(kJunctionKinds, v); }
std::string_view to_string(ReviewStatus v) { return name_of(kReview, v); }
std::optional<JunctionKind> junction_kind_from(std::string_view s) { return lookup(kJunctionKinds, s); }
std::optional<ReviewStatus> review_status_from(std::string_view s) { return lookup(kReview, s); }

std::string_view to_string(LaneType v) { return name_of(kLaneTypes, v); }
std::string_view to_string(Direction v) { return name_of(kDirections, v); }
std::string_view to_string(MarkingKind v) { return name_of(kKinds, v); }
std::string_view to_string(MarkingStyle v) { return name_of(kStyles, v); }
std::string_view to_string(DrivingSide v) { return name_of(kSides, v); }

std::optional<LaneType> lane_type_from(std::string_view s) { return lookup(kLaneTypes, s); }
std::optional<Direction> direction_from(std::string_view s) { return lookup(kDirections, s); }
std::optional<MarkingKind> marking_kind_from(std::string_view s) { return lookup(kKinds, s); }
std::optional<MarkingStyle> marking_style_from(std::string_view s) { return lookup(kStyles, s); }
std::optional<DrivingSide> driving_side_from(std::string_view s) { return lookup(kSides, s); }
std::string_view to_string(PaintColour v) { return name_of(kColours, v); }
std::optional<PaintColour> paint_colour_from(std::string_view s) { return lookup(kColours, s); }

double LaneLayout::max_abs_offset() const {
    double m = 0.0;
    for (const auto& line : markings) m = std::max(m, std::abs(line.offset));
    return m;
}

} // namespace lanemap
