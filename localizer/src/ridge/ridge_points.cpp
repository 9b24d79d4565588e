// The detector's host-side finish, the same for every engine: level points to input pixels, the
// merge across pyramid levels, and the chains that keep what can be paint.
#include "lanemap/localizer/ridge.hpp"

#include "lanemap/localizer/angles.hpp"
#include "lanemap/map/union_find.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace lanemap::loc {
namespace {

struct Acc {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
};
struct Shape {
    double mx = 0, my = 0, ax = 1, ay = 0, lo = 1e30, hi = -1e30, align = 0, across = 0;
};
// Buffers of the finish, kept from frame to frame (per thread): a frame's thousands of points need
// half a megabyte of them, which fresh allocations would take from the kernel page by page.
struct Scratch {
    std::vector<int> head, next, root, chain_id;
    std::vector<Acc> acc;
    std::vector<Shape> shape;
    std::vector<char> drop;
    std::vector<float> sin_a, cos_a;
    std::vector<RidgePoint> kept;
};
thread_local Scratch scratch;

} // namespace

void link_and_filter(std::vector<RidgePoint>& points, const RidgeOptions& options) {
    const std::size_t n = points.size();
    if (n == 0) return;
    int max_level = 0;
    for (const auto& p : points) max_level = std::max(max_level, p.level);
    // Neighbours along a line lie one pixel of their level apart; allow a gap of one such pixel.
    const float cell = 2.1f * static_cast<float>(1 << max_level);
    float minx = points[0].x, miny = points[0].y, maxx = minx, maxy = miny;
    for (const auto& p : points) minx = std::min(minx, p.x), miny = std::min(miny, p.y), maxx = std::max(maxx, p.x), maxy = std::max(maxy, p.y);
    const int gw = static_cast<int>((maxx - minx) / cell) + 1, gh = static_cast<int>((maxy - miny) / cell) + 1;
    std::vector<int>& head = scratch.head;
    std::vector<int>& next = scratch.next;
    head.assign(static_cast<std::size_t>(gw) * gh, -1), next.assign(n, -1);
    auto cell_of = [&](const RidgePoint& p) {
        return std::pair<int, int>{static_cast<int>((p.x - minx) / cell), static_cast<int>((p.y - miny) / cell)};
    };
    for (std::size_t i = 0; i < n; ++i) {
        const auto [cx, cy] = cell_of(points[i]);
        auto& h = head[static_cast<std::size_t>(cy) * gw + cx];
        next[i] = h;
        h = static_cast<int>(i);
    }
    UnionFind uf(n);
    // Each point's direction once, not once a neighbour (the same floats).
    std::vector<float>& sin_a = scratch.sin_a;
    std::vector<float>& cos_a = scratch.cos_a;
    sin_a.resize(n), cos_a.resize(n);
    for (std::size_t i = 0; i < n; ++i) sin_a[i] = std::sin(points[i].angle), cos_a[i] = std::cos(points[i].angle);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& a = points[i];
        const auto [cx, cy] = cell_of(a);
        for (int yy = std::max(0, cy - 1); yy <= std::min(gh - 1, cy + 1); ++yy)
            for (int xx = std::max(0, cx - 1); xx <= std::min(gw - 1, cx + 1); ++xx)
                for (int j = head[static_cast<std::size_t>(yy) * gw + xx]; j >= 0; j = next[static_cast<std::size_t>(j)]) {
                    if (static_cast<std::size_t>(j) <= i) continue;
                    const auto& b = points[static_cast<std::size_t>(j)];
                    const float reach = 2.1f * static_cast<float>(1 << std::max(a.level, b.level));
                    const float dx = b.x - a.x, dy = b.y - a.y;
                    if (dx * dx + dy * dy > reach * reach) continue;
                    // Directions must agree within 30 degrees, and b must lie along a's line, not
                    // beside it: side by side points are a cloud of texture or two lines.
                    // (sin(a - b) from the directions computed once: no sine a pair.)
                    if (std::fabs(sin_a[i] * cos_a[static_cast<std::size_t>(j)] - cos_a[i] * sin_a[static_cast<std::size_t>(j)]) > 0.5f) continue;
                    const float lateral = std::fabs(-dx * sin_a[i] + dy * cos_a[i]);
                    if (lateral > 0.5f * static_cast<float>(1 << std::max(a.level, b.level)) + 0.5f) continue;
                    uf.unite(static_cast<int>(i), j);
                }
    }
    // Per chain: principal axis, extent along it, RMS across it, alignment of the point directions.
    std::vector<int>& root = scratch.root;
    root.resize(n);
    for (std::size_t i = 0; i < n; ++i) root[i] = uf.find(static_cast<int>(i));
    std::vector<Acc>& acc = scratch.acc;
    acc.assign(n, Acc{});
    for (std::size_t i = 0; i < n; ++i) {
        auto& c = acc[static_cast<std::size_t>(root[i])];
        const double x = points[i].x, y = points[i].y;
        c.n += 1, c.sx += x, c.sy += y, c.sxx += x * x, c.sxy += x * y, c.syy += y * y;
    }
    std::vector<Shape>& shape = scratch.shape;
    shape.assign(n, Shape{});
    for (std::size_t i = 0; i < n; ++i) {
        if (root[i] != static_cast<int>(i)) continue;
        const auto& c = acc[i];
        auto& s = shape[i];
        s.mx = c.sx / c.n, s.my = c.sy / c.n;
        const double cxx = c.sxx / c.n - s.mx * s.mx, cyy = c.syy / c.n - s.my * s.my, cxy = c.sxy / c.n - s.mx * s.my;
        const double theta = 0.5 * std::atan2(2 * cxy, cxx - cyy);
        s.ax = std::cos(theta), s.ay = std::sin(theta);
    }
    for (std::size_t i = 0; i < n; ++i) {
        auto& s = shape[static_cast<std::size_t>(root[i])];
        const double dx = points[i].x - s.mx, dy = points[i].y - s.my;
        const double along = dx * s.ax + dy * s.ay, across = -dx * s.ay + dy * s.ax;
        s.lo = std::min(s.lo, along), s.hi = std::max(s.hi, along);
        s.across += across * across;
        s.align += std::fabs(cos_a[i] * s.ax + sin_a[i] * s.ay);
    }
    std::vector<int>& chain_id = scratch.chain_id;
    chain_id.assign(n, -1);
    int chains = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (root[i] != static_cast<int>(i)) continue;
        const auto& s = shape[i];
        const double count = acc[i].n;
        const double length = s.hi - s.lo + static_cast<double>(1 << points[i].level);
        const double rms = std::sqrt(s.across / count);
        if (length < options.min_chain_length) continue;
        if (rms > options.max_thickness * length + 0.75) continue;
        if (s.align / count < options.min_alignment) continue;
        chain_id[i] = chains++;
    }
    std::vector<RidgePoint>& kept = scratch.kept;
    kept.clear();
    kept.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int id = chain_id[static_cast<std::size_t>(root[i])];
        if (id < 0) continue;
        kept.push_back(points[i]);
        kept.back().chain = id;
    }
    points.swap(kept); // the old buffer stays for the next frame
}

