#include "lanemap/generator/network.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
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
namespace {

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

struct Taper {
    End a, b; // a arrives at the node, b leaves it, in traversal order a -> b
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

double metres_between(LonLat a, LonLat b) {
    const double k = 6378137.0 * std::numbers::pi / 180.0;
    return std::hypot((a.lon - b.lon) * k * std::cos(a.lat * std::numbers::pi / 180.0), (a.lat - b.lat) * k);
}

/// The edge's first `reach` metres seen from the given end, without the node itself.
std::vector<LonLat> neighbour_line(const Edge& e, bool at_start, double reach) {
    std::vector<LonLat> out;
    const auto n = e.coords.size();
    LonLat prev = at_start ? e.coords.front() : e.coords.back();
    double acc = 0.0;
    for (std::size_t k = 1; k < n && acc < reach; ++k) {
        const LonLat p = at_start ? e.coords[k] : e.coords[n - 1 - k];
        const double d = metres_between(p, prev);
        if (d <= 1e-3) continue;
        acc += d;
        out.push_back(p);
        prev = p;
    }
    return out;
}

/// The edge from the given end outward, in the frame, until `reach` metres of it are taken.
Polyline outward_line(const Edge& e, bool at_start, const LocalProjection& proj, double reach) {
    Polyline out;
    double acc = 0.0;
    const std::size_t n = e.coords.size();
    for (std::size_t k = 0; k < n && acc < reach; ++k) {
        const Point2 p = proj.forward(at_start ? e.coords[k] : e.coords[n - 1 - k]);
        if (!out.empty()) acc += std::hypot(p.x - out.back().x, p.y - out.back().y);
        out.push_back(p);
    }
    return remove_duplicates(out);
}

/// The carriageway between the offsets `left` and `right` of the line, as a closed ring.
Polyline carriageway(const Polyline& line, double left, double right) {
    Polyline ring = offset_polyline(line, left);
    const Polyline r = offset_polyline(line, right);
    ring.insert(ring.end(), r.rbegin(), r.rend());
    ring.push_back(ring.front());
    return ring;
}

/// Degrees between two road ends leaving the same node, from their first 5 m.
double arm_angle(const Edge& a, bool a_start, const Edge& b, bool b_start) {
    const LonLat node = a_start ? a.coords.front() : a.coords.back();
    const LocalProjection proj(node);
    auto dir = [&](const Edge& e, bool at_start) { return outward_line(e, at_start, proj, 5.0).back(); };
    const Point2 u = dir(a, a_start), v = dir(b, b_start);
    const double nu = std::hypot(u.x, u.y), nv = std::hypot(v.x, v.y);
    if (nu < 1e-6 || nv < 1e-6) return 180.0;
    return std::acos(std::clamp((u.x * v.x + u.y * v.y) / (nu * nv), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

/// How far right the lines move at `s` metres along a way of length `total` (placement:start/end):
/// centre_offset - the OSM line's position interpolated between start and end.
double placement_shift(const LaneLayout& l, double s, double total) {
    if (l.centre_offset_start == l.centre_offset && l.centre_offset_end == l.centre_offset) return 0.0;
    const double f = total > 0.0 ? std::clamp(s / total, 0.0, 1.0) : 0.0;
    return l.centre_offset - (l.centre_offset_start + f * (l.centre_offset_end - l.centre_offset_start));
}

/// Marking offsets seen in the traversal direction (leaving the node when `leaving`).
std::vector<double> traversal_offsets(const LaneLayout& l, bool own_direction, double shift) {
    std::vector<double> out;
    for (const auto& m : l.markings) out.push_back(own_direction ? m.offset + shift : -(m.offset + shift));
    std::sort(out.begin(), out.end());
    return out;
}

bool same_offsets(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::abs(a[i] - b[i]) > 0.01) return false;
    }
    return true;
}

/// Offset point at arclength s along the line.
Point2 offset_point(const Polyline& line, double s, double off) {
    const Point2 p = point_at(line, s);
    // Direction of the segment holding s.
    double acc = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const double l = std::hypot(line[i + 1].x - line[i].x, line[i + 1].y - line[i].y);
        if ((acc + l >= s || i + 2 == line.size()) && l > 0.0) {
            const double tx = (line[i + 1].x - line[i].x) / l, ty = (line[i + 1].y - line[i].y) / l;
            return {p.x + ty * off, p.y - tx * off};
        }
        acc += l;
    }
    return p;
}

bool inside_ring(const Polyline& r, Point2 p) {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
        if ((r[i].y > p.y) != (r[j].y > p.y) && p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x) {
            in = !in;
        }
    }
    return in;
}

double distance_to_ring(const Polyline& r, Point2 p) {
    double d = 1e300;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) d = std::min(d, distance_to_segment(p, r[i], r[i + 1]));
    return d;
}

