#include "wkb.hpp"

#include "lanemap/map/error.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

namespace lanemap::detail {
namespace {
static_assert(std::endian::native == std::endian::little, "WKB code assumes a little-endian host");

template <typename T>
void put(std::string& out, T v) {
    char buf[sizeof(T)];
    std::memcpy(buf, &v, sizeof(T));
    out.append(buf, sizeof(T));
}

template <typename T>
T get(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}
} // namespace

std::string linestring_wkb(const std::vector<LonLat>& points) {
    std::string out;
    out.reserve(9 + points.size() * 16);
    out.push_back(1); // little endian
    put<std::uint32_t>(out, 2);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(points.size()));
    for (const auto& p : points) {
        put(out, p.lon);
        put(out, p.lat);
    }
    return out;
}

namespace {
// Header of a SpatiaLite BLOB: start 0x00, little endian 0x01, SRID, MBR, 0x7C, class.
void spatialite_header(std::string& out, const std::vector<LonLat>& pts, int srid, std::uint32_t cls) {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    if (!pts.empty()) {
        x0 = x1 = pts[0].lon;
        y0 = y1 = pts[0].lat;
    }
    for (const auto& p : pts) {
        x0 = std::min(x0, p.lon), x1 = std::max(x1, p.lon);
        y0 = std::min(y0, p.lat), y1 = std::max(y1, p.lat);
    }
    out.push_back(0x00);
    out.push_back(0x01);
    put<std::int32_t>(out, srid);
    put(out, x0);
    put(out, y0);
    put(out, x1);
    put(out, y1);
    out.push_back(0x7C);
    put<std::uint32_t>(out, cls);
}
void put_points(std::string& out, const std::vector<LonLat>& pts) {
    put<std::uint32_t>(out, static_cast<std::uint32_t>(pts.size()));
    for (const auto& p : pts) {
        put(out, p.lon);
        put(out, p.lat);
    }
}
} // namespace

std::string spatialite_linestring(const std::vector<LonLat>& points, int srid) {
    std::string out;
    out.reserve(48 + points.size() * 16);
    spatialite_header(out, points, srid, 2);
    put_points(out, points);
    out.push_back(static_cast<char>(0xFE));
    return out;
}

std::string spatialite_polygon(const std::vector<LonLat>& ring, int srid) {
    std::string out;
    out.reserve(52 + ring.size() * 16);
    spatialite_header(out, ring, srid, 3);
    put<std::uint32_t>(out, 1); // rings, the exterior included
    put_points(out, ring);
    out.push_back(static_cast<char>(0xFE));
    return out;
}

std::string polygon_wkb(const std::vector<LonLat>& ring) {
    std::string out;
    out.reserve(13 + ring.size() * 16);
    out.push_back(1);
    put<std::uint32_t>(out, 3);
    put<std::uint32_t>(out, 1);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(ring.size()));
    for (const auto& p : ring) {
        put(out, p.lon);
        put(out, p.lat);
    }
    return out;
}

std::vector<LonLat> parse_polygon_wkb(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    if (size < 13 || p[0] != 1 || get<std::uint32_t>(p + 1) != 3 || get<std::uint32_t>(p + 5) < 1) {
        throw DatabaseError("geometry is not a little-endian 2D POLYGON");
    }
    const auto n = get<std::uint32_t>(p + 9);
    if (size < 13 + std::size_t{n} * 16) throw DatabaseError("truncated POLYGON geometry");
    std::vector<LonLat> out(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        out[i].lon = get<double>(p + 13 + i * 16);
        out[i].lat = get<double>(p + 21 + i * 16);
    }
    return out;
}

std::vector<LonLat> parse_linestring_wkb(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    if (size < 9 || p[0] != 1 || get<std::uint32_t>(p + 1) != 2) {
        throw DatabaseError("geometry is not a little-endian 2D LINESTRING");
    }
    const auto n = get<std::uint32_t>(p + 5);
    if (size < 9 + std::size_t{n} * 16) throw DatabaseError("truncated LINESTRING geometry");
    std::vector<LonLat> out(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        out[i].lon = get<double>(p + 9 + i * 16);
        out[i].lat = get<double>(p + 17 + i * 16);
    }
    return out;
}

} // namespace lanemap::detail
