#include "lanemap/map/credit.hpp"
#include "lanemap/generator/export.hpp"
#include "lanemap/generator/lanelet2.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/store.hpp"

#include "shared_nodes.hpp"
#include "xml_text.hpp"

#include <cerrno>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <unordered_map>
#include <vector>

namespace lanemap::gen {
namespace {

/// 7 decimals: 1.1 cm at the equator, the precision of OSM itself.
std::string coord(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7f", v);
    return buf;
}

nlohmann::ordered_json line_coords(const std::vector<LonLat>& g) {
    auto a = nlohmann::ordered_json::array();
    for (const auto& p : g) {
        // Rounded through the same 7-decimal text as the XML, so both exports agree.
        a.push_back({std::stod(coord(p.lon)), std::stod(coord(p.lat))});
    }
    return a;
}

ExportSummary write_geojson(const Store& store, const ExportOptions& opt, std::ostream& os) {
    ExportSummary sum;
    const auto box = store.bounds();
    os << "{\"type\":\"FeatureCollection\",";
    if (box.valid()) {
        os << "\"bbox\":[" << coord(box.min_lon) << "," << coord(box.min_lat) << "," << coord(box.max_lon) << ","
           << coord(box.max_lat) << "],";
    }
    os << "\"attribution\":" << nlohmann::json(read_credit(store).attribution).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
       << ",\"features\":[\n";
    bool first = true;
    auto emit = [&](const nlohmann::ordered_json& props, nlohmann::ordered_json geometry) {
        nlohmann::ordered_json f;
        f["type"] = "Feature";
        f["properties"] = props;
        f["geometry"] = std::move(geometry);
        os << (first ? "" : ",\n") << f.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
        first = false;
    };
    auto feature = [&](const nlohmann::ordered_json& props, const std::vector<LonLat>& g) {
        emit(props, {{"type", "LineString"}, {"coordinates", line_coords(g)}});
    };
    if (opt.roads) {
        store.for_each_road([&](const Road& r) {
            nlohmann::ordered_json p{{"layer", "road"},
                                     {"road_id", r.id},
                                     {"osm_way_id", r.osm_way_id},
                                     {"highway", r.highway},
                                     {"lanes", r.layout.lanes.size()},
                                     {"width", r.layout.width}};
            if (!r.name.empty()) p["name"] = r.name;
            feature(p, r.geometry);
            ++sum.roads;
        });
    }
    if (opt.junctions) {
        store.for_each_junction([&](const Junction& j) {
            const nlohmann::ordered_json props{{"layer", "junction"},
                                               {"junction_id", j.id},
                                               {"osm_node_ids", j.osm_node_ids},
                                               {"degree", j.degree},
                                               {"kind", to_string(j.kind)},
                                               {"complexity", j.complexity},
                                               {"review_status", to_string(j.review_status)}};
            // RFC 7946: exterior rings counter-clockwise.
            auto ring = line_coords(j.polygon);
            double area = 0.0;
            for (std::size_t i = 0; i + 1 < j.polygon.size(); ++i) {
                area += j.polygon[i].lon * j.polygon[i + 1].lat - j.polygon[i + 1].lon * j.polygon[i].lat;
            }
            if (area < 0) std::reverse(ring.begin(), ring.end());
            emit(props, {{"type", "Polygon"}, {"coordinates", nlohmann::ordered_json::array({ring})}});
            ++sum.junctions;
        });
    }
    if (opt.markings) {
        store.for_each_marking([&](const Marking& m) {
            feature({{"layer", "marking"},
                     {"marking", to_string(m.kind)},
                     {"style", to_string(m.style)},
                     {"colour", to_string(m.colour)},
                     {"width", m.width},
                     {"position", m.position},
                     {"offset", m.offset},
                     {"road_id", m.road_id},
                     {"osm_way_id", m.osm_way_id}},
                    m.geometry);
            ++sum.markings;
        });
        store.for_each_transverse([&](const TransverseMarking& t) {
            feature({{"layer", "transverse"},
                     {"marking", to_string(t.kind)},
                     {"style", to_string(t.style)},
                     {"direction", to_string(t.direction)},
                     {"depth", t.depth},
                     {"road_id", t.road_id},
                     {"osm_node_id", t.osm_node_id},
                     {"source", t.source}},
                    t.geometry);
            ++sum.transverse;
        });
        store.for_each_symbol([&](const SurfaceSymbol& y) {
            emit({{"layer", "symbol"},
                  {"marking", to_string(y.kind)},
                  {"value", y.value},
                  {"direction", to_string(y.direction)},
                  {"bearing", y.bearing},
                  {"length", y.length},
                  {"lane", y.lane},
                  {"road_id", y.road_id},
                  {"osm_way_id", y.osm_way_id}},
                 {{"type", "Point"}, {"coordinates", line_coords({y.at}).front()}});
            ++sum.symbols;
        });
    }
    os << "\n]}\n";
    return sum;
}

ExportSummary write_osm_xml(const Store& store, const ExportOptions& opt, std::ostream& os) {
    ExportSummary sum;
    os << "<?xml version='1.0' encoding='UTF-8'?>\n"
       << "<!-- lanemap export. Data " << credit_comment(read_credit(store)) << ". -->\n"
       << "<osm version='0.6' generator='lanemap export' upload='never'>\n";
    const auto box = store.bounds();
    if (box.valid()) {
        os << "  <bounds minlat='" << coord(box.min_lat) << "' minlon='" << coord(box.min_lon) << "' maxlat='"
           << coord(box.max_lat) << "' maxlon='" << coord(box.max_lon) << "'/>\n";
    }
    // JOSM treats negative ids as new objects: nodes and ways count down separately.
    std::int64_t next_node = -1;
    std::int64_t next_way = -1;
    // One node space for all: in OSM two nodes at one place are one node (JOSM flags them otherwise),
    // so a middle line on its road's centreline shares the road's nodes where --roads writes both.
    SharedNodes nodes(7, next_node);
    // The markings first, so that each line's last point is joined to its successors' first before
    // any node is written.
    std::vector<Marking> markings;
    if (opt.markings) {
        store.for_each_marking([&](const Marking& m) { markings.push_back(m); });
        std::unordered_map<std::int64_t, const Marking*> by_id;
        for (const auto& m : markings) by_id[m.id] = &m;
        nodes.join_successors(store, by_id);
    }
    std::string way_text;
    std::vector<std::int64_t> refs;
    auto way = [&](const std::vector<LonLat>& g, const std::vector<std::pair<std::string, std::string>>& tags, SharedNodes& space) {
        refs.clear();
        for (const auto& p : g) {
            const auto n = space.at(p);
            if (n.is_new) {
                os << "  <node id='" << n.id << "' lat='" << coord(p.lat) << "' lon='" << coord(p.lon) << "'/>\n";
                ++sum.nodes;
            }
            // Vertices closer than the written precision are one node, once.
            if (refs.empty() || refs.back() != n.id) refs.push_back(n.id);
        }
        if (refs.size() < 2) return; // shorter than a centimetre: nothing to draw
        way_text.clear();
        way_text += "  <way id='" + std::to_string(next_way--) + "'>\n";
        for (const auto id : refs) way_text += "    <nd ref='" + std::to_string(id) + "'/>\n";
        for (const auto& [k, v] : tags) way_text += "    <tag k='" + xml_escape(k) + "' v='" + xml_escape(v) + "'/>\n";
        way_text += "  </way>\n";
        os << way_text;
    };
    if (opt.roads) {
        store.for_each_road([&](const Road& r) {
            // The way's own OSM tags (layer and bridge among them, so that JOSM sees which roads cross
            // at different levels), then lanemap's keys.
            std::vector<std::pair<std::string, std::string>> tags{{"highway", r.highway}};
            if (!r.name.empty()) tags.emplace_back("name", r.name);
            const auto source = nlohmann::json::parse(r.tags_json, nullptr, false);
            if (source.is_object())
                for (const auto& [k, v] : source.items())
                    if (v.is_string() && k != "highway" && k != "name" && k.rfind("lanemap:", 0) != 0) tags.emplace_back(k, v.get<std::string>());
            tags.emplace_back("lanemap:road_id", std::to_string(r.id));
            tags.emplace_back("source:osm_way_id", std::to_string(r.osm_way_id));
            way(r.geometry, tags, nodes);
            ++sum.roads;
        });
    }
    if (opt.junctions) {
        store.for_each_junction([&](const Junction& j) {
            way(j.polygon,
                {{"area", "yes"},
                 {"lanemap:junction", std::string(to_string(j.kind))},
                 {"lanemap:junction_id", std::to_string(j.id)},
                 {"lanemap:review_status", std::string(to_string(j.review_status))}},
                nodes);
            ++sum.junctions;
        });
    }
    for (const Marking& m : markings) {
        char off[32], width[32];
        std::snprintf(off, sizeof off, "%.2f", m.offset);
        std::snprintf(width, sizeof width, "%.2f", m.width);
        way(m.geometry,
            {{"marking", std::string(to_string(m.kind))},
             {"style", std::string(to_string(m.style))},
             {"colour", std::string(to_string(m.colour))},
             {"width", width},
             {"lanemap:position", std::to_string(m.position)},
             {"lanemap:offset", off},
             {"lanemap:road_id", std::to_string(m.road_id)},
             {"source:osm_way_id", std::to_string(m.osm_way_id)}},
            nodes);
        ++sum.markings;
    }
    if (opt.markings) {
        store.for_each_transverse([&](const TransverseMarking& t) {
            char depth[32];
            std::snprintf(depth, sizeof depth, "%.2f", t.depth);
            way(t.geometry,
                {{"marking", std::string(to_string(t.kind))},
                 {"style", std::string(to_string(t.style))},
                 {"lanemap:direction", std::string(to_string(t.direction))},
                 {"lanemap:depth", depth},
                 {"lanemap:road_id", std::to_string(t.road_id)},
                 {"source:osm_node_id", std::to_string(t.osm_node_id)}},
                nodes);
            ++sum.transverse;
        });
        // A symbol is a node of its own (never one of a line's): the lane's middle, with its bearing
        // in OSM's `direction` (degrees clockwise from north).
        store.for_each_symbol([&](const SurfaceSymbol& y) {
            char bearing[32], len[32];
            std::snprintf(bearing, sizeof bearing, "%.0f", y.bearing);
            std::snprintf(len, sizeof len, "%.1f", y.length);
            os << "  <node id='" << next_node-- << "' lat='" << coord(y.at.lat) << "' lon='" << coord(y.at.lon) << "'>\n";
            std::vector<std::pair<std::string, std::string>> tags{{"marking", std::string(to_string(y.kind))}};
            if (y.kind == SymbolKind::arrow) tags.emplace_back("turn", y.value);
            else tags.emplace_back("lanemap:value", y.value);
            tags.insert(tags.end(), {{"direction", bearing},
                                     {"lanemap:direction", std::string(to_string(y.direction))},
                                     {"lanemap:lane", std::to_string(y.lane)},
                                     {"lanemap:length", len},
                                     {"lanemap:road_id", std::to_string(y.road_id)},
                                     {"source:osm_way_id", std::to_string(y.osm_way_id)}});
            for (const auto& [k, v] : tags) os << "    <tag k='" << xml_escape(k) << "' v='" << xml_escape(v) << "'/>\n";
            os << "  </node>\n";
            ++sum.nodes;
            ++sum.symbols;
        });
    }
    os << "</osm>\n";
    return sum;
}

} // namespace

ExportFormat export_format_for(const std::string& path) {
    if (ends_with(path, ".lanelet2.osm")) return ExportFormat::lanelet2;
    if (ends_with(path, ".osm")) return ExportFormat::osm_xml;
    if (ends_with(path, ".geojson") || ends_with(path, ".json")) return ExportFormat::geojson;
    throw InputError("cannot tell the export format of '" + path + "' (use .osm, .lanelet2.osm, .geojson or .json)");
}

ExportSummary export_map(const Store& store, const ExportOptions& opt) {
    if (opt.format == ExportFormat::lanelet2) {
        const auto l = export_lanelet2(store, opt.output);
        ExportSummary sum;
        sum.markings = l.ways, sum.nodes = l.nodes, sum.lanelets = l.lanelets;
        sum.transverse = l.transverse, sum.symbols = l.symbols, sum.regulatory_elements = l.regulatory_elements;
        return sum;
    }
    AtomicFile out(opt.output);
    ExportSummary sum;
    {
        std::ofstream os(out.temp_path(), std::ios::binary);
        if (!os) out.fail_write(errno);
        sum = opt.format == ExportFormat::osm_xml ? write_osm_xml(store, opt, os) : write_geojson(store, opt, os);
        os.close();
        if (!os) out.fail_write(errno);
    }
    out.commit();
    return sum;
}

} // namespace lanemap::gen
