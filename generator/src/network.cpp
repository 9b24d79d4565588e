#include "lanemap/generator/network.hpp"

// The road network: the steps in order (each in its own file, see network_parts.hpp), with the time
// each takes under LANEMAP_TIMING=1.
#include "network_parts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace lanemap::gen {
using namespace net;

double taper_length(double shift) { return std::clamp(10.0 * std::abs(shift), 10.0, 60.0); }

BuiltNetwork build_network(const std::vector<WayInput>& ways, const NetworkOptions& opt, Warnings& warnings) {
    BuiltNetwork out;
    const auto t_start = std::chrono::steady_clock::now();
    Graph g = build_graph(ways, opt);
    const auto tp0 = std::chrono::steady_clock::now();
    join_way_splits(g, out);
    const auto tp1 = std::chrono::steady_clock::now();
    build_junction_areas(g);
    for (const auto& j : g.jnodes) {
        if (!j.crowded) continue;
        warnings.add("junction: crowded node", "node " + std::to_string(j.node) + " joins " + std::to_string(j.ends.size()) +
                                                   " road ends; its area is a plain polygon, flagged for review");
    }
    const auto tp2 = std::chrono::steady_clock::now();
    const JunctionClusters clusters = merge_junctions(g, out);
    const auto tp3 = std::chrono::steady_clock::now();
    const std::vector<int> built_of = build_markings(g, clusters, out, warnings);
    const auto tp4 = std::chrono::steady_clock::now();
    join_tapers(g, built_of, out);
    open_carriageway_splits(g, built_of, out);
    keep_lines_through(out, g, clusters, built_of);
    if (std::getenv("LANEMAP_TIMING")) {
        const auto tp5 = std::chrono::steady_clock::now();
        auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
        std::fprintf(stderr, "network: graph %.0f, splits %.0f, junctions %.0f, clusters %.0f, markings %.0f, tapers %.0f ms\n",
                     ms(t_start, tp0), ms(tp0, tp1), ms(tp1, tp2), ms(tp2, tp3), ms(tp3, tp4), ms(tp4, tp5));
    }
    return out;
}

} // namespace lanemap::gen
