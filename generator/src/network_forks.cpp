// Step 4 at merges and diverges where a slip road runs beside the through road: the area is the
// gore's nose, not the whole taper (generator/README.md, "Forks").
#include "network_parts.hpp"

#include "lanemap/map/geometry.hpp"
#include "polygon_union.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace lanemap::gen::net {
namespace {

/// Metres of the slip road's carriageway, from the nose towards the node, that the area covers.
constexpr double kForkAreaDepth = 10.0;
/// Metres along the roads the nose is looked for: acceleration and deceleration lanes drawn as part of
/// the slip road run beside the through road for a few hundred metres.
constexpr double kForkReach = 600.0;
/// The slip road's outer border stops this far outside the through road's edge (it meets it, and a
/// line that ends on another must not cross it by a rounding).
constexpr double kMeetGap = 0.02;

Point2 unit_at(const Polyline& out, double s) {
    const Point2 p = point_at(out, std::min(s, length(out)));
    const double l = std::hypot(p.x, p.y);
    return l > 0 ? Point2{p.x / l, p.y / l} : Point2{0, 0};
}

/// Which arm is which at a merge or diverge: x the through road the slip road runs beside, y the
/// through road's other end, c the slip road.
struct Roles {
    int x, y, c;
};

std::optional<Roles> fork_roles(const Graph& g, const std::vector<Arm>& arms) {
    // Three one-way ends, two flowing one way through the node and one the other: a merge or diverge.
    bool flows_in[3];
    int in = 0;
    for (int k = 0; k < 3; ++k) {
        const End& e = arms[static_cast<std::size_t>(k)].end;
        const WayInput& w = g.ways[g.edges[e.edge].way];
        const int ow = w.proto.layout.oneway;
        if (w.roundabout || ow == 0) return std::nullopt;
        flows_in[k] = (ow == 1) != e.at_start;
        in += flows_in[k] ? 1 : 0;
    }
    if (in != 1 && in != 2) return std::nullopt;
    Point2 dir[3];
    for (int k = 0; k < 3; ++k) dir[k] = unit_at(arms[static_cast<std::size_t>(k)].out, 10.0);
    // The two ends that flow alike part at a fine angle; the other end lies in line with one of them.
    // The through road is the wider of the two (the one more in line, where they are as wide), the
    // slip road the other.
    int y = -1;
    for (int k = 0; k < 3; ++k)
        if (flows_in[k] == (in == 1)) y = k;
    const int k1 = (y + 1) % 3, k2 = (y + 2) % 3;
    if (degrees_between(dir[k1], dir[k2]) >= 30.0 || std::max(degrees_between(dir[y], dir[k1]), degrees_between(dir[y], dir[k2])) < 150.0)
        return std::nullopt;
    const double w1 = arms[static_cast<std::size_t>(k1)].width(), w2 = arms[static_cast<std::size_t>(k2)].width();
    const bool first_through = std::abs(w1 - w2) > 0.01 ? w1 > w2 : degrees_between(dir[y], dir[k1]) > degrees_between(dir[y], dir[k2]);
    const Roles r{first_through ? k1 : k2, y, first_through ? k2 : k1};
    // A slip road as wide as the road it leaves is a fork of two roads, not a lane that joins or leaves.
    if (arms[static_cast<std::size_t>(r.x)].width() < arms[static_cast<std::size_t>(r.c)].width() + 0.5) return std::nullopt;
    return r;
}

/// The gore: where the slip road's facing edge leaves the through road (the nose) and where its outer
/// edge meets the through road's edge (metres along the slip road from the node).
struct Gore {
    double nose = 0, meet = 0;
};

std::optional<Gore> gore_of(const Polyline& xo, double x_facing, const Polyline& co, double c_facing, double c_outer, double from) {
    // The nose: where the slip road's facing edge leaves the through road's carriageway for good (for
    // 30 m), from the corner of the two on: the slip road may be drawn inside the through road's
    // width for longer than the corners look. (Clear of it by kMeetGap: the through road's border runs
    // on, and the slip road's must not touch it.)
    auto inside_x = [&](double u) { return distance_to_polyline(xo, offset_point(co, u, c_facing)) < std::abs(x_facing) + kMeetGap; };
    Gore gore;
    gore.nose = from;
    bool moved = false;
    for (double u = from, last = from; u < length(co); u += 1.0) {
        if (inside_x(u)) last = u + 1.0, moved = true;
        if (u >= last + 30.0) break;
        gore.nose = last;
    }
    if (moved) gore.nose = refine_boundary(gore.nose - 1.0, gore.nose, inside_x); // inside a metre before, clear here
    // The through road goes on past the nose, the slip road beyond it, and the nose is no further than
    // a slip road's lane runs beside a carriageway.
    if (gore.nose <= 0.5 || gore.nose > kForkReach - 50.0 || gore.nose >= length(co) - 0.5 || gore.nose + kForkAreaDepth > length(xo))
        return std::nullopt;
    // Walking the slip road's outer edge from the nose towards the node: where it enters the through
    // road's carriageway, the border meets the through road's edge (the lane has joined or left).
    auto outer_inside = [&](double s) { return distance_to_polyline(xo, offset_point(co, s, c_outer)) - std::abs(x_facing) <= kMeetGap; };
    if (outer_inside(gore.nose)) return std::nullopt;
    for (double s = gore.nose - 0.5; s > 0.0; s -= 0.5) {
        if (!outer_inside(s)) continue;
        gore.meet = refine_boundary(s, s + 0.5, outer_inside);
        return gore;
    }
    return std::nullopt; // the slip road's carriageway never lies inside the through road's
}

/// The area: the slip road's carriageway outside the through road's edge, from the nose for a few
/// metres towards the node; bounded by the slip road's outer edge and the through road's edge. Empty
/// where it would reach the taper's lines across the node or makes no valid polygon.
Polyline gore_area(const Polyline& xo, double x_facing, const Polyline& co, double c_facing, double c_outer, const Gore& gore, double half_taper) {
    const double s_end = std::max(gore.meet, gore.nose - kForkAreaDepth);
    Polyline ring;
    // The nose on the through road's edge (the slip road's facing edge is there within a few cm).
    const Point2 nose = offset_point(co, gore.nose, c_facing);
    for (double s = gore.nose; s > s_end; s -= 1.0) ring.push_back(offset_point(co, s, c_outer));
    const Point2 outer_end = offset_point(co, s_end, c_outer);
    ring.push_back(outer_end);
    const double u0 = arclength_of(xo, outer_end), u1 = arclength_of(xo, nose);
    if (u1 <= u0 || u0 < half_taper + 1.0) return {};
    for (double u = u0; u < u1; u += 1.0) ring.push_back(offset_point(xo, u, x_facing));
    ring.push_back(offset_point(xo, u1, x_facing));
    ring = remove_duplicates(ring, 0.01);
    if (ring.size() >= 2 && std::hypot(ring.front().x - ring.back().x, ring.front().y - ring.back().y) < 0.01) ring.pop_back();
    if (ring.size() < 3) return {};
    ring.push_back(ring.front());
    if (ring_area(ring) < 0.0) std::reverse(ring.begin(), ring.end());
    if (std::abs(ring_area(ring)) < 0.01 || !is_valid_polygon(ring)) return {};
    ring = clean_ring(ring);
    return ring.size() < 4 ? Polyline{} : ring;
}

} // namespace

