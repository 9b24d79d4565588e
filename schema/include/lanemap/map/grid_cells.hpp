#pragma once
// The cells of a uniform grid that a segment touches, for the hash grids of validate, compare and the
// simulator. Walking the segment (O(length / cell) cells) and not filling its bounding box matters on
// a damaged or odd map: one segment across a continent would otherwise be billions of cells.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lanemap {

/// A cell index of coordinate v, clamped to +-2^30 so that any finite input gives a defined int.
inline std::int64_t grid_key(double v, double cell) {
    const double k = std::floor(v / cell);
    return static_cast<std::int64_t>(std::clamp(k, -1073741824.0, 1073741824.0));
}

/// Calls fn(cx, cy) once for every cell (side `cell`, same units as the coordinates) within `margin`
/// of the segment a-b. Nothing for non-finite coordinates.
template <typename Fn>
void for_each_cell_along(double ax, double ay, double bx, double by, double cell, double margin, Fn&& fn) {
    if (!(std::isfinite(ax) && std::isfinite(ay) && std::isfinite(bx) && std::isfinite(by)) || !(cell > 0)) return;
    const double len = std::hypot(bx - ax, by - ay);
    // Steps of half a cell, each covering the cells within margin + a cell of the point: every cell the
    // widened segment touches is among them.
    const double steps_d = std::min(std::ceil(len / (0.5 * cell)), 1e7);
    const auto steps = static_cast<std::int64_t>(steps_d);
    const double r = margin + 0.5 * cell;
    std::vector<std::pair<std::int64_t, std::int64_t>> keys;
    for (std::int64_t i = 0; i <= steps; ++i) {
        const double t = steps ? static_cast<double>(i) / static_cast<double>(steps) : 0.0;
        const double x = ax + t * (bx - ax), y = ay + t * (by - ay);
        for (auto cx = grid_key(x - r, cell); cx <= grid_key(x + r, cell); ++cx)
            for (auto cy = grid_key(y - r, cell); cy <= grid_key(y + r, cell); ++cy) keys.emplace_back(cx, cy);
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (const auto& [cx, cy] : keys) fn(cx, cy);
}

} // namespace lanemap
