#include "lanemap/localizer/ridge.hpp"

#include "lanemap/localizer/angles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace lanemap::loc {
namespace {


// Row-wise horizontal 5-tap passes into three float rows: smoothing, first and second derivative.
void horizontal5(const std::uint8_t* src, int w, float* row, float* s, float* d1, float* d2) {
    using namespace ridge;
    for (int x = 0; x < w; ++x) row[x] = static_cast<float>(src[x]);
    const int end = w - 2;
#pragma GCC ivdep
    for (int x = 2; x < end; ++x) {
        const float a = row[x - 2], b = row[x - 1], c = row[x], d = row[x + 1], e = row[x + 2];
        s[x] = smooth5(a, b, c, d, e);
        d1[x] = deriv5(a, b, c, d, e);
        d2[x] = second5(a, b, c, d, e);
    }
}

struct UnionFind {
    std::vector<int> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int i) {
        while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
        return i;
    }
    void unite(int a, int b) {
        a = find(a), b = find(b);
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
};

} // namespace

std::vector<float> ratio_map(const GreyView& img, const ridge::Params& params) {
    RidgeWorkspace ws;
    ratio_map(img, params, ws);
    return std::move(ws.ratio);
}

void ratio_map(const GreyView& img, const ridge::Params& params, RidgeWorkspace& ws) {
    const int w = img.width, h = img.height;
    std::vector<float>& out = ws.ratio;
    out.assign(static_cast<std::size_t>(w) * h, 0.0f);
    if (w < 9 || h < 9) return;
    // Ring of five horizontally filtered rows: the vertical pass needs rows y-2..y+2.
    std::vector<float>& ring = ws.ring;
    ring.resize(static_cast<std::size_t>(16) * w);
    float* row = ring.data() + static_cast<std::size_t>(15) * w;
    auto s_row = [&](int y) { return ring.data() + static_cast<std::size_t>((y % 5) * 3 + 0) * w; };
    auto d1_row = [&](int y) { return ring.data() + static_cast<std::size_t>((y % 5) * 3 + 1) * w; };
    auto d2_row = [&](int y) { return ring.data() + static_cast<std::size_t>((y % 5) * 3 + 2) * w; };
    for (int y = 0; y < 4; ++y) horizontal5(img.data + static_cast<long>(y) * img.stride, w, row, s_row(y), d1_row(y), d2_row(y));
    for (int y = 2; y < h - 2; ++y) {
        horizontal5(img.data + static_cast<long>(y + 2) * img.stride, w, row, s_row(y + 2), d1_row(y + 2), d2_row(y + 2));
        const float* __restrict s0 = s_row(y - 2);
        const float* __restrict s1 = s_row(y - 1);
        const float* __restrict s2 = s_row(y);
        const float* __restrict s3 = s_row(y + 1);
        const float* __restrict s4 = s_row(y + 2);
        const float* __restrict a0 = d1_row(y - 2);
        const float* __restrict a1 = d1_row(y - 1);
        const float* __restrict a2 = d1_row(y);
        const float* __restrict a3 = d1_row(y + 1);
        const float* __restrict a4 = d1_row(y + 2);
        const float* __restrict b0 = d2_row(y - 2);
        const float* __restrict b1 = d2_row(y - 1);
        const float* __restrict b2 = d2_row(y);
        const float* __restrict b3 = d2_row(y + 1);
        const float* __restrict b4 = d2_row(y + 2);
        float* __restrict o = out.data() + static_cast<std::size_t>(y) * w;
        using namespace ridge;
        // Scalars, not the struct: loads through it would keep the loop scalar.
        const float min_lap = params.min_laplacian, min_ratio = params.min_ratio, floor = params.gradient_floor;
        const int end = w - 2;
#pragma GCC ivdep
        for (int x = 2; x < end; ++x) {
            const float lxx = smooth5(b0[x], b1[x], b2[x], b3[x], b4[x]);
            const float lyy = second5(s0[x], s1[x], s2[x], s3[x], s4[x]);
            const float gx = smooth5(a0[x], a1[x], a2[x], a3[x], a4[x]);
            const float gy = deriv5(s0[x], s1[x], s2[x], s3[x], s4[x]);
            o[x] = ratio_response(lxx, lyy, gx, gy, min_lap, min_ratio, floor);
        }
    }
}

