#pragma once
// The ridge detector's pixel work on a CUDA GPU: the bird's-eye warp, the 5x5 ratio pass, the 9x9
// Hessian with the eigen, Steger and non-maximum tests, and the pyramid. The per-pixel math is
// ridge_impl.hpp, the same code the CPU runs. This header needs no CUDA headers; ridge_dispatch.cpp
// wraps it as a RidgeEngine. Private to the localizer.
#include "lanemap/localizer/ridge_params.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lanemap::loc::cuda {

/// A point as the cascade found it at one level (pixels of that level), for the host to finish.
struct RawPoint {
    int x, y, level;
    float nx, ny, t, strength, ratio;
    float centre, minus, plus;
};

/// Whether a CUDA device can be used; when not, `why` says why.
bool device_available(std::string* why);

/// One GPU pipeline: its own stream, device buffers and pinned host buffers, grown when a larger
/// frame comes and otherwise reused (no allocation per frame). Not thread-safe; one per camera.
class RidgeGpu {
public:
    RidgeGpu();
    ~RidgeGpu();
    RidgeGpu(const RidgeGpu&) = delete;
    RidgeGpu& operator=(const RidgeGpu&) = delete;

    std::string name() const;

    /// The cascade on every level of a grey image; valid is an optional mask of the same size.
    /// Points are appended level by level, each level in row-major order (as the CPU finds them).
    void detect_levels(const std::uint8_t* grey, int width, int height, int stride, const std::uint8_t* valid,
                       const ridge::Params& params, int levels, std::vector<RawPoint>& out);

    /// Warp a BGR frame onto a grid_w x grid_h bird's-eye grid (converting the camera rows in `band`
    /// to grey) and run the cascade on it.
    void warp_detect_levels(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                            ridge::Band band, int grid_w, int grid_h, const ridge::Params& params, int levels,
                            std::vector<RawPoint>& out);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lanemap::loc::cuda
