#pragma once
// The bird's-eye view: the camera image resampled onto a metric ground grid, grey, in one pass.
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/ridge.hpp"

#include <cstdint>
#include <vector>

namespace lanemap::loc {

struct BirdsEye {
    GreyImage grey;                 ///< the ground grid, BirdsEyeSpec layout
    std::vector<std::uint8_t> valid; ///< 1 where the ground pixel is seen by the camera
    std::vector<std::uint8_t> source; ///< scratch: the camera rows the grid sees, in grey
    std::vector<float> scratch_u, scratch_v; ///< scratch: a row's source coordinates
    std::vector<float> anchor_u, anchor_v;   ///< scratch: every row's span anchors
    std::vector<std::uint8_t> anchor_front;  ///< scratch: whether each anchor is in view (in front, within the lens field)
    std::vector<int> row_lo, row_hi;         ///< scratch: per camera row, the columns some sample may read
};

/// The camera rows a grid of w x h pixels sees (the warp converts only those to grey), for a camera
/// image of `height` rows.
ridge::Band warp_band(const ridge::WarpParams& warp, int w, int h, int height);

/// Warp a BGR camera image (8-bit, 3 channels, row stride in bytes) onto the grid.
/// @param warp from GroundHomography::warp for the same spec
void warp_birdseye(const std::uint8_t* bgr, int width, int height, int stride, const ridge::WarpParams& warp,
                   const BirdsEyeSpec& spec, BirdsEye& out);

/// Grey conversion of a BGR image with the detector's weights (max(R, G), see ridge::paint_grey).
GreyImage to_grey(const std::uint8_t* bgr, int width, int height, int stride);

} // namespace lanemap::loc
