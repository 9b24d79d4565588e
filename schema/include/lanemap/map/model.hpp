#pragma once
// The map model shared by generator, editor and localizer: lanes, marking lines, roads.
// Offsets are metres from the OSM centreline, negative to the left looking along the way.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lanemap {

enum class LaneType { travel, bus, bicycle, parking, shoulder };
/// A lane for motor traffic: travel or bus.
constexpr bool is_motor(LaneType t) { return t == LaneType::travel || t == LaneType::bus; }
enum class Direction { forward, backward, both };
enum class MarkingKind { middle, border };
/// Line styles. Two-part names read left to right looking along the way: `solid_dashed` is solid on
/// its left half and dashed on its right (traffic on the right may cross it).
enum class MarkingStyle { solid, dashed, double_solid, solid_dashed, dashed_solid, none };
enum class DrivingSide { right, left };
/// The colour of a line's paint.
enum class PaintColour { white, yellow };
/// A line's width where nothing says otherwise, metres (the narrow line of most European rules).
constexpr double kDefaultLineWidth = 0.12;
/// The narrowest line counted as wide (Lanelet2's line_thick): a bus or cycle lane's broad line.
constexpr double kThickLineWidth = 0.2;
/// Paint across the road (table transverse_markings).
enum class TransverseKind { stop_line, give_way_line, crossing };
/// solid/dashed: one line (a give-way line is dashed); zebra: stripes along the road over the band;
/// lines: two transverse lines at the band's edges (a crossing at signals).
enum class TransverseStyle { solid, dashed, zebra, lines };
/// A symbol painted in a lane (table surface_symbols): a turn arrow, the text of a bus lane, the
/// bicycle of a cycle lane.
enum class SymbolKind { arrow, bus, bicycle };

std::string_view to_string(LaneType v);
std::string_view to_string(Direction v);
std::string_view to_string(MarkingKind v);
std::string_view to_string(MarkingStyle v);
std::string_view to_string(DrivingSide v);
std::string_view to_string(PaintColour v);
std::optional<PaintColour> paint_colour_from(std::string_view s);
std::string_view to_string(TransverseKind v);
std::string_view to_string(TransverseStyle v);
std::optional<TransverseKind> transverse_kind_from(std::string_view s);
std::optional<TransverseStyle> transverse_style_from(std::string_view s);
std::string_view to_string(SymbolKind v);
std::optional<SymbolKind> symbol_kind_from(std::string_view s);

std::optional<LaneType> lane_type_from(std::string_view s);
std::optional<Direction> direction_from(std::string_view s);
std::optional<MarkingKind> marking_kind_from(std::string_view s);
std::optional<MarkingStyle> marking_style_from(std::string_view s);
std::optional<DrivingSide> driving_side_from(std::string_view s);

/// One lane of a carriageway.
struct Lane {
    LaneType type = LaneType::travel;
    Direction direction = Direction::forward;
    double width = 3.0; ///< metres, > 0
    /// Where the lane may turn at its end, as turn:lanes gives it ("left;through"); empty: untold or
    /// "none" (no arrow painted).
    std::string turn;
};

/// One marking line of a carriageway, at `offset` metres from the OSM centreline.
struct MarkingLine {
    MarkingKind kind = MarkingKind::middle;
    MarkingStyle style = MarkingStyle::solid;
    double offset = 0.0; ///< metres, negative left
    PaintColour colour = PaintColour::white;
    double width = kDefaultLineWidth; ///< metres of paint across the line, (0, 1]
};

/// The interpreted cross-section of a road: lanes left to right looking along the way, and the
/// lanes+1 marking lines that bound them.
struct LaneLayout {
    std::vector<Lane> lanes;
    std::vector<MarkingLine> markings; ///< lanes.size()+1 entries, left to right
    int forward = 0;   ///< motor lanes (travel+bus) in the way's direction
    int backward = 0;  ///< motor lanes against it
    int both_ways = 0; ///< shared centre lanes
    int oneway = 0;    ///< 1 in the way's direction, -1 against it, 0 two-way
    double width = 0.0;          ///< carriageway width, metres
    double centre_offset = 0.0;  ///< where the OSM line lies, metres from the carriageway's left edge
    /// Where it lies at the way's first and last node (placement:start/end); equal to centre_offset
    /// unless tagged. Marking offsets are given for centre_offset; along the way the lines shift by
    /// centre_offset - (the interpolated value).
    double centre_offset_start = 0.0;
    double centre_offset_end = 0.0;
    std::string placement;       ///< the placement tag honoured, empty for the default (middle)

    double max_abs_offset() const;
};

/// A geographic position, degrees WGS84.
struct LonLat {
    double lon = 0.0; ///< degrees, [-180, 180]
    double lat = 0.0; ///< degrees, [-90, 90]
};

