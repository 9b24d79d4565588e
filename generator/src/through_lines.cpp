#include "network_parts.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lanemap::gen::net {

namespace {

// At a fork the slip road's outer border runs on from the nose to the through road's edge, as the
// carriageway's edge does where a lane joins or leaves; its facing border ends at the nose, on the
// through road's edge, which runs on.
void run_on_at_fork(BuiltNetwork& out, const Fork& f, const std::vector<int>& built_of) {
    for (const End& e : {f.near, f.far, f.slip}) {
        const int bi = built_of[e.edge];
        if (bi < 0 || out.road_junction[bi] >= 0) return;
    }
    if (f.taper) join_taper({f.near, f.far}, built_of, out);
    for (Marking& m : out.roads[built_of[f.slip.edge]].markings) {
        if (m.position != f.slip_outer_line || m.geometry.size() < 2) continue;
        if (f.slip.at_start) m.geometry.insert(m.geometry.begin(), f.outer_run.rbegin(), f.outer_run.rend());
        else m.geometry.insert(m.geometry.end(), f.outer_run.begin(), f.outer_run.end());
        ++out.gores;
    }
}

} // namespace

void keep_lines_through(BuiltNetwork& out, const Graph& g, const JunctionClusters& clusters, const std::vector<int>& built_of) {
    const auto& members = clusters.members;
    const auto& jnodes = g.jnodes;
    const auto& edges = g.edges;
    const auto& ways = g.ways;
    const auto& way_length = g.way_length;
    auto layout_of = [&](std::size_t edge) -> const LaneLayout& { return g.layout_of(edge); };
    // Where two ends leave in line (within 30 degrees) with the same lines and the third joins from one
    // side, the border opposite it is not interrupted: it runs along the area's far edge, so it stays
    // out of the area. Where the third joins at a fine angle (a slip road merging or diverging), its
    // outer border runs on into the through road's border on that side, and its facing border meets
    // the through road's at the gore's nose.
    for (std::size_t mi = 0; mi < members.size(); ++mi) {
        const JunctionKind kind = out.junctions[mi].kind;
        if (members[mi].size() != 1 || (kind != JunctionKind::T && kind != JunctionKind::merge && kind != JunctionKind::diverge)) continue;
        const JNode& j = jnodes[members[mi][0]];
        if (j.ends.size() != 3) continue;
        if (j.fork) {
            run_on_at_fork(out, *j.fork, built_of);
            continue;
        }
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
            bool clear = area.size() >= 4;
            for (double u = 0.0; clear && u <= span; u += 0.25) {
                const double f = span > 0.0 ? u / span : 0.0;
                const Point2 q{p0.x + f * (p1.x - p0.x), p0.y + f * (p1.y - p0.y)};
                clear = !inside_ring(area, q) || distance_to_polyline(area, q) <= 0.04;
            }
            return clear;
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
}

} // namespace lanemap::gen::net
