// The detector's pixel work on the CPU: the row-buffered 5x5 ratio pass, the candidate test of
// ridge_impl.hpp at every pixel, the pyramid, and the level loop of the CPU engine.
#include "lanemap/localizer/ridge.hpp"
#include "lanemap/localizer/ridge_engine.hpp"

#include "ridge_impl.hpp"

#include <algorithm>
#include <cmath>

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
    for (int y = 5; y < h - 5; ++y)
        for (int x = 5; x < w - 5; ++x) {
            ridge::Candidate c;
            if (!ridge::candidate_at(img.data, img.stride, valid, ws.ratio.data(), w, x, y, params, &c)) continue;
            out.push_back(make_point(x, y, c.nx, c.ny, c.t, c.strength, c.ratio));
            set_flanks(out.back(), c.centre, c.minus, c.plus);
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
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) out.at(x, y) = ridge::downsample_at(img.data, img.stride, x, y);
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
        for (int x = 0; x < w; ++x) out[static_cast<std::size_t>(y) * w + x] = ridge::downsample_mask_at(valid, width, x, y);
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

} // namespace lanemap::loc
