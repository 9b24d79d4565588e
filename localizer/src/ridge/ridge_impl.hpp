#pragma once
// The ridge detector's per-pixel math, written once for the CPU (ridge_cpu.cpp, birdseye.cpp) and
// CUDA (ridge_cuda.cu): filter taps, the Laplacian/gradient ratio test, the Hessian eigen test, the
// non-maximum test across the ridge, the whole candidate test at a pixel, the pyramid's 2x2 step and
// the ground-to-image mapping of the bird's-eye warp. Everything here is a plain function of its
// arguments so both compilers see the same code. Private to the localizer: users see ridge_params.hpp.
#include "lanemap/localizer/ridge_params.hpp"

#include <cmath>
#include <cstdint>

#if defined(__CUDACC__)
#define LANEMAP_HD __host__ __device__ __forceinline__
#else
#define LANEMAP_HD inline
#endif

namespace lanemap::loc::ridge {

// Separable 5-tap Sobel kernels (OpenCV's ksize=5), normalised so that they measure derivatives in
// grey levels per pixel: smoothing (sum 1), first derivative (a ramp of slope 1 gives 1) and second
// derivative (a parabola x^2/2 gives 1). The smoothing is the binomial of variance 1 (sigma 1 px).
constexpr int kTaps5 = 5;
constexpr float kS5[5] = {1 / 16.f, 4 / 16.f, 6 / 16.f, 4 / 16.f, 1 / 16.f};
constexpr float kD1_5[5] = {-1 / 8.f, -2 / 8.f, 0.f, 2 / 8.f, 1 / 8.f};
constexpr float kD2_5[5] = {1 / 4.f, 0.f, -2 / 4.f, 0.f, 1 / 4.f};

// Separable 9-tap kernels for the Hessian (OpenCV's Sobel ksize=9 construction: binomials of order 8,
// differenced), same normalisation; smoothing variance 2 (sigma 1.41 px).
constexpr int kTaps9 = 9;
constexpr float kS9[9] = {1 / 256.f, 8 / 256.f, 28 / 256.f, 56 / 256.f, 70 / 256.f, 56 / 256.f, 28 / 256.f, 8 / 256.f, 1 / 256.f};
constexpr float kD1_9[9] = {-1 / 128.f, -6 / 128.f, -14 / 128.f, -14 / 128.f, 0.f, 14 / 128.f, 14 / 128.f, 6 / 128.f, 1 / 128.f};
constexpr float kD2_9[9] = {1 / 64.f, 4 / 64.f, 4 / 64.f, -4 / 64.f, -10 / 64.f, -4 / 64.f, 4 / 64.f, 4 / 64.f, 1 / 64.f};

/// The 5-tap kernels (kS5, kD1_5, kD2_5) applied to five samples a..e (centre c), in the one order of
/// operations both paths use, so the CPU and the GPU compute the same floats. The taps are written
/// out (device code cannot read host arrays); they are exact binary fractions.
LANEMAP_HD float smooth5(float a, float b, float c, float d, float e) { return 0.0625f * (a + e) + 0.25f * (b + d) + 0.375f * c; }
LANEMAP_HD float deriv5(float a, float b, float /*c*/, float d, float e) { return 0.25f * (d - b) + 0.125f * (e - a); }
LANEMAP_HD float second5(float a, float /*b*/, float c, float /*d*/, float e) { return 0.25f * (a + e) + -0.5f * c; }

/// The 9x9 derivatives at one pixel (p points at it; 4 pixels of margin on every side), using the
/// kernels' symmetry: hxx, hxy, hyy of the Hessian and gx, gy of the gradient. Every sum here is of
/// integers (grey levels times integer taps) below 2^24 in magnitude (at most 256 x 256 x 255), so
/// each float operation is exact and any order of them gives these same floats: the CPU's AVX2
/// version (hessian9_avx2 in ridge_cpu.cpp) sums in another order.
LANEMAP_HD void hessian9(const std::uint8_t* p, int stride, float* hxx, float* hxy, float* hyy, float* gx, float* gy) {
    float s[9], d1[9], d2[9];
    for (int j = 0; j < 9; ++j) {
        const std::uint8_t* q = p + static_cast<long>(j - 4) * stride;
        const float c = q[0];
        const float a1 = static_cast<float>(q[-1] + q[1]), a2 = static_cast<float>(q[-2] + q[2]);
        const float a3 = static_cast<float>(q[-3] + q[3]), a4 = static_cast<float>(q[-4] + q[4]);
        const float b1 = static_cast<float>(q[1] - q[-1]), b2 = static_cast<float>(q[2] - q[-2]);
        const float b3 = static_cast<float>(q[3] - q[-3]), b4 = static_cast<float>(q[4] - q[-4]);
        s[j] = 70.0f * c + 56.0f * a1 + 28.0f * a2 + 8.0f * a3 + a4;        // x 1/256
        d1[j] = 14.0f * (b1 + b2) + 6.0f * b3 + b4;                         // x 1/128
        d2[j] = -10.0f * c - 4.0f * a1 + 4.0f * (a2 + a3) + a4;             // x 1/64
    }
    auto sym_s = [&](const float* v) { return 70.0f * v[4] + 56.0f * (v[3] + v[5]) + 28.0f * (v[2] + v[6]) + 8.0f * (v[1] + v[7]) + (v[0] + v[8]); };
    auto sym_d2 = [&](const float* v) { return -10.0f * v[4] - 4.0f * (v[3] + v[5]) + 4.0f * (v[2] + v[6] + v[1] + v[7]) + (v[0] + v[8]); };
    auto anti_d1 = [&](const float* v) { return 14.0f * (v[5] - v[3] + v[6] - v[2]) + 6.0f * (v[7] - v[1]) + (v[8] - v[0]); };
    *hxx = sym_s(d2) * (1.0f / (256.0f * 64.0f));
    *hyy = sym_d2(s) * (1.0f / (64.0f * 256.0f));
    *hxy = anti_d1(d1) * (1.0f / (128.0f * 128.0f));
    *gx = sym_s(d1) * (1.0f / (256.0f * 128.0f));
    *gy = anti_d1(s) * (1.0f / (128.0f * 256.0f));
}

/// The first two tests of the cascade on the 5x5 Sobel derivatives at one pixel.
/// @return the ratio -L / (|grad| + floor) when the pixel passes both thresholds, else 0.
LANEMAP_HD float ratio_response(float lxx, float lyy, float gx, float gy, float min_laplacian, float min_ratio, float gradient_floor) {
    // Branch-free so that the CPU loop vectorises.
    const float neg_lap = -(lxx + lyy);
    const float r = neg_lap / (sqrtf(gx * gx + gy * gy) + gradient_floor);
    const float keep = static_cast<float>((neg_lap >= min_laplacian) & (r >= min_ratio));
    return keep * r;
}

LANEMAP_HD float ratio_response(float lxx, float lyy, float gx, float gy, const Params& p) {
    return ratio_response(lxx, lyy, gx, gy, p.min_laplacian, p.min_ratio, p.gradient_floor);
}

/// The eigen test on the 9x9 Hessian at one pixel. A bright line has one strongly negative eigenvalue
/// across it and a small one along it, and (Steger's condition) the first derivative across it
/// vanishes within the pixel: the bright side of a step edge has the curvature but not the zero.
/// @param gx, gy the 9x9 gradient at the pixel
/// @param[out] nx, ny unit normal of the ridge (the major eigenvector), pointing to +x when ambiguous
/// @param[out] strength -lambda_major, grey levels per px^2
/// @param[out] offset where along the normal the derivative vanishes, px
/// @return whether the pixel looks like a line
LANEMAP_HD bool ridge_eigen(float gx, float gy, float hxx, float hxy, float hyy, const Params& p, float* nx, float* ny,
                            float* strength, float* offset) {
    const float tr = 0.5f * (hxx + hyy);
    const float d = sqrtf(0.25f * (hxx - hyy) * (hxx - hyy) + hxy * hxy);
    const float l1 = tr - d; // most negative
    const float l2 = tr + d;
    if (-l1 < p.min_strength) return false;
    if (fabsf(l2) > p.max_eigen_ratio * fabsf(l1)) return false;
    // Eigenvector of l1: (hxy, l1 - hxx) or (l1 - hyy, hxy), whichever is better conditioned.
    float ex = hxy, ey = l1 - hxx;
    const float fx = l1 - hyy, fy = hxy;
    if (fx * fx + fy * fy > ex * ex + ey * ey) ex = fx, ey = fy;
    const float n = sqrtf(ex * ex + ey * ey);
    if (n <= 0.0f) {
        // Diagonal Hessian: the normal is an axis.
        ex = hxx < hyy ? 1.0f : 0.0f;
        ey = 1.0f - ex;
    } else {
        ex /= n, ey /= n;
    }
    if (ex < 0.0f || (ex == 0.0f && ey < 0.0f)) ex = -ex, ey = -ey;
    // Second-order model along the normal: f(t) = f0 + g t + l1 t^2 / 2, maximum at t = -g / l1.
    const float t = -(gx * ex + gy * ey) / l1;
    if (fabsf(t) > p.max_offset) return false;
    *nx = ex, *ny = ey, *strength = -l1, *offset = t;
    return true;
}

/// Offset of the neighbour across the ridge: the normal rounded to one of the 8 neighbours.
LANEMAP_HD void normal_step(float nx, float ny, int* dx, int* dy) {
    // tan(22.5 deg) = 0.4142: within that of an axis, step along the axis only.
    *dx = fabsf(nx) > 0.4142f * fabsf(ny) ? (nx > 0 ? 1 : -1) : 0;
    *dy = fabsf(ny) > 0.4142f * fabsf(nx) ? (ny > 0 ? 1 : -1) : 0;
}

/// One-pixel-wide lines: the ratio at the pixel must be a maximum across the ridge. Ties go to the
/// pixel on the minus side so a plateau of two keeps exactly one.
LANEMAP_HD bool is_maximum_across(float r, float r_minus, float r_plus) { return r > r_minus && r >= r_plus; }

/// Whether pixel (x, y) with ratio r could pass is_maximum_across whatever its normal: the normal
/// rounds to one of the four neighbour axes, either way along it. A pixel that fails this fails the
/// real test, so the Hessian need not be computed for it.
LANEMAP_HD bool may_be_maximum_across(const float* ratio, int w, int x, int y, float r) {
    const float* c = ratio + static_cast<long>(y) * w + x;
    const int steps[4] = {1, w, w + 1, w - 1};
    for (int k = 0; k < 4; ++k) {
        const float a = c[-steps[k]], b = c[steps[k]];
        const float hi = a > b ? a : b, lo = a > b ? b : a;
        if (r >= hi && r > lo) return true;
    }
    return false;
}

/// The 5x5 pass at one pixel at least 2 px inside: horizontal taps on rows y-2..y+2, then the vertical
/// ones, in the order the CPU's row-buffered pass (ratio_map) computes them.
/// @return ratio_response of the pixel
LANEMAP_HD float ratio_at(const std::uint8_t* img, int stride, int x, int y, float min_laplacian, float min_ratio,
                          float gradient_floor) {
    float s[5], d1[5], d2[5];
    for (int j = 0; j < 5; ++j) {
        const std::uint8_t* q = img + static_cast<long>(y + j - 2) * stride + x;
        const float a = q[-2], b = q[-1], c = q[0], d = q[1], e = q[2];
        s[j] = smooth5(a, b, c, d, e);
        d1[j] = deriv5(a, b, c, d, e);
        d2[j] = second5(a, b, c, d, e);
    }
    const float lxx = smooth5(d2[0], d2[1], d2[2], d2[3], d2[4]);
    const float lyy = second5(s[0], s[1], s[2], s[3], s[4]);
    const float gx = smooth5(d1[0], d1[1], d1[2], d1[3], d1[4]);
    const float gy = deriv5(s[0], s[1], s[2], s[3], s[4]);
    return ratio_response(lxx, lyy, gx, gy, min_laplacian, min_ratio, gradient_floor);
}

/// What the cascade keeps of a pixel: its ridge normal, Steger offset, strength and ratio, and the
/// grey levels of the line and of the ground either side of it (see flanks_at).
struct Candidate {
    float nx, ny, t, strength, ratio;
    float centre, minus, plus;
};

/// The ground either side of a line at pixel (x, y) with unit normal (nx, ny): the mean grey of the
/// pixels 3 and 4 px out along the normal (rounded to the pixel grid), on the minus and the plus side.
/// Inside the 9x9 window the candidate test has already checked, so always inside the image and mask.
LANEMAP_HD void flanks_at(const std::uint8_t* img, int stride, int x, int y, float nx, float ny, float* minus, float* plus) {
    float m = 0.0f, q = 0.0f;
    for (int d = 3; d <= 4; ++d) {
        const int ox = static_cast<int>(floorf(nx * static_cast<float>(d) + 0.5f));
        const int oy = static_cast<int>(floorf(ny * static_cast<float>(d) + 0.5f));
        m += static_cast<float>(img[static_cast<long>(y - oy) * stride + (x - ox)]);
        q += static_cast<float>(img[static_cast<long>(y + oy) * stride + (x + ox)]);
    }
    *minus = 0.5f * m, *plus = 0.5f * q;
}

/// The tests before the Hessian at pixel (x, y), 5 px or more inside a w x h level: the ratio (already
/// computed for every pixel, row stride w), a possible maximum across, and the 9x9 window inside the
/// mask (valid: optional, row stride w, convex, so its four corners decide).
/// @return the pixel's ratio when it passes, else 0
LANEMAP_HD float candidate_ratio(const std::uint8_t* valid, const float* ratio, int w, int x, int y) {
    const float rc = ratio[static_cast<long>(y) * w + x];
    if (rc <= 0.0f || !may_be_maximum_across(ratio, w, x, y, rc)) return 0.0f;
    if (valid) {
        const std::uint8_t* a = valid + static_cast<long>(y - 4) * w + x;
        const std::uint8_t* b = valid + static_cast<long>(y + 4) * w + x;
        if (!(a[-4] && a[4] && b[-4] && b[4])) return 0.0f;
    }
    return rc;
}

/// The tests after the Hessian (hessian9's outputs): eigen and Steger, the maximum across the
/// ridge, and the flanks. @param img the level's grey pixels, row stride `stride`
LANEMAP_HD bool candidate_finish(const std::uint8_t* img, int stride, const float* ratio, int w, int x, int y, float rc, float hxx,
                                 float hxy, float hyy, float gx, float gy, const Params& p, Candidate* out) {
    float nx, ny, strength, t;
    if (!ridge_eigen(gx, gy, hxx, hxy, hyy, p, &nx, &ny, &strength, &t)) return false;
    int dx, dy;
    normal_step(nx, ny, &dx, &dy);
    const float rm = ratio[static_cast<long>(y - dy) * w + (x - dx)];
    const float rp = ratio[static_cast<long>(y + dy) * w + (x + dx)];
    if (!is_maximum_across(rc, rm, rp)) return false;
    float minus, plus;
    flanks_at(img, stride, x, y, nx, ny, &minus, &plus);
    *out = Candidate{nx, ny, t, strength, rc, static_cast<float>(img[static_cast<long>(y) * stride + x]), minus, plus};
    return true;
}

/// The whole candidate test at pixel (x, y), 5 px or more inside a w x h level: candidate_ratio, the
/// 9x9 Hessian, candidate_finish. @param img the level's grey pixels, row stride `stride`
LANEMAP_HD bool candidate_at(const std::uint8_t* img, int stride, const std::uint8_t* valid, const float* ratio, int w, int x, int y,
                             const Params& p, Candidate* out) {
    const float rc = candidate_ratio(valid, ratio, w, x, y);
    if (rc <= 0.0f) return false;
    float hxx, hxy, hyy, gx, gy;
    hessian9(img + static_cast<long>(y) * stride + x, stride, &hxx, &hxy, &hyy, &gx, &gy);
    return candidate_finish(img, stride, ratio, w, x, y, rc, hxx, hxy, hyy, gx, gy, p, out);
}

/// The pyramid's step at pixel (x, y) of the half-size level: the rounded mean of the 2x2 block.
LANEMAP_HD std::uint8_t downsample_at(const std::uint8_t* in, int stride_in, int x, int y) {
    const std::uint8_t* a = in + static_cast<long>(2 * y) * stride_in + 2 * x;
    const std::uint8_t* b = a + stride_in;
    return static_cast<std::uint8_t>((a[0] + a[1] + b[0] + b[1] + 2) / 4);
}

/// The mask's step: usable when all four pixels of the 2x2 block are.
LANEMAP_HD std::uint8_t downsample_mask_at(const std::uint8_t* in, int stride_in, int x, int y) {
    const std::uint8_t* a = in + static_cast<long>(2 * y) * stride_in + 2 * x;
    // Branch-free (the same value as a chain of &&), so that the CPU loop vectorises.
    return static_cast<std::uint8_t>((a[0] != 0) & (a[1] != 0) & (a[stride_in] != 0) & (a[stride_in + 1] != 0));
}

/// Where the ground under bird's-eye pixel (c, r) appears in the camera image, exactly, for any point
/// (the value means nothing behind the camera, where in_front is false).
/// @return whether the point is within the lens model's field (max_r2)
LANEMAP_HD bool ground_to_image_unchecked(const WarpParams& w, float c, float r, float* u, float* v) {
    const float pz = w.az * c + w.bz * r + w.dz;
    const float xn = (w.ax * c + w.bx * r + w.dx) / pz;
    const float yn = (w.ay * c + w.by * r + w.dy) / pz;
    const float r2 = xn * xn + yn * yn;
    const float radial = 1.0f + r2 * (w.k1 + r2 * (w.k2 + r2 * w.k3));
    const float xd = xn * radial + 2.0f * w.p1 * xn * yn + w.p2 * (r2 + 2.0f * xn * xn);
    const float yd = yn * radial + w.p1 * (r2 + 2.0f * yn * yn) + 2.0f * w.p2 * xn * yn;
    *u = w.fx * xd + w.cx;
    *v = w.fy * yd + w.cy;
    return r2 <= w.max_r2;
}

/// Whether the ground under bird's-eye pixel (c, r) is in front of the camera.
LANEMAP_HD bool in_front(const WarpParams& w, float c, float r) { return w.az * c + w.bz * r + w.dz >= 0.1f; }

/// ground_to_image_unchecked where the point is in front of the camera and within the lens's field.
/// @return false when the point is behind the camera or beyond the field
LANEMAP_HD bool ground_to_image_raw(const WarpParams& w, float c, float r, float* u, float* v) {
    if (!in_front(w, c, r)) return false;
    return ground_to_image_unchecked(w, c, r, u, v);
}

/// Inside the camera image, so that bilinear sampling has its four neighbours.
LANEMAP_HD bool inside_source(const WarpParams& w, float u, float v) {
    return u >= 0.0f && v >= 0.0f && u <= static_cast<float>(w.src_width - 1) && v <= static_cast<float>(w.src_height - 1);
}

/// ground_to_image_raw and inside_source together.
LANEMAP_HD bool ground_to_image(const WarpParams& w, float c, float r, float* u, float* v) {
    return ground_to_image_raw(w, c, r, u, v) && inside_source(w, *u, *v);
}

/// The warp evaluates the lens model exactly every kWarpSpan columns and interpolates linearly in
/// between (along a grid row the mapping is nearly linear: the error is far below a hundredth of a
/// pixel), which makes it several times cheaper. CPU and CUDA both go through warp_source.
constexpr int kWarpSpan = 8;

/// Linear interpolation between the span's anchors, step i of kWarpSpan.
LANEMAP_HD void lerp_source(float u0, float v0, float u1, float v1, int i, float* u, float* v) {
    const float t = static_cast<float>(i) * (1.0f / kWarpSpan);
    *u = u0 + t * (u1 - u0);
    *v = v0 + t * (v1 - v0);
}

/// Source coordinates of bird's-eye pixel (c, r) the way the warp computes them (the CPU computes the
/// anchors once per span; a GPU thread computes its own).
/// @return false when a span anchor is behind the camera
LANEMAP_HD bool warp_coord(const WarpParams& w, int c, int r, float* u, float* v) {
    const int c0 = c - c % kWarpSpan;
    float u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    if (!ground_to_image_raw(w, static_cast<float>(c0), static_cast<float>(r), &u0, &v0)) return false;
    if (!ground_to_image_raw(w, static_cast<float>(c0 + kWarpSpan), static_cast<float>(r), &u1, &v1)) return false;
    lerp_source(u0, v0, u1, v1, c - c0, u, v);
    return true;
}

/// Whether a sample at (u, v) is taken: its 2x2 neighbourhood inside the image and the band.
LANEMAP_HD bool sample_seen(float u, float v, int src_width, const Band& band) {
    return u >= 0.0f && u <= static_cast<float>(src_width - 1) - 1e-3f && v >= static_cast<float>(band.vmin) &&
           v <= static_cast<float>(band.vmax) - 1e-3f;
}

/// The detector's grey level of one BGR pixel: max(R, G). Leaving blue out keeps yellow paint
/// brighter than the concrete around it (in luminance it is darker), white paint stays white.
LANEMAP_HD float paint_grey(const std::uint8_t* bgr) { return static_cast<float>(bgr[1] > bgr[2] ? bgr[1] : bgr[2]); }

/// The warp samples in fixed point (as OpenCV's remap does, finer): coordinates and weights in 1/1024
/// px, the products fit in 32 bits.
constexpr int kSubpixelBits = 10;

/// A source coordinate (>= 0) in fixed point.
LANEMAP_HD int fixed_coord(float u) { return static_cast<int>(u * static_cast<float>(1 << kSubpixelBits) + 0.5f); }

/// Bilinear sample of a grey image at fixed-point (iu, iv); the 2x2 neighbourhood must be inside.
LANEMAP_HD std::uint8_t sample_fixed(const std::uint8_t* grey, int stride, int iu, int iv) {
    constexpr int one = 1 << kSubpixelBits, mask = one - 1;
    const int fx = iu & mask, fy = iv & mask;
    const std::uint8_t* p = grey + static_cast<long>(iv >> kSubpixelBits) * stride + (iu >> kSubpixelBits);
    const int top = p[0] * (one - fx) + p[1] * fx;
    const int bottom = p[stride] * (one - fx) + p[stride + 1] * fx;
    return static_cast<std::uint8_t>((top * (one - fy) + bottom * fy + (1 << (2 * kSubpixelBits - 1))) >> (2 * kSubpixelBits));
}

} // namespace lanemap::loc::ridge
