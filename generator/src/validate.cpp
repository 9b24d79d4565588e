#include "lanemap/generator/validate.hpp"
#include "lanemap/generator/tags.hpp"

#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <unordered_map>
#include <unordered_set>

namespace lanemap::gen {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMetresPerDegree = 6378137.0 * kDeg;

/// Degrees to a plane where x and y are metres near `lat0` (enough for tolerances of centimetres
/// over the few metres they apply to; crossings are topological and need no metric at all).
struct Plane {
    double k = 1.0;
    double x(const LonLat& p) const { return p.lon * kMetresPerDegree * k; }
    double y(const LonLat& p) const { return p.lat * kMetresPerDegree; }
    double dist(const LonLat& a, const LonLat& b) const { return std::hypot(x(a) - x(b), y(a) - y(b)); }
    Point2 at(const LonLat& p) const { return {x(p), y(p)}; }
    /// Metres from p to segment ab.
    double to_segment(const LonLat& p, const LonLat& a, const LonLat& b) const {
        return distance_to_segment(at(p), at(a), at(b));
    }
};

struct Seg {
    std::uint32_t line; ///< index into lines
    std::uint32_t i;    ///< segment i: points i, i+1
};

struct Line {
    const Marking* m;
    std::int64_t road;
};

/// Proper crossing parameter of segments ab and cd (both strictly inside), if any.
std::optional<std::pair<double, double>> crossing(LonLat a, LonLat b, LonLat c, LonLat d) {
    const double rx = b.lon - a.lon, ry = b.lat - a.lat, sx = d.lon - c.lon, sy = d.lat - c.lat;
    const double den = rx * sy - ry * sx;
    if (den == 0.0) return std::nullopt;
    const double qx = c.lon - a.lon, qy = c.lat - a.lat;
    const double t = (qx * sy - qy * sx) / den, u = (qx * ry - qy * rx) / den;
    constexpr double e = 1e-9;
    if (t <= e || t >= 1 - e || u <= e || u >= 1 - e) return std::nullopt;
    return std::make_pair(t, u);
}

bool point_in_ring(const std::vector<LonLat>& r, LonLat p) {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
        if ((r[i].lat > p.lat) != (r[j].lat > p.lat) &&
            p.lon < (r[j].lon - r[i].lon) * (p.lat - r[i].lat) / (r[j].lat - r[i].lat) + r[i].lon) {
            in = !in;
        }
    }
    return in;
}

/// Metres from p to the ring's boundary.
double distance_to_ring(const std::vector<LonLat>& r, LonLat p, const Plane& pl) {
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) best = std::min(best, pl.to_segment(p, r[i], r[i + 1]));
    return best;
}

/// Metres of segment ab inside the ring.
double length_inside(const std::vector<LonLat>& ring, LonLat a, LonLat b, const Plane& pl) {
    std::vector<double> ts{0.0, 1.0};
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        const LonLat c = ring[i], d = ring[i + 1];
        const double rx = b.lon - a.lon, ry = b.lat - a.lat, sx = d.lon - c.lon, sy = d.lat - c.lat;
        const double den = rx * sy - ry * sx;
        if (den == 0.0) continue;
        const double qx = c.lon - a.lon, qy = c.lat - a.lat;
        const double t = (qx * sy - qy * sx) / den, u = (qx * ry - qy * rx) / den;
        if (t > 0 && t < 1 && u >= 0 && u <= 1) ts.push_back(t);
    }
    std::sort(ts.begin(), ts.end());
    double inside = 0.0;
    const double len = pl.dist(a, b);
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
        const double tm = (ts[i] + ts[i + 1]) / 2.0;
        const LonLat mid{a.lon + (b.lon - a.lon) * tm, a.lat + (b.lat - a.lat) * tm};
        // A line running on the boundary (a border that is the area's edge) is not inside it.
        if (point_in_ring(ring, mid) && distance_to_ring(ring, mid, pl) > 0.05) inside += (ts[i + 1] - ts[i]) * len;
    }
    return inside;
}

