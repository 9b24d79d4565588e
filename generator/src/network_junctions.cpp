// Step 4 of build_network: the junction areas (the osm2streets idea).
#include "network_parts.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "polygon_union.hpp"


#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace lanemap::gen::net {
namespace {

/// A node of more than kMaxJunctionArms road ends: a regular 32-gon around it, wide enough for the
/// ends' carriageways to lie side by side on its rim (capped at `cap` metres), each end trimmed there.
void crowded_area(JNode& j, const std::vector<Arm>& arms, std::vector<Edge>& edges, const LocalProjection& proj,
                  double cap) {
    double widest = 0.0;
    for (const auto& a : arms) widest = std::max(widest, a.width());
    const double radius = std::clamp(widest * static_cast<double>(arms.size()) / (2.0 * std::numbers::pi), 1.0, cap);
    for (const auto& a : arms) {
        Edge& e = edges[a.end.edge];
        (a.end.at_start ? e.trim_start : e.trim_end) = std::min(radius, length(a.out));
    }
    constexpr int kSides = 32;
    for (int k = 0; k <= kSides; ++k) {
        const double t = 2.0 * std::numbers::pi * (k % kSides) / kSides;
        j.polygon.push_back(proj.reverse({radius * std::cos(t), radius * std::sin(t)}));
    }
    j.crowded = true;
    j.fallback = true;
}

} // namespace

void build_junction_areas(Graph& g) {
    auto& edges = g.edges;
    const auto& ways = g.ways;
    const auto& opt = g.opt;
    const auto& way_length = g.way_length;
    auto& jnodes = g.jnodes;
    auto layout_of = [&](std::size_t edge) -> const LaneLayout& { return g.layout_of(edge); };
    // 4. Junction areas: thicken each road end to its carriageway, meet the neighbours' edges in
    //    angular order, trim each road back to its corners (the osm2streets idea).
    // Each junction writes only the trims of its own road ends: the nodes are independent.
    parallel_for(jnodes.size(), network_threads(g.opt), [&](std::size_t ji, std::size_t) {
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
        if (arms.size() > kMaxJunctionArms) return crowded_area(j, arms, edges, proj, opt.max_trim);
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
            } else if (std::abs(gap - std::numbers::pi) < std::numbers::pi / 6.0) {
                // Nearly straight on (the far side of a T): the edges run on; the other corners trim.
                ++j.missing_corners;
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
        if (fork_area(g, j, proj, arms, trim)) return;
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

}

} // namespace lanemap::gen::net