/// The crossing of the line with the ring farthest along the line.
std::optional<Point2> last_intersection(const Polyline& line, const Polyline& ring) {
    // The ring's box first: most of a road lies far outside it.
    double x0 = ring[0].x, x1 = x0, y0 = ring[0].y, y1 = y0;
    for (const auto& p : ring) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    std::optional<Point2> best;
    double best_s = -1.0, acc = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const Point2 a = line[i], b = line[i + 1];
        const double l = std::hypot(b.x - a.x, b.y - a.y);
        if (std::max(a.x, b.x) >= x0 && std::min(a.x, b.x) <= x1 && std::max(a.y, b.y) >= y0 && std::min(a.y, b.y) <= y1) {
            for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
                if (auto x = segment_intersection(a, b, ring[k], ring[k + 1])) {
                    const double s = acc + std::hypot(x->x - a.x, x->y - a.y);
                    if (s > best_s) best_s = s, best = x;
                }
            }
        }
        acc += l;
    }
    return best;
}

/// A closed ring without repeated points and without spikes (a vertex whose neighbours coincide).
Polyline remove_spikes(Polyline r) {
    if (r.size() >= 2 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
    bool changed = true;
    while (changed && r.size() >= 3) {
        changed = false;
        for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
            const Point2 a = r[(i + r.size() - 1) % r.size()], b = r[i], c = r[(i + 1) % r.size()];
            if ((a.x == b.x && a.y == b.y) || (a.x == c.x && a.y == c.y)) {
                r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
                changed = true;
            }
        }
    }
    if (!r.empty()) r.push_back(r.front());
    return r;
}

/// The ring without points closer than 1 cm, made valid if that is needed.
Polyline clean_ring(Polyline ring) {
    ring = remove_duplicates(ring, 0.01);
    if (ring.size() >= 2) ring.back() = ring.front();
    if (ring.size() >= 4 && is_valid_polygon(ring)) return ring;
    Polyline fixed = remove_duplicates(union_outline({ring}), 0.01);
    if (fixed.size() >= 2) fixed.back() = fixed.front();
    return fixed.size() >= 4 ? fixed : ring;
}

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

