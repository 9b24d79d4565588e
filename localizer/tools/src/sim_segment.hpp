#pragma once
// A world point seen from a straight piece of the simulator's scene (paint, a roadside band, a repair
// patch): how far along it and how far to its left.
#include "lanemap/map/model.hpp"

#include <cmath>
#include <optional>

namespace lanemap::loc::sim {

struct OnSegment {
    double t = 0;      ///< 0 at a, 1 at b (not clamped)
    double length = 0; ///< of the segment, metres
    double left = 0;   ///< signed distance to the left of a->b, metres
};

/// Point (px, py) against segment a-b; nullopt for a segment of no length.
inline std::optional<OnSegment> on_segment(Point2 a, Point2 b, double px, double py) {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    if (len2 <= 0) return std::nullopt;
    const double len = std::sqrt(len2);
    return OnSegment{((px - a.x) * dx + (py - a.y) * dy) / len2, len, (-(px - a.x) * dy + (py - a.y) * dx) / len};
}

} // namespace lanemap::loc::sim
