// Step 6 of build_network: the roads and their markings, trimmed, joined through way splits.
#include "network_parts.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"


#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

namespace lanemap::gen::net {

std::vector<int> build_markings(Graph& graph, const JunctionClusters& clusters, BuiltNetwork& out, Warnings& warnings) {
    auto& edges = graph.edges;
    const auto& ways = graph.ways;
    const auto& opt = graph.opt;
    const auto& way_length = graph.way_length;
    const auto& jnode_of = graph.jnode_of;
    auto length_of = [](const Edge& e) { return edge_length(e); };
    // 6. Markings, trimmed, joined through way splits.
    std::vector<int> built_of(edges.size(), -1);
    // One pointer an edge, not a BuiltRoad: the roads move into out.roads (reserved to size) and each
    // shell goes as it is moved, so the roads are held once, not once here and again there (the
    // largest allocation of a big extract's generate).
    std::vector<std::unique_ptr<BuiltRoad>> built_edges(edges.size());
    std::vector<int> junction_of_edge(edges.size(), -1);
    std::vector<Warnings> thread_warnings(network_threads(opt));
    for (auto& e : edges) {
        if (e.junction >= 0) {
            auto it = clusters.cluster_index.find(clusters.root[e.junction]);
            e.junction = it == clusters.cluster_index.end() ? -1 : it->second; // now an index into out.junctions
        }
    }
    parallel_for(edges.size(), network_threads(opt), [&](std::size_t ei, std::size_t thread) {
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
        // The way's tags and layout JSON are not copied to each piece (see BuiltRoad).
        built.road.osm_way_id = w.proto.osm_way_id;
        built.road.highway = w.proto.highway;
        built.road.name = w.proto.name;
        built.road.layout = w.proto.layout;
        built.way = e.way;
        // Every vector at its size: held for the whole extract until written (push_back's doubling
        // left a third of a big extract's network as slack).
        built.road.geometry.clear();
        built.road.geometry.reserve(local.size());
        for (const auto& p : local) built.road.geometry.push_back(proj.reverse(p));
        built.road.from_node = e.from;
        built.road.to_node = e.to;
        built.trim_start = e.trim_start;
        built.trim_end = e.trim_end;
        int junction = e.junction;
        if (junction < 0 && length(local) - e.trim_start - e.trim_end < 0.5) {
            // Trimmed away from both ends: the road lies inside the area at one of them.
            for (std::int64_t n : {e.from, e.to}) {
                auto jn = jnode_of.find(n);
                if (jn == jnode_of.end()) continue;
                auto ci = clusters.cluster_index.find(clusters.root[jn->second]);
                if (ci != clusters.cluster_index.end()) {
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
            built.markings.reserve(lines.size());
            for (std::size_t k = 0; k < lines.size(); ++k) {
                Marking m;
                m.osm_way_id = w.proto.osm_way_id;
                m.kind = lines[k].kind;
                m.style = lines[k].style;
                m.position = static_cast<int>(k);
                m.offset = lines[k].offset;
                m.colour = lines[k].colour;
                m.width = lines[k].width;
                Polyline g = before.empty() && after.empty()
                                 ? offset_polyline(piece, lines[k].offset, oo)
                                 : offset_through(piece, before, after, lines[k].offset, oo, e.own_start, e.own_end);
                // A fold cut across the whole piece leaves nothing of it: then the piece on its own.
                if (g.size() < 2) g = offset_polyline(piece, lines[k].offset, oo);
                m.geometry.reserve(g.size());
                for (const auto& p : g) m.geometry.push_back(proj.reverse(p));
                built.markings.push_back(std::move(m));
            }
        }
        built_edges[ei] = std::make_unique<BuiltRoad>(std::move(built));
        junction_of_edge[ei] = junction;
    });
    for (auto& tw : thread_warnings) warnings.merge(tw);
    const auto built_count = static_cast<std::size_t>(std::count_if(built_edges.begin(), built_edges.end(), [](const auto& b) { return b != nullptr; }));
    out.roads.reserve(out.roads.size() + built_count);
    out.road_junction.reserve(out.road_junction.size() + built_count);
    for (std::size_t ei = 0; ei < edges.size(); ++ei) {
        if (!built_edges[ei]) continue;
        built_of[ei] = static_cast<int>(out.roads.size());
        out.roads.push_back(std::move(*built_edges[ei]));
        built_edges[ei].reset();
        out.road_junction.push_back(junction_of_edge[ei]);
    }

    return built_of;
}

} // namespace lanemap::gen::net
