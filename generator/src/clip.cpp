#include "lanemap/generator/clip.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lanemap::gen {
namespace {
constexpr double kMetresPerDegree = 6378137.0 * std::numbers::pi / 180.0;
}

std::vector<WayPiece> clip_way(const std::vector<std::int64_t>& nodes, const std::vector<LonLat>& coords,
                               const Box& box, double margin_m, std::int64_t& next_cut_id) {
    const double lat = (box.min_lat + box.max_lat) / 2.0;
    const double dlat = margin_m / kMetresPerDegree;
    const double dlon = margin_m / (kMetresPerDegree * std::max(0.01, std::cos(lat * std::numbers::pi / 180.0)));
    const double x0 = box.min_lon + dlon, x1 = box.max_lon - dlon, y0 = box.min_lat + dlat, y1 = box.max_lat - dlat;
    std::vector<WayPiece> out;
    if (x0 >= x1 || y0 >= y1 || coords.size() < 2) return out;
    auto inside = [&](const LonLat& p) { return p.lon >= x0 && p.lon <= x1 && p.lat >= y0 && p.lat <= y1; };
    if (std::all_of(coords.begin(), coords.end(), inside)) return {WayPiece{nodes, coords}};

    WayPiece cur;
    auto flush = [&] {
        if (cur.coords.size() >= 2) out.push_back(std::move(cur));
        cur = WayPiece{};
    };
    for (std::size_t i = 0; i + 1 < coords.size(); ++i) {
        const LonLat a = coords[i], b = coords[i + 1];
        const double dx = b.lon - a.lon, dy = b.lat - a.lat;
        const double p[4] = {-dx, dx, -dy, dy};
        const double q[4] = {a.lon - x0, x1 - a.lon, a.lat - y0, y1 - a.lat};
        double t0 = 0.0, t1 = 1.0;
        bool keep = true;
        for (int k = 0; k < 4 && keep; ++k) {
            if (p[k] == 0.0) {
                keep = q[k] >= 0.0;
            } else {
                const double t = q[k] / p[k];
                if (p[k] < 0.0) t0 = std::max(t0, t);
                else t1 = std::min(t1, t);
                keep = t0 <= t1;
            }
        }
        if (!keep) {
            flush();
            continue;
        }
        if (cur.coords.empty()) {
            cur.nodes.push_back(t0 == 0.0 ? nodes[i] : next_cut_id--);
            cur.coords.push_back({a.lon + t0 * dx, a.lat + t0 * dy});
        }
        cur.nodes.push_back(t1 == 1.0 ? nodes[i + 1] : next_cut_id--);
        cur.coords.push_back({a.lon + t1 * dx, a.lat + t1 * dy});
        if (t1 < 1.0) flush();
    }
    flush();
    return out;
}

} // namespace lanemap::gen
