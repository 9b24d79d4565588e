// The detector's pixel work on the CPU: the row-buffered 5x5 ratio pass, the candidate test of
// ridge_impl.hpp at every pixel, the pyramid, and the level loop of the CPU engine. Each body is
// inlined into a plain and an AVX2 build (cpu_vector.hpp); the public functions pick one at run time.
#include "lanemap/localizer/ridge.hpp"
#include "lanemap/localizer/ridge_engine.hpp"

#include "cpu_vector.hpp"
#include "ridge_impl.hpp"

#include <algorithm>
#include <cmath>

#if LANEMAP_HAVE_AVX2_PATH
#include <immintrin.h>
#endif

namespace lanemap::loc {
namespace {

#define LANEMAP_BODY [[gnu::always_inline]] inline

#if LANEMAP_HAVE_AVX2_PATH
LANEMAP_TARGET_AVX2 float dot8(__m256 a, __m256 b) {
    const __m256 m = _mm256_mul_ps(a, b);
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(m), _mm256_extractf128_ps(m, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    return _mm_cvtss_f32(_mm_add_ss(s, _mm_shuffle_ps(s, s, 1)));
}

// ridge::hessian9 with the vertical taps first, columns -4..3 of the window as one vector and
// column 4 alone. Its sums are of integers below 2^24, exact in floats in any order (see hessian9),
// so the results are hessian9's to the bit; tests/unit/test_device_parity.cpp checks it.
LANEMAP_TARGET_AVX2 void hessian9_avx2(const std::uint8_t* p, int stride, float* hxx, float* hxy, float* hyy, float* gx, float* gy) {
    // The taps times their denominators (256, 128, 64).
    alignas(32) static constexpr float kS[9] = {1, 8, 28, 56, 70, 56, 28, 8, 1};
    alignas(32) static constexpr float kD1[9] = {-1, -6, -14, -14, 0, 14, 14, 6, 1};
    alignas(32) static constexpr float kD2[9] = {1, 4, 4, -4, -10, -4, 4, 4, 1};
    __m256 ps = _mm256_setzero_ps(), pd1 = _mm256_setzero_ps(), pd2 = _mm256_setzero_ps();
    float ps4 = 0.0f, pd14 = 0.0f, pd24 = 0.0f;
    for (int j = 0; j < 9; ++j) {
        const std::uint8_t* q = p + static_cast<long>(j - 4) * stride - 4;
        const __m256 r = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q))));
        ps = _mm256_add_ps(ps, _mm256_mul_ps(_mm256_set1_ps(kS[j]), r));
        pd1 = _mm256_add_ps(pd1, _mm256_mul_ps(_mm256_set1_ps(kD1[j]), r));
        pd2 = _mm256_add_ps(pd2, _mm256_mul_ps(_mm256_set1_ps(kD2[j]), r));
        const float c = q[8];
        ps4 += kS[j] * c, pd14 += kD1[j] * c, pd24 += kD2[j] * c;
    }
    const __m256 ts = _mm256_load_ps(kS), td1 = _mm256_load_ps(kD1), td2 = _mm256_load_ps(kD2);
    *hxx = (dot8(td2, ps) + kD2[8] * ps4) * (1.0f / (256.0f * 64.0f));
    *hyy = (dot8(ts, pd2) + kS[8] * pd24) * (1.0f / (64.0f * 256.0f));
    *hxy = (dot8(td1, pd1) + kD1[8] * pd14) * (1.0f / (128.0f * 128.0f));
    *gx = (dot8(td1, ps) + kD1[8] * ps4) * (1.0f / (256.0f * 128.0f));
    *gy = (dot8(ts, pd1) + kS[8] * pd14) * (1.0f / (128.0f * 256.0f));
}
#endif

// The 9x9 Hessian of a build: AVX2 or plain.
template <bool Avx2>
LANEMAP_BODY void hessian_of(const std::uint8_t* p, int stride, float* hxx, float* hxy, float* hyy, float* gx, float* gy) {
#if LANEMAP_HAVE_AVX2_PATH
    if constexpr (Avx2) return hessian9_avx2(p, stride, hxx, hxy, hyy, gx, gy);
#endif
    ridge::hessian9(p, stride, hxx, hxy, hyy, gx, gy);
}

