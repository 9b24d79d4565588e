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

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace lanemap::gen {
namespace {

struct Piece {
    const Marking* m;
    std::vector<std::pair<std::int64_t, std::int64_t>> pts; ///< tile units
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
    deflateEnd(&zs);
    return out;
}

std::uint32_t zigzag(std::int64_t v) { return static_cast<std::uint32_t>((v << 1) ^ (v >> 63)); }

std::string encode(const std::vector<Piece>& pieces, std::uint32_t extent) {
    std::vector<std::string> keys{"marking", "style", "position", "osm_way_id", "road_id"};
    std::map<std::pair<int, std::string>, std::uint32_t> value_index; // (type: 0 string, 1 int), text
    std::vector<std::pair<int, std::string>> values;
    auto value = [&](int type, std::string text) {
        auto key = std::make_pair(type, text);
        auto it = value_index.find(key);
        if (it != value_index.end()) return it->second;
        const auto idx = static_cast<std::uint32_t>(values.size());
        value_index.emplace(key, idx);
        values.push_back(std::move(key));
        return idx;
    };
    std::string layer;
    {
        protozero::pbf_writer lw(layer);
        lw.add_uint32(15, 2);
        lw.add_string(1, "markings");
        for (const auto& p : pieces) {
            std::string feature;
            protozero::pbf_writer fw(feature);
            fw.add_uint64(1, static_cast<std::uint64_t>(p.m->id));
            const std::uint32_t tags[] = {0, value(0, std::string(to_string(p.m->kind))),
                                          1, value(0, std::string(to_string(p.m->style))),
                                          2, value(1, std::to_string(p.m->position)),
                                          3, value(1, std::to_string(p.m->osm_way_id)),
                                          4, value(1, std::to_string(p.m->road_id))};
            fw.add_packed_uint32(2, std::begin(tags), std::end(tags));
            fw.add_enum(3, 2); // LINESTRING
            std::vector<std::uint32_t> geom;
            geom.push_back((1u << 3) | 1u); // MoveTo, 1
            geom.push_back(zigzag(p.pts[0].first));
            geom.push_back(zigzag(p.pts[0].second));
            geom.push_back((static_cast<std::uint32_t>(p.pts.size() - 1) << 3) | 2u); // LineTo
            for (std::size_t i = 1; i < p.pts.size(); ++i) {
                geom.push_back(zigzag(p.pts[i].first - p.pts[i - 1].first));
                geom.push_back(zigzag(p.pts[i].second - p.pts[i - 1].second));
            }
            fw.add_packed_uint32(4, geom.begin(), geom.end());
            lw.add_message(2, feature);
        }
        for (const auto& k : keys) lw.add_string(3, k);
        for (const auto& [type, text] : values) {
            std::string v;
            protozero::pbf_writer vw(v);
            if (type == 0) vw.add_string(1, text);
            else vw.add_int64(4, std::stoll(text));
            lw.add_message(4, v);
        }
        lw.add_uint32(5, extent);
    }
    std::string tile;
    protozero::pbf_writer tw(tile);
    tw.add_message(3, layer);
    return tile;
}

} // namespace

TilesSummary export_tiles(const Store& store, const TilesOptions& opt) {
    if (opt.zoom < 10 || opt.zoom > 20) throw InputError("--zoom " + std::to_string(opt.zoom) + " is outside 10..20");
    std::vector<Marking> marks;
    store.for_each_marking([&](const Marking& m) { marks.push_back(m); });
    TilesSummary sum;
    store.for_each_road([&](const Road& r) {
        if (r.junction_id || r.geometry.size() < 2) return;
        const LocalProjection proj(r.geometry[r.geometry.size() / 2]);
        Polyline l;
        for (const auto& p : r.geometry) l.push_back(proj.forward(p));
        sum.road_km += length(l) / 1000.0;
    });

    std::map<TileId, std::vector<Piece>> by_tile;
    const double ext = opt.extent;
    for (const auto& m : marks) {
        Polyline t; // tile coordinates
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const auto& p : m.geometry) {
            double x = 0, y = 0;
            tile_coords(p, opt.zoom, x, y);
            t.push_back({x, y});
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
        if (t.size() < 2) continue;
        for (int tx = static_cast<int>(std::floor(x0)); tx <= static_cast<int>(std::floor(x1)); ++tx) {
            for (int ty = static_cast<int>(std::floor(y0)); ty <= static_cast<int>(std::floor(y1)); ++ty) {
                // Clipped exactly at the tile's edge: the pieces of neighbouring tiles meet there.
                for (const auto& part : clip_to_rect(t, {static_cast<double>(tx), static_cast<double>(ty)},
                                                     {tx + 1.0, ty + 1.0})) {
                    Piece piece{&m, {}};
                    for (const auto& p : part) {
                        const auto q = std::make_pair(static_cast<std::int64_t>(std::llround((p.x - tx) * ext)),
                                                      static_cast<std::int64_t>(std::llround((p.y - ty) * ext)));
                        if (piece.pts.empty() || piece.pts.back() != q) piece.pts.push_back(q);
                    }
                    if (piece.pts.size() >= 2) by_tile[{opt.zoom, tx, ty}].push_back(std::move(piece));
                }
            }
        }
    }

    std::map<TileId, std::string> tiles;
    for (const auto& [id, pieces] : by_tile) {
        tiles[id] = gzip(encode(pieces, opt.extent));
        sum.features += static_cast<std::int64_t>(pieces.size());
        sum.bytes += static_cast<std::int64_t>(tiles[id].size());
    }
    sum.tiles = static_cast<std::int64_t>(tiles.size());

    const Box b = store.bounds();
    char bounds[128], center[128];
    std::snprintf(bounds, sizeof bounds, "%.7f,%.7f,%.7f,%.7f", b.min_lon, b.min_lat, b.max_lon, b.max_lat);
    std::snprintf(center, sizeof center, "%.7f,%.7f,%d", (b.min_lon + b.max_lon) / 2, (b.min_lat + b.max_lat) / 2, opt.zoom);
    nlohmann::ordered_json layers;
    layers["vector_layers"] = nlohmann::ordered_json::array(
        {{{"id", "markings"},
          {"description", "lane marking lines"},
          {"minzoom", opt.zoom},
          {"maxzoom", opt.zoom},
          {"fields", {{"marking", "String"}, {"style", "String"}, {"position", "Number"}, {"osm_way_id", "Number"}, {"road_id", "Number"}}}}});
    std::map<std::string, std::string> meta{
        {"name", "lanemap markings"},
        {"format", "pbf"},
        {"type", "overlay"},
        {"version", "1"},
        {"description", "Lane markings generated by lanemap"},
        {"attribution", read_credit(store).attribution},
        {"bounds", bounds},
        {"center", center},
        {"minzoom", std::to_string(opt.zoom)},
        {"maxzoom", std::to_string(opt.zoom)},
        {"json", layers.dump()},
        {"lanemap:extent", std::to_string(opt.extent)}};
    // The lines' accuracy travels with them (the localizer reads it from either format).
    if (const auto acc = read_accuracy(store.all_meta())) write_accuracy(*acc, meta);
    AtomicFile out(opt.output);
    write_mbtiles(out.temp_path(), meta, tiles);
    out.commit();
    return sum;
}

} // namespace lanemap::gen