void hessian_at(const GreyView& img, int x, int y, float* hxx, float* hxy, float* hyy, float* gx, float* gy) {
    float ggx, ggy;
    ridge::hessian9(img.data + static_cast<long>(y) * img.stride + x, img.stride, hxx, hxy, hyy, &ggx, &ggy);
    if (gx) *gx = ggx, *gy = ggy;
}

std::vector<RidgePoint> detect_level(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params) {
    RidgeWorkspace ws;
    std::vector<RidgePoint> out;
    detect_level(img, valid, params, ws, out);
    return out;
}

void detect_level(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, RidgeWorkspace& ws,
                  std::vector<RidgePoint>& out) {
    const int w = img.width, h = img.height;
    if (w < 11 || h < 11) return;
    ratio_map(img, params, ws);
    const std::vector<float>& r = ws.ratio;
    // The masks are convex (a homography's view of the image, the ground below a horizon), so a 9x9
    // window lies inside when its four corners do.
    auto usable = [&](int x, int y) {
        const std::uint8_t* a = valid + static_cast<long>(y - 4) * w + x;
        const std::uint8_t* b = valid + static_cast<long>(y + 4) * w + x;
        return a[-4] && a[4] && b[-4] && b[4];
    };
    for (int y = 5; y < h - 5; ++y) {
        const float* row = r.data() + static_cast<std::size_t>(y) * w;
        for (int x = 5; x < w - 5; ++x) {
            const float rc = row[x];
            if (rc <= 0.0f) continue;
            if (valid && !usable(x, y)) continue;
            float hxx, hxy, hyy, gx, gy, nx, ny, strength, t;
            hessian_at(img, x, y, &hxx, &hxy, &hyy, &gx, &gy);
            if (!ridge::ridge_eigen(gx, gy, hxx, hxy, hyy, params, &nx, &ny, &strength, &t)) continue;
            int dx, dy;
            ridge::normal_step(nx, ny, &dx, &dy);
            const float rm = r[static_cast<std::size_t>(y - dy) * w + (x - dx)];
            const float rp = r[static_cast<std::size_t>(y + dy) * w + (x + dx)];
            if (!ridge::is_maximum_across(rc, rm, rp)) continue;
            out.push_back(make_point(x, y, nx, ny, t, strength, rc));
        }
    }
}

GreyImage downsample(const GreyView& img) {
    GreyImage out;
    downsample(img, out);
    return out;
}

void downsample(const GreyView& img, GreyImage& out) {
    out.width = img.width / 2, out.height = img.height / 2;
    out.pixels.resize(static_cast<std::size_t>(out.width) * out.height);
    for (int y = 0; y < out.height; ++y) {
        const std::uint8_t* a = img.data + static_cast<long>(2 * y) * img.stride;
        const std::uint8_t* b = a + img.stride;
        for (int x = 0; x < out.width; ++x)
            out.at(x, y) = static_cast<std::uint8_t>((a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1] + 2) / 4);
    }
}

std::vector<std::uint8_t> downsample_mask(const std::uint8_t* valid, int width, int height) {
    std::vector<std::uint8_t> out;
    downsample_mask(valid, width, height, out);
    return out;
}

