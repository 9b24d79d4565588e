#include "lanemap/map/tiles.hpp"
#include "lanemap/map/transverse_lines.hpp"
#include "sqlite_failure.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/geometry.hpp"

#include <protozero/pbf_reader.hpp>
#include <sqlite3.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lanemap {
namespace {

std::string name(TileId id) {
    return std::to_string(id.z) + "/" + std::to_string(id.x) + "/" + std::to_string(id.y);
}

} // namespace

double NearFrame::distance(LonLat a, LonLat b) const {
    // Metres on the plane tangent at the query point: within 50 m the error is below 1e-6 relative.
    const Point2 pa{(a.lon - origin.lon) * kx, (a.lat - origin.lat) * ky};
    const Point2 pb{(b.lon - origin.lon) * kx, (b.lat - origin.lat) * ky};
    return distance_to_segment({0.0, 0.0}, pa, pb);
}

NearFrame::NearFrame(LonLat p) : origin(p) {
    // Meridian and parallel radii of curvature of WGS84 at p.
    const double a = 6378137.0, e2 = 0.00669437999014;
    const double phi = p.lat * std::numbers::pi / 180.0;
    const double w = std::sqrt(1.0 - e2 * std::sin(phi) * std::sin(phi));
    ky = a * (1.0 - e2) / (w * w * w) * std::numbers::pi / 180.0;
    kx = a / w * std::cos(phi) * std::numbers::pi / 180.0;
}

Box NearFrame::box(double radius_m) const {
    return {origin.lon - radius_m / kx, origin.lat - radius_m / ky, origin.lon + radius_m / kx, origin.lat + radius_m / ky};
}



void tile_coords(LonLat p, int z, double& x, double& y) {
    const double n = std::ldexp(1.0, z);
    const double lat = std::clamp(p.lat, -85.05112878, 85.05112878) * std::numbers::pi / 180.0;
    x = (p.lon + 180.0) / 360.0 * n;
    y = (1.0 - std::asinh(std::tan(lat)) / std::numbers::pi) / 2.0 * n;
}

LonLat tile_lonlat(double x, double y, int z) {
    const double n = std::ldexp(1.0, z);
    return {x / n * 360.0 - 180.0, std::atan(std::sinh(std::numbers::pi * (1.0 - 2.0 * y / n))) * 180.0 / std::numbers::pi};
}

TileId tile_of(LonLat p, int z) {
    double x = 0, y = 0;
    tile_coords(p, z, x, y);
    // Clamped to the tiles of the zoom: any coordinate (a damaged map's) gives a defined tile.
    const double last = std::ldexp(1.0, z) - 1;
    const auto clamp_tile = [&](double v) { return static_cast<int>(std::clamp(std::isfinite(v) ? std::floor(v) : 0.0, 0.0, last)); };
    return {z, clamp_tile(x), clamp_tile(y)};
}

std::string inflate_tile(const std::string& data, TileId id) {
    if (data.size() < 2 || !((static_cast<unsigned char>(data[0]) == 0x1f && static_cast<unsigned char>(data[1]) == 0x8b) ||
                             static_cast<unsigned char>(data[0]) == 0x78)) {
        return data; // not compressed
    }
    z_stream zs{};
    if (inflateInit2(&zs, 15 + 32) != Z_OK) throw TileError("tile " + name(id) + ": cannot start inflate");
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    zs.avail_in = static_cast<uInt>(data.size());
    std::string out;
    char buf[16384];
    int rc = Z_OK;
    while (rc == Z_OK) {
        zs.next_out = reinterpret_cast<Bytef*>(buf);
        zs.avail_out = sizeof buf;
        rc = inflate(&zs, Z_NO_FLUSH);
        if (rc != Z_OK && rc != Z_STREAM_END) break;
        out.append(buf, sizeof buf - zs.avail_out);
        if (out.size() > (64u << 20)) break;
    }
    inflateEnd(&zs);
    if (rc != Z_STREAM_END) throw TileError("tile " + name(id) + ": truncated or corrupt compressed data");
    return out;
}

