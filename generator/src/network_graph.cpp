// Steps 1-2 of build_network: the graph.
#include "network_parts.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"


#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace lanemap::gen::net {

Graph build_graph(const std::vector<WayInput>& ways, const NetworkOptions& opt) {
    Graph g(ways, opt);
    auto& edges = g.edges;
    auto& way_length = g.way_length;
    auto& at_node = g.at_node;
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
    way_length.assign(ways.size(), 0.0);
    for (const auto& e : edges) way_length[e.way] = std::max(way_length[e.way], e.way_s1);
    at_node.reserve(edges.size() * 2);
    for (std::size_t i = 0; i < edges.size(); ++i) {
        at_node[edges[i].from].push_back({i, true});
        at_node[edges[i].to].push_back({i, false});
    }
    return g;
}

double edge_length(const Edge& e) {
    double l = 0;
    for (std::size_t k = 1; k < e.coords.size(); ++k) l += metres_between(e.coords[k - 1], e.coords[k]);
    return l;
}

} // namespace lanemap::gen::net