// Row-wise horizontal 5-tap passes into three float rows: smoothing, first and second derivative.
LANEMAP_BODY void horizontal5(const std::uint8_t* src, int w, float* row, float* s, float* d1, float* d2) {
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

template <bool Avx2>
LANEMAP_BODY void ratio_map_body(const GreyView& img, const ridge::Params& params, RidgeWorkspace& ws) {
    const int w = img.width, h = img.height;
    std::vector<float>& out = ws.ratio;
    if (w < 9 || h < 9) {
        out.assign(static_cast<std::size_t>(w) * h, 0.0f);
        return;
    }
    // Every pixel is written below but the 2 px border, which is zeroed here (not the whole map).
    out.resize(static_cast<std::size_t>(w) * h);
    std::fill(out.begin(), out.begin() + 2 * w, 0.0f);
    std::fill(out.end() - 2 * w, out.end(), 0.0f);
    for (int y = 2; y < h - 2; ++y) {
        float* o = out.data() + static_cast<std::size_t>(y) * w;
        o[0] = o[1] = o[w - 2] = o[w - 1] = 0.0f;
    }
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

template <bool Avx2>
LANEMAP_BODY void detect_level_body(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, RidgeWorkspace& ws,
                                    std::vector<RidgePoint>& out) {
    const int w = img.width, h = img.height;
    if (w < 11 || h < 11) return;
    ratio_map_body<Avx2>(img, params, ws);
    // Locals, not the structs' members: the pushes into out could alias them, so the compiler would
    // reload them at every pixel.
    const std::uint8_t* data = img.data;
    const int stride = img.stride;
    const float* ratio = ws.ratio.data();
    const ridge::Params p = params;
    for (int y = 5; y < h - 5; ++y) {
        const float* row = ratio + static_cast<std::size_t>(y) * w;
        for (int x = 5; x < w - 5; ++x) {
            // About 5 % of the pixels pass the ratio: skip the rest 8 at a time.
            if (x + 8 <= w - 5) {
                bool any = false;
                for (int i = 0; i < 8; ++i) any |= row[x + i] > 0.0f;
                if (!any) {
                    x += 7;
                    continue;
                }
            }
            const float rc = ridge::candidate_ratio(valid, ratio, w, x, y);
            if (rc <= 0.0f) continue;
            float hxx, hxy, hyy, gx, gy;
            hessian_of<Avx2>(data + static_cast<long>(y) * stride + x, stride, &hxx, &hxy, &hyy, &gx, &gy);
            ridge::Candidate c;
            if (!ridge::candidate_finish(data, stride, ratio, w, x, y, rc, hxx, hxy, hyy, gx, gy, p, &c)) continue;
            out.push_back(make_point(x, y, c.nx, c.ny, c.t, c.strength, c.ratio));
            set_flanks(out.back(), c.centre, c.minus, c.plus);
        }
    }
}

template <bool Avx2>
LANEMAP_BODY void downsample_body(const GreyView& img, GreyImage& out) {
    out.width = img.width / 2, out.height = img.height / 2;
    out.pixels.resize(static_cast<std::size_t>(out.width) * out.height);
    for (int y = 0; y < out.height; ++y) {
        std::uint8_t* o = out.pixels.data() + static_cast<std::size_t>(y) * out.width;
        for (int x = 0; x < out.width; ++x) o[x] = ridge::downsample_at(img.data, img.stride, x, y);
    }
}

template <bool Avx2>
LANEMAP_BODY void downsample_mask_body(const std::uint8_t* valid, int width, int height, std::vector<std::uint8_t>& out) {
    const int w = width / 2, h = height / 2;
    out.resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
        std::uint8_t* o = out.data() + static_cast<std::size_t>(y) * w;
        for (int x = 0; x < w; ++x) o[x] = ridge::downsample_mask_at(valid, width, x, y);
    }
}

template <bool Avx2>
LANEMAP_BODY void detect_levels_body(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels,
                                     RidgeWorkspace& ws, std::vector<RidgePoint>& all) {
    levels = std::clamp(levels, 1, 5);
    GreyView view = img;
    const std::uint8_t* mask = valid;
    for (int k = 0; k < levels; ++k) {
        if (k > 0) {
            if (view.width < 24 || view.height < 24) break;
            // Two buffers per kind, alternating, so a level is built from the previous one.
            GreyImage& next = ws.pyramid[k % 2];
            downsample_body<Avx2>(view, next);
            if (mask) {
                std::vector<std::uint8_t>& m = ws.pyramid_mask[k % 2];
                downsample_mask_body<Avx2>(mask, view.width, view.height, m);
                mask = m.data();
            }
            view = next.view();
        }
        const std::size_t first = all.size();
        detect_level_body<Avx2>(view, mask, params, ws, all);
        to_input_pixels(all, first, k);
    }
}

// One plain and one AVX2 build of a body, and the public function that picks one.
#if LANEMAP_HAVE_AVX2_PATH
#define LANEMAP_TWO_BUILDS(name, params, args)                                                                                   \
    void name##_plain params { name##_body<false> args; }                                                                               \
    LANEMAP_TARGET_AVX2 void name##_avx2 params { name##_body<true> args; }                                                            \
    void name##_run params {                                                                                                     \
        if (vector_path::avx2()) return name##_avx2 args;                                                                         \
        name##_plain args;                                                                                                       \
    }
