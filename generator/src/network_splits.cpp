// Steps 3 and 7 of build_network: way splits, joined smoothly or bridged by a taper.
#include "network_parts.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace lanemap::gen::net {

void join_smoothly(Graph& g, const End& a, const End& b) {
    auto& edges = g.edges;
    Edge& ea = edges[a.edge];
    Edge& eb = edges[b.edge];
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
    // Enough of the neighbour that the lines' joins and folds near the node come out the same in both
    // pieces.
    const double reach = 8.0 * std::max(g.layout_of(a.edge).max_abs_offset(), 1.0) + 20.0;
    set(ea, a.at_start, neighbour_line(eb, b.at_start, reach), a_owns, b);
    set(eb, b.at_start, neighbour_line(ea, a.at_start, reach), !a_owns, a);
}

void join_way_splits(Graph& g, BuiltNetwork& out) {
    auto& edges = g.edges;
    const auto& opt = g.opt;
    auto& at_node = g.at_node;
    const auto& way_length = g.way_length;
    auto& jnodes = g.jnodes;
    auto& jnode_of = g.jnode_of;
    auto& tapers = g.tapers;
    auto layout_of = [&](std::size_t edge) -> const LaneLayout& { return g.layout_of(edge); };
    auto length_of = [](const Edge& e) { return edge_length(e); };
    // 3. Way splits (degree 2): join smoothly where the lines run on, taper where the layout changes.
    // Nodes in OSM id order, not the hash map's: the map then depends on the data around a node only,
    // not on how much else the extract holds (a region's map equals the whole one's: lanemap merge).
    std::vector<std::int64_t> nodes;
    nodes.reserve(at_node.size());
    for (const auto& kv : at_node) nodes.push_back(kv.first);
    std::sort(nodes.begin(), nodes.end());
    for (const std::int64_t node : nodes) {
        if (!opt.junctions) break;
        auto& ends = at_node.at(node);
        if (ends.size() >= 3) {
            if (auto split = carriageway_split(g, node, ends); split || (split = lane_split(g, node, ends))) {
                g.splits.push_back(*split);
                continue;
            }
            jnode_of[node] = static_cast<int>(jnodes.size());
            const Edge& e0 = edges[ends[0].edge];
            jnodes.push_back({node, ends[0].at_start ? e0.coords.front() : e0.coords.back(), ends, {}, 0, 0, 0, false, 360.0, false, {}});
            continue;
        }
        if (ends.size() != 2 || ends[0].edge == ends[1].edge) continue;
        // A hairpin (the two roads leave the node less than 70 degrees apart): offset lines would fold
        // over each other, so it gets an area like a junction.
        if (arm_angle(edges[ends[0].edge], ends[0].at_start, edges[ends[1].edge], ends[1].at_start) < 70.0) {
            jnode_of[node] = static_cast<int>(jnodes.size());
            const Edge& e0 = edges[ends[0].edge];
            jnodes.push_back({node, ends[0].at_start ? e0.coords.front() : e0.coords.back(), ends, {}, 0, 0, 0, false, 360.0, false, {}});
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
            join_smoothly(g, a, b);
            ++out.smooth_joins;
        } else {
            const double half = std::min({taper_length(taper_shift(off_a, off_b)) / 2.0, 0.4 * length_of(ea), 0.4 * length_of(eb)});
            (a.at_start ? ea.trim_start : ea.trim_end) = half;
            (b.at_start ? eb.trim_start : eb.trim_end) = half;
            tapers.push_back({a, b});
        }
    }

}

void join_tapers(const Graph& g, const std::vector<int>& built_of, BuiltNetwork& out) {
    // 7. Tapers: each line of the road after a layout change starts where the nearest line of the road
    //    before it ended; lines that end there run on to the nearest line that starts.
    for (const Taper& t : g.tapers) join_taper(t, built_of, out);
}

void join_taper(const Taper& t, const std::vector<int>& built_of, BuiltNetwork& out) {
    const int ia = built_of[t.a.edge], ib = built_of[t.b.edge];
    if (ia < 0 || ib < 0 || out.road_junction[ia] >= 0 || out.road_junction[ib] >= 0) return;
    auto& ma = out.roads[ia].markings;
    auto& mb = out.roads[ib].markings;
    if (ma.empty() || mb.empty()) return;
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

} // namespace lanemap::gen::net
