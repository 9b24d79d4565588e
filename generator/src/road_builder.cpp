#include "lanemap/generator/road_builder.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lanemap::gen {
namespace {

constexpr double kMetresPerDegree = 6378137.0 * std::numbers::pi / 180.0;

std::vector<Polyline> clip_lonlat(const std::vector<LonLat>& nodes, const Box& box, double margin_m) {
    const double lat = (box.min_lat + box.max_lat) / 2.0;
    const double dlat = margin_m / kMetresPerDegree;
    const double dlon = margin_m / (kMetresPerDegree * std::max(0.01, std::cos(lat * std::numbers::pi / 180.0)));
    const Point2 mn{box.min_lon + dlon, box.min_lat + dlat};
    const Point2 mx{box.max_lon - dlon, box.max_lat - dlat};
    Polyline line;
    line.reserve(nodes.size());
    bool all_inside = true;
    for (const auto& p : nodes) {
        line.push_back({p.lon, p.lat});
        all_inside = all_inside && p.lon >= mn.x && p.lon <= mx.x && p.lat >= mn.y && p.lat <= mx.y;
    }
    if (all_inside) return {line};
    if (mn.x >= mx.x || mn.y >= mx.y) return {};
    return clip_to_rect(line, mn, mx);
}

} // namespace

std::vector<BuiltRoad> build_road(std::int64_t way_id, const std::vector<LonLat>& nodes, const Road& proto,
                                  const BuildOptions& options, Warnings& warnings) {
    std::vector<BuiltRoad> out;
    if (nodes.size() < 2) {
        warnings.add("way: degenerate geometry", "way " + std::to_string(way_id) + " has fewer than 2 nodes");
        return out;
    }
    // Miter joins reach at most miter_limit times the offset from the centreline.
    const double margin = options.miter_limit * proto.layout.max_abs_offset() + 0.5;
    std::vector<Polyline> pieces;
    if (options.clip) {
        pieces = clip_lonlat(nodes, *options.clip, margin);
    } else {
        Polyline line;
        for (const auto& p : nodes) line.push_back({p.lon, p.lat});
        pieces.push_back(std::move(line));
    }

    for (const auto& piece : pieces) {
        // A local frame centred on the piece keeps the projection's scale error below 1e-6.
        double lo0 = piece[0].x, lo1 = piece[0].x, la0 = piece[0].y, la1 = piece[0].y;
        for (const auto& p : piece) {
            lo0 = std::min(lo0, p.x), lo1 = std::max(lo1, p.x);
            la0 = std::min(la0, p.y), la1 = std::max(la1, p.y);
        }
        const LocalProjection proj({(lo0 + lo1) / 2.0, (la0 + la1) / 2.0});
        Polyline local;
        local.reserve(piece.size());
        for (const auto& p : piece) local.push_back(proj.forward({p.x, p.y}));
        local = remove_duplicates(local);
        if (local.size() < 2 || length(local) < 0.05) {
            if (!options.clip || pieces.size() == 1) {
                warnings.add("way: degenerate geometry",
                             "way " + std::to_string(way_id) + " has fewer than 2 distinct nodes");
            }
            continue;
        }

        BuiltRoad built;
        built.road = proto;
        built.road.osm_way_id = way_id;
        built.road.geometry.clear();
        for (const auto& p : local) built.road.geometry.push_back(proj.reverse(p));

        OffsetOptions oo;
        oo.miter_limit = options.miter_limit;
        const auto& lines = proto.layout.markings;
        for (std::size_t k = 0; k < lines.size(); ++k) {
            Marking m;
            m.osm_way_id = way_id;
            m.kind = lines[k].kind;
            m.style = lines[k].style;
            m.position = static_cast<int>(k);
            m.offset = lines[k].offset;
            for (const auto& p : offset_polyline(local, lines[k].offset, oo)) m.geometry.push_back(proj.reverse(p));
            built.markings.push_back(std::move(m));
        }
        out.push_back(std::move(built));
    }
    return out;
}

} // namespace lanemap::gen
