#pragma once
// The ridge detector's parameters: the cascade's thresholds and the bird's-eye warp as the pixel
// work (CPU or CUDA) receives it. Plain data; the math is private (localizer/src/ridge/ridge_impl.hpp).

namespace lanemap::loc::ridge {

/// Thresholds of the cascade. Units are grey levels (0..255) and pixels of the level being searched.
struct Params {
    /// Minimum of -(Lxx + Lyy), grey levels per px^2: how bright the line must be against its
    /// surroundings. A 3 px wide bar 40 grey levels above the road gives about 11; paint is 20-60.
    float min_laplacian = 6.0f;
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

/// The bird's-eye warp: camera coordinates linear in the output pixel, then the lens, then pixels.
struct WarpParams {
    // P_cam(c, r) = a * c + b * r + d, the camera-frame point of the ground under output pixel (c, r).
    float ax, ay, az, bx, by, bz, dx, dy, dz;
    float fx, fy, cx, cy;       ///< intrinsics, pixels
    float k1, k2, p1, p2, k3;   ///< OpenCV plumb-bob distortion
    int src_width, src_height;  ///< the camera image, pixels
    /// The lens model holds within this squared radius of the undistorted normalised image (where the
    /// radial polynomial stops growing, it folds back: points beyond map into the image, wrongly).
    float max_r2;
};

/// The camera rows the warp converts to grey, [vmin, vmax] (see warp_band in birdseye.hpp).
struct Band {
    int vmin, vmax;
};

} // namespace lanemap::loc::ridge