/// A uniform grid over degrees, cells of about 50 m.
struct Grid {
    double cell = 0.0005;
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
    std::int64_t key(std::int64_t cx, std::int64_t cy) const { return (cx << 32) ^ (cy & 0xffffffff); }
    template <typename Fn>
    void cover(LonLat a, LonLat b, Fn&& fn) const {
        for_each_cell_along(a.lon, a.lat, b.lon, b.lat, cell, 0.0, [&](std::int64_t cx, std::int64_t cy) { fn(key(cx, cy)); });
    }
    void insert(LonLat a, LonLat b, std::uint32_t id) {
        cover(a, b, [&](std::int64_t k) { cells[k].push_back(id); });
    }
};

int layer_of(const std::string& tags_json) {
    try {
        const auto j = nlohmann::json::parse(tags_json);
        auto tag = [&](const char* k) { return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string(); };
        return road_layer(tag("layer"), tag("bridge"), tag("tunnel"));
    } catch (const nlohmann::json::exception&) {
        return 0; // tags that are not a JSON object: no layer
    }
}

} // namespace

std::int64_t ValidationReport::error_count() const {
    std::int64_t n = 0;
    for (const auto& [k, c] : errors) n += c;
    return n;
}

namespace {

/// What every check reads: the map's content, indexed once.
struct Context {
    Context(const MapContent& m, const ValidateOptions& o, ValidationReport& r) : map(m), opt(o), rep(r) {}
    const MapContent& map;
    const ValidateOptions& opt;
    ValidationReport& rep;
    Plane pl;
    std::unordered_map<std::int64_t, const Road*> road_by_id;
    std::unordered_map<std::int64_t, int> layer;           ///< from the tags, parsed once a road
    std::unordered_set<std::int64_t> self_crossing_roads;  ///< whose own centreline crosses itself
    std::unordered_map<std::int64_t, double> half_width;   ///< per road, its widest marking offset
    std::vector<bool> usable;                              ///< per marking: geometry good enough to check
    std::vector<Seg> segs;                                 ///< the usable markings' segments
    Grid grid;                                             ///< ... on a grid
    Grid jgrid;                                            ///< the junction rings on a grid

