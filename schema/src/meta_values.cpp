#include "lanemap/map/meta_values.hpp"

#include <cstdio>

namespace lanemap {

std::string box_text(const Box& b) {
    return std::to_string(b.min_lon) + "," + std::to_string(b.min_lat) + "," + std::to_string(b.max_lon) + "," + std::to_string(b.max_lat);
}

std::string exact_box_text(const Box& b) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g", b.min_lon, b.min_lat, b.max_lon, b.max_lat);
    return buf;
}

std::optional<Box> parse_box_text(const std::string& v) {
    Box b;
    char tail = 0;
    if (std::sscanf(v.c_str(), "%lf,%lf,%lf,%lf%c", &b.min_lon, &b.min_lat, &b.max_lon, &b.max_lat, &tail) != 4 || !b.valid()) return std::nullopt;
    return b;
}

std::string iso_utc(std::time_t t) {
    char buf[32];
    std::tm tm{};
    gmtime_r(&t, &tm);
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

} // namespace lanemap
