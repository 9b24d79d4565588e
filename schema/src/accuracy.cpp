#include "lanemap/map/accuracy.hpp"

#include "lanemap/map/store.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lanemap {
namespace {

constexpr const char* kAcross = "accuracy_across_m";
constexpr const char* kAlong = "accuracy_along_m";
constexpr const char* kHeading = "accuracy_heading_deg";

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::optional<double> positive(const std::map<std::string, std::string>& meta, const char* key) {
    const auto it = meta.find(key);
    if (it == meta.end() || it->second.empty()) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v) || v <= 0 || v > 1e3) return std::nullopt;
    return v;
}

} // namespace

void write_accuracy(const LineAccuracy& a, std::map<std::string, std::string>& meta) {
    meta[kAcross] = number(a.across_m);
    meta[kAlong] = number(a.along_m);
    meta[kHeading] = number(a.heading_deg);
}

void write_accuracy(const LineAccuracy& a, Store& store) {
    std::map<std::string, std::string> meta;
    write_accuracy(a, meta);
    for (const auto& [k, v] : meta) store.set_meta(k, v);
}

std::optional<LineAccuracy> read_accuracy(const std::map<std::string, std::string>& meta) {
    const auto across = positive(meta, kAcross), along = positive(meta, kAlong), heading = positive(meta, kHeading);
    if (!across || !along || !heading) return std::nullopt;
    return LineAccuracy{*across, *along, *heading};
}

} // namespace lanemap
