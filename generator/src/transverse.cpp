#include "lanemap/generator/transverse.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

namespace lanemap::gen {
namespace {

/// How a crossing is painted, from crossing:markings, crossing_ref and crossing; nullopt: no paint
/// (unmarked, or nothing says it is marked).
std::optional<TransverseStyle> crossing_style(const Tags& t) {
    const auto markings = t.get("crossing:markings");
    if (markings) {
        const std::string_view m = *markings;
        if (m == "no") return std::nullopt;
        if (m.rfind("zebra", 0) == 0 || m.rfind("ladder", 0) == 0) return TransverseStyle::zebra;
        if (m == "lines" || m.rfind("lines:", 0) == 0 || m == "dashes" || m == "dots") return TransverseStyle::lines;
    }
    if (t.is("crossing_ref", "zebra")) return TransverseStyle::zebra;
    const auto c = t.get("crossing");
    if (c && (*c == "zebra" || *c == "uncontrolled" || *c == "marked")) return TransverseStyle::zebra;
    if (c && *c == "traffic_signals") return TransverseStyle::lines;
    // crossing:markings=yes with no kind: marked, the common form of a marked crossing is the zebra.
    if (markings && *markings == "yes") return TransverseStyle::zebra;
    return std::nullopt;
}

bool is_crossing(const Tags& t) { return t.is("highway", "crossing") || t.get("crossing").has_value(); }

bool has_signals(const Tags& t) { return t.is("highway", "traffic_signals") || t.is("crossing", "traffic_signals"); }

/// The direction a node's tags give for its sign or signal, relative to the way: forward, backward,
/// both, or nullopt when untold.
std::optional<Direction> tagged_direction(const Tags& t) {
    for (const char* key : {"traffic_signals:direction", "direction"}) {
        const auto v = t.get(key);
        if (!v) continue;
        if (*v == "forward") return Direction::forward;
        if (*v == "backward") return Direction::backward;
        if (*v == "both" || *v == "all") return Direction::both;
    }
    return std::nullopt;
}

/// A road class's rank: lower is more important (a stop sign on a junction node belongs to the
/// roads below the junction's best).
int rank(std::string_view highway) {
    static constexpr std::pair<std::string_view, int> kRanks[] = {
        {"motorway", 0}, {"trunk", 1}, {"primary", 2}, {"secondary", 3}, {"tertiary", 4},
        {"unclassified", 5}, {"residential", 5}, {"living_street", 6}, {"service", 6}};
    const auto base = highway.substr(0, highway.find("_link"));
    for (const auto& [name, r] : kRanks) {
        if (name == base) return r;
    }
    return 5;
}

std::string source_of(const Tags& t) {
    std::string s;
    for (const char* key : {"highway", "crossing", "crossing:markings", "crossing_ref", "stop", "direction",
                            "traffic_signals:direction"}) {
        if (const auto v = t.get(key)) s += (s.empty() ? "" : " ") + std::string(key) + "=" + std::string(*v);
    }
    return s;
}

/// One road piece in a local frame.
struct Piece {
    LocalProjection proj;
    Polyline line;
    double len = 0.0;
};

Piece piece_of(const BuiltRoad& r, LonLat origin) {
    Piece p{LocalProjection(origin), {}, 0.0};
    for (const auto& c : r.road.geometry) p.line.push_back(p.proj.forward(c));
    p.len = length(p.line);
    return p;
}

/// The lanes a line for traffic in `d` spans, as offsets (left, right) of the road's lines; the whole
/// carriageway for `both`. nullopt when the road has no lane in that direction.
std::optional<std::pair<double, double>> span(const LaneLayout& lay, Direction d) {
    if (lay.markings.size() < 2) return std::nullopt;
    if (d == Direction::both) return std::make_pair(lay.markings.front().offset, lay.markings.back().offset);
    std::optional<std::size_t> lo, hi;
    for (std::size_t i = 0; i < lay.lanes.size(); ++i) {
        if (!stopped_by(lay.lanes[i], d)) continue;
        if (!lo) lo = i;
        hi = i;
    }
    if (!lo) return std::nullopt;
    return std::make_pair(lay.markings[*lo].offset, lay.markings[*hi + 1].offset);
}

struct Placer {
    const BuiltNetwork& net;
    const TransverseOptions& opt;
    TransverseSummary& sum;
    std::vector<PlacedTransverse> out;
    /// Per placed stop or give-way line: its road, direction and place along the road.
    struct Held {
        std::size_t road;
        Direction d;
        double s;
    };
    std::vector<Held> held;

