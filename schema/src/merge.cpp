#include "lanemap/map/merge.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/meta_values.hpp"
#include "stmt.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <set>
#include <unordered_map>

namespace lanemap {
using detail::exec;
using detail::Stmt;

LonLat road_anchor(const std::vector<LonLat>& line) {
    if (line.empty()) return {};
    double total = 0;
    for (std::size_t i = 1; i < line.size(); ++i) total += std::hypot(line[i].lon - line[i - 1].lon, line[i].lat - line[i - 1].lat);
    double left = total / 2;
    for (std::size_t i = 1; i < line.size(); ++i) {
        const double d = std::hypot(line[i].lon - line[i - 1].lon, line[i].lat - line[i - 1].lat);
        if (d > 0 && left <= d) {
            const double t = left / d;
            return {line[i - 1].lon + t * (line[i].lon - line[i - 1].lon), line[i - 1].lat + t * (line[i].lat - line[i - 1].lat)};
        }
        left -= d;
    }
    return line.back();
}

LonLat junction_anchor(const std::vector<LonLat>& ring) {
    std::size_t n = ring.size();
    if (n > 1 && ring.front().lon == ring.back().lon && ring.front().lat == ring.back().lat) --n;
    if (n == 0) return {};
    LonLat c;
    for (std::size_t i = 0; i < n; ++i) c.lon += ring[i].lon, c.lat += ring[i].lat;
    return {c.lon / static_cast<double>(n), c.lat / static_cast<double>(n)};
}

namespace {

/// INSERT INTO table (cols) VALUES (?, ...), for copying a row column by column.
Stmt inserter(sqlite3* db, const std::string& table, const std::vector<std::string>& cols) {
    std::string sql = "INSERT INTO " + table + " (", q;
    for (std::size_t i = 0; i < cols.size(); ++i) {
        sql += (i ? ", " : "") + cols[i];
        q += i ? ", ?" : "?";
    }
    return Stmt(db, sql + ") VALUES (" + q + ")");
}

std::string select_of(const std::string& table, const std::vector<std::string>& cols) {
    std::string sql = "SELECT id";
    for (const auto& c : cols) sql += ", " + c;
    return sql + " FROM " + table + " ORDER BY id";
}

/// The merged junction with these osm_node_ids (0: none), through `q`, prepared from kJunctionByNodes.
constexpr const char* kJunctionByNodes = "SELECT id FROM junctions WHERE osm_node_ids = ?";
std::int64_t junction_with(Stmt& q, const std::string& nodes) {
    q.bind(1, nodes);
    const std::int64_t id = q.step() ? q.col_int(0) : 0;
    q.reset();
    return id;
}

} // namespace

// Lookups go to the output's own indexes, not to maps in memory: a merge of the planet's regions
// holds one region's ids at a time.
MapMerge::MapMerge(Store& out) : out_(out) {
    out_.suspend_spatial_indexes();
    exec(out_.handle(), "CREATE INDEX merge_junction_nodes ON junctions (osm_node_ids)", "merge index");
}


MergeInput MapMerge::add(const Store& in, const std::string& path) {
    if (in.schema_version() != latest_schema_version())
        throw InputError("'" + path + "' has schema version " + std::to_string(in.schema_version()) + "; lanemap merge reads maps of version " +
                         std::to_string(latest_schema_version()) + " (regenerate it, or open and save it once in lanemap-editor)");
    MergeInput r;
    r.path = path;
    auto meta = in.all_meta();
    if (const auto it = meta.find(kRegionCoreKey); it != meta.end()) {
        r.core = parse_box_text(it->second);
        if (!r.core) throw InputError("'" + path + "' has a region_core '" + it->second + "' that is no box minlon,minlat,maxlon,maxlat");
    }
    // Cores must not overlap: a road in two cores would be kept twice.
    if (r.core) {
        for (std::size_t i = 0; i < cores_.size(); ++i) {
            const Box& o = cores_[i];
            if (r.core->min_lon < o.max_lon && o.min_lon < r.core->max_lon && r.core->min_lat < o.max_lat && o.min_lat < r.core->max_lat)
                throw InputError("the region cores of '" + paths_[core_of_[i]] + "' and '" + path + "' overlap: what lies in both would be kept twice");
        }
        cores_.push_back(*r.core);
        core_of_.push_back(paths_.size());
    }
    metas_.push_back(std::move(meta));
    paths_.push_back(path);
    sqlite3* src = in.handle();
    sqlite3* dst = out_.handle();

    // Junctions first, so that the roads inside them find them (those of other maps at finish()).
    const std::vector<std::string> jcols = {"osm_node_ids", "degree", "kind", "complexity", "review_status", "geom", "review_reason"};
    std::unordered_map<std::int64_t, std::string> junction_nodes; // this map's id -> nodes
    std::unordered_map<std::int64_t, std::int64_t> junction_ids;  // this map's id -> merged id (kept ones)
    {
        Stmt s(src, select_of("junctions", jcols));
        Stmt ins = inserter(dst, "junctions", jcols);
        Stmt kept(dst, kJunctionByNodes);
        while (s.step()) {
            const std::int64_t id = s.col_int(0);
            const std::string nodes = s.col_text(1);
            junction_nodes[id] = nodes;
            const bool owned = r.core ? core_owns(*r.core, junction_anchor(s.col_polygon(6, "junctions", id))) : true;
            if (!owned || junction_with(kept, nodes)) {
                ++r.junctions_elsewhere;
                continue;
            }
            for (int c = 0; c < static_cast<int>(jcols.size()); ++c) ins.bind_column(c + 1, s, c + 1);
            ins.run();
            const std::int64_t nid = sqlite3_last_insert_rowid(dst);
            junction_ids[id] = nid;
            ++r.junctions;
        }
    }

    // Roads, by their anchor; junction_id is set in finish().
    const std::vector<std::string> rcols = {"osm_way_id", "highway", "name", "oneway", "lanes_forward", "lanes_backward", "lanes_both_ways", "lane_count", "width",
                                            "centre_offset", "placement", "layout", "tags", "geom", "from_node", "to_node"};
    std::unordered_map<std::int64_t, std::int64_t> road_ids; // this map's id -> merged id
    {
        Stmt s(src, "SELECT id, osm_way_id, highway, name, oneway, lanes_forward, lanes_backward, lanes_both_ways, lane_count, width, centre_offset, "
                    "placement, layout, tags, geom, from_node, to_node, coalesce(junction_id, 0) FROM roads ORDER BY id");
        Stmt ins = inserter(dst, "roads", rcols);
        Stmt kept(dst, "SELECT 1 FROM roads WHERE osm_way_id = ? AND from_node = ? AND to_node = ?");
        auto already = [&] {
            kept.bind(1, s.col_int(1)).bind(2, s.col_int(15)).bind(3, s.col_int(16));
            const bool found = kept.step();
            kept.reset();
            return found;
        };
        while (s.step()) {
            const std::int64_t id = s.col_int(0);
            const bool owned = r.core ? core_owns(*r.core, road_anchor(s.col_linestring(14, "roads", id))) : true;
            if (!owned || already()) {
                ++r.roads_elsewhere;
                continue;
            }
            for (int c = 0; c < static_cast<int>(rcols.size()); ++c) ins.bind_column(c + 1, s, c + 1);
            ins.run();
            const std::int64_t nid = sqlite3_last_insert_rowid(dst);
            road_ids[id] = nid;
            if (const std::int64_t j = s.col_int(17)) {
                const auto it = junction_nodes.find(j);
                if (it == junction_nodes.end()) throw InputError("'" + path + "': road " + std::to_string(id) + " lies in junction " + std::to_string(j) + ", which the map does not have");
                road_junctions_.emplace_back(nid, it->second);
            }
            ++r.roads;
        }
    }

    // What lies on a road follows it. Returns the rows copied; `ids` gets this map's id -> merged id.
    auto copy_on_roads = [&](const std::string& table, const std::vector<std::string>& cols, std::unordered_map<std::int64_t, std::int64_t>* ids) {
        std::int64_t n = 0;
        Stmt s(src, select_of(table, cols));
        Stmt ins = inserter(dst, table, cols);
        while (s.step()) {
            const auto it = road_ids.find(s.col_int(1)); // cols[0] is road_id
            if (it == road_ids.end()) continue;
            ins.bind(1, it->second);
            for (int c = 1; c < static_cast<int>(cols.size()); ++c) ins.bind_column(c + 1, s, c + 1);
            ins.run();
            if (ids) (*ids)[s.col_int(0)] = sqlite3_last_insert_rowid(dst);
            ++n;
        }
        return n;
    };
    std::unordered_map<std::int64_t, std::int64_t> marking_ids, transverse_ids;
    r.markings = copy_on_roads("markings", {"road_id", "osm_way_id", "marking", "style", "position", "offset_m", "geom", "colour", "width_m"}, &marking_ids);
    r.transverse = copy_on_roads("transverse_markings", {"road_id", "osm_node_id", "kind", "style", "direction", "depth_m", "source", "geom"}, &transverse_ids);
    r.symbols = copy_on_roads("surface_symbols", {"road_id", "osm_way_id", "lane", "kind", "value", "direction", "bearing_deg", "length_m", "geom"}, nullptr);

    // Hand edits: once each (a map and a region cut from it hold the same ones), pointing at the
    // merged rows where those were kept; the stable keys (way, position, geometry) are what
    // --keep-edits uses, the row id is the record of where the edit was made.
    {
        Stmt s(src, "SELECT id, time, object, object_id, action, osm_way_id, position, before_json, after_json FROM edits ORDER BY id");
        Stmt ins(dst, "INSERT INTO edits (time, object, object_id, action, osm_way_id, position, before_json, after_json) VALUES (?,?,?,?,?,?,?,?)");
        while (s.step()) {
            const std::string object = s.col_text(2);
            std::string key;
            for (int c = 1; c <= 8; ++c) key += (c == 3 ? std::string() : s.col_text(c)) + '\x1f';
            if (!edit_keys_.insert(key).second) continue;
            std::int64_t oid = s.col_int(3);
            const auto& ids = object == "marking" ? marking_ids : object == "junction" ? junction_ids : transverse_ids;
            if (const auto it = ids.find(oid); it != ids.end()) oid = it->second;
            ins.bind_column(1, s, 1).bind_column(2, s, 2).bind(3, oid);
            for (int c = 4; c <= 8; ++c) ins.bind_column(c, s, c);
            ins.run();
            ++r.edits;
        }
    }
    return r;
}

std::vector<std::string> MapMerge::finish() {
    sqlite3* dst = out_.handle();
    {
        Stmt set(dst, "UPDATE roads SET junction_id = ? WHERE id = ?");
        Stmt kept(dst, kJunctionByNodes);
        for (const auto& [road, nodes] : road_junctions_) {
            const std::int64_t j = junction_with(kept, nodes);
            if (!j) throw InputError("the junction at OSM nodes " + nodes + " that a road lies in is in no map's core (are the regions' cores a tiling?)");
            set.bind(1, j).bind(2, road).run();
        }
    }
    exec(dst, "DROP INDEX merge_junction_nodes", "merge index");
    // The rows came in by SQL, without SpatiaLite's triggers: their boxes go in one statement a table.
    out_.index_copied_rows();
    out_.restore_spatial_indexes();
    out_.rebuild_successors();

    // Meta: what every input agrees on is kept; these must agree; the rest is the merge's own.
    std::vector<std::string> disagreed;
    const std::set<std::string> must_agree = {"driving_side", "include_service", "junction_areas"};
    const std::set<std::string> own = {"schema_version", "source_file", "source_timestamp", "generator", "generator_version", "created_at", "clip_bbox", kRegionCoreKey};
    std::map<std::string, std::string> merged;
    std::set<std::string> keys;
    for (const auto& m : metas_)
        for (const auto& [k, v] : m) keys.insert(k);
    for (const auto& k : keys) {
        if (own.count(k)) continue;
        std::optional<std::string> first;
        std::size_t first_at = 0;
        bool differ = false;
        for (std::size_t i = 0; i < metas_.size(); ++i) {
            const auto it = metas_[i].find(k);
            const std::string v = it == metas_[i].end() ? std::string() : it->second;
            if (!first) first = v, first_at = i;
            else if (v != *first) {
                if (must_agree.count(k))
                    throw InputError("'" + paths_[first_at] + "' and '" + paths_[i] + "' differ in " + k + " (" + *first + ", " + v + "): generate the regions alike");
                differ = true;
            }
        }
        if (differ) disagreed.push_back(k);
        if (first && !first->empty()) merged[k] = *first;
    }
    std::set<std::string> sources;
    std::string oldest;
    std::optional<Box> clip;
    bool clipped_all = true;
    for (const auto& m : metas_) {
        if (const auto it = m.find("source_file"); it != m.end()) sources.insert(it->second);
        if (const auto it = m.find("source_timestamp"); it != m.end() && (oldest.empty() || it->second < oldest)) oldest = it->second;
        const auto it = m.find("clip_bbox");
        const auto b = it == m.end() ? std::nullopt : parse_box_text(it->second);
        if (!b) {
            clipped_all = false;
            continue;
        }
        if (!clip) clip = *b;
        clip->min_lon = std::min(clip->min_lon, b->min_lon), clip->min_lat = std::min(clip->min_lat, b->min_lat);
        clip->max_lon = std::max(clip->max_lon, b->max_lon), clip->max_lat = std::max(clip->max_lat, b->max_lat);
    }
    std::string src_list;
    for (const auto& s : sources) src_list += (src_list.empty() ? "" : ";") + s;
    merged["source_file"] = src_list;
    if (!oldest.empty()) merged["source_timestamp"] = oldest;
    merged["generator"] = "lanemap merge";
    merged["generator_version"] = library_version();
    merged["created_at"] = iso_utc(std::time(nullptr));
    if (clip && clipped_all) merged["clip_bbox"] = box_text(*clip);
    merged["merged_maps"] = std::to_string(metas_.size());
    for (const auto& [k, v] : merged) out_.set_meta(k, v);
    return disagreed;
}

} // namespace lanemap
