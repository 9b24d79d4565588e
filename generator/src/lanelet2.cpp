#include "lanemap/map/credit.hpp"
#include "xml_text.hpp"
#include "lanemap/generator/lanelet2.hpp"
#include "lanemap/generator/tags.hpp"
#include "lanemap/generator/transverse.hpp"

#include "lanemap/map/accuracy.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"
#include "lanelet2_read.hpp"
#include "shared_nodes.hpp"

#include <cerrno>
#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>

namespace lanemap::gen {
namespace lanelet2 {

void Collect::way(const osmium::Way& w) {
    LineString l;
    l.type = w.tags().get_value_by_key("type", "");
    l.subtype = w.tags().get_value_by_key("subtype", "");
    l.color = w.tags().get_value_by_key("color", "");
    if (const char* wd = w.tags().get_value_by_key("width")) {
        if (const auto m = parse_width(wd)) l.width = *m;
    }
    for (const auto& n : w.nodes()) {
        if (!n.location().valid()) throw InputError("Lanelet2 way " + std::to_string(w.id()) + " refers to a missing node " + std::to_string(n.ref()));
        l.geometry.push_back({n.location().lon(), n.location().lat()});
    }
    if (!w.nodes().empty()) l.first = w.nodes().front().ref(), l.last = w.nodes().back().ref();
    ways[w.id()] = std::move(l);
}
void Collect::relation(const osmium::Relation& r) {
    if (std::string(r.tags().get_value_by_key("type", "")) != "lanelet") return;
    ++lanelets;
    Lanelet ll;
    ll.id = r.id();
    ll.subtype = r.tags().get_value_by_key("subtype", "");
    for (const auto& m : r.members()) {
        if (m.type() != osmium::item_type::way) continue;
        const std::string role = m.role();
        if (role == "left") ll.left = m.ref(), ++bounds[m.ref()];
        if (role == "right") ll.right = m.ref(), ++bounds[m.ref()];
    }
    if (ll.left && ll.right) lanelet_list.push_back(ll);
}

Collect read(const osmium::io::File& file, const std::string& name) {
    Collect c;
    try {
        osmium::io::Reader reader(file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way | osmium::osm_entity_bits::relation);
        // Lanelet2 files from editors (and our own export) use negative ids: a second index for those.
        osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location> index, negative;
        osmium::handler::NodeLocationsForWays<decltype(index), decltype(negative)> locations(index, negative);
        osmium::apply(reader, locations, c);
        reader.close();
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError("cannot read Lanelet2 map '" + name + "': " + e.what());
    }
    return c;
}

std::vector<Road> lane_roads(const Collect& c) {
    std::vector<Road> out;
    // The origin: the first line string with a place (a way without nodes has none).
    const auto with_nodes = std::find_if(c.ways.begin(), c.ways.end(), [](const auto& w) { return w.second.geometry.size() >= 2; });
    if (with_nodes == c.ways.end()) return out;
    const LocalProjection proj(with_nodes->second.geometry.front());
    auto pair_node = [](std::int64_t a, std::int64_t b) { return -static_cast<std::int64_t>((static_cast<std::uint64_t>(a) * 1000003u) ^ static_cast<std::uint64_t>(b)) - 1; };
    for (const auto& ll : c.lanelet_list) {
        if (ll.subtype != "road" && ll.subtype != "highway" && !ll.subtype.empty()) continue;
        const auto li = c.ways.find(ll.left), ri = c.ways.find(ll.right);
        if (li == c.ways.end() || ri == c.ways.end() || li->second.geometry.size() < 2 || ri->second.geometry.size() < 2) continue;
        auto to_local = [&](const std::vector<LonLat>& g) {
            Polyline line;
            for (const auto& p : g) {
                const auto q = proj.forward(p);
                line.push_back({q.x, q.y});
            }
            return line;
        };
        Polyline left = to_local(li->second.geometry), right = to_local(ri->second.geometry);
        std::int64_t rf = ri->second.first, rl = ri->second.last;
        // Bounds may be stored against the driving direction (Lanelet2 inverts them): align the
        // right bound with the left one.
        auto d2 = [](const Point2& a, const Point2& b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); };
        std::int64_t lf = li->second.first, lt = li->second.last;
        if (d2(left.front(), right.back()) < d2(left.front(), right.front())) std::reverse(right.begin(), right.end()), std::swap(rf, rl);
        // The driving direction is the one with the left bound on the left: flip both otherwise.
        {
            const Point2 a = point_at(left, 0.5 * length(left)), b = point_at(right, 0.5 * length(right));
            const Point2 p0 = point_at(left, 0.4 * length(left)), p1 = point_at(left, 0.6 * length(left));
            const double cross = (p1.x - p0.x) * (a.y - b.y) - (p1.y - p0.y) * (a.x - b.x);
            if (cross < 0) {
                std::reverse(left.begin(), left.end()), std::reverse(right.begin(), right.end());
                std::swap(lf, lt), std::swap(rf, rl);
            }
        }
        const int n = 20;
        Polyline centre;
        double width = 0;
        for (int k = 0; k <= n; ++k) {
            const double t = static_cast<double>(k) / n;
            const Point2 a = point_at(left, t * length(left)), b = point_at(right, t * length(right));
            centre.push_back({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
            width += std::sqrt(d2(a, b)) / (n + 1);
        }
        Road road;
        road.osm_way_id = ll.id;
        road.highway = "lanelet2_lane";
        road.tags_json = nlohmann::json{{"type", "lanelet"}, {"subtype", ll.subtype}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
        for (const auto& p : centre) road.geometry.push_back(proj.reverse(p));
        road.from_node = pair_node(lf, rf);
        road.to_node = pair_node(lt, rl);
        Lane lane;
        lane.width = width;
        road.layout.lanes = {lane};
        road.layout.markings = {MarkingLine{MarkingKind::border, MarkingStyle::none, -0.5 * width}, MarkingLine{MarkingKind::border, MarkingStyle::none, 0.5 * width}};
        road.layout.forward = 1, road.layout.oneway = 1, road.layout.width = width, road.layout.centre_offset = 0.5 * width;
        road.layout.centre_offset_start = road.layout.centre_offset_end = road.layout.centre_offset;
        out.push_back(std::move(road));
    }
    return out;
}

} // namespace lanelet2

namespace {
using lanelet2::LineString;

int bounds_of(const lanelet2::Collect& c, std::int64_t way) {
    const auto it = c.bounds.find(way);
    return it == c.bounds.end() ? 0 : it->second;
}

std::optional<MarkingStyle> style_of(const LineString& l) {
    if (l.type == "stop_line") return MarkingStyle::solid;
    if (l.type != "line_thin" && l.type != "line_thick") return std::nullopt;
    if (l.subtype == "solid") return MarkingStyle::solid;
    if (l.subtype == "dashed") return MarkingStyle::dashed;
    if (l.subtype == "solid_solid") return MarkingStyle::double_solid;
    if (l.subtype == "solid_dashed") return MarkingStyle::solid_dashed;
    if (l.subtype == "dashed_solid") return MarkingStyle::dashed_solid;
    return MarkingStyle::solid; // unknown subtype of a painted line: drawn solid
}

/// Lanelet2's arrow subtypes (straight, left, right, straight_left, straight_right, left_right) for
/// turn:lanes values; other turns keep OSM's names, ';' read as '_' ("slight_left", "left_reverse").
std::string arrow_subtype(const std::string& turn) {
    std::set<std::string> parts;
    std::size_t at = 0;
    while (at <= turn.size()) {
        const auto end = std::min(turn.find(';', at), turn.size());
        parts.insert(turn.substr(at, end - at));
        at = end + 1;
    }
    const bool s = parts.count("through"), l = parts.count("left"), r = parts.count("right");
    if (parts.size() == 1 && (s || l || r)) return s ? "straight" : l ? "left" : "right";
    if (parts.size() == 2 && s && (l || r)) return l ? "straight_left" : "straight_right";
    if (parts.size() == 2 && l && r) return "left_right";
    std::string out = turn;
    std::replace(out.begin(), out.end(), ';', '_');
    return out;
}

std::string_view lanelet_subtype(MarkingStyle s) {
    switch (s) {
    case MarkingStyle::solid: return "solid";
    case MarkingStyle::dashed: return "dashed";
    case MarkingStyle::double_solid: return "solid_solid";
    case MarkingStyle::solid_dashed: return "solid_dashed";
    case MarkingStyle::dashed_solid: return "dashed_solid";
    case MarkingStyle::none: return "";
    }
    return "solid";
}

} // namespace

Lanelet2ImportSummary import_lanelet2(const std::string& input, const std::string& output, bool overwrite) {
    if (!std::filesystem::is_regular_file(input)) throw InputError("input '" + input + "' does not exist");
    if (!overwrite && std::filesystem::exists(output)) throw InputError("output '" + output + "' exists (use --overwrite to replace it)");
    const lanelet2::Collect c = lanelet2::read(osmium::io::File(input), input);
    Lanelet2ImportSummary sum;
    sum.line_strings = static_cast<std::int64_t>(c.ways.size());
    sum.lanelets = c.lanelets;
    AtomicFile out(output);
    {
        Store store = Store::create(out.temp_path());
        Transaction tx(store);
        store.set_meta("generator", "lanemap import-lanelet2");
        store.set_meta("source", std::filesystem::path(input).filename().string());
        store.set_meta("source_format", "lanelet2");
        // Not OpenStreetMap's data: the survey's own credit, which the file does not state.
        write_credit({"from the Lanelet2 map " + std::filesystem::path(input).filename().string(),
                      "the source's own (not stated in the file)"}, store);
        write_accuracy(LineAccuracy::surveyed(), store);
        for (auto& [id, l] : c.ways) {
            const auto style = style_of(l);
            if (!style || l.geometry.size() < 2) {
                ++sum.skipped;
                continue;
            }
            Road road;
            road.osm_way_id = id;
            road.highway = "lanelet2";
            road.name = l.type + (l.subtype.empty() ? "" : ":" + l.subtype);
            road.tags_json = nlohmann::json{{"type", l.type}, {"subtype", l.subtype}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
            road.geometry = l.geometry;
            store.insert_road(road);
            if (l.type == "stop_line") {
                // Paint across the road: a stop line (a dashed one is a give-way line), its depth the
                // line string's width where tagged, else 0.5 m (German RMS; 0.3-0.6 m elsewhere). Which
                // traffic it stops is the lanelets' business: both.
                TransverseMarking t;
                t.road_id = road.id;
                t.osm_node_id = id;
                t.kind = l.subtype == "dashed" ? TransverseKind::give_way_line : TransverseKind::stop_line;
                t.style = l.subtype == "dashed" ? TransverseStyle::dashed : TransverseStyle::solid;
                t.direction = Direction::both;
                t.depth = l.width > 0 && l.width <= 2.0 ? l.width : 0.5;
                t.source = "lanelet2 type=stop_line" + (l.subtype.empty() ? "" : " subtype=" + l.subtype);
                t.geometry = l.geometry;
                store.insert_transverse(t);
                ++sum.stop_lines;
                continue;
            }
            Marking m;
            m.road_id = road.id;
            m.osm_way_id = id;
            m.kind = bounds_of(c, id) >= 2 ? MarkingKind::middle : MarkingKind::border;
            m.style = *style;
            m.geometry = l.geometry;
            // The paint: its tagged width, else a thick line's 0.2 m or a thin one's default; yellow
            // where the survey says so.
            m.width = l.width > 0.0 && l.width <= 1.0 ? l.width : l.type == "line_thick" ? kThickLineWidth : kDefaultLineWidth;
            m.colour = l.color == "yellow" ? PaintColour::yellow : PaintColour::white;
            store.insert_marking(m);
            ++sum.markings;
        }
        if (sum.markings == 0) throw InputError("'" + input + "' has no painted line strings (line_thin, line_thick)");
        // Drivable lanelets as one-lane roads along their centrelines (no markings of their own), so
        // that the simulator can drive the HD map: successors share their bounds' end nodes.
        for (auto& road : lanelet2::lane_roads(c)) {
            store.insert_road(road);
            ++sum.lanes;
        }
        store.rebuild_successors();
        tx.commit();
    }
    out.commit();
    return sum;
}

Lanelet2ExportSummary export_lanelet2(const Store& store, const std::string& output) {
    // Markings by road and position; one lanelet per pair of neighbours.
    std::map<std::int64_t, std::map<int, Marking>> by_road;
    store.for_each_marking([&](const Marking& m) { by_road[m.road_id][m.position] = m; });
    std::map<std::int64_t, int> oneway;
    std::map<std::int64_t, LaneLayout> layouts;
    store.for_each_road([&](const Road& r) {
        oneway[r.id] = r.layout.oneway;
        layouts[r.id] = r.layout;
    });
    AtomicFile out(output);
    Lanelet2ExportSummary sum;
    {
        std::ofstream os(out.temp_path(), std::ios::binary);
        if (!os) out.fail_write(errno);
        os << "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' upload='never' generator='lanemap export'>\n";
        os << "  <!-- Map data " << credit_comment(read_credit(store)) << " -->\n";
        std::int64_t next = -1;
        std::map<std::int64_t, std::int64_t> way_of; // marking id -> way id
        std::string ways, rels;
        char buf[160];
        // Bounds that run on share their end nodes: Lanelet2's routing graph connects lanelets whose
        // bounds' end points are their successors' start points.
        SharedNodes nodes(9, next);
        {
            std::unordered_map<std::int64_t, const Marking*> by_id;
            for (const auto& [road, ms] : by_road)
                for (const auto& [pos, m] : ms) by_id[m.id] = &m;
            nodes.join_successors(store, by_id);
        }
        // A line's nodes, each written where it is first used; vertices within the precision are one.
        auto node_ids = [&](const std::vector<LonLat>& g) {
            std::vector<std::int64_t> ids;
            for (const auto& p : g) {
                const auto n = nodes.at(p);
                if (n.is_new) {
                    std::snprintf(buf, sizeof buf, "  <node id='%lld' visible='true' version='1' lat='%.9f' lon='%.9f' />\n",
                                  static_cast<long long>(n.id), p.lat, p.lon);
                    os << buf;
                    ++sum.nodes;
                }
                if (ids.empty() || ids.back() != n.id) ids.push_back(n.id);
            }
            return ids;
        };
        for (const auto& [road, ms] : by_road)
            for (const auto& [pos, m] : ms) {
                const auto ids = node_ids(m.geometry);
                const std::int64_t wid = next--;
                way_of[m.id] = wid;
                ways += "  <way id='" + std::to_string(wid) + "' visible='true' version='1'>\n";
                for (auto id : ids) ways += "    <nd ref='" + std::to_string(id) + "' />\n";
                if (m.style == MarkingStyle::none) {
                    ways += "    <tag k='type' v='virtual' />\n";
                } else {
                    // Lanelet2's line_thick for a wide line (a bus or cycle lane's), its width and colour as tags.
                    char width[32];
                    std::snprintf(width, sizeof width, "%.2f", m.width);
                    ways += std::string("    <tag k='type' v='") + (m.width >= kThickLineWidth - 1e-9 ? "line_thick" : "line_thin") + "' />\n    <tag k='subtype' v='" +
                            std::string(lanelet_subtype(m.style)) + "' />\n    <tag k='width' v='" + width + "' />\n";
                    if (m.colour != PaintColour::white) ways += "    <tag k='color' v='" + std::string(to_string(m.colour)) + "' />\n";
                }
                ways += "  </way>\n";
                ++sum.ways;
            }
        // Paint across the road as Lanelet2's own line types: stop_line (a give-way line: subtype
        // dashed), zebra_marking, pedestrian_marking (a crossing's edge lines). A stop or give-way
        // line is the ref_line of a regulatory element (traffic_light at signals, else traffic_sign)
        // that the lanelets it spans reference; its light or sign stands at the kerb side's end of
        // the line, a metre out (OSM says where the signal is, not where its post stands).
        const bool right_hand = store.meta("driving_side").value_or("right") != "left";
        std::map<std::pair<std::int64_t, int>, std::vector<std::int64_t>> regulations; // (road, lane) -> relations
        auto write_way = [&](const std::vector<std::int64_t>& ids, const std::string& tags) {
            const std::int64_t wid = next--;
            ways += "  <way id='" + std::to_string(wid) + "' visible='true' version='1'>\n";
            for (auto id : ids) ways += "    <nd ref='" + std::to_string(id) + "' />\n";
            ways += tags + "  </way>\n";
            ++sum.ways;
            return wid;
        };
        store.for_each_transverse([&](const TransverseMarking& t) {
            const auto ids = node_ids(t.geometry);
            if (ids.size() < 2) return;
            std::string tags;
            if (t.kind == TransverseKind::crossing) {
                tags = std::string("    <tag k='type' v='") + (t.style == TransverseStyle::zebra ? "zebra_marking" : "pedestrian_marking") + "' />\n";
            } else {
                tags = "    <tag k='type' v='stop_line' />\n";
                if (t.kind == TransverseKind::give_way_line) tags += "    <tag k='subtype' v='dashed' />\n";
            }
            const std::int64_t line = write_way(ids, tags);
            ++sum.transverse;
            if (t.kind == TransverseKind::crossing) return;
            const auto road = layouts.find(t.road_id);
            if (road == layouts.end()) return;
            // The lanes the line spans: those of its traffic between its two ends.
            const LocalProjection proj(t.geometry.front());
            const Point2 b = proj.forward(t.geometry.back());
            const double span = std::hypot(b.x, b.y);
            const auto& lay = road->second;
            std::vector<int> lanes;
            for (std::size_t i = 0; i < lay.lanes.size(); ++i)
                if (stopped_by(lay.lanes[i], t.direction)) lanes.push_back(static_cast<int>(i));
            if (lanes.empty() || span <= 0.0) return;
            // The kerb side's end: the right of the traffic with right-hand traffic.
            const bool along = t.direction != Direction::backward;
            const bool at_back = along == right_hand;
            const Point2 u{b.x / span, b.y / span};
            const Point2 end = at_back ? b : Point2{0.0, 0.0};
            const double out_sign = at_back ? 1.0 : -1.0;
            const std::vector<LonLat> post{proj.reverse({end.x + out_sign * 1.0 * u.x, end.y + out_sign * 1.0 * u.y}),
                                           proj.reverse({end.x + out_sign * 1.5 * u.x, end.y + out_sign * 1.5 * u.y})};
            const bool signals = t.source.find("traffic_signals") != std::string::npos;
            std::string sign_tags;
            if (signals) {
                sign_tags = "    <tag k='type' v='traffic_light' />\n    <tag k='subtype' v='red_yellow_green' />\n    <tag k='height' v='0.8' />\n";
            } else {
                // No country is known here, so not Lanelet2's ISO code + number ("de206"): the OSM value.
                sign_tags = std::string("    <tag k='type' v='traffic_sign' />\n    <tag k='subtype' v='") +
                            (t.kind == TransverseKind::give_way_line ? "give_way" : "stop") + "' />\n";
            }
            const std::int64_t sign = write_way(node_ids(post), sign_tags);
            const std::int64_t rid = next--;
            rels += "  <relation id='" + std::to_string(rid) + "' visible='true' version='1'>\n";
            rels += "    <member type='way' ref='" + std::to_string(sign) + "' role='refers' />\n";
            rels += "    <member type='way' ref='" + std::to_string(line) + "' role='ref_line' />\n";
            rels += std::string("    <tag k='type' v='regulatory_element' />\n    <tag k='subtype' v='") +
                    (signals ? "traffic_light" : "traffic_sign") + "' />\n";
            rels += "    <tag k='lanemap:osm_node_id' v='" + std::to_string(t.osm_node_id) + "' />\n  </relation>\n";
            ++sum.regulatory_elements;
            for (const int lane : lanes) regulations[{t.road_id, lane}].push_back(rid);
        });
        // Turn arrows as Lanelet2's arrow (tail to head along the lane, two points), the lane symbols
        // as `symbol` line strings of lanemap's own subtypes (bus, bicycle).
        store.for_each_symbol([&](const SurfaceSymbol& y) {
            const LocalProjection proj(y.at);
            const double a = y.bearing * std::numbers::pi / 180.0, h = y.length / 2.0;
            const Point2 u{std::sin(a), std::cos(a)};
            const auto ids = node_ids({proj.reverse({-h * u.x, -h * u.y}), proj.reverse({h * u.x, h * u.y})});
            if (ids.size() < 2) return;
            std::string tags = y.kind == SymbolKind::arrow
                                   ? "    <tag k='type' v='arrow' />\n    <tag k='subtype' v='" + arrow_subtype(y.value) + "' />\n"
                                   : "    <tag k='type' v='symbol' />\n    <tag k='subtype' v='" + std::string(to_string(y.kind)) + "' />\n";
            write_way(ids, tags);
            ++sum.symbols;
        });
        for (const auto& [road, ms] : by_road)
            for (auto it = ms.begin(); it != ms.end(); ++it) {
                const auto nx = std::next(it);
                if (nx == ms.end() || nx->first != it->first + 1) continue;
                // Lanelet2's left/right bounds follow the driving direction; ours run along the way.
                rels += "  <relation id='" + std::to_string(next--) + "' visible='true' version='1'>\n";
                rels += "    <member type='way' ref='" + std::to_string(way_of[it->second.id]) + "' role='left' />\n";
                rels += "    <member type='way' ref='" + std::to_string(way_of[nx->second.id]) + "' role='right' />\n";
                rels += "    <tag k='type' v='lanelet' />\n    <tag k='subtype' v='road' />\n    <tag k='location' v='urban' />\n";
                if (const auto reg = regulations.find({road, it->first}); reg != regulations.end())
                    for (const auto id : reg->second) rels += "    <member type='relation' ref='" + std::to_string(id) + "' role='regulatory_element' />\n";
                rels += std::string("    <tag k='one_way' v='") + (oneway[road] != 0 ? "yes" : "no") + "' />\n  </relation>\n";
                ++sum.lanelets;
            }
        os << ways << rels << "</osm>\n";
        os.close();
        if (!os) out.fail_write(errno);
    }
    out.commit();
    return sum;
}

} // namespace lanemap::gen