std::vector<TileLine> decode_tile(const std::string& pbf, TileId id) {
    std::vector<TileLine> out;
    try {
        protozero::pbf_reader tile(pbf);
        while (tile.next(3)) { // layers
            protozero::pbf_reader layer = tile.get_message();
            std::string layer_name;
            std::uint32_t extent = 4096;
            std::vector<std::string> keys;
            std::vector<std::string> values; // every value as text
            std::vector<std::pair<std::uint64_t, std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>>>> features;
            while (layer.next()) {
                switch (layer.tag()) {
                case 1: layer_name = layer.get_string(); break;
                case 2: {
                    protozero::pbf_reader f = layer.get_message();
                    std::uint64_t fid = 0;
                    std::vector<std::uint32_t> tags, geom;
                    std::uint32_t type = 0;
                    while (f.next()) {
                        switch (f.tag()) {
                        case 1: fid = f.get_uint64(); break;
                        case 2: for (auto v : f.get_packed_uint32()) tags.push_back(v); break;
                        case 3: type = f.get_enum(); break;
                        case 4: for (auto v : f.get_packed_uint32()) geom.push_back(v); break;
                        default: f.skip();
                        }
                    }
                    if (type == 2) features.push_back({fid, {std::move(tags), std::move(geom)}});
                    break;
                }
                case 3: keys.push_back(layer.get_string()); break;
                case 4: {
                    protozero::pbf_reader v = layer.get_message();
                    std::string text;
                    while (v.next()) {
                        switch (v.tag()) {
                        case 1: text = v.get_string(); break;
                        case 4: text = std::to_string(v.get_int64()); break;
                        case 5: text = std::to_string(v.get_uint64()); break;
                        case 6: text = std::to_string(v.get_sint64()); break;
                        case 3: text = std::to_string(v.get_double()); break;
                        case 2: text = std::to_string(v.get_float()); break;
                        case 7: text = v.get_bool() ? "true" : "false"; break;
                        default: v.skip();
                        }
                    }
                    values.push_back(std::move(text));
                    break;
                }
                case 5: extent = layer.get_uint32(); break;
                default: layer.skip();
                }
            }
            // The lane lines, and the paint across the road (its lines as seen, transverse_lines.hpp).
            const bool across = layer_name == "transverse";
            if (layer_name != "markings" && !across) continue;
            if (extent == 0) throw TileError("tile " + name(id) + ": layer extent 0");
            for (auto& [fid, tg] : features) {
                auto& [tags, geom] = tg;
                TileLine line;
                line.marking_id = static_cast<std::int64_t>(fid);
                line.across = across;
                TransverseMarking crossing;
                bool known = !across;
                for (std::size_t k = 0; k + 1 < tags.size(); k += 2) {
                    if (tags[k] >= keys.size() || tags[k + 1] >= values.size()) throw TileError("tile " + name(id) + ": tag index out of range");
                    const auto& key = keys[tags[k]];
                    const auto& val = values[tags[k + 1]];
                    if (across) {
                        if (key == "marking") {
                            const auto t = transverse_kind_from(val);
                            known = t.has_value();
                            if (t) crossing.kind = *t;
                        } else if (key == "style") crossing.style = transverse_style_from(val).value_or(TransverseStyle::solid);
                        else if (key == "depth_cm") crossing.depth = std::stoll(val) / 100.0;
                        continue;
                    }
                    if (key == "marking") line.kind = marking_kind_from(val).value_or(MarkingKind::border);
                    else if (key == "style") line.style = marking_style_from(val).value_or(MarkingStyle::solid);
                    else if (key == "position") line.position = std::stoi(val);
                    else if (key == "colour") line.colour = paint_colour_from(val).value_or(PaintColour::white);
                    else if (key == "width_cm") line.width = std::stoll(val) / 100.0;
                    else if (key == "osm_way_id") line.osm_way_id = std::stoll(val);
                }
                if (!known) continue;
                // Geometry: MoveTo/LineTo commands with zigzag deltas in tile units.
                std::int64_t cx = 0, cy = 0;
                std::size_t i = 0;
                auto zz = [](std::uint32_t v) { return static_cast<std::int64_t>(static_cast<std::int32_t>((v >> 1) ^ (0u - (v & 1u)))); };
                std::vector<LonLat> part;
                auto add = [&](std::vector<LonLat> g) {
                    TileLine piece = line;
                    piece.box = {g[0].lon, g[0].lat, g[0].lon, g[0].lat};
                    for (const auto& q : g) {
                        piece.box.min_lon = std::min(piece.box.min_lon, q.lon), piece.box.max_lon = std::max(piece.box.max_lon, q.lon);
                        piece.box.min_lat = std::min(piece.box.min_lat, q.lat), piece.box.max_lat = std::max(piece.box.max_lat, q.lat);
                    }
                    piece.geometry = std::move(g);
                    out.push_back(std::move(piece));
                };
                auto flush = [&] {
                    if (part.size() >= 2 && across) {
                        crossing.geometry = part;
                        for (auto& g : seen_lines(crossing)) add(std::move(g));
                    } else if (part.size() >= 2) {
                        add(std::move(part));
                    }
                    part.clear();
                };
                while (i < geom.size()) {
                    const std::uint32_t cmd = geom[i] & 7, count = geom[i] >> 3;
                    ++i;
                    if (cmd != 1 && cmd != 2) throw TileError("tile " + name(id) + ": unexpected geometry command");
                    if (cmd == 1) flush();
                    for (std::uint32_t c = 0; c < count; ++c) {
                        if (i + 2 > geom.size()) throw TileError("tile " + name(id) + ": truncated geometry");
                        cx += zz(geom[i]);
                        cy += zz(geom[i + 1]);
                        i += 2;
                        part.push_back(tile_lonlat(id.x + static_cast<double>(cx) / extent, id.y + static_cast<double>(cy) / extent, id.z));
                    }
                }
                flush();
            }
        }
    } catch (const protozero::exception& e) {
        throw TileError("tile " + name(id) + ": malformed vector tile (" + e.what() + ")");
    } catch (const std::invalid_argument&) {
        throw TileError("tile " + name(id) + ": malformed attribute value");
    } catch (const std::out_of_range&) {
        throw TileError("tile " + name(id) + ": attribute value out of range");
    }
    return out;
}