    /// A line across road `ri` at arclength s (metres along its geometry) spanning `d`'s lanes.
    /// A stop or give-way line is one already drawn where one of the road and direction lies within
    /// merge_within metres.
    void add(std::size_t ri, double s, Direction d, TransverseKind kind, TransverseStyle style, double depth,
             const FeatureNode& node, double merge_within = 0.0) {
        const BuiltRoad& r = net.roads[ri];
        const auto sp = span(r.road.layout, d);
        if (!sp) return;
        if (kind != TransverseKind::crossing) {
            for (const auto& h : held) {
                if (h.road == ri && h.d == d && std::abs(h.s - s) < std::max(merge_within, opt.same_line)) {
                    ++sum.merged;
                    return;
                }
            }
            held.push_back({ri, d, s});
        }
        const Piece p = piece_of(r, r.road.geometry.front());
        const Point2 c = point_at(p.line, s), t = tangent_at(p.line, s);
        const Point2 right{t.y, -t.x};
        TransverseMarking m;
        m.osm_node_id = node.id;
        m.kind = kind;
        m.style = style;
        m.direction = d;
        m.depth = depth;
        m.source = source_of(node.tags);
        for (const double o : {sp->first, sp->second}) m.geometry.push_back(p.proj.reverse({c.x + o * right.x, c.y + o * right.y}));
        out.push_back({ri, std::move(m)});
        if (kind == TransverseKind::stop_line) ++sum.stop_lines;
        else if (kind == TransverseKind::give_way_line) ++sum.give_way_lines;
        else ++sum.crossings;
    }

