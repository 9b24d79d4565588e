#include "lanemap/generator/keep_edits.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace lanemap::gen {
namespace {

struct State {
    std::vector<LonLat> geometry;
    MarkingKind kind = MarkingKind::border;
    MarkingStyle style = MarkingStyle::solid;
    PaintColour colour = PaintColour::white;
    double width = kDefaultLineWidth;
    TransverseMarking across; ///< a line across the road's own (its "across" object); geometry as above
};

State parse_state(const std::string& json) {
    State s;
    const auto j = nlohmann::json::parse(json);
    for (const auto& p : j.at("geometry")) s.geometry.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    s.kind = marking_kind_from(j.value("marking", "border")).value_or(MarkingKind::border);
    s.style = marking_style_from(j.value("style", "solid")).value_or(MarkingStyle::solid);
    s.colour = paint_colour_from(j.value("colour", "white")).value_or(PaintColour::white);
    s.width = j.value("width", kDefaultLineWidth);
    if (!(s.width > 0.0 && s.width <= 1.0)) s.width = kDefaultLineWidth;
    if (j.contains("across")) {
        const auto& a = j.at("across");
        s.across.kind = transverse_kind_from(a.value("kind", "stop_line")).value_or(TransverseKind::stop_line);
        s.across.style = transverse_style_from(a.value("style", "solid")).value_or(TransverseStyle::solid);
        s.across.direction = direction_from(a.value("direction", "both")).value_or(Direction::both);
        s.across.depth = a.value("depth", 0.5);
        s.across.osm_node_id = a.value("osm_node_id", std::int64_t{0});
        s.across.source = a.value("source", std::string{});
    }
    s.across.geometry = s.geometry;
    return s;
}

// Mean distance of a's vertices to line b, metres.
double mean_distance(const std::vector<LonLat>& a, const std::vector<LonLat>& b) {
    if (a.empty() || b.size() < 2) return 1e9;
    const LocalProjection proj(a.front());
    Polyline pb;
    for (const auto& p : b) pb.push_back(proj.forward(p));
    double sum = 0;
    for (const auto& p : a) {
        const Point2 q = proj.forward(p);
        double best = 1e18;
        for (std::size_t i = 1; i < pb.size(); ++i) best = std::min(best, distance_to_segment(q, pb[i - 1], pb[i]));
        sum += best;
    }
    return sum / static_cast<double>(a.size());
}

/// The candidate whose line lies nearest `was` (mean distance under `within` metres), or end().
template <typename Lines>
typename Lines::iterator nearest_within(Lines& cands, const std::vector<LonLat>& was, double within = 5.0) {
    auto best = cands.end();
    double bd = within;
    for (auto it = cands.begin(); it != cands.end(); ++it)
        if (const double d = mean_distance(was, it->geometry); d < bd) bd = d, best = it;
    return best;
}

} // namespace

