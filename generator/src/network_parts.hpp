#pragma once
// The road network while it is built, and its steps (build_network in network.cpp runs them in
// order): the graph (network_graph.cpp), way splits and tapers (network_splits.cpp), junction areas
// (network_junctions.cpp), their clusters (network_clusters.cpp), the markings
// (network_markings.cpp) and the lines through junctions (through_lines.cpp), with the geometry they
// share (network_geometry.cpp). Private to the generator.
#include "lanemap/generator/network.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/union_find.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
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

/// A merge or diverge where the slip road runs beside one through end at a fine angle and the through
/// road goes on with the same lines (network_forks.cpp): the through road's lines run on across the
/// node, the slip road's stop at the gore's nose, and the area is the nose's few metres.
struct Fork {
    End near, far, slip;       ///< the through end the slip road runs beside, the other, the slip road
    int slip_outer_line = 0;   ///< the slip road's outer border: its index in the layout's markings
    std::vector<LonLat> outer_run; ///< that border's run on from the nose until it meets the through road's edge
    bool taper = false;        ///< the through road gains or drops a lane at the node: a taper joins it
    /// The through road's ends run on beside the area (the lines leave no area to be trimmed from).
    bool runs_beside(const End& e) const { return !(e.edge == slip.edge && e.at_start == slip.at_start); }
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
    bool crowded = false; ///< more road ends than kMaxJunctionArms: a plain area, flagged for review
    std::optional<Fork> fork;
};

/// A road end at a junction node in the node's frame (step 4): its line outward, its carriageway's
/// edges (negative left, looking outward) and its direction.
struct Arm {
    End end;
    Polyline out; ///< from the node outward, local metres
    double left = 0, right = 0; ///< carriageway edges, seen outward
    double angle = 0;
    double width() const { return right - left; }
};

/// More road ends at one node than any real junction has (a mapping fault, or a hub drawn as a star
/// of ways): the corner search is quadratic in them and its polygon has no meaning, so the node gets a
/// regular polygon for a person to look at instead.
constexpr std::size_t kMaxJunctionArms = 64;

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
/// How far a taper moves the lines sideways (m): the largest distance from a line of `after` to the
/// nearest line of `before` (offsets as traversal_offsets gives them).
double taper_shift(const std::vector<double>& before, const std::vector<double>& after);
/// Degrees (0-180) between two unit vectors.
double degrees_between(Point2 a, Point2 b);
/// Where between `in` (where `is_in` holds) and `out` (where it does not) it stops holding, to a
/// millionth of the step: the value on the `out` side.
template <class Pred> double refine_boundary(double in, double out, Pred is_in) {
    for (int it = 0; it < 30; ++it) {
        const double mid = 0.5 * (in + out);
        (is_in(mid) ? in : out) = mid;
    }
    return out;
}
/// Offset point at arclength s along the line.
Point2 offset_point(const Polyline& line, double s, double off);
/// Point in a closed ring (even-odd).
bool inside_ring(const Polyline& r, Point2 p);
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

/// A layout change at a way split, bridged by a taper: a arrives at the node, b leaves it, in
/// traversal order a -> b.
struct Taper {
    End a, b;
};

/// A two-way road that splits into two one-way carriageways at a node (a dual carriageway begins):
/// no junction, the lanes run on (network_carriageways.cpp).
/// Also a one-way road whose lanes part into two one-way roads (lane_split): then `two_way` is that
/// stem, `away` and `towards` the left and the right part, and the parts' inner lines start on the
/// stem's line between their lanes.
struct CarriagewaySplit {
    std::int64_t node = 0;
    End two_way;
    End away;    ///< the carriageway whose traffic leaves the node (the two-way road's lanes towards it)
    End towards; ///< the one whose traffic comes to the node
    double split_at = 0.0;    ///< where across the stem the parts' inner lines start (left positive, into the node)
    bool two_way_stem = true; ///< false at a lane split
    /// A lane split whose stem has more lanes than its parts together (a toll plaza): the stem's lines
    /// from `outer_left` to `outer_right` (left positive, into the node) go on from the parts'; those
    /// beyond start from the nearer of these two at the node and widen out in a taper.
    bool widens = false;
    double outer_left = 0.0, outer_right = 0.0;
};

/// The graph the steps work on: edges (ways cut at graph nodes), their ends at each node, the ways'
/// lengths, and the junction nodes and tapers step 3 finds. The steps fill in trims and junctions.
struct Graph {
    Graph(const std::vector<WayInput>& w, const NetworkOptions& o) : ways(w), opt(o) {}
    const std::vector<WayInput>& ways;
    const NetworkOptions& opt;
    std::vector<Edge> edges;
    std::unordered_map<std::int64_t, std::vector<End>> at_node;
    std::vector<double> way_length; ///< per way, metres
    std::vector<JNode> jnodes;
    std::unordered_map<std::int64_t, int> jnode_of; ///< OSM node -> index into jnodes
    std::vector<Taper> tapers;
    std::vector<CarriagewaySplit> splits;
    const LaneLayout& layout_of(std::size_t edge) const { return ways[edges[edge].way].proto.layout; }
};