    /// The stretch of road `ri` where its lines run (between the junction areas at its ends, each
    /// setback metres back), or nullopt when there is none.
    std::optional<std::pair<double, double>> room(std::size_t ri, double len) const {
        const BuiltRoad& r = net.roads[ri];
        if (net.road_junction[ri] >= 0 || r.markings.empty()) return std::nullopt;
        const double a = r.trim_start > 0 ? r.trim_start + opt.setback : 0.0;
        const double b = r.trim_end > 0 ? len - r.trim_end - opt.setback : len;
        if (b < a) return std::nullopt;
        return std::make_pair(a, b);
    }
};

} // namespace

bool stopped_by(const Lane& lane, Direction d) {
    if (lane.type == LaneType::parking || lane.type == LaneType::shoulder) return false;
    return d == Direction::both || lane.direction == d || lane.direction == Direction::both;
}

bool is_transverse_feature(const Tags& t) {
    const auto h = t.get("highway");
    if (h && (*h == "stop" || *h == "give_way" || *h == "traffic_signals" || *h == "crossing")) return true;
    return t.get("crossing").has_value() && !t.get("railway").has_value();
}

std::vector<PlacedTransverse> place_transverse(const std::vector<WayInput>& ways, const BuiltNetwork& net,
                                               const std::vector<FeatureNode>& nodes,
                                               const TransverseOptions& opt, TransverseSummary& sum) {
    Placer placer{net, opt, sum, {}, {}};
    // Which ways each feature node lies on, and which road pieces each way became.
    std::unordered_map<std::int64_t, std::size_t> feature_of;
    for (std::size_t i = 0; i < nodes.size(); ++i) feature_of.emplace(nodes[i].id, i);
    std::vector<std::vector<std::int64_t>> ways_of(nodes.size());
    for (const auto& w : ways) {
        for (const auto id : w.nodes) {
            const auto it = feature_of.find(id);
            if (it == feature_of.end()) continue;
            auto& v = ways_of[it->second];
            if (std::find(v.begin(), v.end(), w.proto.osm_way_id) == v.end()) v.push_back(w.proto.osm_way_id);
        }
    }
    std::unordered_map<std::int64_t, std::vector<std::size_t>> roads_of_way;
    for (std::size_t r = 0; r < net.roads.size(); ++r) roads_of_way[net.roads[r].road.osm_way_id].push_back(r);
    std::unordered_map<std::int64_t, std::size_t> junction_of_node;
    for (std::size_t j = 0; j < net.junctions.size(); ++j)
        for (const auto id : net.junctions[j].osm_node_ids) junction_of_node.emplace(id, j);
    // The ends of the roads with lines at each junction node, with the traffic that enters there.
    std::unordered_map<std::int64_t, std::vector<std::pair<std::size_t, Direction>>> entering_at;
    for (std::size_t r = 0; r < net.roads.size(); ++r) {
        const auto& road = net.roads[r].road;
        if (net.road_junction[r] >= 0 || net.roads[r].markings.empty()) continue;
        if (junction_of_node.count(road.to_node)) entering_at[road.to_node].emplace_back(r, Direction::forward);
        if (junction_of_node.count(road.from_node)) entering_at[road.from_node].emplace_back(r, Direction::backward);
    }

    // Nodes on a road first, junction nodes after: a line a mapper placed on the approach wins over
    // the one a signal on the junction node implies for that approach.
    std::vector<std::size_t> at_junction;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const FeatureNode& f = nodes[i];
        const Tags& t = f.tags;
        if (junction_of_node.count(f.id)) {
            at_junction.push_back(i);
            continue;
        }
        // The road pieces the node lies on (a node at a way split ends two); the first carries the
        // crossing and gives the directions, a line before the node may lie on the other.
        std::vector<std::pair<std::size_t, Piece>> pieces; // in frames at the node
        for (const auto way : ways_of[i]) {
            for (const auto r : roads_of_way[way]) {
                Piece p = piece_of(net.roads[r], f.at);
                if (distance_to_polyline(p.line, {0.0, 0.0}) <= opt.match_tolerance) pieces.emplace_back(r, std::move(p));
            }
        }
        const std::optional<std::size_t> on = pieces.empty() ? std::nullopt : std::optional<std::size_t>(pieces.front().first);
        const Piece* piece = pieces.empty() ? nullptr : &pieces.front().second;
        if (!on) {
            ++sum.off_road;
            continue;
        }
        const double s = arclength_of(piece->line, {0.0, 0.0}), len = piece->len;
        const BuiltRoad& road = net.roads[*on];
        const LaneLayout& lay = road.road.layout;
        std::optional<TransverseStyle> cstyle;
        double band = opt.crossing_depth;
        if (is_crossing(t)) {
            cstyle = crossing_style(t);
            if (const auto w = t.get("width")) {
                if (const auto m = parse_width(*w); m && *m <= 10.0) band = *m;
            }
            if (cstyle) placer.add(*on, s, Direction::both, TransverseKind::crossing, *cstyle, band, f);
            else ++sum.unmarked_crossings;
        }
        const bool signals = has_signals(t);
        const bool stop = t.is("highway", "stop"), give_way = t.is("highway", "give_way");
        if (!signals && !stop && !give_way) continue;
        // The traffic it stops: as tagged; else a one-way road's; else, for a sign, the traffic heading
        // for the nearer junction (signals stop both directions).
        std::vector<Direction> dirs;
        const auto tagged = tagged_direction(t);
        if (tagged && *tagged != Direction::both) dirs = {*tagged};
        else if (lay.oneway != 0) dirs = {lay.oneway == 1 ? Direction::forward : Direction::backward};
        else if (tagged) dirs = {Direction::forward, Direction::backward}; // direction=both|all
        else {
            const bool j_from = junction_of_node.count(road.road.from_node) > 0, j_to = junction_of_node.count(road.road.to_node) > 0;
            const bool to_end = j_from == j_to ? len - s < s : j_to;
            // Signals near a junction are that junction's, for the traffic heading for it (a signal
            // per approach is how most are mapped); away from one (a crossing's) they stop both ways.
            const double to_junction = std::min(j_to ? len - s : 1e9, j_from ? s : 1e9);
            if (signals && to_junction > opt.signal_reach) dirs = {Direction::forward, Direction::backward};
            else dirs = {to_end ? Direction::forward : Direction::backward};
        }
        // Before the crossing band where the node is a crossing too; inside the stretch where the
        // lines run (a node inside a junction area puts its line at the area's edge). Where "before"
        // falls off the piece's end at the node, it lies on the piece that ends there too, for the
        // traffic on it heading for the node.
        const double back = cstyle ? band / 2.0 + opt.gap_before_crossing : 0.0;
        for (const Direction d : dirs) {
            std::size_t ri = *on;
            Direction dd = d;
            double at = d == Direction::forward ? s - back : s + back;
            double piece_len = len;
            if (at < 0.0 || at > len) {
                const std::int64_t end = at < 0.0 ? road.road.from_node : road.road.to_node;
                const auto other = std::find_if(pieces.begin() + 1, pieces.end(), [&](const auto& c) {
                    const auto& rr = net.roads[c.first].road;
                    return end == f.id && (rr.to_node == f.id || rr.from_node == f.id);
                });
                if (other == pieces.end()) {
                    ++sum.no_room;
                    continue;
                }
                const auto& rr = net.roads[other->first].road;
                ri = other->first, piece_len = other->second.len;
                dd = rr.to_node == f.id ? Direction::forward : Direction::backward;
                at = dd == Direction::forward ? piece_len - back : back;
            }
            // Into a junction area ahead the line goes back to the area's edge; behind the traffic (in
            // the area it has just left) there is no line to draw.
            const auto room = placer.room(ri, piece_len);
            const bool behind = room && (dd == Direction::forward ? at < room->first : at > room->second);
            if (!room || behind) {
                ++sum.no_room;
                continue;
            }
            placer.add(ri, std::clamp(at, room->first, room->second), dd,
                       give_way ? TransverseKind::give_way_line : TransverseKind::stop_line,
                       give_way ? TransverseStyle::dashed : TransverseStyle::solid, opt.line_depth, f);
        }
    }

