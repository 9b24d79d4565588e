#pragma once
// The ridge detector (CPU): bright lines of paint in a grey image. The seed's cascade per pyramid level
// (Laplacian from 5x5 Sobel second derivatives, Laplacian-to-gradient ratio, 9x9 Hessian eigen test,
// one-pixel non-maximum suppression across the ridge), then points linked into chains so that what
// cannot be paint (too short, too curved, a cloud of texture) is dropped. The per-pixel math is in
// the private localizer/src/ridge/ridge_impl.hpp, shared with the CUDA path (ridge_engine.hpp picks one).
#include "lanemap/localizer/ridge_params.hpp"

#include <cstdint>
#include <vector>

namespace lanemap::loc {

/// A grey image seen through a pointer: 8-bit, row stride in bytes.
struct GreyView {
    const std::uint8_t* data = nullptr;
    int width = 0, height = 0, stride = 0;
    std::uint8_t at(int x, int y) const { return data[static_cast<long>(y) * stride + x]; }
};

/// A grey image that owns its pixels.
struct GreyImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> pixels;
    GreyImage() = default;
    GreyImage(int w, int h, std::uint8_t fill = 0) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
    GreyView view() const { return {pixels.data(), width, height, width}; }
    std::uint8_t& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

struct RidgeOptions {
    ridge::Params params;
    /// Pyramid levels searched. Level k finds lines about 2^k..2^(k+2) px wide; 1..5.
    int levels = 2;
    /// Link points into chains and drop chains that cannot be paint.
    bool link = true;
    /// Shortest chain kept, pixels of the input image.
    float min_chain_length = 10.0f;
    /// Straightness: RMS distance of a chain's points from its axis over its length, above this the chain
    /// is too curved (or a cloud). 0..0.5.
    float max_thickness = 0.08f;
    /// Mean |cos| between the points' ridge directions and the chain's axis, below this the chain is
    /// texture, not a line. 0..1.
    float min_alignment = 0.85f;
};

/// One detected ridge point.
struct RidgePoint {
    float x = 0, y = 0;     ///< sub-pixel position, pixels of the input image
    float angle = 0;        ///< direction of the line, radians in (-pi/2, pi/2], image axes (x right, y down)
    float strength = 0;     ///< -lambda_major of the Hessian at its level, grey levels per px^2
    float ratio = 0;        ///< the Laplacian-to-gradient ratio, 1/px
    /// Grey levels at the point's pixel and of the ground either side of the line, 3-4 px of its level
    /// out against and along the ridge normal (which side is which may flip between points), 0..255.
    float centre = 0, flank_minus = 0, flank_plus = 0;
    int level = 0;          ///< pyramid level it was found at
    int chain = -1;         ///< index of its chain after linking, -1 when not linked
};

/// Buffers the detector reuses from frame to frame (no allocation per frame once warm).
struct RidgeWorkspace {
    std::vector<float> ratio, ring;
    GreyImage pyramid[2];
    std::vector<std::uint8_t> pyramid_mask[2];
};

/// Step 1 and 2 of the cascade over a whole image: the ratio map (0 where a pixel fails either
/// threshold; a 2 px border is 0). Exposed for tests and the OpenCV comparison.
std::vector<float> ratio_map(const GreyView& img, const ridge::Params& params);
/// The same into ws.ratio.
void ratio_map(const GreyView& img, const ridge::Params& params, RidgeWorkspace& ws);

/// The 9x9 Hessian (hxx, hxy, hyy) and gradient (gx, gy, optional) at one pixel at least 4 px inside.
void hessian_at(const GreyView& img, int x, int y, float* hxx, float* hxy, float* hyy, float* gx = nullptr, float* gy = nullptr);

/// The cascade on one level (no linking); points in that level's pixels.
/// @param valid optional mask (nonzero = usable pixel) of the same size, convex; pixels whose 9x9
///              window leaves it are not searched.
std::vector<RidgePoint> detect_level(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params);
/// The same, appending to `out`.
void detect_level(const GreyView& img, const std::uint8_t* valid, const ridge::Params& params, RidgeWorkspace& ws,
                  std::vector<RidgePoint>& out);

/// The whole detector: all levels, merged, linked and filtered.
std::vector<RidgePoint> detect_ridges(const GreyView& img, const std::uint8_t* valid, const RidgeOptions& options);
std::vector<RidgePoint> detect_ridges(const GreyView& img, const std::uint8_t* valid, const RidgeOptions& options, RidgeWorkspace& ws);

/// After the levels: merge across levels, then link and filter (when options.link).
void finish_ridges(std::vector<RidgePoint>& points, const RidgeOptions& options);
/// Points [first, end) found at `level`: to pixels of the input image, level recorded.
void to_input_pixels(std::vector<RidgePoint>& points, std::size_t first, int level);
/// A level point from the cascade's results at pixel (x, y): normal, Steger offset, strength, ratio.
RidgePoint make_point(int x, int y, float nx, float ny, float t, float strength, float ratio);

/// The point's grey levels from the cascade's: `minus` is the side against its normal.
void set_flanks(RidgePoint& p, float centre, float minus, float plus);

/// Of points found at several levels near each other, keep the strongest level's.
void suppress_across_levels(std::vector<RidgePoint>& points);

/// Link points into chains (sets RidgePoint::chain) and drop those failing the chain filters.
void link_and_filter(std::vector<RidgePoint>& points, const RidgeOptions& options);

/// Half-size image (2x2 mean) and mask (2x2 all-valid).
GreyImage downsample(const GreyView& img);
void downsample(const GreyView& img, GreyImage& out);
std::vector<std::uint8_t> downsample_mask(const std::uint8_t* valid, int width, int height);
void downsample_mask(const std::uint8_t* valid, int width, int height, std::vector<std::uint8_t>& out);

} // namespace lanemap::loc