/// Where the offset line `v` crosses the cross-section of the source line at its vertex ext[i] (the
/// bisector of the two segments' normals): the index k of the crossing segment v[k]-v[k+1] and the
/// point. Of several crossings the one nearest where the join would lie. Used where the join at a way
/// split was folded away: both pieces then cut the line at the same point, whichever window each saw.
std::optional<std::pair<std::size_t, Point2>> node_crossing(const std::vector<std::pair<Point2, double>>& v,
                                                            const Polyline& ext, std::size_t i, double d) {
    if (i == 0 || i + 1 >= ext.size() || v.size() < 2) return std::nullopt;
    auto normal = [](Point2 a, Point2 b) {
        const double l = std::hypot(b.x - a.x, b.y - a.y);
        return l > 0.0 ? Point2{(b.y - a.y) / l, -(b.x - a.x) / l} : Point2{0.0, 0.0};
    };
    const Point2 n0 = normal(ext[i - 1], ext[i]), n1 = normal(ext[i], ext[i + 1]);
    Point2 n{n0.x + n1.x, n0.y + n1.y};
    const double len = std::hypot(n.x, n.y);
    if (len < 0.2) return std::nullopt; // a hairpin: no cross-section to speak of
    n = {n.x / len, n.y / len};
    const double expected = d / (len / 2.0); // where the miter point would lie along n
    const double reach = 4.0 * std::abs(expected) + 1.0;
    const Point2 c = ext[i], a{c.x - n.x * reach, c.y - n.y * reach}, b{c.x + n.x * reach, c.y + n.y * reach};
    std::optional<std::pair<std::size_t, Point2>> best;
    double best_gap = 1e300;
    for (std::size_t k = 0; k + 1 < v.size(); ++k) {
        if (auto x = segment_intersection(v[k].first, v[k + 1].first, a, b)) {
            const double t = (x->x - c.x) * n.x + (x->y - c.y) * n.y;
            if (std::abs(t - expected) < best_gap) best_gap = std::abs(t - expected), best = std::pair{k, *x};
        }
    }
    return best;
}