    // Signals, stop and give-way signs on a junction node: a line on each road entering the junction
    // (signs: only the roads below the junction's best class, unless stop=all), at the area's edge.
    for (const std::size_t i : at_junction) {
        const FeatureNode& f = nodes[i];
        const Tags& t = f.tags;
        const bool signals = has_signals(t);
        const bool stop = t.is("highway", "stop"), give_way = t.is("highway", "give_way");
        if (is_crossing(t) && !crossing_style(t)) ++sum.unmarked_crossings;
        if (!signals && !stop && !give_way) continue;
        std::vector<std::pair<std::size_t, Direction>> entries;
        for (const auto n : net.junctions[junction_of_node.at(f.id)].osm_node_ids) {
            if (const auto it = entering_at.find(n); it != entering_at.end()) entries.insert(entries.end(), it->second.begin(), it->second.end());
        }
        // In road order, entering at the end before the start, so that the lines come out in the same
        // order whichever of the area's nodes carries the feature.
        std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
            return a.first != b.first ? a.first < b.first : a.second == Direction::forward && b.second != Direction::forward;
        });
        int best = std::numeric_limits<int>::max();
        for (const auto& [r, d] : entries) best = std::min(best, rank(net.roads[r].road.highway));
        // Roads of the best class keep right of way from a sign, unless all are of that class.
        const bool one_class = std::all_of(entries.begin(), entries.end(), [&](const auto& e) { return rank(net.roads[e.first].road.highway) <= best; });
        const bool every = signals || t.is("stop", "all") || one_class;
        for (const auto& [r, d] : entries) {
            if (!every && rank(net.roads[r].road.highway) <= best) continue;
            const auto& lay = net.roads[r].road.layout;
            if (lay.oneway != 0 && (lay.oneway == 1) != (d == Direction::forward)) continue; // leaves the junction
            const auto room = placer.room(r, piece_of(net.roads[r], f.at).len);
            if (!room) {
                ++sum.no_room;
                continue;
            }
            // A line a node on this approach drew within 30 m is this one.
            placer.add(r, d == Direction::forward ? room->second : room->first, d,
                       give_way ? TransverseKind::give_way_line : TransverseKind::stop_line,
                       give_way ? TransverseStyle::dashed : TransverseStyle::solid, opt.line_depth, f, 3.0 * opt.same_line);
        }
        if (entries.empty()) ++sum.off_road;
    }
    return std::move(placer.out);
}

} // namespace lanemap::gen
