#pragma once
// The road network's parts shared by its steps (network.cpp builds the graph, junction areas and lines;
// through_lines.cpp lets lines run on through T junctions, merges and diverges): the graph's edges and
// junction nodes, and the geometry they are built with. Private to the generator.
#include "lanemap/generator/network.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace lanemap::gen::net {

/// A piece of a way between two graph nodes.
struct Edge {
    std::size_t way = 0;
    std::vector<LonLat> coords;
    std::int64_t from = 0, to = 0;
    double trim_start = 0.0, trim_end = 0.0;
    // Where the road runs on through a way split: the neighbour's first metres beyond each end, from
    // the node outward (the node itself left out).
    std::vector<LonLat> before, after;
    int before_edge = -1, after_edge = -1; ///< the neighbour each came from
    bool before_at_start = false, after_at_start = false; ///< the neighbour's end at the shared node
    bool own_start = true, own_end = true;
    int junction = -1; ///< cluster index when the edge lies inside a junction
    double way_s0 = 0.0, way_s1 = 0.0; ///< metres along its way where the edge starts and ends
};

/// One end of an edge at a graph node.
struct End {
    std::size_t edge;
    bool at_start;
};

/// A junction node while it is being built.
struct JNode {
    std::int64_t node;
    LonLat loc;
    std::vector<End> ends;
    std::vector<LonLat> polygon;
    int capped = 0, missing_corners = 0, long_merge = 0;
    bool fallback = false;
    double min_angle = 360.0;
};

/// Metres between two nearby points (equirectangular).
double metres_between(LonLat a, LonLat b);
/// The edge's first `reach` metres seen from the given end, without the node itself.
std::vector<LonLat> neighbour_line(const Edge& e, bool at_start, double reach);
/// The edge from the given end outward, in the frame, until `reach` metres of it are taken.
Polyline outward_line(const Edge& e, bool at_start, const LocalProjection& proj, double reach);
/// The carriageway between the offsets `left` and `right` of the line, as a closed ring.
Polyline carriageway(const Polyline& line, double left, double right);
/// Degrees between two road ends leaving the same node, from their first 5 m.
double arm_angle(const Edge& a, bool a_start, const Edge& b, bool b_start);
/// How far right the lines move at `s` metres along a way of length `total` (placement:start/end).
double placement_shift(const LaneLayout& l, double s, double total);
/// Marking offsets seen in the traversal direction, sorted.
std::vector<double> traversal_offsets(const LaneLayout& l, bool own_direction, double shift);
/// The same offsets within a centimetre.
bool same_offsets(const std::vector<double>& a, const std::vector<double>& b);
/// Offset point at arclength s along the line.
Point2 offset_point(const Polyline& line, double s, double off);
/// Point in a closed ring (even-odd).
bool inside_ring(const Polyline& r, Point2 p);
/// Metres from p to the ring's boundary.
double distance_to_ring(const Polyline& r, Point2 p);
/// The crossing of the line with the ring farthest along the line.
std::optional<Point2> last_intersection(const Polyline& line, const Polyline& ring);
/// A closed ring without repeated points and without spikes (a vertex whose neighbours coincide).
Polyline remove_spikes(Polyline r);
/// The ring without points closer than 1 cm, made valid if that is needed.
Polyline clean_ring(Polyline ring);
/// The offset line of `piece` computed on before + piece + after and cut where the piece begins and
/// ends. At a bevelled join the owner keeps both bevel points, the other piece only its own.
Polyline offset_through(const Polyline& piece, const Polyline& before, const Polyline& after, double d,
                        const OffsetOptions& oo, bool own_start, bool own_end);

/// Calls fn(u, p) for u = from, from + step, ... < min(to, length): p the point at `off` metres across
/// the line at arclength u. One pass along the line; fn returns false to stop.
template <typename Fn>
void sample_across(const Polyline& line, double from, double to, double step, double off, Fn&& fn) {
    double acc = 0.0, u = from;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const double dx = line[i + 1].x - line[i].x, dy = line[i + 1].y - line[i].y;
        const double l = std::sqrt(dx * dx + dy * dy);
        if (l <= 0.0) continue;
        const double tx = dx / l, ty = dy / l;
        for (; u < acc + l && u < to; u += step) {
            const double r = u - acc;
            if (r < 0.0) continue;
            if (!fn(u, Point2{line[i].x + tx * r + ty * off, line[i].y + ty * r - tx * off})) return;
        }
        acc += l;
        if (u >= to) return;
    }
}

/// Step 8 of build_network: lines that run on through one-node T junctions, merges and diverges
/// (far borders, a slip road's outer border, gore noses); counts them in `out`.
void keep_lines_through(BuiltNetwork& out, const std::vector<std::vector<int>>& members, const std::vector<JNode>& jnodes,
                        const std::vector<Edge>& edges, const std::vector<int>& built_of, const std::vector<WayInput>& ways,
                        const std::vector<double>& way_length);

} // namespace lanemap::gen::net