#else
#define LANEMAP_TWO_BUILDS(name, params, args)                                                                                   \
    void name##_run params { name##_body<false> args; }
#endif

LANEMAP_TWO_BUILDS(ratio_map, (const GreyView& img, const ridge::Params& params, RidgeWorkspace& ws), (img, params, ws))
LANEMAP_TWO_BUILDS(detect_level,
                   (const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, RidgeWorkspace& ws,
                    std::vector<RidgePoint>& out),
                   (img, valid, params, ws, out))
LANEMAP_TWO_BUILDS(downsample, (const GreyView& img, GreyImage& out), (img, out))
LANEMAP_TWO_BUILDS(downsample_mask, (const std::uint8_t* valid, int width, int height, std::vector<std::uint8_t>& out),
                   (valid, width, height, out))
LANEMAP_TWO_BUILDS(detect_levels,
                   (const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels, RidgeWorkspace& ws,
                    std::vector<RidgePoint>& all),
                   (img, valid, params, levels, ws, all))

} // namespace

std::vector<float> ratio_map(const GreyView& img, const ridge::Params& params) {
    RidgeWorkspace ws;
    ratio_map(img, params, ws);
    return std::move(ws.ratio);
}

void ratio_map(const GreyView& img, const ridge::Params& params, RidgeWorkspace& ws) { ratio_map_run(img, params, ws); }

void hessian_at(const GreyView& img, int x, int y, float* hxx, float* hxy, float* hyy, float* gx, float* gy) {
    float ggx, ggy;
    const std::uint8_t* p = img.data + static_cast<long>(y) * img.stride + x;
#if LANEMAP_HAVE_AVX2_PATH
    if (vector_path::avx2())
        hessian9_avx2(p, img.stride, hxx, hxy, hyy, &ggx, &ggy);
    else
#endif
        ridge::hessian9(p, img.stride, hxx, hxy, hyy, &ggx, &ggy);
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
    detect_level_run(img, valid, params, ws, out);
}

GreyImage downsample(const GreyView& img) {
    GreyImage out;
    downsample(img, out);
    return out;
}

void downsample(const GreyView& img, GreyImage& out) { downsample_run(img, out); }

std::vector<std::uint8_t> downsample_mask(const std::uint8_t* valid, int width, int height) {
    std::vector<std::uint8_t> out;
    downsample_mask(valid, width, height, out);
    return out;
}

void downsample_mask(const std::uint8_t* valid, int width, int height, std::vector<std::uint8_t>& out) {
    downsample_mask_run(valid, width, height, out);
}

std::vector<RidgePoint> detect_ridges(const GreyView& img, const std::uint8_t* valid, const RidgeOptions& options) {
    RidgeWorkspace ws;
    return detect_ridges(img, valid, options, ws);
}

void cpu_detect_levels(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, int levels, RidgeWorkspace& ws,
                       std::vector<RidgePoint>& all) {
    detect_levels_run(img, valid, params, levels, ws, all);
}

std::vector<RidgePoint> detect_ridges(const GreyView& img, const std::uint8_t* valid, const RidgeOptions& options, RidgeWorkspace& ws) {
    std::vector<RidgePoint> all;
    cpu_detect_levels(img, valid, options.params, options.levels, ws, all);
    finish_ridges(all, options);
    return all;
}

} // namespace lanemap::loc
