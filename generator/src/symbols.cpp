#include "lanemap/generator/symbols.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <unordered_map>
#include <unordered_set>

namespace lanemap::gen {
namespace {

/// Degrees clockwise from north of a direction in the local frame (x east, y north), in [0, 360).
double bearing_of(Point2 t) {
    double b = std::atan2(t.x, t.y) * 180.0 / std::numbers::pi;
    if (b < 0.0) b += 360.0;
    return b >= 360.0 ? 0.0 : b;
}

/// One road piece and its lines in a local frame at the piece's first point.
struct Piece {
    LocalProjection proj;
    Polyline line;
    double len = 0.0;
    std::vector<Polyline> lines; ///< by position, empty where the road has no such line
};

Piece piece_of(const BuiltRoad& r) {
    Piece p{LocalProjection(r.road.geometry.front()), {}, 0.0, {}};
    for (const auto& c : r.road.geometry) p.line.push_back(p.proj.forward(c));
    p.len = length(p.line);
    p.lines.resize(r.road.layout.markings.size());
    for (const auto& m : r.markings) {
        if (m.position < 0 || static_cast<std::size_t>(m.position) >= p.lines.size()) continue;
        for (const auto& c : m.geometry) p.lines[static_cast<std::size_t>(m.position)].push_back(p.proj.forward(c));
    }
    return p;
}

/// The middle of lane i at arclength s of the road: halfway between the points of its two lines
/// across from the road's point (the lines as built, tapers and placement included); from the
/// layout's offsets where a line is missing there.
Point2 lane_centre(const Piece& p, const LaneLayout& lay, std::size_t i, double s) {
    const Point2 at = point_at(p.line, s), t = tangent_at(p.line, s);
    const Point2 right{t.y, -t.x};
    auto across = [&](std::size_t k) -> std::optional<Point2> {
        const Polyline& l = p.lines[k];
        if (l.size() < 2) return std::nullopt;
        const Point2 q = point_at(l, arclength_of(l, at));
        // The line's nearest point is across from the road's only where the line runs there.
        if (std::hypot(q.x - at.x, q.y - at.y) > std::abs(lay.markings[k].offset) + 1.0) return std::nullopt;
        return q;
    };
    const auto a = across(i), b = across(i + 1);
    if (a && b) return {(a->x + b->x) / 2.0, (a->y + b->y) / 2.0};
    const double o = (lay.markings[i].offset + lay.markings[i + 1].offset) / 2.0;
    return {at.x + o * right.x, at.y + o * right.y};
}

} // namespace

std::vector<PlacedSymbol> place_symbols(const BuiltNetwork& net, const std::vector<PlacedTransverse>& transverse,
                                        const SymbolOptions& opt, SymbolSummary& sum) {
    std::vector<PlacedSymbol> out;
    std::unordered_set<std::int64_t> junction_node;
    for (const auto& j : net.junctions) junction_node.insert(j.osm_node_ids.begin(), j.osm_node_ids.end());
    auto usable = [&](std::size_t r) {
        return net.road_junction[r] < 0 && !net.roads[r].markings.empty() && net.roads[r].road.geometry.size() >= 2 &&
               net.roads[r].road.layout.markings.size() == net.roads[r].road.layout.lanes.size() + 1;
    };
    // The pieces ending at each node, to tell where a bus or cycle lane begins from where it goes on.
    std::unordered_map<std::int64_t, std::vector<std::size_t>> ends_at;
    for (std::size_t r = 0; r < net.roads.size(); ++r) {
        if (!usable(r)) continue;
        ends_at[net.roads[r].road.from_node].push_back(r);
        ends_at[net.roads[r].road.to_node].push_back(r);
    }
    std::unordered_map<std::size_t, std::vector<const TransverseMarking*>> lines_on;
    for (const auto& t : transverse) {
        if (t.marking.kind != TransverseKind::crossing) lines_on[t.road].push_back(&t.marking);
    }

    for (std::size_t r = 0; r < net.roads.size(); ++r) {
        if (!usable(r)) continue;
        const BuiltRoad& br = net.roads[r];
        const LaneLayout& lay = br.road.layout;
        // Most roads have nothing to paint in their lanes: no frame for them.
        const bool any = std::any_of(lay.lanes.begin(), lay.lanes.end(), [](const Lane& l) {
            return !l.turn.empty() || l.type == LaneType::bus || l.type == LaneType::bicycle;
        });
        if (!any) continue;
        const Piece p = piece_of(br);
        for (std::size_t i = 0; i < lay.lanes.size(); ++i) {
            const Lane& lane = lay.lanes[i];
            if (lane.direction == Direction::both) continue;
            const bool fwd = lane.direction == Direction::forward;
            // u: metres along the road in the lane's direction of travel.
            auto s_of = [&](double u) { return fwd ? u : p.len - u; };
            const std::int64_t start_node = fwd ? br.road.from_node : br.road.to_node;
            const std::int64_t end_node = fwd ? br.road.to_node : br.road.from_node;
            const bool start_j = junction_node.count(start_node) > 0, end_j = junction_node.count(end_node) > 0;
            double u0 = fwd ? br.trim_start : br.trim_end;
            double u1 = p.len - (fwd ? br.trim_end : br.trim_start);
            if (start_j) u0 += opt.setback;
            if (end_j) u1 -= opt.setback;
            if (u1 <= u0) continue;
            auto add = [&](SymbolKind kind, const std::string& value, double u, double len) {
                const double s = s_of(u);
                Point2 t = tangent_at(p.line, s);
                if (!fwd) t = {-t.x, -t.y};
                SurfaceSymbol y;
                y.osm_way_id = br.road.osm_way_id;
                y.lane = static_cast<int>(i);
                y.kind = kind;
                y.value = value;
                y.direction = lane.direction;
                y.bearing = std::round(bearing_of(t) * 100.0) / 100.0;
                if (y.bearing >= 360.0) y.bearing = 0.0;
                y.length = len;
                y.at = p.proj.reverse(lane_centre(p, lay, i, s));
                out.push_back({r, std::move(y)});
            };

            // A turn arrow before the end of an approach to a junction, before its stop line if any.
            if (!lane.turn.empty() && end_j && is_motor(lane.type)) {
                double ref = u1;
                double best = -1.0;
                for (const TransverseMarking* t : lines_on[r]) {
                    if (t->direction != lane.direction || t->geometry.size() < 2) continue;
                    const LonLat& a = t->geometry.front();
                    const LonLat& b = t->geometry.back();
                    const double s = arclength_of(p.line, p.proj.forward({(a.lon + b.lon) / 2.0, (a.lat + b.lat) / 2.0}));
                    const double u = fwd ? s : p.len - s;
                    if (u > u0 && u <= u1 + 0.01 && u > best) best = u, ref = u - t->depth / 2.0;
                }
                const double L = opt.arrow_length, uc = ref - opt.arrow_gap - L / 2.0;
                if (uc - L / 2.0 < u0) ++sum.no_room;
                else {
                    add(SymbolKind::arrow, lane.turn, uc, L);
                    ++sum.arrows;
                }
            }

            // A bus or cycle lane's symbol where the lane begins, then every symbol_spacing metres,
            // clear of the arrows before a junction ahead.
            if (lane.type != LaneType::bus && lane.type != LaneType::bicycle) continue;
            bool goes_on = false; // the lane comes from the piece before, across a way split
            if (!start_j) {
                for (const auto q : ends_at[start_node]) {
                    if (q == r) continue;
                    const auto& qr = net.roads[q].road;
                    for (const auto& l : qr.layout.lanes) {
                        const bool into = (qr.to_node == start_node && l.direction == Direction::forward) ||
                                          (qr.from_node == start_node && l.direction == Direction::backward);
                        goes_on = goes_on || (into && l.type == lane.type);
                    }
                }
            }
            const bool bus = lane.type == LaneType::bus;
            const double L = bus ? opt.bus_length : opt.bicycle_length;
            const double limit = u1 - (end_j ? opt.arrow_gap + opt.arrow_length + opt.symbol_gap : 0.0);
            double u = goes_on ? u0 + opt.symbol_spacing : u0 + opt.symbol_gap + L / 2.0;
            if (goes_on && opt.symbol_spacing <= 0.0) continue;
            for (; u + L / 2.0 <= limit; u += opt.symbol_spacing) {
                add(bus ? SymbolKind::bus : SymbolKind::bicycle, bus ? "BUS" : "bicycle", u, L);
                ++(bus ? sum.bus : sum.bicycle);
                if (opt.symbol_spacing <= 0.0) break;
            }
        }
    }
    return out;
}

} // namespace lanemap::gen