/// Junction nodes merged into areas (step 5).
struct JunctionClusters {
    std::unordered_map<int, int> cluster_index; ///< a cluster's root node -> index into BuiltNetwork::junctions
    std::vector<std::vector<int>> members;      ///< per junction area, its junction nodes
    std::vector<int> root;                      ///< per junction node, its cluster's root node
};

/// Steps 1-2: graph nodes (way ends, shared nodes, sharp bends) and the edges between them.
Graph build_graph(const std::vector<WayInput>& ways, const NetworkOptions& opt);
/// Step 3: way splits joined smoothly where the lines run on, tapers where the layout changes; finds
/// the junction nodes.
void join_way_splits(Graph& g, BuiltNetwork& out);
/// Step 4: each junction node's area and the trims of its road ends.
void build_junction_areas(Graph& g);
/// Step 4 at a fork (see Fork): where the node's three arms (sorted by angle, with the trims the
/// corners gave) are one, sets the trims, joins the through road smoothly across the node and gives
/// the node its area at the nose; false, with nothing changed, where they are not.
bool fork_area(Graph& g, JNode& j, const LocalProjection& proj, const std::vector<Arm>& arms, const std::vector<double>& trim);
/// The lines of a and b (the same offsets) joined across their node as at a way split.
void join_smoothly(Graph& g, const End& a, const End& b);
/// Step 5: roads too short to keep markings lie inside the junction; the junctions they join become
/// one area; roads leave the area where their last line does.
JunctionClusters merge_junctions(Graph& g, BuiltNetwork& out);
/// Step 6: the roads and their markings, trimmed and joined through way splits. Returns, per edge, its
/// index into out.roads (-1 when it has none).
std::vector<int> build_markings(Graph& g, const JunctionClusters& c, BuiltNetwork& out, Warnings& warnings);
/// Step 7: at each taper the lines of one road run on to the nearest of the other's.
void join_tapers(const Graph& g, const std::vector<int>& built_of, BuiltNetwork& out);
/// One taper of step 7 (also a fork's, step 8); counted in out.tapers.
void join_taper(const Taper& t, const std::vector<int>& built_of, BuiltNetwork& out);
/// Step 8: lines that run on through one-node T junctions, merges and diverges (far borders, a slip
/// road's outer border, gore noses); counts them in `out`.
void keep_lines_through(BuiltNetwork& out, const Graph& g, const JunctionClusters& c, const std::vector<int>& built_of);

/// The node's three road ends as a carriageway split: one two-way road and two one-way carriageways,
/// one leaving and one arriving, both carrying the road on (within 45 degrees of it, within 60 of each
/// other), the leaving one on the side where the two-way road's lanes towards the node are.
std::optional<CarriagewaySplit> carriageway_split(const Graph& g, std::int64_t node, const std::vector<End>& ends);
/// The node's three road ends as a lane split: a one-way road whose lanes go on side by side as two
/// one-way roads (a motorway whose lanes part, an exit lane that leaves, a slip road's lane that joins
/// as a lane of its own), the parts within 45 degrees of the stem and of each other.
std::optional<CarriagewaySplit> lane_split(const Graph& g, std::int64_t node, const std::vector<End>& ends);
/// Step 7b: at each carriageway split, each carriageway's lines move out by their inner line's
/// distance from the way at the node, less as the ways part, until they lie that far apart: the
/// inner lines start on the two-way road's centre line and run together until the ways have parted.
void open_carriageway_splits(const Graph& g, const std::vector<int>& built_of, BuiltNetwork& out);

/// The length of an edge's line, metres.
double edge_length(const Edge& e);

/// The threads NetworkOptions::threads asks for: 0 the machine's cores, at most 4.
inline std::size_t network_threads(const NetworkOptions& opt) {
    if (opt.threads > 0) return static_cast<std::size_t>(opt.threads);
    return std::min<std::size_t>(4, std::max(1u, std::thread::hardware_concurrency()));
}

/// Runs fn(i, thread) for i in [0, n) on `threads` threads (thread < threads), in interleaved chunks:
/// each i's result lands in its own slot, so the outcome does not depend on the count.
template <typename Fn>
void parallel_for(std::size_t n, std::size_t threads, Fn&& fn) {
    if (threads == 1 || n < 64) {
        for (std::size_t i = 0; i < n; ++i) fn(i, 0);
        return;
    }
    std::vector<std::thread> pool;
    std::exception_ptr error;
    std::mutex error_mutex;
    for (std::size_t t = 0; t < threads; ++t) {
        pool.emplace_back([&, t] {
            try {
                for (std::size_t i = t; i < n; i += threads) fn(i, t);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
            }
        });
    }
    for (auto& th : pool) th.join();
    if (error) std::rethrow_exception(error);
}

} // namespace lanemap::gen::net