/// An axis-aligned box in degrees.
struct Box {
    double min_lon = 0, min_lat = 0, max_lon = 0, max_lat = 0;
    bool valid() const { return min_lon < max_lon && min_lat < max_lat; }
    bool contains(const LonLat& p) const {
        return p.lon >= min_lon && p.lon <= max_lon && p.lat >= min_lat && p.lat <= max_lat;
    }
};

/// A road as stored: its OSM centreline and the layout read from its tags.
struct Road {
    std::int64_t id = 0; ///< row id, assigned by the store
    std::int64_t osm_way_id = 0;
    std::string highway;
    std::string name;
    std::string tags_json; ///< every source tag, as a JSON object
    LaneLayout layout;
    /// layout as JSON when the writer already has it (the pieces of one way share it); empty: the
    /// store serializes `layout`.
    std::string layout_json;
    std::vector<LonLat> geometry;
    std::int64_t from_node = 0;  ///< OSM node id at the start (negative: a cut made by the bounds)
    std::int64_t to_node = 0;    ///< OSM node id at the end
    std::int64_t junction_id = 0; ///< the junction this road lies inside (too short to keep markings), or 0
};

/// A marking line as stored.
struct Marking {
    std::int64_t id = 0;
    std::int64_t road_id = 0;
    std::int64_t osm_way_id = 0;
    MarkingKind kind = MarkingKind::border;
    MarkingStyle style = MarkingStyle::solid;
    int position = 0; ///< 0 = leftmost line of the carriageway
    double offset = 0.0;
    std::vector<LonLat> geometry;
    PaintColour colour = PaintColour::white;
    double width = kDefaultLineWidth; ///< metres of paint across the line, (0, 1]
};

/// A line across the road: a stop line, a give-way line or a pedestrian crossing.
struct TransverseMarking {
    std::int64_t id = 0;
    std::int64_t road_id = 0;
    std::int64_t osm_node_id = 0; ///< the OSM node it was read from
    TransverseKind kind = TransverseKind::stop_line;
    TransverseStyle style = TransverseStyle::solid;
    Direction direction = Direction::both; ///< the traffic it stops, along the road; both for a crossing
    double depth = 0.3;                    ///< metres along the road: a line's width, a crossing's band
    std::string source;                    ///< the tags it was read from, e.g. "highway=stop direction=forward"
    std::vector<LonLat> geometry;          ///< across the carriageway, left to right looking along the road
};

/// A symbol painted in the middle of a lane.
struct SurfaceSymbol {
    std::int64_t id = 0;
    std::int64_t road_id = 0;
    std::int64_t osm_way_id = 0;
    int lane = 0;            ///< index into the road's layout lanes, left to right looking along the way
    SymbolKind kind = SymbolKind::arrow;
    std::string value;       ///< an arrow's turns ("left;through"), "BUS", "bicycle"
    Direction direction = Direction::forward; ///< the traffic it is for, along the road (never both)
    double bearing = 0.0;    ///< degrees clockwise from north the traffic drives, [0, 360)
    double length = 5.0;     ///< metres along the lane, > 0
    LonLat at;               ///< the symbol's centre
};

/// A segment of a marking line, for map matching.
struct MapSegment {
    LonLat a, b;
    std::int64_t marking_id = 0;
    MarkingKind kind = MarkingKind::border;
    MarkingStyle style = MarkingStyle::solid;
    /// A line across the road (a stop or give-way line, a signalled crossing's edge): marking_id is
    /// then the transverse_markings id.
    bool across = false;
};

enum class JunctionKind { crossroads, T, roundabout, merge, diverge, other };
enum class ReviewStatus { unreviewed, reviewed, needs_fix };

std::string_view to_string(JunctionKind v);
std::string_view to_string(ReviewStatus v);
std::optional<JunctionKind> junction_kind_from(std::string_view s);
std::optional<ReviewStatus> review_status_from(std::string_view s);

/// A junction area: where three or more road ends meet (several nodes when short roads join them).
/// A recorded hand edit (the `edits` table): object and action, the stable keys of a marking
/// (osm_way_id, position) and the state before and after as JSON.
struct Edit {
    std::int64_t id = 0;
    std::string time;   ///< ISO 8601 UTC
    std::string object; ///< "marking" | "junction"
    std::int64_t object_id = 0;
    std::string action; ///< "modify" | "create" | "delete" | "review"
    std::int64_t osm_way_id = 0;
    int position = -1;
    std::string before_json, after_json;
};

struct Junction {
    std::int64_t id = 0;
    std::vector<std::int64_t> osm_node_ids;
    int degree = 0; ///< road ends leaving the area
    JunctionKind kind = JunctionKind::other;
    double complexity = 0.0; ///< higher: more likely to need a human (see generator/README.md)
    ReviewStatus review_status = ReviewStatus::unreviewed;
    std::string review_reason;   ///< why it starts as needs_fix (what flagged it); empty otherwise
    std::vector<LonLat> polygon; ///< outer ring, closed (first == last)
};

} // namespace lanemap