void suppress_across_levels(std::vector<RidgePoint>& points) {
    // A line is found at several levels; the level matching its width answers strongest (the
    // scale-normalised Hessian peaks there). Drop a point when another level has a stronger one within
    // a pixel of the coarser level.
    if (points.empty()) return;
    int max_level = 0;
    float minx = points[0].x, miny = points[0].y, maxx = minx, maxy = miny;
    for (const auto& p : points) {
        max_level = std::max(max_level, p.level);
        minx = std::min(minx, p.x), miny = std::min(miny, p.y), maxx = std::max(maxx, p.x), maxy = std::max(maxy, p.y);
    }
    if (max_level == 0) return;
    const float cell = static_cast<float>(1 << max_level);
    const int gw = static_cast<int>((maxx - minx) / cell) + 1, gh = static_cast<int>((maxy - miny) / cell) + 1;
    std::vector<int>& head = scratch.head;
    std::vector<int>& next = scratch.next;
    head.assign(static_cast<std::size_t>(gw) * gh, -1), next.assign(points.size(), -1);
    auto cx_of = [&](const RidgePoint& p) { return static_cast<int>((p.x - minx) / cell); };
    auto cy_of = [&](const RidgePoint& p) { return static_cast<int>((p.y - miny) / cell); };
    for (std::size_t i = 0; i < points.size(); ++i) {
        auto& h = head[static_cast<std::size_t>(cy_of(points[i])) * gw + cx_of(points[i])];
        next[i] = h;
        h = static_cast<int>(i);
    }
    std::vector<char>& drop = scratch.drop;
    drop.assign(points.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& a = points[i];
        const int cx = cx_of(a), cy = cy_of(a);
        for (int yy = std::max(0, cy - 1); yy <= std::min(gh - 1, cy + 1) && !drop[i]; ++yy)
            for (int xx = std::max(0, cx - 1); xx <= std::min(gw - 1, cx + 1) && !drop[i]; ++xx)
                for (int j = head[static_cast<std::size_t>(yy) * gw + xx]; j >= 0; j = next[static_cast<std::size_t>(j)]) {
                    const auto& b = points[static_cast<std::size_t>(j)];
                    // Within 20 % both stay: a line between two levels' widths is best seen by both.
                    if (b.level == a.level || b.strength <= 1.2f * a.strength) continue;
                    const float r = static_cast<float>(1 << std::max(a.level, b.level));
                    if ((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) > r * r) continue;
                    drop[i] = 1;
                    break;
                }
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!drop[i]) points[k++] = points[i];
    points.resize(k);
}

void finish_ridges(std::vector<RidgePoint>& all, const RidgeOptions& options) {
    suppress_across_levels(all);
    if (options.link) link_and_filter(all, options);
}

void to_input_pixels(std::vector<RidgePoint>& points, std::size_t first, int level) {
    const float scale = static_cast<float>(1 << level);
    const float shift = 0.5f * (scale - 1.0f);
    for (std::size_t i = first; i < points.size(); ++i) {
        auto& p = points[i];
        p.x = p.x * scale + shift, p.y = p.y * scale + shift, p.level = level;
    }
}

void set_flanks(RidgePoint& p, float centre, float minus, float plus) { p.centre = centre, p.flank_minus = minus, p.flank_plus = plus; }

RidgePoint make_point(int x, int y, float nx, float ny, float t, float strength, float ratio) {
    RidgePoint p;
    p.x = static_cast<float>(x) + t * nx;
    p.y = static_cast<float>(y) + t * ny;
    // The line runs perpendicular to its normal.
    p.angle = wrap_half_turn(std::atan2(nx, -ny));
    p.strength = strength;
    p.ratio = ratio;
    return p;
}

} // namespace lanemap::loc