bool fork_area(Graph& g, JNode& j, const LocalProjection& proj, const std::vector<Arm>& arms, const std::vector<double>& trim) {
    if (arms.size() != 3 || j.ends.size() != 3) return false;
    const auto roles = fork_roles(g, arms);
    if (!roles) return false;
    const Arm& ax = arms[static_cast<std::size_t>(roles->x)];
    const Arm& ay = arms[static_cast<std::size_t>(roles->y)];
    const Arm& ac = arms[static_cast<std::size_t>(roles->c)];
    // The through road goes on (x -> node -> y): with the same lines, joined smoothly; with a lane
    // more or less, a taper across the node.
    const Edge& ex = g.edges[ax.end.edge];
    const Edge& ey = g.edges[ay.end.edge];
    const Edge& ec = g.edges[ac.end.edge];
    const auto& lx = g.layout_of(ax.end.edge);
    const auto& ly = g.layout_of(ay.end.edge);
    const auto off_x = traversal_offsets(lx, !ax.end.at_start, placement_shift(lx, ax.end.at_start ? ex.way_s0 : ex.way_s1, g.way_length[ex.way]));
    const auto off_y = traversal_offsets(ly, ay.end.at_start, placement_shift(ly, ay.end.at_start ? ey.way_s0 : ey.way_s1, g.way_length[ey.way]));
    const bool taper = !same_offsets(off_x, off_y);
    const double half_taper = taper ? std::min({taper_length(taper_shift(off_x, off_y)) / 2.0, 0.4 * edge_length(ex), 0.4 * edge_length(ey)}) : 0.0;
    // Facing edges: in angular (counter-clockwise) order an arm's left edge faces the next arm's right.
    const bool c_after_x = (roles->x + 1) % 3 == roles->c;
    const double x_facing = c_after_x ? ax.left : ax.right;
    const double c_facing = c_after_x ? ac.right : ac.left;
    const double c_outer = c_after_x ? ac.left : ac.right;
    const Polyline xo = outward_line(ex, ax.end.at_start, proj, kForkReach);
    const Polyline co = outward_line(ec, ac.end.at_start, proj, kForkReach);
    const auto gore = gore_of(xo, x_facing, co, c_facing, c_outer, trim[static_cast<std::size_t>(roles->c)]);
    if (!gore) return false;
    const Polyline ring = gore_area(xo, x_facing, co, c_facing, c_outer, *gore, half_taper);
    if (ring.empty()) return false;

    // The slip road's outer border runs on from the nose to where it meets the through road's edge.
    Fork f{ax.end, ay.end, ac.end, 0, {}};
    const auto& lc = g.layout_of(ac.end.edge);
    // Seen outward, the left edge is the layout's first line at the road's start, its last at its end.
    const bool outer_is_left = c_outer == ac.left;
    f.slip_outer_line = (outer_is_left == ac.end.at_start) ? 0 : static_cast<int>(lc.markings.size()) - 1;
    // Where a taper joins the through road across the node, the border stops where the taper begins.
    // The same points as the area's edge (a chord across a bend would run inside the area).
    for (double s = gore->nose - 1.0; s > gore->meet; s -= 1.0) {
        const Point2 p = offset_point(co, s, c_outer);
        if (taper && arclength_of(xo, p) < half_taper + 0.5) break;
        f.outer_run.push_back(proj.reverse(p));
    }
    if (const Point2 p = offset_point(co, gore->meet, c_outer); !taper || arclength_of(xo, p) >= half_taper + 0.5) f.outer_run.push_back(proj.reverse(p));
    f.taper = taper;

    auto set_trim = [&](const End& e, double t) { (e.at_start ? g.edges[e.edge].trim_start : g.edges[e.edge].trim_end) = t; };
    set_trim(ax.end, half_taper);
    set_trim(ay.end, half_taper);
    set_trim(ac.end, gore->nose);
    if (!taper) join_smoothly(g, ax.end, ay.end);
    j.capped = j.long_merge = j.missing_corners = 0;
    j.fallback = false;
    for (const auto& p : ring) j.polygon.push_back(proj.reverse(p));
    j.fork = std::move(f);
    return true;
}

} // namespace lanemap::gen::net