    void add(Level lv, const std::string& kind, const Marking& m, std::int64_t other, LonLat at, std::string detail) {
        rep.findings.push_back({lv, kind, m.id, other, m.osm_way_id, at.lon, at.lat, std::move(detail)});
        ++(lv == Level::error ? rep.errors : rep.warnings)[kind];
    }
    double width_of(std::int64_t road) const {
        const auto it = half_width.find(road);
        return it == half_width.end() ? 0.0 : it->second;
    }
    /// The road's centreline in the plane's metres.
    Polyline plane_line(const std::vector<LonLat>& g) const {
        Polyline out;
        for (const auto& p : g) out.push_back(pl.at(p));
        return out;
    }
    /// Inside a junction area, or on its boundary within 5 cm (lines end there).
    bool in_junction(LonLat p) const {
        bool found = false;
        jgrid.cover(p, p, [&](std::int64_t key) {
            auto it = jgrid.cells.find(key);
            if (it == jgrid.cells.end() || found) return;
            for (auto k : it->second) {
                const auto& ring = map.junctions[k].polygon;
                if (point_in_ring(ring, p) || distance_to_ring(ring, p, pl) < 0.05) found = true;
            }
        });
        return found;
    }
    /// Lines of two connected roads that cross where their centrelines run closer than their half
    /// widths together, farther from every shared node than the roads are wide: the carriageways
    /// overlap in the data (a loop folded back beside itself, a fork drawn inside its own width), which
    /// no trimming fixes. Near a shared node a crossing stays the generator's fault.
    bool drawn_too_close(const Road& r1, const Road& r2, LonLat at) const {
        const double w = width_of(r1.id) + width_of(r2.id);
        for (const std::int64_t n : {r1.from_node, r1.to_node}) {
            if (n != r2.from_node && n != r2.to_node) continue;
            const LonLat node = n == r1.from_node ? r1.geometry.front() : r1.geometry.back();
            if (pl.dist(at, node) < 2.0 * w + 10.0) return false;
        }
        // From the crossing to r1's centreline, and from there to r2's.
        const Polyline g1 = plane_line(r1.geometry), g2 = plane_line(r2.geometry);
        const Point2 f1 = point_at(g1, arclength_of(g1, pl.at(at)));
        const Point2 f2 = point_at(g2, arclength_of(g2, f1));
        return std::hypot(f1.x - f2.x, f1.y - f2.y) < w - 0.1;
    }
    const Road* road(std::int64_t id) const {
        const auto it = road_by_id.find(id);
        return it == road_by_id.end() ? nullptr : it->second;
    }
};

bool usable_geometry(const std::vector<LonLat>& g) {
    bool ok = g.size() >= 2;
    bool distinct = false;
    for (const auto& p : g) {
        ok = ok && std::isfinite(p.lon) && std::isfinite(p.lat) && std::abs(p.lon) <= 180 && std::abs(p.lat) <= 90;
        distinct = distinct || (p.lon != g[0].lon || p.lat != g[0].lat);
    }
    return ok && distinct;
}

void index_map(Context& c) {
    const auto& roads = c.map.roads;
    const auto& marks = c.map.markings;
    for (const auto& r : roads) c.road_by_id[r.id] = &r, c.layer[r.id] = layer_of(r.tags_json);
    // Roads whose own centreline crosses itself (a spiral ramp drawn as one way on one layer): their
    // lines must cross too.
    for (const auto& r : roads) {
        const auto& g = r.geometry;
        bool crosses = false;
        for (std::size_t i = 0; i + 1 < g.size() && !crosses; ++i)
            for (std::size_t k = i + 2; k + 1 < g.size() && !crosses; ++k) crosses = crossing(g[i], g[i + 1], g[k], g[k + 1]).has_value();
        if (crosses) c.self_crossing_roads.insert(r.id);
    }
    for (const auto& m : marks) c.half_width[m.road_id] = std::max(c.half_width[m.road_id], std::abs(m.offset));
    c.usable.assign(marks.size(), true);
    for (std::size_t i = 0; i < marks.size(); ++i) c.usable[i] = usable_geometry(marks[i].geometry);
    for (std::size_t li = 0; li < marks.size(); ++li) {
        if (!c.usable[li]) continue;
        const auto& g = marks[li].geometry;
        for (std::size_t i = 0; i + 1 < g.size(); ++i) {
            c.grid.insert(g[i], g[i + 1], static_cast<std::uint32_t>(c.segs.size()));
            c.segs.push_back({static_cast<std::uint32_t>(li), static_cast<std::uint32_t>(i)});
        }
    }
    for (std::size_t k = 0; k < c.map.junctions.size(); ++k) {
        const auto& r = c.map.junctions[k].polygon;
        for (std::size_t i = 0; i + 1 < r.size(); ++i) c.jgrid.insert(r[i], r[i + 1], static_cast<std::uint32_t>(k));
        if (!r.empty()) c.jgrid.insert(r[0], r[r.size() / 2], static_cast<std::uint32_t>(k)); // interior cells too
    }
}

/// invalid_geometry: a line of fewer than two distinct points or with coordinates that are not
/// numbers, a junction polygon of fewer than four points.
void check_geometry(Context& c) {
    const auto& marks = c.map.markings;
    for (std::size_t i = 0; i < marks.size(); ++i) {
        if (c.usable[i]) continue;
        const auto& g = marks[i].geometry;
        c.add(Level::error, "invalid_geometry", marks[i], 0, g.empty() ? LonLat{} : g[0], "fewer than two distinct points or bad coordinates");
    }
    for (const auto& j : c.map.junctions) {
        if (j.polygon.size() < 4) {
            Marking none;
            c.add(Level::error, "invalid_geometry", none, 0, j.polygon.empty() ? LonLat{} : j.polygon[0],
                  "junction " + std::to_string(j.id) + " has a degenerate polygon");
        }
    }
}

/// self_intersection: a line crossing itself at `at` (a warning where the road's own centreline does).
void self_intersection_at(Context& c, const Marking& m, LonLat at) {
    if (c.self_crossing_roads.count(m.road_id)) c.add(Level::warning, "self_intersection", m, 0, at, "the road's own centreline crosses itself");
    else c.add(Level::error, "self_intersection", m, 0, at, "the line crosses itself");
}

/// crossing: two lines crossing at `at`, segments s1 and s2, outside every junction area; an error
/// where the generator is to blame (lines of one road, of connected roads), a warning where the
/// data is (roads without a shared node, carriageways that abut or are drawn too close).
void crossing_at(Context& c, const Seg& s1, const Seg& s2, LonLat at) {
    const Marking& m1 = c.map.markings[s1.line];
    const Marking& m2 = c.map.markings[s2.line];
    if (c.in_junction(at)) return;
    const Road* r1 = c.road(m1.road_id);
    const Road* r2 = c.road(m2.road_id);
    if (m1.road_id == m2.road_id) {
        if (c.self_crossing_roads.count(m1.road_id)) c.add(Level::warning, "crossing", m1, m2.id, at, "the road's own centreline crosses itself");
        else c.add(Level::error, "crossing", m1, m2.id, at, "two lines of one road cross");
        return;
    }
    if (r1 && r2 && c.layer.at(r1->id) != c.layer.at(r2->id)) return; // a bridge or tunnel
    const bool connected = r1 && r2 &&
                           (r1->from_node == r2->from_node || r1->from_node == r2->to_node || r1->to_node == r2->from_node ||
                            r1->to_node == r2->to_node);
    // Two carriageways side by side whose edges weave across each other at a hair's angle: they abut
    // (a dual carriageway without a median, drawn exactly its width apart).
    const auto& g1 = m1.geometry;
    const auto& g2 = m2.geometry;
    const LonLat a0 = g1[s1.i], a1 = g1[s1.i + 1], b0 = g2[s2.i], b1 = g2[s2.i + 1];
    const Plane& pl = c.pl;
    const double ax = pl.x(a1) - pl.x(a0), ay = pl.y(a1) - pl.y(a0);
    const double bx = pl.x(b1) - pl.x(b0), by = pl.y(b1) - pl.y(b0);
    const double sin_angle = std::abs(ax * by - ay * bx) / std::max(1e-12, std::hypot(ax, ay) * std::hypot(bx, by));
    const bool abut = m1.kind == MarkingKind::border && m2.kind == MarkingKind::border && sin_angle < std::sin(10.0 * kDeg);
    if (abut) {
        c.add(Level::warning, "crossing", m1, m2.id, at, "the edges of two carriageways side by side touch (they abut)");
    } else if (connected && c.drawn_too_close(*r1, *r2, at)) {
        c.add(Level::warning, "crossing", m1, m2.id, at,
              "connected roads drawn closer than their widths away from their shared node (an OSM geometry to fix by hand)");
    } else if (connected) {
        c.add(Level::error, "crossing", m1, m2.id, at, "lines of connected roads cross outside a junction area");
    } else {
        c.add(Level::warning, "crossing", m1, m2.id, at, "roads cross without a shared node (an untagged bridge or tunnel, or an OSM error)");
    }
}

/// Every pair of segments that cross, once: a line with itself goes to self_intersection_at, two lines
/// to crossing_at.
void check_segment_crossings(Context& c) {
    std::unordered_set<std::uint64_t> seen;
    for (const auto& [key, ids] : c.grid.cells) {
        for (std::size_t x = 0; x < ids.size(); ++x) {
            for (std::size_t y = x + 1; y < ids.size(); ++y) {
                const Seg& s1 = c.segs[ids[x]];
                const Seg& s2 = c.segs[ids[y]];
                const bool same = s1.line == s2.line;
                if (same && (s1.i + 1 == s2.i || s2.i + 1 == s1.i)) continue;
                const auto& g1 = c.map.markings[s1.line].geometry;
                const auto& g2 = c.map.markings[s2.line].geometry;
                auto cr = crossing(g1[s1.i], g1[s1.i + 1], g2[s2.i], g2[s2.i + 1]);
                if (!cr) continue;
                const std::uint64_t pair = same ? (std::uint64_t{s1.line} << 32 | std::min(s1.i, s2.i))
                                                : (std::uint64_t{std::min(s1.line, s2.line)} << 32 | std::max(s1.line, s2.line));
                if (!seen.insert(pair * 2 + (same ? 1 : 0)).second) continue;
                const LonLat at{g1[s1.i].lon + (g1[s1.i + 1].lon - g1[s1.i].lon) * cr->first,
                                g1[s1.i].lat + (g1[s1.i + 1].lat - g1[s1.i].lat) * cr->first};
                if (same) self_intersection_at(c, c.map.markings[s1.line], at);
                else crossing_at(c, s1, s2, at);
            }
        }
    }
}

/// inside_junction: more than opt.inside_tolerance of a line inside a junction area; an error for a
/// road that meets the junction, a warning for one that does not (the data draws it too close).
void check_inside_junctions(Context& c) {
    const auto& marks = c.map.markings;
    for (std::size_t li = 0; li < marks.size(); ++li) {
        if (!c.usable[li]) continue;
        const auto& g = marks[li].geometry;
        std::unordered_map<std::uint32_t, double> inside;
        for (std::size_t i = 0; i + 1 < g.size(); ++i) {
            std::unordered_set<std::uint32_t> cand;
            c.jgrid.cover(g[i], g[i + 1], [&](std::int64_t key) {
                auto it = c.jgrid.cells.find(key);
                if (it != c.jgrid.cells.end()) cand.insert(it->second.begin(), it->second.end());
            });
            for (auto k : cand) inside[k] += length_inside(c.map.junctions[k].polygon, g[i], g[i + 1], c.pl);
        }
        for (const auto& [k, len] : inside) {
            if (len <= c.opt.inside_tolerance) continue;
            const Road* r = c.road(marks[li].road_id);
            const auto& nodes = c.map.junctions[k].osm_node_ids;
            const bool meets = r && (std::find(nodes.begin(), nodes.end(), r->from_node) != nodes.end() ||
                                     std::find(nodes.begin(), nodes.end(), r->to_node) != nodes.end());
            char buf[128];
            std::snprintf(buf, sizeof buf, "%.2f m inside junction %lld%s", len, static_cast<long long>(c.map.junctions[k].id),
                          meets ? "" : " (a road that does not meet it: drawn closer than its width)");
            c.add(meets ? Level::error : Level::warning, "inside_junction", marks[li], 0, g[g.size() / 2], buf);
        }
    }
}

/// gap_at_split: where exactly two roads meet outside a junction, a line end that meets no line of
/// the other road within opt.gap_tolerance.
void check_way_splits(Context& c) {
    const auto& marks = c.map.markings;
    std::unordered_map<std::int64_t, std::vector<std::pair<const Road*, bool>>> ends;
    for (const auto& r : c.map.roads) {
        // A loop (from == to) counts twice: its node is no way split.
        ends[r.from_node].push_back({&r, true});
        ends[r.to_node].push_back({&r, false});
    }
    std::unordered_map<std::int64_t, std::vector<const Marking*>> by_road;
    for (std::size_t i = 0; i < marks.size(); ++i) {
        if (c.usable[i]) by_road[marks[i].road_id].push_back(&marks[i]);
    }
    std::unordered_set<std::int64_t> junction_nodes;
    for (const auto& j : c.map.junctions) junction_nodes.insert(j.osm_node_ids.begin(), j.osm_node_ids.end());
    for (const auto& [node, list] : ends) {
        if (node <= 0 || list.size() != 2 || junction_nodes.count(node)) continue; // a hairpin has an area
        const auto [ra, a_start] = list[0];
        const auto [rb, b_start] = list[1];
        if (ra->junction_id || rb->junction_id) continue;
        struct EndSeg {
            const Marking* m;
            LonLat p, q; ///< the end point and its neighbour on the line
        };
        auto end_points = [&](const Road* r, bool at_start) {
            std::vector<EndSeg> out;
            for (const Marking* m : by_road[r->id]) {
                const auto& g = m->geometry;
                out.push_back(at_start ? EndSeg{m, g[0], g[1]} : EndSeg{m, g[g.size() - 1], g[g.size() - 2]});
            }
            return out;
        };
        const auto pa = end_points(ra, a_start), pb = end_points(rb, b_start);
        if (pa.empty() || pb.empty()) continue;
        // A line end meets the other road where it touches one of its lines' end segments (a line that
        // ends at a taper runs into the first segment of the line that goes on).
        const auto node_id = node; // a structured binding: lambdas capture a copy (clang 14 cannot capture bindings)
        auto check = [&](const auto& from, const auto& to) {
            for (const auto& [m, p, unused] : from) {
                (void)unused;
                double best = 1e18;
                for (const auto& e : to) best = std::min(best, c.pl.to_segment(p, e.p, e.q));
                if (best > c.opt.gap_tolerance) {
                    char buf[80];
                    std::snprintf(buf, sizeof buf, "%.3f m gap at node %lld", best, static_cast<long long>(node_id));
                    c.add(Level::error, "gap_at_split", *m, 0, p, buf);
                }
            }
        };
        check(pa, pb);
        check(pb, pa);
    }
}

} // namespace