MbtilesWriter::MbtilesWriter(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
        std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
        sqlite3_close(db_);
        db_ = nullptr;
        throw Error("cannot create '" + path + "': " + msg);
    }
    exec("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; BEGIN;"
         "CREATE TABLE metadata (name TEXT, value TEXT);"
         "CREATE TABLE tiles (zoom_level INTEGER, tile_column INTEGER, tile_row INTEGER, tile_data BLOB);"
         "CREATE UNIQUE INDEX tile_index ON tiles (zoom_level, tile_column, tile_row);"
         "CREATE UNIQUE INDEX name ON metadata (name);");
    if (sqlite3_prepare_v2(db_, "INSERT INTO tiles (zoom_level, tile_column, tile_row, tile_data) VALUES (?, ?, ?, ?)", -1, &insert_, nullptr) != SQLITE_OK)
        fail("MBTiles: cannot prepare the tile insert");
}

MbtilesWriter::~MbtilesWriter() {
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
}

void MbtilesWriter::exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
        sqlite3_free(err);
        fail("MBTiles");
    }
}

void MbtilesWriter::fail(const std::string& what) {
    const std::string msg = detail::sqlite_failure(db_, what);
    sqlite3_finalize(insert_);
    insert_ = nullptr;
    sqlite3_close(db_);
    db_ = nullptr;
    throw DatabaseError(msg);
}

void MbtilesWriter::add(const TileId& id, const std::string& data) {
    if (!db_) throw Error("MBTiles: a tile after the file was finished or failed");
    sqlite3_bind_int(insert_, 1, id.z);
    sqlite3_bind_int(insert_, 2, id.x);
    sqlite3_bind_int(insert_, 3, (1 << id.z) - 1 - id.y);
    sqlite3_bind_blob(insert_, 4, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(insert_) != SQLITE_DONE) fail("MBTiles: cannot insert tile " + name(id));
    sqlite3_reset(insert_);
}

void MbtilesWriter::finish(const std::map<std::string, std::string>& metadata) {
    if (!db_) throw Error("MBTiles: finished twice, or after a failure");
    sqlite3_stmt* m = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO metadata (name, value) VALUES (?, ?)", -1, &m, nullptr);
    for (const auto& [k, v] : metadata) {
        sqlite3_bind_text(m, 1, k.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(m, 2, v.c_str(), -1, SQLITE_TRANSIENT);
        if (sqlite3_step(m) != SQLITE_DONE) {
            sqlite3_finalize(m);
            fail("MBTiles: cannot write metadata '" + k + "'");
        }
        sqlite3_reset(m);
    }
    sqlite3_finalize(m);
    exec("COMMIT");
    sqlite3_finalize(insert_);
    insert_ = nullptr;
    if (sqlite3_close(db_) != SQLITE_OK) fail("MBTiles: cannot close");
    db_ = nullptr;
}

void write_mbtiles(const std::string& path, const std::map<std::string, std::string>& metadata,
                   const std::map<TileId, std::string>& tiles) {
    MbtilesWriter w(path);
    for (const auto& [id, data] : tiles) w.add(id, data);
    w.finish(metadata);
}

TileReader::TileReader(const std::string& path, std::size_t cache_tiles) : cache_tiles_(std::max<std::size_t>(cache_tiles, 1)) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
        std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
        sqlite3_close(db_);
        db_ = nullptr;
        throw InputError("cannot open tiles '" + path + "': " + msg);
    }
    const auto m = metadata();
    auto f = m.find("format");
    if (f == m.end() || f->second != "pbf") {
        sqlite3_close(db_);
        db_ = nullptr;
        throw InputError("'" + path + "' is not an MBTiles file of vector tiles (no format=pbf)");
    }
    auto z = m.find("maxzoom");
    zoom_ = z == m.end() ? 0 : std::atoi(z->second.c_str());
    if (zoom_ < 0 || zoom_ > 22 || (z != m.end() && z->second.find_first_not_of("0123456789") != std::string::npos)) {
        sqlite3_close(db_);
        db_ = nullptr;
        throw InputError("'" + path + "': maxzoom '" + printable(z->second) + "' is not a zoom level from 0 to 22");
    }
}

