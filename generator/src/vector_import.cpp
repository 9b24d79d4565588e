#include "lanemap/generator/vector_import.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/gdal_api.hpp"

#include "xml_text.hpp"


#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

namespace lanemap::gen {

FieldMapping parse_field_mapping(const std::string& spec) {
    FieldMapping m;
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--field '" + spec + "' is not FIELD=TAG or FIELD=TAG:V1=W1,V2=W2");
    m.field = spec.substr(0, eq);
    std::string rest = spec.substr(eq + 1);
    const auto colon = rest.find(':');
    m.tag = rest.substr(0, colon);
    if (m.tag.empty()) throw InputError("--field '" + spec + "' names no tag");
    if (colon != std::string::npos) {
        std::stringstream ss(rest.substr(colon + 1));
        std::string pair;
        while (std::getline(ss, pair, ',')) {
            const auto e = pair.find('=');
            if (e == std::string::npos) throw InputError("--field '" + spec + "': '" + pair + "' is not VALUE=TAGVALUE");
            m.values[pair.substr(0, e)] = pair.substr(e + 1);
        }
    }
    return m;
}

bool is_osm_file(const std::string& p) {
    for (const char* e : {".osm", ".pbf", ".osm.bz2", ".osm.gz", ".opl", ".o5m", ".osc", ".osh"})
        if (ends_with(p, e)) return true;
    return false;
}

long vector_to_osm(const std::string& source, const std::vector<FieldMapping>& fields, const std::map<std::string, std::string>& tags,
                   const std::string& osm_path) {
    gdal::GDALAllRegister();
    gdal::CPLSetErrorHandler(gdal::api().CPLQuietErrorHandler); // its last message goes into ours (one stderr line)
    std::unique_ptr<void, void (*)(void*)> ds(gdal::GDALOpenEx(source.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr),
                                              [](void* p) { if (p) gdal::GDALClose(p); });
    if (!ds) throw InputError("cannot open '" + source + "' as an OSM file or a GDAL vector source: " + gdal::CPLGetLastErrorMsg());
    OGRSpatialReferenceH wgs84 = gdal::OSRNewSpatialReference(nullptr);
    gdal::OSRImportFromEPSG(wgs84, 4326);
    gdal::OSRSetAxisMappingStrategy(wgs84, OAMS_TRADITIONAL_GIS_ORDER);
    std::map<std::pair<long long, long long>, long> node_ids;
    std::vector<std::pair<double, double>> nodes;
    std::ostringstream ways;
    long way_id = 0;
    for (int li = 0; li < gdal::GDALDatasetGetLayerCount(ds.get()); ++li) {
        OGRLayerH layer = gdal::GDALDatasetGetLayer(ds.get(), li);
        OGRSpatialReferenceH srs = gdal::OGR_L_GetSpatialRef(layer);
        OGRCoordinateTransformationH ct = nullptr;
        if (srs && !gdal::OSRIsSame(srs, wgs84)) {
            OGRSpatialReferenceH src = gdal::OSRClone(srs);
            gdal::OSRSetAxisMappingStrategy(src, OAMS_TRADITIONAL_GIS_ORDER);
            ct = gdal::OCTNewCoordinateTransformation(src, wgs84);
            gdal::OSRDestroySpatialReference(src);
        }
        gdal::OGR_L_ResetReading(layer);
        while (OGRFeatureH f = gdal::OGR_L_GetNextFeature(layer)) {
            OGRGeometryH g = gdal::OGR_F_GetGeometryRef(f);
            std::vector<OGRGeometryH> lines;
            if (g) {
                const auto type = gdal::flatten(gdal::OGR_G_GetGeometryType(g));
                if (type == wkbLineString) lines.push_back(g);
                else if (type == wkbMultiLineString)
                    for (int k = 0; k < gdal::OGR_G_GetGeometryCount(g); ++k) lines.push_back(gdal::OGR_G_GetGeometryRef(g, k));
            }
            std::map<std::string, std::string> t = tags;
            for (const auto& m : fields) {
                const int idx = gdal::OGR_F_GetFieldIndex(f, m.field.c_str());
                if (idx < 0 || !gdal::OGR_F_IsFieldSetAndNotNull(f, idx)) continue;
                const std::string v = gdal::OGR_F_GetFieldAsString(f, idx);
                if (m.values.empty()) t[m.tag] = v;
                else if (const auto it = m.values.find(v); it != m.values.end()) t[m.tag] = it->second;
            }
            for (OGRGeometryH l : lines) {
                OGRGeometryH c = gdal::OGR_G_Clone(l);
                if (ct) gdal::OGR_G_Transform(c, ct);
                const int n = gdal::OGR_G_GetPointCount(c);
                if (n >= 2) {
                    ways << "  <way id='" << ++way_id << "' version='1'>\n";
                    for (int k = 0; k < n; ++k) {
                        const double lon = gdal::OGR_G_GetX(c, k), lat = gdal::OGR_G_GetY(c, k);
                        const auto key = std::pair{std::llround(lon * 1e7), std::llround(lat * 1e7)};
                        auto it = node_ids.find(key);
                        if (it == node_ids.end()) {
                            it = node_ids.emplace(key, static_cast<long>(nodes.size()) + 1).first;
                            nodes.push_back({lon, lat});
                        }
                        ways << "    <nd ref='" << it->second << "'/>\n";
                    }
                    for (const auto& [k, v] : t) ways << "    <tag k='" << xml_escape(k) << "' v='" << xml_escape(v) << "'/>\n";
                    ways << "  </way>\n";
                }
                gdal::OGR_G_DestroyGeometry(c);
            }
            gdal::OGR_F_Destroy(f);
        }
        if (ct) gdal::OCTDestroyCoordinateTransformation(ct);
    }
    gdal::OSRDestroySpatialReference(wgs84);
    if (way_id == 0) throw InputError("'" + source + "' has no line features");
    std::ofstream os(osm_path);
    os << "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='lanemap (GDAL vector import)'>\n";
    char buf[128];
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        std::snprintf(buf, sizeof buf, "  <node id='%zu' version='1' lat='%.9f' lon='%.9f'/>\n", i + 1, nodes[i].second, nodes[i].first);
        os << buf;
    }
    os << ways.str() << "</osm>\n";
    if (!os) throw Error("cannot write '" + osm_path + "'");
    return way_id;
}

} // namespace lanemap::gen
