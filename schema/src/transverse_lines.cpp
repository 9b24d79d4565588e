#include "lanemap/map/transverse_lines.hpp"

#include "lanemap/map/projection.hpp"

#include <cmath>

namespace lanemap {

std::vector<std::vector<LonLat>> seen_lines(const TransverseMarking& t) {
    if (t.geometry.size() < 2 || t.style == TransverseStyle::zebra) return {};
    if (t.kind != TransverseKind::crossing) return {t.geometry};
    // The band's edges: the line moved half the band along the road (square to the line) each way.
    const LocalProjection proj(t.geometry.front());
    const Point2 b = proj.forward(t.geometry.back());
    const double n = std::hypot(b.x, b.y);
    if (n <= 0.0) return {};
    const Point2 along{b.y / n, -b.x / n}; // square to the line: along the road (which way does not matter here)
    std::vector<std::vector<LonLat>> out;
    for (const double side : {-0.5, 0.5}) {
        std::vector<LonLat> l;
        for (const auto& p : t.geometry) {
            const Point2 q = proj.forward(p);
            l.push_back(proj.reverse({q.x + side * t.depth * along.x, q.y + side * t.depth * along.y}));
        }
        out.push_back(std::move(l));
    }
    return out;
}

} // namespace lanemap
