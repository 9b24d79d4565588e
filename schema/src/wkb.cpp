#include "wkb.hpp"

#include "lanemap/map/error.hpp"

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
