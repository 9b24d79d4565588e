#pragma once
// The cells of a uniform grid that a segment touches, for the hash grids of validate, compare and the
// simulator. Walking the segment (O(length / cell) cells) and not filling its bounding box matters on
// a damaged or odd map: one segment across a continent would otherwise be billions of cells.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace lanemap {

/// A cell index of coordinate v, clamped to +-2^30 so that any finite input gives a defined int.
inline std::int64_t grid_key(double v, double cell) {
    const double k = std::floor(v / cell);
    return static_cast<std::int64_t>(std::clamp(k, -1073741824.0, 1073741824.0));
}

/// Calls fn(cx, cy) once for every cell (side `cell`, same units as the coordinates) within `margin`
/// of the segment a-b (a superset of at most a cell's width more). Nothing for non-finite coordinates.
template <typename Fn>
void for_each_cell_along(double ax, double ay, double bx, double by, double cell, double margin, Fn&& fn) {
    if (!(std::isfinite(ax) && std::isfinite(ay) && std::isfinite(bx) && std::isfinite(by)) || !(cell > 0)) return;
    // Column by column along the segment's longer axis: in each column, the cells of the other axis
    // that the segment, widened by the margin, spans. Exact, and each cell once.
    const bool steep = std::fabs(by - ay) > std::fabs(bx - ax);
    double u0 = steep ? ay : ax, v0 = steep ? ax : ay, u1 = steep ? by : bx, v1 = steep ? bx : by;
    if (u1 < u0) std::swap(u0, u1), std::swap(v0, v1);
    const double du = u1 - u0, dv = v1 - v0;
    for (auto cu = grid_key(u0 - margin, cell); cu <= grid_key(u1 + margin, cell); ++cu) {
        // The part of the segment within this column widened by the margin.
        const double lo = std::max(u0, static_cast<double>(cu) * cell - margin), hi = std::min(u1, static_cast<double>(cu + 1) * cell + margin);
        double va = v0, vb = v0;
        if (du > 0) {
            va = v0 + dv * (std::clamp(lo, u0, u1) - u0) / du;
            vb = v0 + dv * (std::clamp(hi, u0, u1) - u0) / du;
        } else {
            va = std::min(v0, v1), vb = std::max(v0, v1);
        }
        for (auto cv = grid_key(std::min(va, vb) - margin, cell); cv <= grid_key(std::max(va, vb) + margin, cell); ++cv)
            steep ? fn(cv, cu) : fn(cu, cv);
    }
}

/// Segment ids bucketed by the cells (side `cell`) they pass within `margin` of: the hash grid of the
/// simulator's paint and of compare. Sparse, so a map of any extent costs only its segments' cells.
class SegmentCells {
public:
    explicit SegmentCells(double cell, double margin = 0.0) : cell_(cell), margin_(margin) {}
    void insert(double ax, double ay, double bx, double by, int id) {
        for_each_cell_along(ax, ay, bx, by, cell_, margin_, [&](std::int64_t x, std::int64_t y) { cells_[pack(x, y)].push_back(id); });
    }
    /// The ids in the cell holding (x, y); nullptr when none.
    const std::vector<int>* at(double x, double y) const {
        const auto it = cells_.find(pack(grid_key(x, cell_), grid_key(y, cell_)));
        return it == cells_.end() ? nullptr : &it->second;
    }
    /// fn(ids) for every non-empty cell overlapping the square of half side `bound` around (x, y).
    template <typename Fn>
    void for_each_near(double x, double y, double bound, Fn&& fn) const {
        for (auto cy = grid_key(y - bound, cell_); cy <= grid_key(y + bound, cell_); ++cy)
            for (auto cx = grid_key(x - bound, cell_); cx <= grid_key(x + bound, cell_); ++cx) {
                const auto it = cells_.find(pack(cx, cy));
                if (it != cells_.end()) fn(it->second);
            }
    }

private:
    static long long pack(std::int64_t x, std::int64_t y) { return (x << 32) ^ static_cast<std::uint32_t>(y); }
    double cell_, margin_;
    std::unordered_map<long long, std::vector<int>> cells_;
};

} // namespace lanemap
