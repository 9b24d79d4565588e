#include "wkb.hpp"

#include "lanemap/map/error.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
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

std::string spatialite_point(LonLat p, int srid) {
    std::string out;
    out.reserve(60);
    spatialite_header(out, {p}, srid, 1);
    put(out, p.lon);
    put(out, p.lat);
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

namespace {

/// A bounds-checked reader over a SpatiaLite BLOB body.
class BlobReader {
public:
    BlobReader(const void* data, std::size_t size) : p_(static_cast<const unsigned char*>(data)), n_(data ? size : 0) {
        // 0x00, endian, SRID, MBR (4 doubles), 0x7C, class, ..., 0xFE.
        if (n_ < 44 || p_[0] != 0x00 || (p_[1] != 0x00 && p_[1] != 0x01) || p_[38] != 0x7C || p_[n_ - 1] != 0xFE)
            throw DatabaseError("geometry blob is damaged (not a SpatiaLite geometry: bad start, end or MBR marker)");
        little_ = p_[1] == 0x01;
        at_ = 39;
    }
    std::uint32_t u32() {
        need(4);
        std::uint32_t v = get<std::uint32_t>(p_ + at_);
        if (!little_) v = __builtin_bswap32(v);
        at_ += 4;
        return v;
    }
    double f64() {
        need(8);
        std::uint64_t v = get<std::uint64_t>(p_ + at_);
        if (!little_) v = __builtin_bswap64(v);
        at_ += 8;
        double d;
        std::memcpy(&d, &v, sizeof d);
        return d;
    }
    /// `count` items of `bytes` each must fit before the end marker: a count from a damaged blob
    /// cannot make a huge allocation or a read past the end.
    void need_items(std::uint64_t count, std::size_t bytes) const {
        if (count > (n_ - 1 - at_) / bytes) throw DatabaseError("geometry blob is damaged (a count of " + std::to_string(count) + " does not fit its size)");
    }
    void finish() const {
        if (at_ != n_ - 1) throw DatabaseError("geometry blob is damaged (" + std::to_string(n_ - 1 - at_) + " stray bytes before the end)");
    }

private:
    void need(std::size_t k) const {
        if (at_ + k > n_ - 1) throw DatabaseError("geometry blob is damaged (truncated)");
    }
    const unsigned char* p_;
    std::size_t n_, at_ = 0;
    bool little_ = true;
};

/// Dimensions of a SpatiaLite class: the base type (2 line, 3 polygon) and doubles per vertex.
std::pair<std::uint32_t, int> class_of(std::uint32_t cls) {
    if (cls >= 1000000) throw DatabaseError("geometry blob uses a compressed encoding (class " + std::to_string(cls) + "), which lanemap does not read");
    const std::uint32_t base = cls % 1000, dims = cls / 1000;
    if (dims > 3) throw DatabaseError("geometry blob is damaged (class " + std::to_string(cls) + ")");
    return {base, dims == 0 ? 2 : dims == 3 ? 4 : 3};
}

std::vector<LonLat> read_points(BlobReader& r, int per_vertex) {
    const std::uint32_t n = r.u32();
    r.need_items(n, static_cast<std::size_t>(per_vertex) * 8);
    std::vector<LonLat> out(n);
    for (auto& q : out) {
        q.lon = r.f64(), q.lat = r.f64();
        for (int k = 2; k < per_vertex; ++k) (void)r.f64();
        if (!(std::fabs(q.lon) <= 180.0 && std::fabs(q.lat) <= 90.0))
            throw DatabaseError("geometry blob is damaged (a coordinate out of range or not a number)");
    }
    return out;
}

} // namespace

std::vector<LonLat> parse_spatialite_linestring(const void* data, std::size_t size) {
    BlobReader r(data, size);
    const auto [base, per_vertex] = class_of(r.u32());
    if (base != 2) throw DatabaseError("geometry is not a LINESTRING (SpatiaLite class " + std::to_string(base) + ")");
    auto pts = read_points(r, per_vertex);
    r.finish();
    return pts;
}

LonLat parse_spatialite_point(const void* data, std::size_t size) {
    BlobReader r(data, size);
    const auto [base, per_vertex] = class_of(r.u32());
    if (base != 1) throw DatabaseError("geometry is not a POINT (SpatiaLite class " + std::to_string(base) + ")");
    LonLat q;
    q.lon = r.f64(), q.lat = r.f64();
    for (int k = 2; k < per_vertex; ++k) (void)r.f64();
    if (!(std::fabs(q.lon) <= 180.0 && std::fabs(q.lat) <= 90.0))
        throw DatabaseError("geometry blob is damaged (a coordinate out of range or not a number)");
    r.finish();
    return q;
}

std::vector<LonLat> parse_spatialite_polygon(const void* data, std::size_t size) {
    BlobReader r(data, size);
    const auto [base, per_vertex] = class_of(r.u32());
    if (base != 3) throw DatabaseError("geometry is not a POLYGON (SpatiaLite class " + std::to_string(base) + ")");
    const std::uint32_t rings = r.u32();
    if (rings < 1) throw DatabaseError("geometry blob is damaged (a polygon without rings)");
    r.need_items(rings, 4);
    std::vector<LonLat> outer;
    for (std::uint32_t i = 0; i < rings; ++i) {
        auto ring = read_points(r, per_vertex);
        if (i == 0) outer = std::move(ring);
    }
    r.finish();
    return outer;
}

} // namespace lanemap::detail