TileReader::~TileReader() {
    if (db_) sqlite3_close(db_);
}

bool is_mbtiles(const std::string& path) {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
        sqlite3_close(db);
        return false;
    }
    sqlite3_stmt* st = nullptr;
    bool found = false;
    if (sqlite3_prepare_v2(db, "SELECT 1 FROM sqlite_master WHERE name = 'tiles'", -1, &st, nullptr) == SQLITE_OK)
        found = sqlite3_step(st) == SQLITE_ROW;
    sqlite3_finalize(st);
    sqlite3_close(db);
    return found;
}

std::map<std::string, std::string> TileReader::metadata() const {
    std::map<std::string, std::string> out;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, "SELECT name, value FROM metadata", -1, &s, nullptr) != SQLITE_OK) return out;
    while (sqlite3_step(s) == SQLITE_ROW) {
        const auto* k = sqlite3_column_text(s, 0);
        const auto* v = sqlite3_column_text(s, 1);
        if (k && v) out[reinterpret_cast<const char*>(k)] = reinterpret_cast<const char*>(v);
    }
    sqlite3_finalize(s);
    return out;
}

std::vector<TileId> TileReader::tiles() const {
    std::vector<TileId> out;
    sqlite3_stmt* s = nullptr;
    // The zoom the reader reads (maxzoom): the pyramid below it is for web maps.
    if (sqlite3_prepare_v2(db_, "SELECT zoom_level, tile_column, tile_row FROM tiles WHERE zoom_level = ?", -1, &s, nullptr) != SQLITE_OK) return out;
    sqlite3_bind_int(s, 1, zoom_);
    while (sqlite3_step(s) == SQLITE_ROW) {
        const int z = sqlite3_column_int(s, 0);
        const int x = sqlite3_column_int(s, 1);
        const int tms = sqlite3_column_int(s, 2);
        out.push_back({z, x, (1 << z) - 1 - tms}); // MBTiles rows count from the south (TMS)
    }
    sqlite3_finalize(s);
    return out;
}

const std::vector<TileLine>& TileReader::tile(TileId id) {
    if (auto it = index_.find(id); it != index_.end()) {
        lru_.splice(lru_.begin(), lru_, it->second);
        return it->second->second;
    }
    sqlite3_stmt* s = nullptr;
    std::string blob;
    if (sqlite3_prepare_v2(db_, "SELECT tile_data FROM tiles WHERE zoom_level = ? AND tile_column = ? AND tile_row = ?", -1,
                           &s, nullptr) == SQLITE_OK) {
        sqlite3_bind_int(s, 1, id.z);
        sqlite3_bind_int(s, 2, id.x);
        sqlite3_bind_int(s, 3, (1 << id.z) - 1 - id.y);
        if (sqlite3_step(s) == SQLITE_ROW) {
            const auto* d = static_cast<const char*>(sqlite3_column_blob(s, 0));
            blob.assign(d ? d : "", static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
        }
    }
    sqlite3_finalize(s);
    std::vector<TileLine> lines = blob.empty() ? std::vector<TileLine>{} : decode_tile(inflate_tile(blob, id), id);
    lru_.emplace_front(id, std::move(lines));
    index_[id] = lru_.begin();
    while (lru_.size() > cache_tiles_) {
        index_.erase(lru_.back().first);
        lru_.pop_back();
    }
    return lru_.front().second;
}

std::vector<MapSegment> TileReader::segments_near(LonLat p, double radius_m, bool across) {
    std::vector<MapSegment> out;
    const NearFrame frame(p);
    const Box q = frame.box(radius_m);
    const TileId a = tile_of({q.min_lon, q.max_lat}, zoom_), b = tile_of({q.max_lon, q.min_lat}, zoom_);
    for (int x = a.x; x <= b.x; ++x) {
        for (int y = a.y; y <= b.y; ++y) {
            for (const auto& line : tile({zoom_, x, y})) {
                if (line.across && !across) continue;
                if (line.box.max_lon < q.min_lon || line.box.min_lon > q.max_lon || line.box.max_lat < q.min_lat ||
                    line.box.min_lat > q.max_lat) {
                    continue;
                }
                for (std::size_t i = 0; i + 1 < line.geometry.size(); ++i) {
                    if (frame.distance(line.geometry[i], line.geometry[i + 1]) <= radius_m) {
                        out.push_back({line.geometry[i], line.geometry[i + 1], line.marking_id, line.kind, line.style, line.across});
                    }
                }
            }
        }
    }
    return out;
}

} // namespace lanemap
