#include "lanemap/generator/network.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "network_parts.hpp"
#include "polygon_union.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <numbers>
#include <limits>
#include <numeric>
#include <optional>
#include <exception>
#include <mutex>
#include <thread>
#include <unordered_map>

namespace lanemap::gen {
using namespace net;
namespace {

struct Taper {
    End a, b; // a arrives at the node, b leaves it, in traversal order a -> b
};

/// Union-find over junction nodes joined by roads too short to keep markings.
struct Clusters {
    std::vector<int> parent;
    explicit Clusters(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); }
    void join(int a, int b) { parent[find(a)] = find(b); }
};

/// Runs fn(i) for i in [0, n) on the machine's cores (at most 4 threads), in interleaved chunks.
template <typename Fn>
void parallel_for(std::size_t n, Fn&& fn) {
    const std::size_t threads = std::min<std::size_t>(4, std::max(1u, std::thread::hardware_concurrency()));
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


struct Arm {
    End end;
    Polyline out; ///< from the node outward, local metres
    double left = 0, right = 0; ///< carriageway edges, seen outward
    double angle = 0;
    double width() const { return right - left; }
};

int motor_lanes(const LaneLayout& l) { return l.forward + l.backward + l.both_ways; }

} // namespace

double taper_length(double shift) { return std::clamp(10.0 * std::abs(shift), 10.0, 60.0); }

BuiltNetwork build_network(const std::vector<WayInput>& ways, const NetworkOptions& opt, Warnings& warnings) {
    BuiltNetwork out;
    const auto t_start = std::chrono::steady_clock::now();

    // 1. Graph nodes: way ends, and nodes more than one way (or one way twice) passes.
    std::unordered_map<std::int64_t, int> uses;
    uses.reserve(ways.size() * 8);
    for (const auto& w : ways) {
        const std::size_t n = w.nodes.size();
        const bool ring = n > 2 && w.nodes.front() == w.nodes.back();
        for (std::size_t i = 0; i + (ring ? 1 : 0) < n; ++i) ++uses[w.nodes[i]];
    }

    // Sharp bends inside a way (a hairpin folding the carriageway onto itself) become graph nodes too,
    // so that step 3 gives them an area.
    for (const auto& w : ways) {
        const std::size_t n = w.coords.size();
        const double k = std::cos(w.coords[0].lat * std::numbers::pi / 180.0);
        for (std::size_t i = 1; i + 1 < n; ++i) {
            const double ax = (w.coords[i - 1].lon - w.coords[i].lon) * k, ay = w.coords[i - 1].lat - w.coords[i].lat;
            const double bx = (w.coords[i + 1].lon - w.coords[i].lon) * k, by = w.coords[i + 1].lat - w.coords[i].lat;
            const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
            if (na == 0.0 || nb == 0.0) continue;
            if ((ax * bx + ay * by) / (na * nb) > std::cos(70.0 * std::numbers::pi / 180.0)) uses[w.nodes[i]] += 2;
        }
    }

    // 2. Edges between graph nodes.
    std::vector<Edge> edges;
    for (std::size_t wi = 0; wi < ways.size(); ++wi) {
        const auto& w = ways[wi];
        std::size_t start = 0;
        double s_start = 0.0, s_here = 0.0;
        for (std::size_t i = 1; i < w.nodes.size(); ++i) {
            s_here += metres_between(w.coords[i - 1], w.coords[i]);
            if (i + 1 == w.nodes.size() || (opt.junctions && uses[w.nodes[i]] >= 2)) {
                Edge e;
                e.way = wi;
                e.coords.assign(w.coords.begin() + start, w.coords.begin() + i + 1);
                e.from = w.nodes[start];
                e.to = w.nodes[i];
                e.way_s0 = s_start;
                e.way_s1 = s_here;
                edges.push_back(std::move(e));
                start = i;
                s_start = s_here;
            }
        }
    }
    std::vector<double> way_length(ways.size(), 0.0);
    for (const auto& e : edges) way_length[e.way] = std::max(way_length[e.way], e.way_s1);
    std::unordered_map<std::int64_t, std::vector<End>> at_node;
    at_node.reserve(edges.size() * 2);
    for (std::size_t i = 0; i < edges.size(); ++i) {
        at_node[edges[i].from].push_back({i, true});
        at_node[edges[i].to].push_back({i, false});
    }
    auto layout_of = [&](std::size_t edge) -> const LaneLayout& { return ways[edges[edge].way].proto.layout; };
    auto length_of = [&](const Edge& e) {
        double l = 0;
        for (std::size_t k = 1; k < e.coords.size(); ++k) l += metres_between(e.coords[k - 1], e.coords[k]);
        return l;
    };

    const auto tp0 = std::chrono::steady_clock::now();
    // 3. Way splits (degree 2): join smoothly where the lines run on, taper where the layout changes.
    std::vector<Taper> tapers;
    std::vector<JNode> jnodes;
    std::unordered_map<std::int64_t, int> jnode_of;
    for (auto& [node, ends] : at_node) {
        if (!opt.junctions) break;
        if (ends.size() >= 3) {
            jnode_of[node] = static_cast<int>(jnodes.size());
            const Edge& e0 = edges[ends[0].edge];
            jnodes.push_back({node, ends[0].at_start ? e0.coords.front() : e0.coords.back(), ends, {}, 0, 0, 0, false, 360.0});
            continue;
        }
        if (ends.size() != 2 || ends[0].edge == ends[1].edge) continue;
        // A hairpin (the two roads leave the node less than 70 degrees apart): offset lines would fold
        // over each other, so it gets an area like a junction.
        if (arm_angle(edges[ends[0].edge], ends[0].at_start, edges[ends[1].edge], ends[1].at_start) < 70.0) {
            jnode_of[node] = static_cast<int>(jnodes.size());
            const Edge& e0 = edges[ends[0].edge];
            jnodes.push_back({node, ends[0].at_start ? e0.coords.front() : e0.coords.back(), ends, {}, 0, 0, 0, false, 360.0});
            continue;
        }
        // Traverse a -> node -> b. a arrives in its own direction when the node is its end.
        const End a = ends[0].at_start ? ends[1] : ends[0];
        const End b = ends[0].at_start ? ends[0] : ends[1];
        Edge& ea = edges[a.edge];
        Edge& eb = edges[b.edge];
        const double shift_a = placement_shift(layout_of(a.edge), a.at_start ? ea.way_s0 : ea.way_s1, way_length[ea.way]);
        const double shift_b = placement_shift(layout_of(b.edge), b.at_start ? eb.way_s0 : eb.way_s1, way_length[eb.way]);
        const auto off_a = traversal_offsets(layout_of(a.edge), !a.at_start, shift_a);
        const auto off_b = traversal_offsets(layout_of(b.edge), b.at_start, shift_b);
        if (same_offsets(off_a, off_b)) {
            const bool a_owns = a.edge < b.edge;
            auto set = [](Edge& e, bool at_start, std::vector<LonLat> line, bool owns, const End& other) {
                if (at_start) {
                    e.before = std::move(line), e.own_start = owns;
                    e.before_edge = static_cast<int>(other.edge), e.before_at_start = other.at_start;
                } else {
                    e.after = std::move(line), e.own_end = owns;
                    e.after_edge = static_cast<int>(other.edge), e.after_at_start = other.at_start;
                }
            };
            // Enough of the neighbour that the lines' joins and folds near the node come out the same
            // in both pieces.
            const double reach = 8.0 * std::max(layout_of(a.edge).max_abs_offset(), 1.0) + 20.0;
            set(ea, a.at_start, neighbour_line(eb, b.at_start, reach), a_owns, b);
            set(eb, b.at_start, neighbour_line(ea, a.at_start, reach), !a_owns, a);
            ++out.smooth_joins;
        } else {
            double shift = 0.0;
            for (double x : off_b) {
                double best = 1e9;
                for (double y : off_a) best = std::min(best, std::abs(x - y));
                shift = std::max(shift, best);
            }
            const double half = std::min({taper_length(shift) / 2.0, 0.4 * length_of(ea), 0.4 * length_of(eb)});
            (a.at_start ? ea.trim_start : ea.trim_end) = half;
            (b.at_start ? eb.trim_start : eb.trim_end) = half;
            tapers.push_back({a, b});
        }
    }

    const auto tp1 = std::chrono::steady_clock::now();
    // 4. Junction areas: thicken each road end to its carriageway, meet the neighbours' edges in
    //    angular order, trim each road back to its corners (the osm2streets idea).
    // Each junction writes only the trims of its own road ends: the nodes are independent.
    parallel_for(jnodes.size(), [&](std::size_t ji, std::size_t) {
        JNode& j = jnodes[ji];
        const LocalProjection proj(j.loc);
        std::vector<Arm> arms;
        for (const End& end : j.ends) {
            const Edge& e = edges[end.edge];
            Arm arm{end, outward_line(e, end.at_start, proj, 150.0), 0, 0, 0};
            if (arm.out.size() < 2) continue;
            const auto& m = layout_of(end.edge).markings;
            const double total = ways[e.way].coords.empty() ? 0.0 : way_length[e.way];
            const double shift = placement_shift(layout_of(end.edge), end.at_start ? e.way_s0 : e.way_s1, total);
            arm.left = end.at_start ? m.front().offset + shift : -(m.back().offset + shift);
            arm.right = end.at_start ? m.back().offset + shift : -(m.front().offset + shift);
            const Point2 dir = point_at(arm.out, std::min(5.0, length(arm.out)));
            arm.angle = std::atan2(dir.y, dir.x);
            arms.push_back(std::move(arm));
        }
        if (arms.size() < 2) return;
        std::sort(arms.begin(), arms.end(), [](const Arm& x, const Arm& y) { return x.angle < y.angle; });
        double widest = 0.0;
        for (const auto& a : arms) widest = std::max(widest, a.width());
        const double cap = opt.max_trim;
        const double long_trim = opt.long_trim_factor * widest;
        const std::size_t n = arms.size();
        std::vector<double> trim(n, 0.0);
        std::vector<std::optional<Point2>> corner(n);
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t i = k, q = (k + 1) % n;
            double gap = arms[q].angle - arms[i].angle;
            if (q == 0) gap += 2 * std::numbers::pi;
            j.min_angle = std::min(j.min_angle, gap * 180.0 / std::numbers::pi);
            const Polyline li = offset_polyline(arms[i].out, arms[i].left);
            const Polyline rq = offset_polyline(arms[q].out, arms[q].right);
            auto x = first_intersection(li, rq);
            if (x && (arclength_of(arms[i].out, x->second) > cap || arclength_of(arms[q].out, x->second) > cap)) {
                x.reset(); // beyond any sensible area: treat as diverging
            }
            if (x) {
                corner[k] = x->second;
                trim[i] = std::max(trim[i], arclength_of(arms[i].out, x->second));
                trim[q] = std::max(trim[q], arclength_of(arms[q].out, x->second));
            } else if (gap < std::numbers::pi / 3.0) {
                // Roads leaving at a fine angle whose edges do not meet within reach (one of them ends
                // first): they separate where the angle has opened the two half widths apart.
                ++j.missing_corners;
                const double sep = (std::abs(arms[i].left) + std::abs(arms[q].right)) / std::max(std::sin(gap), 1e-3);
                trim[i] = std::max(trim[i], std::min(sep, cap));
                trim[q] = std::max(trim[q], std::min(sep, cap));
            } else {
                // The edges diverge (the outside of a bend): the neighbour's half width is enough.
                ++j.missing_corners;
                trim[i] = std::max(trim[i], std::max(std::abs(arms[q].left), std::abs(arms[q].right)));
                trim[q] = std::max(trim[q], std::max(std::abs(arms[i].left), std::abs(arms[i].right)));
            }
        }
        // Neighbours at a fine angle may still overlap beyond their corner (roads drawn closer than their
        // widths, weaving): each is trimmed on until its facing edge has left the other's carriageway.
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t q = (k + 1) % n;
            double gap = arms[q].angle - arms[k].angle;
            if (q == 0) gap += 2 * std::numbers::pi;
            if (gap >= std::numbers::pi / 3.0) continue;
            auto overlap_until = [&](const Arm& a, double edge, const Arm& b, double from) {
                double last = from;
                sample_across(a.out, from, cap, 1.0, edge, [&](double u, Point2 p) {
                    if (u >= last + 30.0) return false; // parted for 30 m: done
                    double d = 1e300;
                    for (std::size_t t = 0; t + 1 < b.out.size(); ++t) d = std::min(d, distance_to_segment(p, b.out[t], b.out[t + 1]));
                    if (d < b.width() / 2.0 - 0.05) last = u + 1.0;
                    return true;
                });
                return last;
            };
            trim[k] = std::max(trim[k], overlap_until(arms[k], arms[k].left, arms[q], trim[k]));
            trim[q] = std::max(trim[q], overlap_until(arms[q], arms[q].right, arms[k], trim[q]));
        }
        Polyline ring;
        for (std::size_t k = 0; k < n; ++k) {
            if (trim[k] > cap) trim[k] = cap, ++j.capped;
            if (trim[k] > long_trim) ++j.long_merge;
            trim[k] = std::min(trim[k], length(arms[k].out));
            Edge& e = edges[arms[k].end.edge];
            (arms[k].end.at_start ? e.trim_start : e.trim_end) = trim[k];
            ring.push_back(offset_point(arms[k].out, trim[k], arms[k].right));
            ring.push_back(offset_point(arms[k].out, trim[k], arms[k].left));
            if (corner[k]) ring.push_back(*corner[k]);
        }
        // Points closer than a centimetre (a corner on a trim point) would leave sub-millimetre zig-zags
        // that turn into self-intersections once written in degrees.
        ring = remove_duplicates(ring, 0.01);
        if (ring.size() >= 2 && std::hypot(ring.front().x - ring.back().x, ring.front().y - ring.back().y) < 0.01) ring.pop_back();
        if (ring.size() >= 3) ring.push_back(ring.front());
        // The area: the corners' polygon, and each road's carriageway from the node to its trim, so that
        // every trimmed end lies on the boundary even where the corners alone make no simple polygon.
        std::vector<Polyline> parts{ring};
        const bool simple = ring.size() >= 4 && ring_area(ring) > 0.0 && is_valid_polygon(ring);
        for (std::size_t k = 0; k < n && !simple; ++k) {
            if (trim[k] <= 0.0) continue;
            const Polyline piece = cut(arms[k].out, 0.0, trim[k]);
            if (piece.size() >= 2) parts.push_back(carriageway(piece, arms[k].left, arms[k].right));
        }
        int pieces = 0;
        Polyline area = simple ? ring : union_outline(parts, &pieces);
        if (area.size() < 4) {
            std::vector<Point2> pts(ring.begin(), ring.end());
            area = convex_hull(pts);
            j.fallback = true;
        }
        if (pieces > 1) j.fallback = true;
        area = clean_ring(area);
        for (const auto& p : area) j.polygon.push_back(proj.reverse(p));
    });

    const auto tp2 = std::chrono::steady_clock::now();
    // 5. Roads too short to keep markings between their trims lie inside the junction; junctions
    //    they join become one area.
    Clusters clusters(jnodes.size());
    for (auto& e : edges) {
        const double len = length_of(e);
        const auto js = jnode_of.find(e.from), je = jnode_of.find(e.to);
        const bool at_s = js != jnode_of.end(), at_e = je != jnode_of.end();
        if ((at_s || at_e) && e.trim_start + e.trim_end >= len - 0.5) {
            e.junction = at_s ? js->second : je->second;
            if (at_s && at_e) clusters.join(js->second, je->second);
        }
    }
    std::unordered_map<int, int> cluster_index;
    std::vector<std::vector<int>> members;
    for (std::size_t i = 0; i < jnodes.size(); ++i) {
        if (jnodes[i].polygon.empty()) continue;
        const int root = clusters.find(static_cast<int>(i));
        auto [it, fresh] = cluster_index.emplace(root, static_cast<int>(members.size()));
        if (fresh) members.emplace_back();
        members[it->second].push_back(static_cast<int>(i));
    }
    // The areas are independent: built on all cores, from the state before this step (roots of the
    // clusters, which roads lie inside, the trims), with roads found inside applied afterwards in order.
    std::vector<int> root(jnodes.size());
    for (std::size_t i = 0; i < jnodes.size(); ++i) root[i] = clusters.find(static_cast<int>(i));
    std::vector<int> inside_before(edges.size());
    std::vector<std::pair<double, double>> trims_before(edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k) {
        inside_before[k] = edges[k].junction;
        trims_before[k] = {edges[k].trim_start, edges[k].trim_end};
    }
    auto internal = [&](std::size_t edge, int idx) { return inside_before[edge] >= 0 && root[inside_before[edge]] == root[idx]; };
    out.junctions.resize(members.size());
    std::vector<std::vector<std::pair<std::size_t, int>>> consumed(members.size());
    parallel_for(members.size(), [&](std::size_t mi, std::size_t) {
        const auto& m = members[mi];
        Junction jn;
        int capped = 0, missing = 0;
        bool fallback = false, roundabout = false;
        double min_angle = 360.0, lanes = 0.0;
        int in = 0, outgoing = 0, oneways = 0;
        for (int idx : m) {
            const JNode& node = jnodes[idx];
            if (node.node > 0) jn.osm_node_ids.push_back(node.node);
            capped += node.capped + node.long_merge, missing += node.missing_corners;
            fallback = fallback || node.fallback;
            min_angle = std::min(min_angle, node.min_angle);
            for (const End& end : node.ends) {
                const Edge& e = edges[end.edge];
                const WayInput& w = ways[e.way];
                roundabout = roundabout || w.roundabout;
                if (internal(end.edge, idx)) continue;
                ++jn.degree;
                lanes += motor_lanes(w.proto.layout);
                const int ow = w.proto.layout.oneway;
                if (ow != 0) {
                    ++oneways;
                    const bool flows_in = (ow == 1) != end.at_start;
                    (flows_in ? in : outgoing) += 1;
                }
            }
        }
        std::sort(jn.osm_node_ids.begin(), jn.osm_node_ids.end());
        if (roundabout) jn.kind = JunctionKind::roundabout;
        else if (jn.degree == 3 && oneways == 3 && in == 2) jn.kind = JunctionKind::merge;
        else if (jn.degree == 3 && oneways == 3 && outgoing == 2) jn.kind = JunctionKind::diverge;
        else if (jn.degree == 4) jn.kind = JunctionKind::crossroads;
        else if (jn.degree == 3) jn.kind = JunctionKind::T;
        // (degree 2: a hairpin between two roads, other)
        else jn.kind = JunctionKind::other;
        if (m.size() == 1) {
            jn.polygon = jnodes[m[0]].polygon;
        } else {
            // The members' areas and the carriageways of the short roads between them, as one.
            const LocalProjection proj(jnodes[m[0]].loc);
            std::vector<Polyline> parts;
            std::vector<Point2> pts;
            for (int idx : m) {
                Polyline r;
                for (const auto& p : jnodes[idx].polygon) r.push_back(proj.forward(p)), pts.push_back(r.back());
                parts.push_back(std::move(r));
                for (const End& end : jnodes[idx].ends) {
                    const Edge& e = edges[end.edge];
                    if (!end.at_start || !internal(end.edge, idx)) continue;
                    Polyline line;
                    for (const auto& p : e.coords) line.push_back(proj.forward(p));
                    line = remove_duplicates(line);
                    if (line.size() < 2) continue;
                    const auto& mk = ways[e.way].proto.layout.markings;
                    parts.push_back(carriageway(line, mk.front().offset, mk.back().offset));
                }
            }
            int pieces = 0;
            Polyline area = union_outline(parts, &pieces);
            if (area.size() < 4 || pieces > 1) {
                area = convex_hull(pts);
                fallback = true;
            }
            area = clean_ring(area);
            for (const auto& p : area) jn.polygon.push_back(proj.reverse(p));
        }
        // Every road leaving the area starts where its last line leaves the area: the corners of one
        // node alone do not see the neighbours of a cluster, nor a road's strip overlapping another.
        {
            const LocalProjection proj(jnodes[m[0]].loc);
            Polyline area;
            for (const auto& p : jn.polygon) area.push_back(proj.forward(p));
            double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
            for (const auto& p : area) bx0 = std::min(bx0, p.x), bx1 = std::max(bx1, p.x), by0 = std::min(by0, p.y), by1 = std::max(by1, p.y);
            for (int idx : m) {
                for (const End& end : jnodes[idx].ends) {
                    Edge& e = edges[end.edge];
                    if (internal(end.edge, idx)) continue;
                    // Nothing beyond the area's farthest point from this node can leave it.
                    const Point2 at = proj.forward(end.at_start ? e.coords.front() : e.coords.back());
                    double reach = 0.0;
                    for (const auto& p : area) reach = std::max(reach, std::hypot(p.x - at.x, p.y - at.y));
                    reach = 1.5 * reach + 10.0; // arclength: a road may curve before it leaves
                    const Polyline out_line = outward_line(e, end.at_start, proj, reach);
                    if (out_line.size() < 2) continue;
                    double& trim = end.at_start ? e.trim_start : e.trim_end;
                    double need = trim;
                    for (const auto& mk : ways[e.way].proto.layout.markings) {
                        const double off = end.at_start ? mk.offset : -mk.offset;
                        const Polyline line = offset_polyline(out_line, off);
                        // Half a metre beyond the exit: on a polyline the cross-section through the exit
                        // point is only approximately perpendicular to the line there.
                        if (!line.empty() && inside_ring(area, line.back()) && length(out_line) >= length_of(e) - 0.01) {
                            need = std::numeric_limits<double>::infinity(); // never leaves the area on this road
                        } else if (auto x = last_intersection(line, area)) {
                            const double sx = arclength_of(out_line, *x);
                            if (sx > trim + 0.01) need = std::max(need, sx + 0.5);
                        }
                        // A line running along the boundary, just inside, may never cross it: walk it too.
                        if (std::isfinite(need)) {
                            // Cross-sections every 0.25 m; inside by more than 5 cm counts (a line ending on
                            // the boundary is not inside).
                            const double from = need;
                            sample_across(out_line, from, 1e300, 0.25, off, [&](double u, Point2 p) {
                                if (p.x >= bx0 && p.x <= bx1 && p.y >= by0 && p.y <= by1 && inside_ring(area, p) &&
                                    distance_to_ring(area, p) > 0.05) {
                                    need = std::max(need, u + 0.25);
                                }
                                return true;
                            });
                        }
                    }
                    const double len = length_of(e);
                    const double other = end.at_start ? trims_before[end.edge].second : trims_before[end.edge].first;
                    if (need >= len - other - 0.5) {
                        consumed[mi].emplace_back(end.edge, idx); // nothing of it is left outside the area
                        continue;
                    }
                    trim = need;
                }
            }
        }
        // See generator/README.md for the score.
        jn.complexity = jn.degree + 0.25 * lanes + 2.0 * (static_cast<double>(m.size()) - 1.0) + 2.0 * capped +
                        1.0 * missing + (fallback ? 2.0 : 0.0) + (min_angle < 20.0 ? 2.0 : 0.0);
        jn.complexity = std::round(jn.complexity * 100.0) / 100.0;
        // Written in degrees: snap to 1e-7 degree (about 1 cm, OSM's own precision) and make sure the
        // ring is valid there, where SpatiaLite and GDAL will check it.
        {
            Polyline deg;
            for (const auto& p : jn.polygon) deg.push_back({std::round(p.lon * 1e7) / 1e7, std::round(p.lat * 1e7) / 1e7});
            deg = remove_spikes(deg);
            if (deg.size() < 4 || !is_valid_polygon(deg)) {
                Polyline fixed = union_outline({deg});
                for (auto& p : fixed) p = {std::round(p.x * 1e7) / 1e7, std::round(p.y * 1e7) / 1e7};
                fixed = remove_spikes(fixed);
                if (fixed.size() < 4 || !is_valid_polygon(fixed)) fixed = convex_hull(deg), fallback = true;
                deg = fixed;
            }
            jn.polygon.clear();
            for (const auto& p : deg) jn.polygon.push_back({p.x, p.y});
        }
        jn.review_status = jn.complexity >= opt.needs_fix_score ? ReviewStatus::needs_fix : ReviewStatus::unreviewed;
        out.junctions[mi] = std::move(jn);
    });
    for (const auto& list : consumed) {
        for (const auto& [edge, idx] : list) edges[edge].junction = idx;
    }

    const auto tp3 = std::chrono::steady_clock::now();
    // 6. Markings, trimmed, joined through way splits.
    std::vector<int> built_of(edges.size(), -1);
    std::vector<std::optional<BuiltRoad>> built_edges(edges.size());
    std::vector<int> junction_of_edge(edges.size(), -1);
    std::vector<Warnings> thread_warnings(4);
    for (auto& e : edges) {
        if (e.junction >= 0) {
            auto it = cluster_index.find(clusters.find(e.junction));
            e.junction = it == cluster_index.end() ? -1 : it->second; // now an index into out.junctions
        }
    }
    parallel_for(edges.size(), [&](std::size_t ei, std::size_t thread) {
        const Edge& e = edges[ei];
        const WayInput& w = ways[e.way];
        double lo0 = e.coords[0].lon, lo1 = lo0, la0 = e.coords[0].lat, la1 = la0;
        for (const auto& p : e.coords) {
            lo0 = std::min(lo0, p.lon), lo1 = std::max(lo1, p.lon);
            la0 = std::min(la0, p.lat), la1 = std::max(la1, p.lat);
        }
        const LocalProjection proj({(lo0 + lo1) / 2.0, (la0 + la1) / 2.0});
        Polyline local;
        for (const auto& p : e.coords) local.push_back(proj.forward(p));
        local = remove_duplicates(local);
        if (local.size() < 2 || length(local) < 0.05) {
            thread_warnings[thread].add("way: degenerate geometry", "way " + std::to_string(w.proto.osm_way_id) +
                                                                         " has a piece with fewer than 2 distinct nodes");
            return;
        }
        BuiltRoad built;
        built.road = w.proto;
        built.road.geometry.clear();
        for (const auto& p : local) built.road.geometry.push_back(proj.reverse(p));
        built.road.from_node = e.from;
        built.road.to_node = e.to;
        int junction = e.junction;
        if (junction < 0 && length(local) - e.trim_start - e.trim_end < 0.5) {
            // Trimmed away from both ends: the road lies inside the area at one of them.
            for (std::int64_t n : {e.from, e.to}) {
                auto jn = jnode_of.find(n);
                if (jn == jnode_of.end()) continue;
                auto ci = cluster_index.find(root[jn->second]);
                if (ci != cluster_index.end()) {
                    junction = ci->second;
                    break;
                }
            }
        }
        const double len = length(local);
        if (junction < 0) {
            const double s0 = e.trim_start, s1 = len - e.trim_end;
            // placement:start/end: the lines' reference moves across the way, vertex by vertex.
            Polyline lines_ref = local;
            const auto& lay = w.proto.layout;
            if (lay.centre_offset_start != lay.centre_offset || lay.centre_offset_end != lay.centre_offset) {
                double acc = 0.0;
                for (std::size_t k = 0; k < local.size(); ++k) {
                    if (k) acc += std::hypot(local[k].x - local[k - 1].x, local[k].y - local[k - 1].y);
                    const Point2 a = local[k == 0 ? 0 : k - 1], b = local[k + 1 < local.size() ? k + 1 : k];
                    const double dx = b.x - a.x, dy = b.y - a.y, l = std::hypot(dx, dy);
                    if (l <= 0.0) continue;
                    // Arclength mapped onto the way's own measure, so its ends come out exact.
                    const double f = len > 0.0 ? acc / len : 0.0;
                    const double sh = placement_shift(lay, e.way_s0 + f * (e.way_s1 - e.way_s0), way_length[e.way]);
                    lines_ref[k] = {local[k].x + dy / l * sh, local[k].y - dx / l * sh};
                }
            }
            const Polyline piece = s1 - s0 >= 0.5 ? cut(lines_ref, s0, s1) : lines_ref;
            OffsetOptions oo;
            oo.miter_limit = opt.miter_limit;
            // Through a way split the line is offset together with the neighbour's first metres and
            // cut at the node, so both pieces get the same join there, and folds across it are cut.
            // Only as far as the neighbour keeps its lines: both pieces must see the same window.
            auto kept = [&](int other, bool other_at_start) {
                const Edge& n = edges[static_cast<std::size_t>(other)];
                return length_of(n) - (other_at_start ? n.trim_end : n.trim_start);
            };
            // From the node, exactly `limit` metres (the last point interpolated).
            auto window = [&](const std::vector<LonLat>& line, double limit, Point2 node) {
                Polyline win;
                double acc = 0.0;
                Point2 prev = node;
                for (const auto& c : line) {
                    const Point2 p = proj.forward(c);
                    const double l = std::hypot(p.x - prev.x, p.y - prev.y);
                    if (acc + l >= limit) {
                        if (l > 0.0 && limit - acc > 1e-3) {
                            const double f = (limit - acc) / l;
                            win.push_back({prev.x + f * (p.x - prev.x), prev.y + f * (p.y - prev.y)});
                        }
                        break;
                    }
                    acc += l;
                    win.push_back(p);
                    prev = p;
                }
                return win;
            };
            Polyline before, after;
            if (s0 == 0.0 && e.before_edge >= 0) {
                before = window(e.before, kept(e.before_edge, e.before_at_start), local.front());
                std::reverse(before.begin(), before.end());
            }
            if (e.trim_end == 0.0 && e.after_edge >= 0) {
                after = window(e.after, kept(e.after_edge, e.after_at_start), local.back());
            }
            const auto& lines = w.proto.layout.markings;
            for (std::size_t k = 0; k < lines.size(); ++k) {
                Marking m;
                m.osm_way_id = w.proto.osm_way_id;
                m.kind = lines[k].kind;
                m.style = lines[k].style;
                m.position = static_cast<int>(k);
                m.offset = lines[k].offset;
                Polyline g = before.empty() && after.empty()
                                 ? offset_polyline(piece, lines[k].offset, oo)
                                 : offset_through(piece, before, after, lines[k].offset, oo, e.own_start, e.own_end);
                // A fold cut across the whole piece leaves nothing of it: then the piece on its own.
                if (g.size() < 2) g = offset_polyline(piece, lines[k].offset, oo);
                for (const auto& p : g) m.geometry.push_back(proj.reverse(p));
                built.markings.push_back(std::move(m));
            }
        }
        built_edges[ei] = std::move(built);
        junction_of_edge[ei] = junction;
    });
    for (auto& tw : thread_warnings) warnings.merge(tw);
    for (std::size_t ei = 0; ei < edges.size(); ++ei) {
        if (!built_edges[ei]) continue;
        built_of[ei] = static_cast<int>(out.roads.size());
        out.roads.push_back(std::move(*built_edges[ei]));
        out.road_junction.push_back(junction_of_edge[ei]);
    }

    const auto tp4 = std::chrono::steady_clock::now();
    // 7. Tapers: each line of the road after a layout change starts where the nearest line of the road
    //    before it ended; lines that end there run on to the nearest line that starts.
    for (const Taper& t : tapers) {
        const int ia = built_of[t.a.edge], ib = built_of[t.b.edge];
        if (ia < 0 || ib < 0 || out.road_junction[ia] >= 0 || out.road_junction[ib] >= 0) continue;
        auto& ma = out.roads[ia].markings;
        auto& mb = out.roads[ib].markings;
        if (ma.empty() || mb.empty()) continue;
        auto node_end = [](const Marking& m, bool at_start) { return at_start ? m.geometry.front() : m.geometry.back(); };
        auto extend = [](Marking& m, bool at_start, LonLat p) {
            if (at_start) m.geometry.insert(m.geometry.begin(), p);
            else m.geometry.push_back(p);
        };
        std::vector<LonLat> ea, eb;
        std::vector<double> oa, ob;
        for (const auto& m : ma) ea.push_back(node_end(m, t.a.at_start)), oa.push_back(t.a.at_start ? -m.offset : m.offset);
        for (const auto& m : mb) eb.push_back(node_end(m, t.b.at_start)), ob.push_back(t.b.at_start ? m.offset : -m.offset);
        auto nearest = [](const std::vector<double>& v, double x) {
            std::size_t best = 0;
            for (std::size_t i = 1; i < v.size(); ++i) {
                if (std::abs(v[i] - x) < std::abs(v[best] - x)) best = i;
            }
            return best;
        };
        std::vector<bool> used(ma.size(), false);
        for (std::size_t k = 0; k < mb.size(); ++k) {
            const std::size_t pa = nearest(oa, ob[k]);
            used[pa] = true;
            extend(mb[k], t.b.at_start, ea[pa]);
        }
        for (std::size_t k = 0; k < ma.size(); ++k) {
            if (!used[k]) extend(ma[k], t.a.at_start, eb[nearest(ob, oa[k])]);
        }
        ++out.tapers;
    }
    // 8. Lines that run on through a T, a merge or a diverge (through_lines.cpp).
    keep_lines_through(out, members, jnodes, edges, built_of, ways, way_length);
    if (std::getenv("LANEMAP_TIMING")) {
        const auto tp5 = std::chrono::steady_clock::now();
        auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
        std::fprintf(stderr, "network: graph %.0f, splits %.0f, junctions %.0f, clusters %.0f, markings %.0f, tapers %.0f ms\n",
                     ms(t_start, tp0), ms(tp0, tp1), ms(tp1, tp2), ms(tp2, tp3), ms(tp3, tp4), ms(tp4, tp5));
    }
    return out;
}

} // namespace lanemap::gen