ValidationReport validate(const MapContent& map, const ValidateOptions& opt, const Box& bounds) {
    ValidationReport rep;
    rep.roads = static_cast<std::int64_t>(map.roads.size());
    rep.markings = static_cast<std::int64_t>(map.markings.size());
    rep.junctions = static_cast<std::int64_t>(map.junctions.size());
    Context c(map, opt, rep);
    if (bounds.valid()) c.pl.k = std::cos((bounds.min_lat + bounds.max_lat) / 2.0 * kDeg);
    index_map(c);
    check_geometry(c);
    check_segment_crossings(c);
    check_inside_junctions(c);
    check_way_splits(c);
    return rep;
}

ValidationReport validate(const Store& store, const ValidateOptions& opt) {
    MapContent map;
    store.for_each_road([&](const Road& r) { map.roads.push_back(r); });
    store.for_each_marking([&](const Marking& m) { map.markings.push_back(m); });
    store.for_each_junction([&](const Junction& j) { map.junctions.push_back(j); });
    return validate(map, opt, store.bounds());
}

std::string report_json(const ValidationReport& r, int indent) {
    nlohmann::ordered_json j;
    j["markings"] = r.markings;
    j["roads"] = r.roads;
    j["junctions"] = r.junctions;
    j["counts"] = {{"errors", r.errors}, {"warnings", r.warnings}};
    j["findings"] = nlohmann::ordered_json::array();
    for (const auto& f : r.findings) {
        j["findings"].push_back({{"level", f.level == Level::error ? "error" : "warning"},
                                 {"kind", f.kind},
                                 {"marking_id", f.marking_id},
                                 {"other_marking_id", f.other_id},
                                 {"osm_way_id", f.osm_way_id},
                                 {"lon", f.lon},
                                 {"lat", f.lat},
                                 {"detail", f.detail}});
    }
    return j.dump(indent);
}

} // namespace lanemap::gen