/// The offset line of `piece` computed on before + piece + after and cut where the piece begins and
/// ends. At a bevelled join the owner keeps both bevel points, the other piece only its own.
Polyline offset_through(const Polyline& piece, const Polyline& before, const Polyline& after, double d,
                        const OffsetOptions& oo, bool own_start, bool own_end) {
    // The node's arclength must come out exactly as offset_polyline counts it: no merging of points
    // here, so the windows leave out anything within a millimetre of the piece's ends.
    auto far = [](Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y) > 1e-3; };
    Polyline ext;
    for (const auto& p : before) {
        if (far(p, piece.front()) && (ext.empty() || far(p, ext.back()))) ext.push_back(p);
    }
    const std::size_t first = ext.size();
    ext.insert(ext.end(), piece.begin(), piece.end());
    const std::size_t last = ext.size() - 1;
    for (const auto& p : after) {
        if (far(p, piece.back()) && far(p, ext.back())) ext.push_back(p);
    }
    double s0 = 0.0, s1 = 0.0, acc = 0.0;
    for (std::size_t i = 1; i < ext.size(); ++i) {
        // Summed exactly as offset_polyline sums it (sqrt, not hypot), so the comparisons below hold.
        const double dx = ext[i].x - ext[i - 1].x, dy = ext[i].y - ext[i - 1].y;
        acc += std::sqrt(dx * dx + dy * dy);
        if (i == first) s0 = acc;
        if (i == last) s1 = acc;
    }
    if (last == 0) s1 = 0.0;
    const auto v = offset_polyline_with_arclength(ext, d, oo);
    constexpr double eps = 1e-7;
    Polyline out;
    std::vector<Point2> start, end;
    // Vertex indices of v kept between the ends (all, unless a folded join moves an end).
    std::size_t k_lo = 0, k_hi = v.size();
    for (const auto& [p, sv] : v) {
        if (std::abs(sv - s0) <= eps && !before.empty()) start.push_back(p);
    }
    if (before.empty()) {
        for (const auto& [p, sv] : v) {
            if (sv <= eps) start.push_back(p);
        }
    } else if (start.empty()) {
        // The join at the node was cut away with a fold: the piece starts where the line crosses the
        // node's cross-section, where the other piece ends.
        if (auto x = node_crossing(v, ext, first, d)) {
            start.push_back(x->second);
            k_lo = x->first + 1;
        }
    } else if (!own_start && start.size() > 1) {
        start.erase(start.begin(), start.end() - 1);
    }
    out.insert(out.end(), start.begin(), start.end());
    for (const auto& [p, sv] : v) {
        if (std::abs(sv - s1) <= eps) end.push_back(p);
    }
    if (!after.empty() && end.empty()) {
        if (auto x = node_crossing(v, ext, last, d)) {
            end.push_back(x->second); // where the other piece starts
            k_hi = x->first + 1;
        } else {
            for (const auto& [p, sv] : v) {
                if (sv > s1 + eps) {
                    end.push_back(p); // no cross-section: the first vertex past the node
                    break;
                }
            }
        }
    }
    for (std::size_t k = k_lo; k < k_hi; ++k) {
        if (v[k].second > s0 + eps && v[k].second < s1 - eps) out.push_back(v[k].first);
    }
    if (!after.empty() && !own_end && end.size() > 1) {
        end.resize(1);
    }
    out.insert(out.end(), end.begin(), end.end());
    return remove_reversals(remove_duplicates(out, 1e-6), std::max(0.5, std::abs(d)));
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
    // 8. Lines that run on through a T, a merge or a diverge. Where two ends leave in line (within 30
    //    degrees) with the same lines and the third joins from one side: the border opposite it is
    //    not interrupted; it runs along the area's far edge, so it stays out of the area. Where the
    //    third joins at a fine angle (a slip road merging or diverging), the facing borders of it and
    //    of the through end beside it meet at a gore nose, and the V between them leaves the area.
    for (std::size_t mi = 0; mi < members.size(); ++mi) {
        const JunctionKind kind = out.junctions[mi].kind;
        if (members[mi].size() != 1 || (kind != JunctionKind::T && kind != JunctionKind::merge && kind != JunctionKind::diverge)) continue;
        const JNode& j = jnodes[members[mi][0]];
        if (j.ends.size() != 3) continue;
        const LocalProjection proj(j.loc);
        Point2 dir[3];
        bool ok = true;
        for (std::size_t k = 0; k < 3; ++k) {
            const End& end = j.ends[k];
            const Polyline o = outward_line(edges[end.edge], end.at_start, proj, 10.0);
            const int bi = built_of[end.edge];
            if (o.size() < 2 || bi < 0 || out.road_junction[bi] >= 0 || out.roads[bi].markings.size() < 2 ||
                ways[edges[end.edge].way].roundabout) {
                ok = false;
                break;
            }
            const double l = std::hypot(o.back().x, o.back().y);
            dir[k] = {o.back().x / l, o.back().y / l};
        }
        if (!ok) continue;
        auto angle = [&](int x, int y) {
            return std::acos(std::clamp(dir[x].x * dir[y].x + dir[x].y * dir[y].y, -1.0, 1.0)) * 180.0 / std::numbers::pi;
        };
        int side = -1;
        bool fine = false;
        for (int c = 0; c < 3; ++c) {
            const int x = (c + 1) % 3, y = (c + 2) % 3;
            if (angle(x, y) < 150.0) continue;
            const double narrow = std::min(angle(c, x), angle(c, y));
            if (narrow >= 30.0) side = c, fine = false;
            else if (kind != JunctionKind::T) side = c, fine = true;
        }
        if (side < 0) continue;
        // Outward offsets of an end's lines (negative: left, looking away from the node).
        auto outward = [&](const End& e, const Marking& m) { return e.at_start ? m.offset : -m.offset; };
        auto border_at = [&](const End& e, bool leftmost) -> Marking* {
            Marking* best = nullptr;
            for (auto& m : out.roads[built_of[e.edge]].markings) {
                if (m.kind != MarkingKind::border || m.geometry.size() < 2) continue;
                if (!best || (leftmost ? outward(e, m) < outward(e, *best) : outward(e, m) > outward(e, *best))) best = &m;
            }
            return best;
        };
        auto node_end = [](const End& e, const Marking& m) { return e.at_start ? m.geometry.front() : m.geometry.back(); };
        auto extend = [](const End& e, Marking& m, LonLat p) {
            if (e.at_start) m.geometry.insert(m.geometry.begin(), p);
            else m.geometry.push_back(p);
        };
        Polyline area;
        for (const auto& p : out.junctions[mi].polygon) area.push_back(proj.forward(p));
        // Traverse a -> node -> b; the side road lies right of it when it turns clockwise from a's way in.
        const End a = j.ends[(side + 1) % 3], b = j.ends[(side + 2) % 3], c = j.ends[side];
        const Point2 da = dir[(side + 1) % 3], db = dir[(side + 2) % 3], dc = dir[side];
        const bool c_right = (-da.x) * dc.y - (-da.y) * dc.x < 0.0; // travelling in along -da
        const auto& la = layout_of(a.edge);
        const auto& lb = layout_of(b.edge);
        const Edge& ea = edges[a.edge];
        const Edge& eb = edges[b.edge];
        const auto off_a = traversal_offsets(la, !a.at_start, placement_shift(la, a.at_start ? ea.way_s0 : ea.way_s1, way_length[ea.way]));
        const auto off_b = traversal_offsets(lb, b.at_start, placement_shift(lb, b.at_start ? eb.way_s0 : eb.way_s1, way_length[eb.way]));
        if (!same_offsets(off_a, off_b)) continue;
        // A bridge from one line end to another is kept only where it keeps to the area's edge (a long,
        // skewed area may put it across the middle): inside by more than a few centimetres, it would
        // cross the other road's way in.
        auto along_edge = [&](LonLat from, LonLat to) {
            const Point2 p0 = proj.forward(from), p1 = proj.forward(to);
            const double span = std::hypot(p1.x - p0.x, p1.y - p0.y);
            bool ok = area.size() >= 4;
            for (double u = 0.0; ok && u <= span; u += 0.25) {
                const double f = span > 0.0 ? u / span : 0.0;
                const Point2 q{p0.x + f * (p1.x - p0.x), p0.y + f * (p1.y - p0.y)};
                ok = !inside_ring(area, q) || distance_to_ring(area, q) <= 0.04;
            }
            return ok;
        };
        // The far border: a's leftmost outward line is its right in traversal, b's leftmost its left.
        Marking* ma = border_at(a, !c_right);
        Marking* mb = border_at(b, c_right);
        if (ma && mb && along_edge(node_end(a, *ma), node_end(b, *mb))) extend(a, *ma, node_end(b, *mb)), ++out.through_borders;
        if (!fine) continue;
        // A slip road at a fine angle: x is the through end it runs beside, y the other. Its border
        // facing x and x's border on its side end at their common corner, the gore's nose (step 4
        // trims both to it); its outer border runs on into y's border on that side, along the area's
        // edge, as the carriageway's edge does where a lane merges or leaves.
        const bool x_is_b = angle(side, (side + 2) % 3) < angle(side, (side + 1) % 3);
        const End x = x_is_b ? b : a, y = x_is_b ? a : b;
        const Point2 dx = x_is_b ? db : da;
        const bool c_left_of_x = dx.x * dc.y - dx.y * dc.x > 0.0;
        Marking* mx = border_at(x, c_left_of_x);
        Marking* mc = border_at(c, !c_left_of_x);
        if (mx && mc) {
            const Point2 px = proj.forward(node_end(x, *mx)), pc = proj.forward(node_end(c, *mc));
            if (std::hypot(px.x - pc.x, px.y - pc.y) < 0.05) ++out.gores;
        }
        Marking* mo = border_at(c, c_left_of_x);
        Marking* my = border_at(y, !c_left_of_x);
        if (mo && my && mo != mc && along_edge(node_end(c, *mo), node_end(y, *my))) extend(c, *mo, node_end(y, *my)), ++out.through_borders;
    }
    if (std::getenv("LANEMAP_TIMING")) {
        const auto tp5 = std::chrono::steady_clock::now();
        auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
        std::fprintf(stderr, "network: graph %.0f, splits %.0f, junctions %.0f, clusters %.0f, markings %.0f, tapers %.0f ms\n",
                     ms(t_start, tp0), ms(tp0, tp1), ms(tp1, tp2), ms(tp2, tp3), ms(tp3, tp4), ms(tp4, tp5));
    }
    return out;
}

} // namespace lanemap::gen