void downsample_mask(const std::uint8_t* valid, int width, int height, std::vector<std::uint8_t>& out) {
    const int w = width / 2, h = height / 2;
    out.resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* a = valid + static_cast<long>(2 * y) * width + 2 * x;
            out[static_cast<std::size_t>(y) * w + x] = a[0] && a[1] && a[width] && a[width + 1];
        }
}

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
    std::vector<int> head(static_cast<std::size_t>(gw) * gh, -1), next(n, -1);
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
                    if (std::fabs(std::sin(a.angle - b.angle)) > 0.5f) continue;
                    const float lateral = std::fabs(-dx * std::sin(a.angle) + dy * std::cos(a.angle));
                    if (lateral > 0.5f * static_cast<float>(1 << std::max(a.level, b.level)) + 0.5f) continue;
                    uf.unite(static_cast<int>(i), j);
                }
    }
    // Per chain: principal axis, extent along it, RMS across it, alignment of the point directions.
    std::vector<int> root(n);
    for (std::size_t i = 0; i < n; ++i) root[i] = uf.find(static_cast<int>(i));
    struct Acc {
        double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    };
    std::vector<Acc> acc(n);
    for (std::size_t i = 0; i < n; ++i) {
        auto& c = acc[static_cast<std::size_t>(root[i])];
        const double x = points[i].x, y = points[i].y;
        c.n += 1, c.sx += x, c.sy += y, c.sxx += x * x, c.sxy += x * y, c.syy += y * y;
    }
    struct Shape {
        double mx = 0, my = 0, ax = 1, ay = 0, lo = 1e30, hi = -1e30, align = 0, across = 0;
    };
    std::vector<Shape> shape(n);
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
        s.align += std::fabs(std::cos(points[i].angle) * s.ax + std::sin(points[i].angle) * s.ay);
    }
    std::vector<int> chain_id(n, -1);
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
    std::vector<RidgePoint> kept;
    kept.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int id = chain_id[static_cast<std::size_t>(root[i])];
        if (id < 0) continue;
        kept.push_back(points[i]);
        kept.back().chain = id;
    }
    points = std::move(kept);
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
    std::vector<int> head(static_cast<std::size_t>(gw) * gh, -1), next(points.size(), -1);
    auto cx_of = [&](const RidgePoint& p) { return static_cast<int>((p.x - minx) / cell); };
    auto cy_of = [&](const RidgePoint& p) { return static_cast<int>((p.y - miny) / cell); };
    for (std::size_t i = 0; i < points.size(); ++i) {
        auto& h = head[static_cast<std::size_t>(cy_of(points[i])) * gw + cx_of(points[i])];
        next[i] = h;
        h = static_cast<int>(i);
    }
    std::vector<char> drop(points.size(), 0);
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

std::vector<RidgePoint> detect_ridges(const GreyView& img, const std::uint8_t* valid, const RidgeOptions& options) {
    RidgeWorkspace ws;
    return detect_ridges(img, valid, options, ws);
}

void cpu_detect_levels(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels, RidgeWorkspace& ws,
                       std::vector<RidgePoint>& all) {
    levels = std::clamp(levels, 1, 5);
    GreyView view = img;
    const std::uint8_t* mask = valid;
    for (int k = 0; k < levels; ++k) {
        if (k > 0) {
            if (view.width < 24 || view.height < 24) break;
            // Two buffers per kind, alternating, so a level is built from the previous one.
            GreyImage& next = ws.pyramid[k % 2];
            downsample(view, next);
            if (mask) {
                std::vector<std::uint8_t>& m = ws.pyramid_mask[k % 2];
                downsample_mask(mask, view.width, view.height, m);
                mask = m.data();
            }
            view = next.view();
        }
        const std::size_t first = all.size();
        detect_level(view, mask, params, ws, all);
        to_input_pixels(all, first, k);
    }
}

std::vector<RidgePoint> detect_ridges(const GreyView& img, const std::uint8_t* valid, const RidgeOptions& options, RidgeWorkspace& ws) {
    std::vector<RidgePoint> all;
    cpu_detect_levels(img, valid, options.params, options.levels, ws, all);
    finish_ridges(all, options);
    return all;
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
