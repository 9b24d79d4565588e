#include "lanemap/map/geopackage.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/gdal_api.hpp"
#include "lanemap/map/layout_json.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

namespace lanemap {
namespace {

/// GDAL's last message, for an error line.
std::string gdal_error() {
    const char* m = gdal::CPLGetLastErrorMsg();
    return m && *m ? m : "unknown GDAL error";
}

struct Field {
    const char* name;
    OGRFieldType type;
};

/// A GeoPackage being written: one data source, layers created in order, features with their FIDs.
class Writer {
public:
    explicit Writer(const std::string& path) : path_(path) {
        gdal::GDALAllRegister();
        GDALDriverH drv = gdal::GDALGetDriverByName("GPKG");
        if (!drv) throw Error("GDAL has no GeoPackage driver");
        ds_ = gdal::GDALCreate(drv, path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
        if (!ds_) throw Error("cannot create GeoPackage '" + path + "': " + gdal_error());
        srs_ = gdal::OSRNewSpatialReference(nullptr);
        gdal::OSRImportFromEPSG(srs_, 4326);
        gdal::OSRSetAxisMappingStrategy(srs_, OAMS_TRADITIONAL_GIS_ORDER);
        gdal::GDALDatasetStartTransaction(ds_, TRUE);
    }
    ~Writer() {
        if (srs_) gdal::OSRDestroySpatialReference(srs_);
        if (ds_) gdal::GDALClose(ds_);
    }
    OGRLayerH layer(const char* name, OGRwkbGeometryType type, const std::vector<Field>& fields) {
        char** opts = nullptr;
        opts = gdal::CSLSetNameValue(opts, "FID", "id");
        if (type != wkbNone) opts = gdal::CSLSetNameValue(opts, "GEOMETRY_NAME", "geom");
        OGRLayerH l = gdal::GDALDatasetCreateLayer(ds_, name, type == wkbNone ? nullptr : srs_, type, opts);
        gdal::CSLDestroy(opts);
        if (!l) throw Error("cannot create layer " + std::string(name) + " in '" + path_ + "': " + gdal_error());
        for (const auto& f : fields) {
            OGRFieldDefnH d = gdal::OGR_Fld_Create(f.name, f.type);
            gdal::OGR_L_CreateField(l, d, TRUE);
            gdal::OGR_Fld_Destroy(d);
        }
        return l;
    }
    void finish() {
        if (gdal::GDALDatasetCommitTransaction(ds_) != OGRERR_NONE) throw Error("cannot write GeoPackage '" + path_ + "': " + gdal_error());
        gdal::GDALClose(ds_);
        ds_ = nullptr;
    }

private:
    std::string path_;
    GDALDatasetH ds_ = nullptr;
    OGRSpatialReferenceH srs_ = nullptr;
};

/// One feature to be written: fields by name, a FID, an optional geometry.
class Out {
public:
    explicit Out(OGRLayerH l) : l_(l), f_(gdal::OGR_F_Create(gdal::OGR_L_GetLayerDefn(l))) {}
    ~Out() { gdal::OGR_F_Destroy(f_); }
    Out& fid(std::int64_t id) { return gdal::OGR_F_SetFID(f_, id), *this; }
    Out& set(const char* k, const std::string& v) { return gdal::OGR_F_SetFieldString(f_, idx(k), v.c_str()), *this; }
    Out& set(const char* k, std::int64_t v) { return gdal::OGR_F_SetFieldInteger64(f_, idx(k), v), *this; }
    Out& set(const char* k, double v) { return gdal::OGR_F_SetFieldDouble(f_, idx(k), v), *this; }
    Out& line(const std::vector<LonLat>& g, bool ring) {
        OGRGeometryH geom = gdal::OGR_G_CreateGeometry(ring ? wkbPolygon : wkbLineString);
        OGRGeometryH target = geom;
        if (ring) target = gdal::OGR_G_CreateGeometry(wkbLinearRing);
        for (const auto& p : g) gdal::OGR_G_AddPoint_2D(target, p.lon, p.lat);
        if (ring) gdal::OGR_G_AddGeometryDirectly(geom, target);
        gdal::OGR_F_SetGeometryDirectly(f_, geom);
        return *this;
    }
    Out& point(LonLat p) {
        OGRGeometryH geom = gdal::OGR_G_CreateGeometry(wkbPoint);
        gdal::OGR_G_SetPoint_2D(geom, 0, p.lon, p.lat);
        gdal::OGR_F_SetGeometryDirectly(f_, geom);
        return *this;
    }
    void write(const std::string& what) {
        if (gdal::OGR_L_CreateFeature(l_, f_) != OGRERR_NONE) throw Error("cannot write " + what + ": " + gdal_error());
    }

private:
    int idx(const char* k) const { return gdal::OGR_F_GetFieldIndex(f_, k); }
    OGRLayerH l_;
    OGRFeatureH f_;
};

/// A GeoPackage being read.
class Reader {
public:
    explicit Reader(const std::string& path) : path_(path) {
        gdal::GDALAllRegister();
        const char* drivers[] = {"GPKG", nullptr};
        ds_ = gdal::GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, nullptr, nullptr);
        // GDAL cannot read it as a GeoPackage, so it holds no lanemap map either.
        if (!ds_) throw InputError("'" + path + "' is not a lanemap map (a GeoPackage without lanemap's meta)");
    }
    ~Reader() {
        if (ds_) gdal::GDALClose(ds_);
    }
    OGRLayerH layer(const char* name) const { return gdal::GDALDatasetGetLayerByName(ds_, name); }
    /// Each feature of layer `name`; throws when the layer is missing.
    template <class Fn>
    void each(const char* name, Fn fn) const {
        OGRLayerH l = layer(name);
        if (!l) throw InputError("GeoPackage '" + path_ + "' has no layer " + name + " (not a lanemap map?)");
        gdal::OGR_L_ResetReading(l);
        while (OGRFeatureH f = gdal::OGR_L_GetNextFeature(l)) {
            struct Keep {
                OGRFeatureH f;
                ~Keep() { gdal::OGR_F_Destroy(f); }
            } keep{f};
            fn(f);
        }
    }
    const std::string& path() const { return path_; }

private:
    std::string path_;
    GDALDatasetH ds_ = nullptr;
};

std::string text(OGRFeatureH f, const char* k) {
    const int i = gdal::OGR_F_GetFieldIndex(f, k);
    return i >= 0 && gdal::OGR_F_IsFieldSetAndNotNull(f, i) ? gdal::OGR_F_GetFieldAsString(f, i) : "";
}
std::int64_t integer(OGRFeatureH f, const char* k) {
    const int i = gdal::OGR_F_GetFieldIndex(f, k);
    return i >= 0 && gdal::OGR_F_IsFieldSetAndNotNull(f, i) ? gdal::OGR_F_GetFieldAsInteger64(f, i) : 0;
}
double real(OGRFeatureH f, const char* k) {
    const int i = gdal::OGR_F_GetFieldIndex(f, k);
    return i >= 0 && gdal::OGR_F_IsFieldSetAndNotNull(f, i) ? gdal::OGR_F_GetFieldAsDouble(f, i) : 0.0;
}
/// The points of a feature's line, or of its polygon's outer ring.
std::vector<LonLat> points(OGRFeatureH f) {
    std::vector<LonLat> out;
    OGRGeometryH g = gdal::OGR_F_GetGeometryRef(f);
    if (!g) return out;
    if (gdal::flatten(gdal::OGR_G_GetGeometryType(g)) == wkbPolygon) g = gdal::OGR_G_GetGeometryRef(g, 0);
    if (!g) return out;
    for (int i = 0; i < gdal::OGR_G_GetPointCount(g); ++i) out.push_back({gdal::OGR_G_GetX(g, i), gdal::OGR_G_GetY(g, i)});
    return out;
}

} // namespace

bool is_geopackage(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    char head[72] = {};
    if (!f.read(head, sizeof head)) return false;
    if (std::memcmp(head, "SQLite format 3", 16) != 0) return false;
    return std::memcmp(head + 68, "GPKG", 4) == 0; // the application id, big-endian at offset 68
}

void write_geopackage(const Store& store, const std::string& path) {
    // GDAL's warnings (a temporary's name without .gpkg, say) are not lanemap's messages.
    gdal::CPLSetErrorHandler(gdal::api().CPLQuietErrorHandler);
    Writer w(path);
    OGRLayerH roads = w.layer("roads", wkbLineString,
                              {{"osm_way_id", OFTInteger64}, {"highway", OFTString}, {"name", OFTString}, {"layout", OFTString},
                               {"tags", OFTString}, {"from_node", OFTInteger64}, {"to_node", OFTInteger64}, {"junction_id", OFTInteger64}});
    store.for_each_road([&](const Road& r) {
        Out(roads)
            .fid(r.id)
            .set("osm_way_id", r.osm_way_id)
            .set("highway", r.highway)
            .set("name", r.name)
            .set("layout", layout_to_json(r.layout))
            .set("tags", r.tags_json)
            .set("from_node", r.from_node)
            .set("to_node", r.to_node)
            .set("junction_id", r.junction_id)
            .line(r.geometry, false)
            .write("road " + std::to_string(r.id));
    });
    OGRLayerH markings = w.layer("markings", wkbLineString,
                                 {{"road_id", OFTInteger64}, {"osm_way_id", OFTInteger64}, {"marking", OFTString}, {"style", OFTString},
                                  {"position", OFTInteger64}, {"offset_m", OFTReal}, {"colour", OFTString}, {"width_m", OFTReal}});
    store.for_each_marking([&](const Marking& m) {
        Out(markings)
            .fid(m.id)
            .set("road_id", m.road_id)
            .set("osm_way_id", m.osm_way_id)
            .set("marking", std::string(to_string(m.kind)))
            .set("style", std::string(to_string(m.style)))
            .set("position", static_cast<std::int64_t>(m.position))
            .set("offset_m", m.offset)
            .set("colour", std::string(to_string(m.colour)))
            .set("width_m", m.width)
            .line(m.geometry, false)
            .write("marking " + std::to_string(m.id));
    });
    OGRLayerH junctions = w.layer("junctions", wkbPolygon,
                                  {{"osm_node_ids", OFTString}, {"degree", OFTInteger64}, {"kind", OFTString}, {"complexity", OFTReal},
                                   {"review_status", OFTString}, {"review_reason", OFTString}});
    store.for_each_junction([&](const Junction& j) {
        Out(junctions)
            .fid(j.id)
            .set("osm_node_ids", nlohmann::json(j.osm_node_ids).dump())
            .set("degree", static_cast<std::int64_t>(j.degree))
            .set("kind", std::string(to_string(j.kind)))
            .set("complexity", j.complexity)
            .set("review_status", std::string(to_string(j.review_status)))
            .set("review_reason", j.review_reason)
            .line(j.polygon, true)
            .write("junction " + std::to_string(j.id));
    });
    OGRLayerH transverse = w.layer("transverse_markings", wkbLineString,
                                   {{"road_id", OFTInteger64}, {"osm_node_id", OFTInteger64}, {"kind", OFTString}, {"style", OFTString},
                                    {"direction", OFTString}, {"depth_m", OFTReal}, {"source", OFTString}});
    store.for_each_transverse([&](const TransverseMarking& t) {
        Out(transverse)
            .fid(t.id)
            .set("road_id", t.road_id)
            .set("osm_node_id", t.osm_node_id)
            .set("kind", std::string(to_string(t.kind)))
            .set("style", std::string(to_string(t.style)))
            .set("direction", std::string(to_string(t.direction)))
            .set("depth_m", t.depth)
            .set("source", t.source)
            .line(t.geometry, false)
            .write("transverse marking " + std::to_string(t.id));
    });
    OGRLayerH symbols = w.layer("surface_symbols", wkbPoint,
                                {{"road_id", OFTInteger64}, {"osm_way_id", OFTInteger64}, {"lane", OFTInteger64}, {"kind", OFTString},
                                 {"value", OFTString}, {"direction", OFTString}, {"bearing_deg", OFTReal}, {"length_m", OFTReal}});
    store.for_each_symbol([&](const SurfaceSymbol& y) {
        Out(symbols)
            .fid(y.id)
            .set("road_id", y.road_id)
            .set("osm_way_id", y.osm_way_id)
            .set("lane", static_cast<std::int64_t>(y.lane))
            .set("kind", std::string(to_string(y.kind)))
            .set("value", y.value)
            .set("direction", std::string(to_string(y.direction)))
            .set("bearing_deg", y.bearing)
            .set("length_m", y.length)
            .point(y.at)
            .write("surface symbol " + std::to_string(y.id));
    });
    OGRLayerH meta = w.layer("meta", wkbNone, {{"key", OFTString}, {"value", OFTString}});
    for (const auto& [k, v] : store.all_meta()) Out(meta).set("key", k).set("value", v).write("meta " + k);
    OGRLayerH edits = w.layer("edits", wkbNone,
                              {{"time", OFTString}, {"object", OFTString}, {"object_id", OFTInteger64}, {"action", OFTString},
                               {"osm_way_id", OFTInteger64}, {"position", OFTInteger64}, {"before_json", OFTString}, {"after_json", OFTString}});
    store.for_each_edit([&](const Edit& e) {
        Out(edits)
            .fid(e.id)
            .set("time", e.time)
            .set("object", e.object)
            .set("object_id", e.object_id)
            .set("action", e.action)
            .set("osm_way_id", e.osm_way_id)
            .set("position", static_cast<std::int64_t>(e.position))
            .set("before_json", e.before_json)
            .set("after_json", e.after_json)
            .write("edit " + std::to_string(e.id));
    });
    OGRLayerH succ = w.layer("marking_successors", wkbNone, {{"marking_id", OFTInteger64}, {"successor_id", OFTInteger64}});
    for (const auto& [a, b] : store.successors()) Out(succ).set("marking_id", a).set("successor_id", b).write("marking successor");
    w.finish();
}

void read_geopackage(const std::string& gpkg, const std::string& sqlite_path) {
    gdal::CPLSetErrorHandler(gdal::api().CPLQuietErrorHandler);
    const Reader r(gpkg);
    std::map<std::string, std::string> meta;
    if (r.layer("meta"))
        r.each("meta", [&](OGRFeatureH f) { meta[text(f, "key")] = text(f, "value"); });
    if (!meta.count("schema_version") || !r.layer("markings") || !r.layer("roads"))
        throw InputError("'" + gpkg + "' is not a lanemap map (a GeoPackage without lanemap's meta)");
    Store store = Store::create(sqlite_path);
    Transaction tx(store);
    store.suspend_spatial_indexes();
    // Rows take new ids in the order read; references follow them (for a map lanemap wrote, whose
    // ids run from 1 without gaps, they are the same).
    std::map<std::int64_t, std::int64_t> junction_of, road_of, marking_of;
    if (r.layer("junctions")) {
        r.each("junctions", [&](OGRFeatureH f) {
            Junction j;
            const auto ids = nlohmann::json::parse(text(f, "osm_node_ids"), nullptr, false);
            if (ids.is_array())
                for (const auto& n : ids)
                    if (n.is_number_integer()) j.osm_node_ids.push_back(n.get<std::int64_t>());
            j.degree = static_cast<int>(integer(f, "degree"));
            j.kind = junction_kind_from(text(f, "kind")).value_or(JunctionKind::other);
            j.complexity = real(f, "complexity");
            j.review_status = review_status_from(text(f, "review_status")).value_or(ReviewStatus::unreviewed);
            j.review_reason = text(f, "review_reason");
            j.polygon = points(f);
            junction_of[gdal::OGR_F_GetFID(f)] = store.insert_junction(j);
        });
    }
    r.each("roads", [&](OGRFeatureH f) {
        Road road;
        road.osm_way_id = integer(f, "osm_way_id");
        road.highway = text(f, "highway");
        road.name = text(f, "name");
        road.tags_json = text(f, "tags");
        try {
            road.layout = layout_from_json(text(f, "layout"));
        } catch (const std::exception& e) {
            throw InputError("'" + gpkg + "': road " + std::to_string(gdal::OGR_F_GetFID(f)) + " has no lane layout lanemap reads: " + e.what());
        }
        road.from_node = integer(f, "from_node"), road.to_node = integer(f, "to_node");
        if (const auto j = integer(f, "junction_id"); j && junction_of.count(j)) road.junction_id = junction_of[j];
        road.geometry = points(f);
        road_of[gdal::OGR_F_GetFID(f)] = store.insert_road(road);
    });
    r.each("markings", [&](OGRFeatureH f) {
        Marking m;
        const auto road = road_of.find(integer(f, "road_id"));
        if (road == road_of.end()) throw InputError("'" + gpkg + "': marking " + std::to_string(gdal::OGR_F_GetFID(f)) + " names no road of the map");
        m.road_id = road->second;
        m.osm_way_id = integer(f, "osm_way_id");
        const auto kind = marking_kind_from(text(f, "marking"));
        const auto style = marking_style_from(text(f, "style"));
        if (!kind || !style) throw InputError("'" + gpkg + "': marking " + std::to_string(gdal::OGR_F_GetFID(f)) + " has an unknown marking or style");
        m.kind = *kind, m.style = *style;
        m.position = static_cast<int>(integer(f, "position"));
        m.offset = real(f, "offset_m");
        // A GeoPackage written before lanes had paint colours and widths: white lines of the default width.
        const std::string colour = text(f, "colour");
        const auto c = colour.empty() ? std::optional(PaintColour::white) : paint_colour_from(colour);
        m.width = gdal::OGR_F_GetFieldIndex(f, "width_m") >= 0 ? real(f, "width_m") : kDefaultLineWidth;
        if (!c || !(m.width > 0.0 && m.width <= 1.0))
            throw InputError("'" + gpkg + "': marking " + std::to_string(gdal::OGR_F_GetFID(f)) + " has an unknown colour or a width outside (0, 1] m");
        m.colour = *c;
        m.geometry = points(f);
        marking_of[gdal::OGR_F_GetFID(f)] = store.insert_marking(m);
    });
    if (r.layer("transverse_markings")) {
        r.each("transverse_markings", [&](OGRFeatureH f) {
            TransverseMarking t;
            const auto road = road_of.find(integer(f, "road_id"));
            const auto kind = transverse_kind_from(text(f, "kind"));
            const auto style = transverse_style_from(text(f, "style"));
            const auto dir = direction_from(text(f, "direction"));
            const std::string what = "'" + gpkg + "': transverse marking " + std::to_string(gdal::OGR_F_GetFID(f));
            if (road == road_of.end()) throw InputError(what + " names no road of the map");
            if (!kind || !style || !dir || !(real(f, "depth_m") > 0)) throw InputError(what + " has an unknown kind, style, direction or depth");
            t.road_id = road->second;
            t.osm_node_id = integer(f, "osm_node_id");
            t.kind = *kind, t.style = *style, t.direction = *dir;
            t.depth = real(f, "depth_m");
            t.source = text(f, "source");
            t.geometry = points(f);
            store.insert_transverse(t);
        });
    }
    if (r.layer("surface_symbols")) {
        r.each("surface_symbols", [&](OGRFeatureH f) {
            SurfaceSymbol y;
            const auto road = road_of.find(integer(f, "road_id"));
            const auto kind = symbol_kind_from(text(f, "kind"));
            const auto dir = direction_from(text(f, "direction"));
            const auto at = points(f);
            const double bearing = real(f, "bearing_deg"), len = real(f, "length_m");
            const std::string what = "'" + gpkg + "': surface symbol " + std::to_string(gdal::OGR_F_GetFID(f));
            if (road == road_of.end()) throw InputError(what + " names no road of the map");
            if (!kind || !dir || *dir == Direction::both || !(bearing >= 0 && bearing < 360) || !(len > 0) || at.size() != 1 || integer(f, "lane") < 0)
                throw InputError(what + " has an unknown kind or direction, or a bad lane, bearing, length or point");
            y.road_id = road->second;
            y.osm_way_id = integer(f, "osm_way_id");
            y.lane = static_cast<int>(integer(f, "lane"));
            y.kind = *kind, y.direction = *dir;
            y.value = text(f, "value");
            y.bearing = bearing, y.length = len;
            y.at = at.front();
            store.insert_symbol(y);
        });
    }
    if (r.layer("edits")) {
        r.each("edits", [&](OGRFeatureH f) {
            Edit e;
            e.time = text(f, "time"), e.object = text(f, "object"), e.action = text(f, "action");
            e.object_id = integer(f, "object_id");
            if (e.object == "marking" && marking_of.count(e.object_id)) e.object_id = marking_of[e.object_id];
            if (e.object == "junction" && junction_of.count(e.object_id)) e.object_id = junction_of[e.object_id];
            e.osm_way_id = integer(f, "osm_way_id");
            e.position = static_cast<int>(integer(f, "position"));
            e.before_json = text(f, "before_json"), e.after_json = text(f, "after_json");
            store.insert_edit(e);
        });
    }
    for (const auto& [k, v] : meta)
        if (k != "schema_version") store.set_meta(k, v);
    store.restore_spatial_indexes();
    store.rebuild_successors();
    tx.commit();
}

} // namespace lanemap
