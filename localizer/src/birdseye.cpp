#include "lanemap/localizer/birdseye.hpp"

#include "ridge/cpu_vector.hpp"
#include "ridge/ridge_impl.hpp"

#if LANEMAP_HAVE_AVX2_PATH
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lanemap::loc {

ridge::Band warp_band(const ridge::WarpParams& wp, int w, int h, int height) {
    using ridge::kWarpSpan;
    // The grid sees a band of the camera's rows (below the horizon): convert just that band to grey
    // once, rather than four pixels per sample.
    int vmin = height, vmax = -1;
    auto extend = [&](int c, int r) {
        float u, vv;
        if (!ridge::in_front(wp, static_cast<float>(c), static_cast<float>(r))) {
            vmin = 0, vmax = height - 1; // part of the grid is behind the camera: take every row
            return;
        }
        if (!ridge::ground_to_image_unchecked(wp, static_cast<float>(c), static_cast<float>(r), &u, &vv)) {
            // Beyond the lens's field: not seen. What is seen near it lies towards the image's edge,
            // the bottom for the grid's near row, the top for its far one.
            if (r == 0)
                vmin = 0;
            else
                vmax = height - 1;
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

namespace {

// Pass 2 of a row, plain: fixed-point bilinear samples where seen.
void sample_row(const float* us, const float* vs, int first, int n, const std::uint8_t* src, int width, const ridge::Band& band,
                std::uint8_t* g, std::uint8_t* v) {
    for (int c = first; c < n; ++c) {
        const float u = us[c], vv = vs[c];
        const bool seen = ridge::sample_seen(u, vv, width, band);
        v[c] = seen;
        g[c] = seen ? ridge::sample_fixed(src, width, ridge::fixed_coord(u), ridge::fixed_coord(vv)) : 0;
    }
}

#if LANEMAP_HAVE_AVX2_PATH
// The same for 8 pixels with AVX2 gathers: sample_seen, fixed_coord and sample_fixed lane by lane (the
// same float compares and roundings, the same integer products). The 2x2 neighbourhood is one 32-bit
// load per row (the source has 4 bytes of padding).
struct Sampler8 {
    __m256 zero, umax, vmin, vmax, scale, half;
    __m256i m, vone, bytes, stride, round;
    const int* base;
};

LANEMAP_TARGET_AVX2 inline Sampler8 make_sampler8(const std::uint8_t* src, int width, const ridge::Band& band) {
    constexpr int one = 1 << ridge::kSubpixelBits, mask = one - 1;
    return {_mm256_setzero_ps(),
            _mm256_set1_ps(static_cast<float>(width - 1) - 1e-3f),
            _mm256_set1_ps(static_cast<float>(band.vmin)),
            _mm256_set1_ps(static_cast<float>(band.vmax) - 1e-3f),
            _mm256_set1_ps(static_cast<float>(one)),
            _mm256_set1_ps(0.5f),
            _mm256_set1_epi32(mask),
            _mm256_set1_epi32(one),
            _mm256_set1_epi32(0xff),
            _mm256_set1_epi32(width),
            _mm256_set1_epi32(1 << (2 * ridge::kSubpixelBits - 1)),
            reinterpret_cast<const int*>(src)};
}

LANEMAP_TARGET_AVX2 inline void sample8(const Sampler8& s, __m256 u, __m256 vv, std::uint8_t* g, std::uint8_t* v) {
    const __m256 seen_f = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(u, s.zero, _CMP_GE_OQ), _mm256_cmp_ps(u, s.umax, _CMP_LE_OQ)),
                                        _mm256_and_ps(_mm256_cmp_ps(vv, s.vmin, _CMP_GE_OQ), _mm256_cmp_ps(vv, s.vmax, _CMP_LE_OQ)));
    const __m256i seen = _mm256_castps_si256(seen_f);
    // Unseen lanes sample pixel 0 (any address inside), then give 0.
    const __m256i iu = _mm256_and_si256(_mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(u, s.scale), s.half)), seen);
    const __m256i iv = _mm256_and_si256(_mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(vv, s.scale), s.half)), seen);
    const __m256i fx = _mm256_and_si256(iu, s.m), fy = _mm256_and_si256(iv, s.m);
    const __m256i idx = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srai_epi32(iv, ridge::kSubpixelBits), s.stride),
                                         _mm256_srai_epi32(iu, ridge::kSubpixelBits));
    const __m256i t = _mm256_i32gather_epi32(s.base, idx, 1);
    const __m256i b = _mm256_i32gather_epi32(s.base, _mm256_add_epi32(idx, s.stride), 1);
    const __m256i gx = _mm256_sub_epi32(s.vone, fx), gy = _mm256_sub_epi32(s.vone, fy);
    const __m256i top = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(t, s.bytes), gx),
                                         _mm256_mullo_epi32(_mm256_and_si256(_mm256_srli_epi32(t, 8), s.bytes), fx));
    const __m256i bottom = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(b, s.bytes), gx),
                                            _mm256_mullo_epi32(_mm256_and_si256(_mm256_srli_epi32(b, 8), s.bytes), fx));
    __m256i r = _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(top, gy), _mm256_mullo_epi32(bottom, fy)), s.round);
    r = _mm256_and_si256(_mm256_srli_epi32(r, 2 * ridge::kSubpixelBits), seen);
    const __m128i r16 = _mm_packus_epi32(_mm256_castsi256_si128(r), _mm256_extracti128_si256(r, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(g), _mm_packus_epi16(r16, r16));
    const __m256i s1 = _mm256_and_si256(seen, _mm256_set1_epi32(1));
    const __m128i s16 = _mm_packus_epi32(_mm256_castsi256_si128(s1), _mm256_extracti128_si256(s1, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(v), _mm_packus_epi16(s16, s16));
}

// A row's spans, one 8-lane vector each (kWarpSpan is 8): lerp_source's t * (u1 - u0) + u0 lane by
// lane (no FMA on this target: the same roundings), sampled at once. Returns the first pixel left
// undone (the last, partial span).
LANEMAP_TARGET_AVX2 int warp_row_avx2(const float* au, const float* av, const std::uint8_t* front, int w, const Sampler8& s,
                                      std::uint8_t* g, std::uint8_t* v) {
    static_assert(ridge::kWarpSpan == 8, "one vector a span");
    const __m256 steps = _mm256_mul_ps(_mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_ps(1.0f / ridge::kWarpSpan));
    const int full = w / ridge::kWarpSpan;
    for (int k = 0; k < full; ++k) {
        std::uint8_t* gk = g + k * ridge::kWarpSpan;
        std::uint8_t* vk = v + k * ridge::kWarpSpan;
        if (!(front[k] && front[k + 1])) {
            std::memset(gk, 0, ridge::kWarpSpan), std::memset(vk, 0, ridge::kWarpSpan);
            continue;
        }
        const __m256 u0 = _mm256_set1_ps(au[k]), v0 = _mm256_set1_ps(av[k]);
        const __m256 u = _mm256_add_ps(u0, _mm256_mul_ps(steps, _mm256_sub_ps(_mm256_set1_ps(au[k + 1]), u0)));
        const __m256 vv = _mm256_add_ps(v0, _mm256_mul_ps(steps, _mm256_sub_ps(_mm256_set1_ps(av[k + 1]), v0)));
        sample8(s, u, vv, gk, vk);
    }
    return full * ridge::kWarpSpan;
}
#endif

// The warp's body, inlined into a plain and an AVX2 build (warp_birdseye picks one at run time), so
// that the compiler vectorises the grey conversion and the span interpolation for each target.
template <bool Avx2>
[[gnu::always_inline]] inline void warp_rows(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& wp,
                                             const ridge::Band& band, BirdsEye& out) {
    using ridge::kWarpSpan;
    const int w = out.grey.width, h = out.grey.height;
    // 4 bytes of padding: the AVX2 sampler reads a 2x2 neighbourhood as two 32-bit words.
    out.source.resize(static_cast<std::size_t>(width) * height + 4);
    const int spans = (w + kWarpSpan - 1) / kWarpSpan, stride_a = spans + 1;
    out.anchor_u.resize(static_cast<std::size_t>(stride_a) * h), out.anchor_v.resize(out.anchor_u.size());
    out.anchor_front.resize(out.anchor_u.size());
    // Pass 0: every row's span anchors (as warp_coord computes them), and from them the columns of
    // each camera row that some sample may read: a grid row maps to a curve across the image, so the
    // far rows see only the middle of theirs. Only those pixels are converted to grey (the samples
    // interpolate between anchors, inside their box; a pixel's margin covers the rounding).
    out.row_lo.assign(static_cast<std::size_t>(height), width), out.row_hi.assign(static_cast<std::size_t>(height), -1);
    int* __restrict lo = out.row_lo.data();
    int* __restrict hi = out.row_hi.data();
    for (int r = 0; r < h; ++r) {
        float* __restrict au = out.anchor_u.data() + static_cast<std::size_t>(r) * stride_a;
        float* __restrict av = out.anchor_v.data() + static_cast<std::size_t>(r) * stride_a;
        std::uint8_t* __restrict front = out.anchor_front.data() + static_cast<std::size_t>(r) * stride_a;
        const float fr = static_cast<float>(r);
        for (int k = 0; k <= spans; ++k) {
            const float c = static_cast<float>(k * kWarpSpan);
            const bool field = ridge::ground_to_image_unchecked(wp, c, fr, &au[k], &av[k]);
            front[k] = ridge::in_front(wp, c, fr) && field;
        }
        float umin = 1e30f, umax = -1e30f, vlo = 1e30f, vhi = -1e30f;
        for (int k = 0; k < spans; ++k) {
            if (!(front[k] && front[k + 1])) continue;
            umin = std::min({umin, au[k], au[k + 1]}), umax = std::max({umax, au[k], au[k + 1]});
            vlo = std::min({vlo, av[k], av[k + 1]}), vhi = std::max({vhi, av[k], av[k + 1]});
        }
        if (umin > umax) continue;
        const int c0 = static_cast<int>(std::clamp(std::floor(umin) - 1.0f, 0.0f, static_cast<float>(width - 1)));
        const int c1 = static_cast<int>(std::clamp(std::floor(umax) + 2.0f, 0.0f, static_cast<float>(width - 1)));
        const int y0 = static_cast<int>(std::clamp(std::floor(vlo) - 1.0f, static_cast<float>(band.vmin), static_cast<float>(band.vmax)));
        const int y1 = static_cast<int>(std::clamp(std::floor(vhi) + 2.0f, static_cast<float>(band.vmin), static_cast<float>(band.vmax)));
        for (int y = y0; y <= y1; ++y) lo[y] = std::min(lo[y], c0), hi[y] = std::max(hi[y], c1);
    }
    for (int y = band.vmin; y <= band.vmax; ++y) {
        const int x0 = lo[y], n = hi[y] - x0 + 1; // locals: the loop below vectorises
        const std::uint8_t* __restrict p = bgr + static_cast<long>(y) * stride + 3L * x0;
        std::uint8_t* __restrict o = out.source.data() + static_cast<std::size_t>(y) * width + x0;
        for (int x = 0; x < n; ++x) o[x] = static_cast<std::uint8_t>(ridge::paint_grey(p + 3 * x));
    }
    const std::uint8_t* src = out.source.data();
    std::vector<float>& us = out.scratch_u;
    std::vector<float>& vs = out.scratch_v;
    us.resize(static_cast<std::size_t>(spans) * kWarpSpan), vs.resize(us.size());
#if LANEMAP_HAVE_AVX2_PATH
    [[maybe_unused]] Sampler8 sampler;
    if constexpr (Avx2) sampler = make_sampler8(src, width, band);
#endif
    for (int r = 0; r < h; ++r) {
        std::uint8_t* g = out.grey.pixels.data() + static_cast<std::size_t>(r) * w;
        std::uint8_t* v = out.valid.data() + static_cast<std::size_t>(r) * w;
        const float* __restrict au = out.anchor_u.data() + static_cast<std::size_t>(r) * stride_a;
        const float* __restrict av = out.anchor_v.data() + static_cast<std::size_t>(r) * stride_a;
        const std::uint8_t* __restrict front = out.anchor_front.data() + static_cast<std::size_t>(r) * stride_a;
        int first = 0;
#if LANEMAP_HAVE_AVX2_PATH
        // AVX2: each span interpolated and sampled in registers.
        if constexpr (Avx2) first = warp_row_avx2(au, av, front, w, sampler, g, v);
#endif
        // Pass 1: source coordinates of the row (what is left of it): the interpolation between its
        // anchors, a loop the compiler vectorises.
        for (int k = first / kWarpSpan; k < spans; ++k) {
            const bool ok = front[k] && front[k + 1];
            float* __restrict uo = us.data() + static_cast<std::size_t>(k) * kWarpSpan;
            float* __restrict vo = vs.data() + static_cast<std::size_t>(k) * kWarpSpan;
            for (int i = 0; i < kWarpSpan; ++i) {
                float u, vv;
                ridge::lerp_source(au[k], av[k], au[k + 1], av[k + 1], i, &u, &vv);
                // Unseen pixels get a coordinate that fails the bounds test below.
                uo[i] = ok ? u : -1.0f;
                vo[i] = vv;
            }
        }
        // Pass 2: fixed-point bilinear samples.
        sample_row(us.data(), vs.data(), first, w, src, width, band, g, v);
    }
}

void warp_plain(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& wp, const ridge::Band& band,
                BirdsEye& out) {
    warp_rows<false>(bgr, width, height, stride, wp, band, out);
}

#if LANEMAP_HAVE_AVX2_PATH
LANEMAP_TARGET_AVX2 void warp_avx2(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& wp,
                                   const ridge::Band& band, BirdsEye& out) {
    warp_rows<true>(bgr, width, height, stride, wp, band, out);
}
#endif

} // namespace

void warp_birdseye(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                   const BirdsEyeSpec& spec, BirdsEye& out) {
    const int w = spec.width(), h = spec.height();
    if (out.grey.width != w || out.grey.height != h) {
        out.grey = GreyImage(w, h);
        out.valid.assign(static_cast<std::size_t>(w) * h, 0);
    }
    ridge::WarpParams wp = warp;
    wp.src_width = width, wp.src_height = height;
    const ridge::Band band = warp_band(wp, w, h, height);
#if LANEMAP_HAVE_AVX2_PATH
    if (vector_path::avx2()) return warp_avx2(bgr, width, height, stride, wp, band, out);
#endif
    warp_plain(bgr, width, height, stride, wp, band, out);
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
