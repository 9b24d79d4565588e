#include "lanemap/localizer/birdseye.hpp"

#include "ridge/ridge_impl.hpp"

#include <algorithm>
#include <cmath>

namespace lanemap::loc {

ridge::Band warp_band(const ridge::WarpParams& wp, int w, int h, int height) {
    using ridge::kWarpSpan;
    // The grid sees a band of the camera's rows (below the horizon): convert just that band to grey
    // once, rather than four pixels per sample.
    int vmin = height, vmax = -1;
    auto extend = [&](int c, int r) {
        float u, vv;
        if (!ridge::ground_to_image_raw(wp, static_cast<float>(c), static_cast<float>(r), &u, &vv)) {
            vmin = 0, vmax = height - 1; // part of the grid is behind the camera: take every row
            return;
        }
        vmin = std::min(vmin, static_cast<int>(std::floor(vv)) - 1);
        vmax = std::max(vmax, static_cast<int>(std::ceil(vv)) + 2);
    };
    // The mapping is monotonic over the grid, so its border bounds the band; samples outside the band
    // (should the lens bend it) are marked unseen, never read from unconverted rows.
    for (int c = 0; c <= w + kWarpSpan; c += kWarpSpan) extend(c, 0), extend(c, h - 1);
    for (int r = 0; r < h; r += 8) extend(0, r), extend(w - 1, r);
    return {std::clamp(vmin, 0, height - 1), std::clamp(vmax, 0, height - 1)};
}

void warp_birdseye(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                   const BirdsEyeSpec& spec, BirdsEye& out) {
    const int w = spec.width(), h = spec.height();
    if (out.grey.width != w || out.grey.height != h) {
        out.grey = GreyImage(w, h);
        out.valid.assign(static_cast<std::size_t>(w) * h, 0);
    }
    ridge::WarpParams wp = warp;
    wp.src_width = width, wp.src_height = height;
    using ridge::kWarpSpan;
    const ridge::Band band = warp_band(wp, w, h, height);
    const int vmin = band.vmin, vmax = band.vmax;
    out.source.resize(static_cast<std::size_t>(width) * height);
    for (int y = vmin; y <= vmax; ++y) {
        const std::uint8_t* p = bgr + static_cast<long>(y) * stride;
        std::uint8_t* o = out.source.data() + static_cast<std::size_t>(y) * width;
        for (int x = 0; x < width; ++x) o[x] = static_cast<std::uint8_t>(ridge::paint_grey(p + 3 * x));
    }
    const std::uint8_t* src = out.source.data();
    std::vector<float>& us = out.scratch_u;
    std::vector<float>& vs = out.scratch_v;
    us.resize(static_cast<std::size_t>(w) + kWarpSpan), vs.resize(us.size());
    for (int r = 0; r < h; ++r) {
        std::uint8_t* g = out.grey.pixels.data() + static_cast<std::size_t>(r) * w;
        std::uint8_t* v = out.valid.data() + static_cast<std::size_t>(r) * w;
        const float fr = static_cast<float>(r);
        // Pass 1: source coordinates of the row (anchors once per span, as warp_source computes them).
        float u1 = 0, v1 = 0;
        bool ok1 = ridge::ground_to_image_raw(wp, 0.0f, fr, &u1, &v1);
        for (int c0 = 0; c0 < w; c0 += kWarpSpan) {
            const float u0 = u1, v0 = v1;
            const bool ok0 = ok1;
            ok1 = ridge::ground_to_image_raw(wp, static_cast<float>(c0 + kWarpSpan), fr, &u1, &v1);
            for (int i = 0; i < kWarpSpan; ++i) {
                float u, vv;
                ridge::lerp_source(u0, v0, u1, v1, i, &u, &vv);
                // Unseen pixels get a coordinate that fails the bounds test below.
                us[static_cast<std::size_t>(c0 + i)] = ok0 && ok1 ? u : -1.0f;
                vs[static_cast<std::size_t>(c0 + i)] = vv;
            }
        }
        // Pass 2: fixed-point bilinear samples.
        for (int c = 0; c < w; ++c) {
            const float u = us[static_cast<std::size_t>(c)], vv = vs[static_cast<std::size_t>(c)];
            const bool seen = ridge::sample_seen(u, vv, width, band);
            v[c] = seen;
            g[c] = seen ? ridge::sample_fixed(src, width, ridge::fixed_coord(u), ridge::fixed_coord(vv)) : 0;
        }
    }
}

GreyImage to_grey(const std::uint8_t* bgr, int width, int height, int stride) {
    GreyImage out(width, height);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* p = bgr + static_cast<long>(y) * stride;
        std::uint8_t* o = out.pixels.data() + static_cast<std::size_t>(y) * width;
        for (int x = 0; x < width; ++x) o[x] = static_cast<std::uint8_t>(ridge::paint_grey(p + 3 * x));
    }
    return out;
}

} // namespace lanemap::loc
