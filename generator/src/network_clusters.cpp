// Step 5 of build_network: junction nodes merged into areas, roads leaving them where their lines do.
#include "network_parts.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "polygon_union.hpp"


#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace lanemap::gen::net {
namespace {

int motor_lanes(const LaneLayout& l) { return l.forward + l.backward + l.both_ways; }

} // namespace

JunctionClusters merge_junctions(Graph& g, BuiltNetwork& out) {
    auto& edges = g.edges;
    const auto& ways = g.ways;
    const auto& opt = g.opt;
    const auto& jnodes = g.jnodes;
    const auto& jnode_of = g.jnode_of;
    auto length_of = [](const Edge& e) { return edge_length(e); };
    // 5. Roads too short to keep markings between their trims lie inside the junction; junctions
    //    they join become one area.
    UnionFind clusters(jnodes.size());
    for (auto& e : edges) {
        const double len = length_of(e);
        const auto js = jnode_of.find(e.from), je = jnode_of.find(e.to);
        const bool at_s = js != jnode_of.end(), at_e = je != jnode_of.end();
        if ((at_s || at_e) && e.trim_start + e.trim_end >= len - 0.5) {
            e.junction = at_s ? js->second : je->second;
            if (at_s && at_e) clusters.unite(js->second, je->second);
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
    parallel_for(members.size(), network_threads(g.opt), [&](std::size_t mi, std::size_t) {
        const auto& m = members[mi];
        Junction jn;
        int capped = 0, missing = 0;
        bool fallback = false, roundabout = false, crowded = false;
        double min_angle = 360.0, lanes = 0.0;
        int in = 0, outgoing = 0, oneways = 0;
        for (int idx : m) {
            const JNode& node = jnodes[idx];
            if (node.node > 0) jn.osm_node_ids.push_back(node.node);
            capped += node.capped + node.long_merge, missing += node.missing_corners;
            fallback = fallback || node.fallback;
            crowded = crowded || node.crowded;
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
                const auto& fork = jnodes[idx].fork;
                for (const End& end : jnodes[idx].ends) {
                    Edge& e = edges[end.edge];
                    if (internal(end.edge, idx)) continue;
                    // At a fork of its own the through road runs on beside the area.
                    if (fork && m.size() == 1 && fork->runs_beside(end)) continue;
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
                            // the boundary is not inside). Only within reach: the outward line keeps its last
                            // segment whole, and a node mapped thousands of km away (a typo in a coordinate)
                            // would otherwise mean millions of cross-sections.
                            const double from = need;
                            sample_across(out_line, from, reach, 0.25, off, [&](double u, Point2 p) {
                                if (p.x >= bx0 && p.x <= bx1 && p.y >= by0 && p.y <= by1 && inside_ring(area, p) &&
                                    distance_to_polyline(area, p) > 0.05) {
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
        jn.review_status = jn.complexity >= opt.needs_fix_score || crowded ? ReviewStatus::needs_fix : ReviewStatus::unreviewed;
        // What flagged it, for the review queue: the score's large parts (see generator/README.md).
        if (crowded) {
            jn.review_reason = "crowded node: " + std::to_string(jn.degree) + " road ends meet at one node";
        } else if (jn.review_status == ReviewStatus::needs_fix) {
            std::vector<std::string> why;
            auto count = [](int n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); };
            if (m.size() > 1) why.push_back(count(static_cast<int>(m.size()), "node", "nodes") + " merged into one area");
            if (capped > 0) why.push_back(count(capped, "road end", "road ends") + " trimmed at the cap or far out (a fine merge)");
            if (missing > 0) why.push_back(count(missing, "corner", "corners") + " where the edges do not meet");
            if (fallback) why.push_back("no clean outline (a fallback shape)");
            if (min_angle < 20.0) why.push_back("two ends " + count(static_cast<int>(std::round(min_angle)), "degree", "degrees") + " apart");
            why.push_back(count(jn.degree, "road end", "road ends"));
            char score[64];
            std::snprintf(score, sizeof score, "complexity %.1f >= %.0f: ", jn.complexity, opt.needs_fix_score);
            jn.review_reason = score;
            for (std::size_t k = 0; k < why.size(); ++k) jn.review_reason += (k ? ", " : "") + why[k];
        }
        out.junctions[mi] = std::move(jn);
    });
    for (const auto& list : consumed) {
        for (const auto& [edge, idx] : list) edges[edge].junction = idx;
    }

    return JunctionClusters{std::move(cluster_index), std::move(members), std::move(root)};
}

} // namespace lanemap::gen::net