KeptEdits apply_kept_edits(Store& to, const Store& from) {
    KeptEdits res;
    // Maps from before the edits table (schema 3) have nothing recorded.
    if (from.schema_version() < 3) return res;
    std::vector<Edit> edits;
    from.for_each_edit([&](const Edit& e) { edits.push_back(e); });
    if (edits.empty()) return res;
    std::map<std::pair<std::int64_t, int>, std::vector<Marking>> by_key;
    to.for_each_marking([&](const Marking& m) { by_key[{m.osm_way_id, m.position}].push_back(m); });
    // Paint across the road by the OSM node it was read from (a crossing's two lines share one).
    std::map<std::int64_t, std::vector<TransverseMarking>> across_by_node;
    to.for_each_transverse([&](const TransverseMarking& t) { across_by_node[t.osm_node_id].push_back(t); });
    std::map<std::set<std::int64_t>, std::int64_t> junction_by_nodes;
    to.for_each_junction([&](const Junction& j) { junction_by_nodes[{j.osm_node_ids.begin(), j.osm_node_ids.end()}] = j.id; });
    Transaction tx(to);
    auto describe = [](const Edit& e) {
        if (e.object == "transverse") return e.action + " of transverse marking " + std::to_string(e.object_id);
        return e.action + " of " + e.object + " " + std::to_string(e.object_id) + " (way " + std::to_string(e.osm_way_id) + ", line " + std::to_string(e.position) + ")";
    };
    // The road a line across the road lies on in the new map: the one under its middle.
    auto road_under = [&](const std::vector<LonLat>& g) -> std::int64_t {
        if (g.size() < 2) return 0;
        const LonLat mid{(g.front().lon + g.back().lon) / 2, (g.front().lat + g.back().lat) / 2};
        std::int64_t best = 0;
        double bd = 30.0;
        for (const auto& seg : to.segments_near(mid, 30.0)) {
            const LocalProjection proj(mid);
            const double d = distance_to_segment({0, 0}, proj.forward(seg.a), proj.forward(seg.b));
            if (d < bd) bd = d, best = seg.marking_id;
        }
        if (!best) return 0;
        std::int64_t road = 0;
        to.for_each_marking([&](const Marking& m) {
            if (m.id == best) road = m.road_id;
        });
        return road;
    };
    for (const auto& e : edits) {
        try {
            if (e.object == "junction") {
                const auto before = nlohmann::json::parse(e.before_json), after = nlohmann::json::parse(e.after_json);
                std::set<std::int64_t> nodes;
                for (const auto& n : before.at("osm_node_ids")) nodes.insert(n.get<std::int64_t>());
                const auto it = junction_by_nodes.find(nodes);
                const auto st = review_status_from(after.at("review_status").get<std::string>());
                if (it == junction_by_nodes.end() || !st) {
                    res.unplaced.push_back(describe(e) + ": no junction with the same OSM nodes");
                    continue;
                }
                to.set_review_status(it->second, *st);
            } else if (e.object == "transverse") {
                if (e.action == "create") {
                    State after = parse_state(e.after_json);
                    after.across.road_id = road_under(after.geometry);
                    if (!after.across.road_id) {
                        res.unplaced.push_back(describe(e) + ": no road under it in the new map");
                        continue;
                    }
                    to.insert_transverse(after.across);
                } else {
                    const State before = parse_state(e.before_json);
                    auto& cands = across_by_node[before.across.osm_node_id];
                    const auto best = nearest_within(cands, before.geometry);
                    if (best == cands.end()) {
                        res.unplaced.push_back(describe(e) + ": no such line near its old place in the new map");
                        continue;
                    }
                    if (e.action == "delete") {
                        to.delete_transverse(best->id);
                        cands.erase(best);
                    } else {
                        const State after = parse_state(e.after_json);
                        const std::int64_t id = best->id, road = best->road_id;
                        *best = after.across;
                        best->id = id, best->road_id = road;
                        to.update_transverse(*best);
                    }
                }
            } else if (e.action == "create") {
                const State after = parse_state(e.after_json);
                Road road;
                road.highway = "manual";
                road.osm_way_id = e.osm_way_id;
                road.geometry = after.geometry;
                to.insert_road(road);
                Marking m;
                m.road_id = road.id, m.osm_way_id = e.osm_way_id, m.position = std::max(e.position, 0), m.kind = after.kind, m.style = after.style;
                m.colour = after.colour, m.width = after.width;
                m.geometry = after.geometry;
                to.insert_marking(m);
            } else {
                const State before = parse_state(e.before_json);
                auto& cands = by_key[{e.osm_way_id, e.position}];
                const auto best = nearest_within(cands, before.geometry);
                if (best == cands.end()) {
                    res.unplaced.push_back(describe(e) + ": no such line near its old place in the new map");
                    continue;
                }
                if (e.action == "delete") {
                    to.delete_marking(best->id);
                    cands.erase(best);
                } else {
                    const State after = parse_state(e.after_json);
                    best->geometry = after.geometry, best->kind = after.kind, best->style = after.style;
                    to.update_marking(*best);
                }
            }
            Edit copy = e;
            to.insert_edit(copy);
            ++res.applied;
        } catch (const nlohmann::json::exception& ex) {
            res.unplaced.push_back(describe(e) + ": unreadable record (" + ex.what() + ")");
        }
    }
    // The kept edits moved, added or removed lines: the topology again.
    to.rebuild_successors();
    tx.commit();
    return res;
}

} // namespace lanemap::gen
