#pragma once
// The ridge detector's per-pixel math, written once for the CPU path (ridge.cpp) and the CUDA path
// (cuda/ridge.cu): filter taps, the Laplacian/gradient ratio test, the Hessian eigen test, the
// non-maximum test across the ridge and the ground-to-image mapping of the bird's-eye warp.
// Everything here is a plain function of its arguments so both compilers see the same code.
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

/// Thresholds of the cascade. Units are grey levels (0..255) and pixels of the level being searched.
struct Params {
    /// Minimum of -(Lxx + Lyy), grey levels per px^2: how bright the line must be against its
    /// surroundings. A 3 px wide bar 40 grey levels above the road gives about 11.
    float min_laplacian = 3.0f;
    /// Minimum of -L / (|grad| + gradient_floor), 1/px. For a ridge, |grad|/|L| estimates the distance to
    /// its centre, so 0.5 keeps pixels within about 2 px of the centre line.
    float min_ratio = 0.5f;
    /// Gradient noise floor, grey levels per px, so flat bright spots do not divide by zero.
    float gradient_floor = 1.0f;
    /// Drop pixels whose Hessian eigenvalues are nearly equal: |lambda_minor| / |lambda_major| above
    /// this (blobs, dash corners, texture). 0..1.
    float max_eigen_ratio = 0.5f;
    /// Minimum of -lambda_major of the 9x9 Hessian, grey levels per px^2 (> 0): faint ridges are
    /// texture and worn paint.
    float min_strength = 8.0f;
    /// Steger's test: the centre of the line (where the derivative across it vanishes) must lie
    /// within this of the pixel, px.
    float max_offset = 0.7f;
};

/// The first two tests of the cascade on the 5x5 Sobel derivatives at one pixel.
/// @return the ratio -L / (|grad| + floor) when the pixel passes both thresholds, else 0.
LANEMAP_HD float ratio_response(float lxx, float lyy, float gx, float gy, const Params& p) {
    const float neg_lap = -(lxx + lyy);
    if (neg_lap < p.min_laplacian) return 0.0f;
    const float r = neg_lap / (sqrtf(gx * gx + gy * gy) + p.gradient_floor);
    return r >= p.min_ratio ? r : 0.0f;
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

/// The bird's-eye warp: camera coordinates linear in the output pixel, then the lens, then pixels.
struct WarpParams {
    // P_cam(c, r) = a * c + b * r + d, the camera-frame point of the ground under output pixel (c, r).
    float ax, ay, az, bx, by, bz, dx, dy, dz;
    float fx, fy, cx, cy;       ///< intrinsics, pixels
    float k1, k2, p1, p2, k3;   ///< OpenCV plumb-bob distortion
    int src_width, src_height;  ///< the camera image, pixels
};

/// Where the ground under bird's-eye pixel (c, r) appears in the camera image.
/// @return false when the point is behind the camera or outside the image (with a 1 px border)
LANEMAP_HD bool ground_to_image(const WarpParams& w, float c, float r, float* u, float* v) {
    const float pz = w.az * c + w.bz * r + w.dz;
    if (pz < 0.1f) return false;
    const float xn = (w.ax * c + w.bx * r + w.dx) / pz;
    const float yn = (w.ay * c + w.by * r + w.dy) / pz;
    const float r2 = xn * xn + yn * yn;
    const float radial = 1.0f + r2 * (w.k1 + r2 * (w.k2 + r2 * w.k3));
    const float xd = xn * radial + 2.0f * w.p1 * xn * yn + w.p2 * (r2 + 2.0f * xn * xn);
    const float yd = yn * radial + w.p1 * (r2 + 2.0f * yn * yn) + 2.0f * w.p2 * xn * yn;
    *u = w.fx * xd + w.cx;
    *v = w.fy * yd + w.cy;
    return *u >= 0.0f && *v >= 0.0f && *u <= static_cast<float>(w.src_width - 1) && *v <= static_cast<float>(w.src_height - 1);
}

/// Grey level of a BGR image at (u, v), bilinear; (u, v) inside [0, w-1] x [0, h-1].
/// Grey is (B + 2G + R) / 4, which keeps yellow paint bright against asphalt.
LANEMAP_HD float sample_grey(const std::uint8_t* bgr, int width, int height, int stride, float u, float v) {
    int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
    u0 = u0 > width - 2 ? width - 2 : u0;
    v0 = v0 > height - 2 ? height - 2 : v0;
    const float fu = u - static_cast<float>(u0), fv = v - static_cast<float>(v0);
    const std::uint8_t* p = bgr + static_cast<long>(v0) * stride + 3 * u0;
    const std::uint8_t* q = p + stride;
    const float g00 = static_cast<float>(p[0] + 2 * p[1] + p[2]);
    const float g01 = static_cast<float>(p[3] + 2 * p[4] + p[5]);
    const float g10 = static_cast<float>(q[0] + 2 * q[1] + q[2]);
    const float g11 = static_cast<float>(q[3] + 2 * q[4] + q[5]);
    const float top = g00 + fu * (g01 - g00), bottom = g10 + fu * (g11 - g10);
    return 0.25f * (top + fv * (bottom - top));
}

} // namespace lanemap::loc::ridge
