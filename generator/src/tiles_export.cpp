#include "lanemap/map/credit.hpp"
#include "lanemap/generator/tiles_export.hpp"

#include "lanemap/map/accuracy.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"
#include "lanemap/map/tiles.hpp"

#include <protozero/pbf_writer.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>
#include <nlohmann/json.hpp>

namespace lanemap::gen {
namespace {

using IPt = std::pair<std::int64_t, std::int64_t>; ///< tile units

/// A property value of a feature: text or an integer (MVT's string_value and int_value).
struct Value {
    bool is_int = false;
    std::string text;
    std::int64_t number = 0;
    auto operator<=>(const Value&) const = default;
};
Value text(std::string v) { return {false, std::move(v), 0}; }
Value integer(std::int64_t v) { return {true, {}, v}; }
/// Keys are the layers' fixed field names (string literals): no string a feature.
using Props = std::vector<std::pair<const char*, Value>>;

struct Feature {
    std::uint64_t id = 0;
    int type = 2;                        ///< 1 point, 2 line, 3 polygon
    const Props* props = nullptr;        ///< shared by the pieces of one source feature
    std::vector<std::vector<IPt>> parts; ///< a line's points, or a polygon's one exterior ring
};

std::string gzip(const std::string& in) {
    z_stream zs{};
    deflateInit2(&zs, Z_BEST_COMPRESSION, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY);
    std::string out(deflateBound(&zs, static_cast<uLong>(in.size())) + 32, '\0');
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    zs.avail_in = static_cast<uInt>(in.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = static_cast<uInt>(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    out.shrink_to_fit(); // deflateBound reserves more than the tile: kept per tile until written
    deflateEnd(&zs);
    return out;
}

std::uint32_t zigzag(std::int64_t v) { return static_cast<std::uint32_t>((v << 1) ^ (v >> 63)); }

/// One MVT layer (version 2): keys and values indexed in order of first use.
std::string encode_layer(const std::string& name, const std::vector<Feature>& features, std::uint32_t extent) {
    std::vector<std::string> keys;
    std::map<std::string, std::uint32_t> key_index;
    std::map<Value, std::uint32_t> value_index;
    std::vector<Value> values;
    auto index_of = [](auto& index, auto& list, const auto& v) {
        const auto it = index.find(v);
        if (it != index.end()) return it->second;
        const auto i = static_cast<std::uint32_t>(list.size());
        index.emplace(v, i);
        list.push_back(v);
        return i;
    };
    std::string layer;
    protozero::pbf_writer lw(layer);
    lw.add_uint32(15, 2);
    lw.add_string(1, name);
    for (const auto& f : features) {
        std::string feature;
        protozero::pbf_writer fw(feature);
        fw.add_uint64(1, f.id);
        std::vector<std::uint32_t> tags;
        for (const auto& [k, v] : *f.props) tags.push_back(index_of(key_index, keys, k)), tags.push_back(index_of(value_index, values, v));
        fw.add_packed_uint32(2, tags.begin(), tags.end());
        fw.add_enum(3, f.type);
        // MoveTo, LineTo and, for a ring, ClosePath, with zigzag deltas from the cursor.
        std::vector<std::uint32_t> geom;
        IPt cursor{0, 0};
        for (const auto& part : f.parts) {
            const std::size_t n = f.type == 3 ? part.size() - 1 : part.size(); // a ring's last point repeats its first
            geom.push_back((1u << 3) | 1u);
            geom.push_back(zigzag(part[0].first - cursor.first));
            geom.push_back(zigzag(part[0].second - cursor.second));
            cursor = part[0];
            if (f.type == 1) continue; // a point is its MoveTo
            geom.push_back((static_cast<std::uint32_t>(n - 1) << 3) | 2u);
            for (std::size_t i = 1; i < n; ++i) {
                geom.push_back(zigzag(part[i].first - cursor.first));
                geom.push_back(zigzag(part[i].second - cursor.second));
                cursor = part[i];
            }
            if (f.type == 3) geom.push_back((1u << 3) | 7u);
        }
        fw.add_packed_uint32(4, geom.begin(), geom.end());
        lw.add_message(2, feature);
    }
    for (const auto& k : keys) lw.add_string(3, k);
    for (const auto& v : values) {
        std::string e;
        protozero::pbf_writer vw(e);
        if (v.is_int) vw.add_int64(4, v.number);
        else vw.add_string(1, v.text);
        lw.add_message(4, e);
    }
    lw.add_uint32(5, extent);
    return layer;
}

/// A source feature: its geometry in fractional tile coordinates of zoom 0 scaled to the output zoom
/// on use, and its properties.
struct Source {
    std::uint64_t id = 0;
    int type = 2;
    Props props;
    std::vector<LonLat> geometry;
    double x0 = 0, x1 = 0; ///< its extent across, in tiles of zoom 0 (tile_coords; set before cutting)
};

/// Rings are clipped this far beyond a tile's edges (in tiles), so that filled areas show no seams.
constexpr double kRingBuffer = 64.0 / 4096;

/// How one zoom is cut: its extent, how much lines may be simplified and what is too small to keep.
struct ZoomRule {
    int z = 15;
    std::uint32_t extent = 4096;
    double tolerance = 0;   ///< tile units (Douglas-Peucker); 0 at the full-precision zoom
    double min_length = 0;  ///< tile units: shorter line pieces are dropped
    double min_area = 0;    ///< square tile units: smaller polygon pieces are dropped
};

/// The pieces of `src` in each tile of `rule.z` it touches: lines clipped exactly at the tile edge (the
/// pieces of neighbouring tiles meet there), rings clipped with a small buffer (no seams where they are
/// filled), simplified and thinned by the rule.
/// Only the tiles of columns [tx_lo, tx_hi) are cut (a band of the zoom, see export_tiles).
void cut(const Source& src, const ZoomRule& rule, std::map<TileId, std::vector<Feature>>& layer, int tx_lo, int tx_hi) {
    if (src.type == 1) {
        if (src.geometry.empty()) return;
        double x = 0, y = 0;
        tile_coords(src.geometry.front(), rule.z, x, y);
        const int n = 1 << rule.z;
        const int tx = std::clamp(static_cast<int>(std::floor(x)), 0, n - 1), ty = std::clamp(static_cast<int>(std::floor(y)), 0, n - 1);
        if (tx < tx_lo || tx >= tx_hi) return;
        const double ext = rule.extent;
        Feature f{src.id, 1, &src.props, {{IPt{std::llround((x - tx) * ext), std::llround((y - ty) * ext)}}}};
        layer[{rule.z, tx, ty}].push_back(std::move(f));
        return;
    }
    Polyline t;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& p : src.geometry) {
        double x = 0, y = 0;
        tile_coords(p, rule.z, x, y);
        if (!t.empty() && t.back().x == x && t.back().y == y) continue;
        t.push_back({x, y});
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    if (t.size() < (src.type == 3 ? 4u : 2u)) return;
    const double ext = rule.extent;
    const double buffer = src.type == 3 ? kRingBuffer : 0.0;
    const int n = 1 << rule.z;
    for (int tx = std::max({0, tx_lo, static_cast<int>(std::floor(x0 - buffer))}); tx <= std::min({n - 1, tx_hi - 1, static_cast<int>(std::floor(x1 + buffer))}); ++tx) {
        for (int ty = std::max(0, static_cast<int>(std::floor(y0 - buffer))); ty <= std::min(n - 1, static_cast<int>(std::floor(y1 + buffer))); ++ty) {
            std::vector<Polyline> parts;
            if (src.type == 3) {
                if (auto r = clip_ring_to_rect(t, {tx - buffer, ty - buffer}, {tx + 1 + buffer, ty + 1 + buffer}); !r.empty()) parts.push_back(std::move(r));
            } else {
                parts = clip_to_rect(t, {static_cast<double>(tx), static_cast<double>(ty)}, {tx + 1.0, ty + 1.0});
            }
            for (auto& part : parts) {
                Polyline units;
                for (const auto& p : part) units.push_back({(p.x - tx) * ext, (p.y - ty) * ext});
                if (rule.tolerance > 0) units = simplify(units, rule.tolerance);
                if (src.type == 2 && rule.min_length > 0 && length(units) < rule.min_length) continue;
                Feature f{src.id, src.type, &src.props, {{}}};
                for (const auto& p : units) {
                    const IPt q{std::llround(p.x), std::llround(p.y)};
                    if (f.parts[0].empty() || f.parts[0].back() != q) f.parts[0].push_back(q);
                }
                auto& ring = f.parts[0];
                if (src.type == 2 && ring.size() < 2) continue;
                if (src.type == 3) {
                    if (ring.size() < 4 || ring.front() != ring.back()) continue;
                    Polyline r;
                    for (const auto& q : ring) r.push_back({static_cast<double>(q.first), static_cast<double>(q.second)});
                    const double a2 = twice_signed_area(r);
                    if (std::abs(a2) / 2 < std::max(rule.min_area, 1.0)) continue;
                    // MVT 2: an exterior ring has a positive surveyor's area in tile coordinates (y down).
                    if (a2 < 0) std::reverse(ring.begin(), ring.end());
                }
                layer[{rule.z, tx, ty}].push_back(std::move(f));
            }
        }
    }
}

} // namespace

TilesSummary export_tiles(const Store& store, const TilesOptions& opt) {
    if (opt.zoom < 10 || opt.zoom > 20) throw InputError("--zoom " + std::to_string(opt.zoom) + " is outside 10..20");
    if (opt.min_zoom < 0 || opt.min_zoom > opt.zoom)
        throw InputError("--min-zoom " + std::to_string(opt.min_zoom) + " is outside 0.." + std::to_string(opt.zoom) + " (the zoom)");
    TilesSummary sum;
    // The layers' features: markings and the paint across the road (what the car reads), the symbols
    // in the lanes, roads and junction areas (for a map a person looks at).
    std::vector<Source> markings, roads, junctions, transverse, symbols;
    // Layers left out are not read (the roads are, for the kilometres of road).
    if (opt.transverse) {
        // Paint across the road: a layer of its own (other properties).
        store.for_each_transverse([&](const TransverseMarking& t) {
            transverse.push_back({static_cast<std::uint64_t>(t.id), 2,
                                  {{"marking", text(std::string(to_string(t.kind)))},
                                   {"style", text(std::string(to_string(t.style)))},
                                   {"direction", text(std::string(to_string(t.direction)))},
                                   {"depth_cm", integer(std::llround(t.depth * 100.0))},
                                   {"osm_node_id", integer(t.osm_node_id)},
                                   {"road_id", integer(t.road_id)}},
                                  t.geometry});
        });
    }
    if (opt.symbols) {
        store.for_each_symbol([&](const SurfaceSymbol& y) {
            symbols.push_back({static_cast<std::uint64_t>(y.id), 1,
                               {{"marking", text(std::string(to_string(y.kind)))},
                                {"value", text(y.value)},
                                {"direction", text(std::string(to_string(y.direction)))},
                                {"bearing", integer(std::llround(y.bearing) % 360)},
                                {"length_dm", integer(std::llround(y.length * 10.0))},
                                {"lane", integer(y.lane)},
                                {"road_id", integer(y.road_id)}},
                               {y.at}});
        });
    }
    if (opt.markings) {
        store.for_each_marking([&](const Marking& m) {
            markings.push_back({static_cast<std::uint64_t>(m.id), 2,
                                {{"marking", text(std::string(to_string(m.kind)))},
                                 {"style", text(std::string(to_string(m.style)))},
                                 {"colour", text(std::string(to_string(m.colour)))},
                                 {"width_cm", integer(std::llround(m.width * 100.0))},
                                 {"position", integer(m.position)},
                                 {"osm_way_id", integer(m.osm_way_id)},
                                 {"road_id", integer(m.road_id)}},
                                m.geometry});
        });
    }
    store.for_each_road([&](const Road& r) {
        if (r.geometry.size() < 2) return;
        if (opt.roads) {
            Props p{{"highway", text(r.highway)}};
            if (!r.name.empty()) p.emplace_back("name", text(r.name));
            p.emplace_back("lanes", integer(static_cast<std::int64_t>(r.layout.lanes.size())));
            p.emplace_back("oneway", integer(r.layout.oneway));
            p.emplace_back("osm_way_id", integer(r.osm_way_id));
            p.emplace_back("road_id", integer(r.id));
            roads.push_back({static_cast<std::uint64_t>(r.id), 2, std::move(p), r.geometry});
        }
        if (r.junction_id) return;
        const LocalProjection proj(r.geometry[r.geometry.size() / 2]);
        Polyline l;
        for (const auto& q : r.geometry) l.push_back(proj.forward(q));
        sum.road_km += length(l) / 1000.0;
    });
    if (opt.junctions) {
        store.for_each_junction([&](const Junction& j) {
            junctions.push_back({static_cast<std::uint64_t>(j.id), 3,
                                 {{"junction_id", integer(j.id)},
                                  {"kind", text(std::string(to_string(j.kind)))},
                                  {"review_status", text(std::string(to_string(j.review_status)))}},
                                 j.polygon});
        });
    }
    std::vector<std::pair<const char*, const std::vector<Source>*>> layers;
    if (opt.markings) layers.emplace_back("markings", &markings);
    if (opt.transverse && !transverse.empty()) layers.emplace_back("transverse", &transverse);
    if (opt.symbols && !symbols.empty()) layers.emplace_back("symbols", &symbols);
    if (opt.roads) layers.emplace_back("roads", &roads);
    if (opt.junctions) layers.emplace_back("junctions", &junctions);
    if (layers.empty()) throw InputError("no tile layers to write (--layers names markings, transverse, symbols, roads, junctions)");

    const int symbols_min_zoom = std::max(opt.min_zoom, std::min(opt.zoom, 14));
    // The column at zoom z (clamped) of an x in tiles of zoom 0, and whether a source reaches into
    // columns [lo, hi) (with the rings' buffer).
    auto column = [](double x, int z) {
        const int n = 1 << z;
        return std::clamp(static_cast<int>(std::floor(x * n)), 0, n - 1);
    };
    auto reaches = [](const Source& src, int z, int lo, int hi) {
        const double n = static_cast<double>(1 << z), pad = kRingBuffer + 1e-9;
        return src.x1 * n + pad >= lo && src.x0 * n - pad < hi;
    };
    // One zoom's tiles (only `only` when given), gzipped, layers in a fixed order (markings first).
    auto build = [&](const ZoomRule& rule, const std::set<TileId>* only, int lo, int hi) {
        std::vector<std::map<TileId, std::vector<Feature>>> cut_layers(layers.size());
        for (std::size_t k = 0; k < layers.size(); ++k) {
            // Symbols a few metres long are for the zooms where a lane is wider than a pixel.
            if (layers[k].second == &symbols && rule.z < symbols_min_zoom) continue;
            for (const auto& src : *layers[k].second)
                if (reaches(src, rule.z, lo, hi)) cut(src, rule, cut_layers[k], lo, hi);
        }
        std::set<TileId> ids;
        for (const auto& l : cut_layers)
            for (const auto& [id, f] : l)
                if (!only || only->count(id)) ids.insert(id);
        std::map<TileId, std::pair<std::string, std::int64_t>> out; // gzip, features
        for (const auto& id : ids) {
            std::string tile;
            std::int64_t n = 0;
            for (std::size_t k = 0; k < layers.size(); ++k) {
                const auto it = cut_layers[k].find(id);
                if (it == cut_layers[k].end()) continue;
                protozero::pbf_writer(tile).add_message(3, encode_layer(layers[k].first, it->second, rule.extent));
                n += static_cast<std::int64_t>(it->second.size());
            }
            out[id] = {gzip(tile), n};
        }
        return out;
    };

    // Each band's tiles go into the file as that band is done: never every zoom's at once.
    AtomicFile out(opt.output);
    MbtilesWriter writer(out.temp_path());
    double x_min = 1, x_max = 0; // the sources' extent across, in tiles of zoom 0 (none while x_min > x_max)
    for (auto* sources : {&markings, &roads, &junctions, &transverse, &symbols})
        for (auto& src : *sources) {
            src.x0 = 1, src.x1 = 0;
            for (const auto& p : src.geometry) {
                double x = 0, y = 0;
                tile_coords(p, 0, x, y);
                src.x0 = std::min(src.x0, x), src.x1 = std::max(src.x1, x);
            }
            x_min = std::min(x_min, src.x0), x_max = std::max(x_max, src.x1);
        }
    // A zoom is cut in bands of columns, so that only a band's features are held at a time, not the
    // whole zoom's (the full-precision zoom of a big map is most of the memory); every tile lies in
    // one band and comes out as it would whole.
    constexpr int kBandColumns = 32;
    for (int z = opt.min_zoom; z <= opt.zoom; ++z) {
        auto& zs = sum.zooms[z];
        const int c0 = x_min <= x_max ? column(x_min, z) - 1 : 0, c1 = x_min <= x_max ? column(x_max, z) + 1 : -1;
        for (int lo = std::max(0, c0); lo <= c1; lo += kBandColumns) {
            const int hi = std::min(c1 + 1, lo + kBandColumns);
            // The full-precision zoom as it is; below it 4096 units a tile, lines simplified to half a
            // unit and pieces under 8 units (a pixel of a 512 px tile) dropped.
            ZoomRule rule{z, z == opt.zoom ? opt.extent : 4096u, z == opt.zoom ? 0.0 : 0.5, z == opt.zoom ? 0.0 : 8.0, z == opt.zoom ? 0.0 : 16.0};
            auto built = build(rule, nullptr, lo, hi);
            // Tiles over the size limit are cut again, simplified twice as much each time (not the
            // full-precision zoom, whose lines the car reads).
            for (int round = 0; round < 6 && z < opt.zoom; ++round) {
                std::set<TileId> big;
                for (const auto& [id, t] : built)
                    if (t.first.size() > opt.max_tile_bytes) big.insert(id);
                if (big.empty()) break;
                rule.tolerance *= 2, rule.min_length *= 2, rule.min_area *= 4;
                for (auto& [id, t] : build(rule, &big, lo, hi)) built[id] = std::move(t);
            }
            for (auto& [id, t] : built) {
                if (t.first.size() > opt.max_tile_bytes) ++zs.over_limit;
                zs.features += t.second;
                zs.bytes += static_cast<std::int64_t>(t.first.size());
                zs.largest = std::max<std::int64_t>(zs.largest, static_cast<std::int64_t>(t.first.size()));
                ++zs.tiles;
                writer.add(id, t.first);
            }
        }
        sum.tiles += zs.tiles, sum.features += zs.features, sum.bytes += zs.bytes;
    }

    const Box b = store.bounds();
    char bounds[128], center[128];
    std::snprintf(bounds, sizeof bounds, "%.7f,%.7f,%.7f,%.7f", b.min_lon, b.min_lat, b.max_lon, b.max_lat);
    std::snprintf(center, sizeof center, "%.7f,%.7f,%d", (b.min_lon + b.max_lon) / 2, (b.min_lat + b.max_lat) / 2, opt.zoom);
    auto layer_json = [&](const char* id, const char* description, nlohmann::ordered_json fields) {
        return nlohmann::ordered_json{{"id", id}, {"description", description}, {"minzoom", opt.min_zoom}, {"maxzoom", opt.zoom}, {"fields", std::move(fields)}};
    };
    nlohmann::ordered_json vector_layers;
    vector_layers["vector_layers"] = nlohmann::ordered_json::array();
    if (opt.markings)
        vector_layers["vector_layers"].push_back(layer_json("markings", "lane marking lines", {{"marking", "String"}, {"style", "String"}, {"colour", "String"}, {"width_cm", "Number"}, {"position", "Number"}, {"osm_way_id", "Number"}, {"road_id", "Number"}}));
    if (opt.roads)
        vector_layers["vector_layers"].push_back(layer_json("roads", "the source's road centrelines", {{"highway", "String"}, {"name", "String"}, {"lanes", "Number"}, {"oneway", "Number"}, {"osm_way_id", "Number"}, {"road_id", "Number"}}));
    if (opt.transverse && !transverse.empty())
        vector_layers["vector_layers"].push_back(layer_json("transverse", "stop lines, give-way lines and crossings across the road",
                                                            {{"marking", "String"}, {"style", "String"}, {"direction", "String"}, {"depth_cm", "Number"}, {"osm_node_id", "Number"}, {"road_id", "Number"}}));
    if (opt.symbols && !symbols.empty())
        vector_layers["vector_layers"].push_back(layer_json("symbols", "turn arrows and lane symbols painted in the lanes (points; bearing in degrees clockwise from north)",
                                                            {{"marking", "String"}, {"value", "String"}, {"direction", "String"}, {"bearing", "Number"}, {"length_dm", "Number"}, {"lane", "Number"}, {"road_id", "Number"}}));
    if (opt.symbols && !symbols.empty()) vector_layers["vector_layers"].back()["minzoom"] = symbols_min_zoom;
    if (opt.junctions) vector_layers["vector_layers"].push_back(layer_json("junctions", "junction areas", {{"junction_id", "Number"}, {"kind", "String"}, {"review_status", "String"}}));
    std::map<std::string, std::string> meta{
        {"name", "lanemap markings"},
        {"format", "pbf"},
        {"type", "overlay"},
        {"version", "1"},
        {"description", "Lane markings generated by lanemap"},
        {"attribution", read_credit(store).attribution},
        {"bounds", bounds},
        {"center", center},
        {"minzoom", std::to_string(opt.min_zoom)},
        {"maxzoom", std::to_string(opt.zoom)},
        {"json", vector_layers.dump()},
        {"lanemap:extent", std::to_string(opt.extent)}};
    // The lines' accuracy travels with them (the localizer reads it from either format).
    if (const auto acc = read_accuracy(store.all_meta())) write_accuracy(*acc, meta);
    writer.finish(meta);
    out.commit();
    return sum;
}

} // namespace lanemap::gen
