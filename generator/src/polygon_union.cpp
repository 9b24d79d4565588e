#include "polygon_union.hpp"

#include <geos_c.h>

#include <algorithm>
#include <memory>

namespace lanemap::gen {
namespace {

struct Context {
    GEOSContextHandle_t h = GEOS_init_r();
    ~Context() { GEOS_finish_r(h); }
};

GEOSContextHandle_t ctx() {
    thread_local Context c;
    return c.h;
}

/// The ring as a GEOS polygon, as it is (possibly invalid).
GEOSGeometry* raw_polygon(GEOSContextHandle_t h, const Polyline& r) {
    if (r.size() < 4) return nullptr;
    GEOSCoordSequence* seq = GEOSCoordSeq_create_r(h, static_cast<unsigned>(r.size()), 2);
    for (unsigned i = 0; i < r.size(); ++i) GEOSCoordSeq_setXY_r(h, seq, i, r[i].x, r[i].y);
    // Close exactly: GEOS refuses rings whose ends differ in the last bit.
    GEOSCoordSeq_setXY_r(h, seq, static_cast<unsigned>(r.size() - 1), r[0].x, r[0].y);
    GEOSGeometry* ring = GEOSGeom_createLinearRing_r(h, seq);
    return ring ? GEOSGeom_createPolygon_r(h, ring, nullptr, 0) : nullptr;
}

GEOSGeometry* make_polygon(GEOSContextHandle_t h, const Polyline& r) {
    GEOSGeometry* poly = raw_polygon(h, r);
    if (!poly) return nullptr;
    GEOSGeometry* valid = GEOSMakeValid_r(h, poly);
    GEOSGeom_destroy_r(h, poly);
    return valid;
}

Polyline exterior(GEOSContextHandle_t h, const GEOSGeometry* poly) {
    Polyline out;
    const GEOSGeometry* ring = GEOSGetExteriorRing_r(h, poly);
    const GEOSCoordSequence* seq = ring ? GEOSGeom_getCoordSeq_r(h, ring) : nullptr;
    unsigned n = 0;
    if (!seq || !GEOSCoordSeq_getSize_r(h, seq, &n)) return out;
    for (unsigned i = 0; i < n; ++i) {
        Point2 p;
        GEOSCoordSeq_getXY_r(h, seq, i, &p.x, &p.y);
        out.push_back(p);
    }
    if (ring_area(out) < 0) std::reverse(out.begin(), out.end());
    return out;
}

} // namespace

bool is_valid_polygon(const Polyline& r) {
    const auto h = ctx();
    GEOSGeometry* poly = raw_polygon(h, r);
    if (!poly) return false;
    const bool ok = GEOSisValid_r(h, poly) == 1;
    GEOSGeom_destroy_r(h, poly);
    return ok;
}

Polyline union_outline(const std::vector<Polyline>& rings, int* pieces) {
    const auto h = ctx();
    std::vector<GEOSGeometry*> parts;
    for (const auto& r : rings) {
        if (GEOSGeometry* g = make_polygon(h, r)) parts.push_back(g);
    }
    if (pieces) *pieces = 0;
    if (parts.empty()) return {};
    GEOSGeometry* coll =
        GEOSGeom_createCollection_r(h, GEOS_GEOMETRYCOLLECTION, parts.data(), static_cast<unsigned>(parts.size()));
    GEOSGeometry* u = coll ? GEOSUnaryUnion_r(h, coll) : nullptr;
    if (coll) GEOSGeom_destroy_r(h, coll);
    if (!u) return {};
    Polyline best;
    double best_area = 0.0;
    const int n = GEOSGetNumGeometries_r(h, u);
    int count = 0;
    for (int i = 0; i < n; ++i) {
        const GEOSGeometry* g = GEOSGetGeometryN_r(h, u, i);
        if (GEOSGeomTypeId_r(h, g) != GEOS_POLYGON) continue;
        double a = 0.0;
        GEOSArea_r(h, g, &a);
        if (a <= 1e-6) continue;
        ++count;
        if (a > best_area) best_area = a, best = exterior(h, g);
    }
    GEOSGeom_destroy_r(h, u);
    if (pieces) *pieces = count;
    return best;
}

} // namespace lanemap::gen
