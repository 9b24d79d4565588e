#pragma once
// The camera's extrinsics from one frame of a straight road, when nothing else is known: the two lines
// of the ego lane meet at the vanishing point, which gives pitch and yaw; the known lane width gives the
// height. Roll cannot be told from one vanishing point and is taken as 0.
#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/lines.hpp"

#include <array>
#include <cstdint>

namespace lanemap::loc {

struct GroundFit {
    CameraModel camera;                  ///< the input intrinsics with camera_height, pitch, yaw set
    std::array<double, 2> vanishing_point{}; ///< undistorted pixels
    Line2 left, right;                   ///< the ego lane's lines, undistorted pixels
};

/// @param bgr a frame (8-bit BGR) with the vehicle driving straight along straight, parallel lines
/// @param intrinsics fx, fy, cx, cy and distortion (from `lanemap calibrate --chessboard`)
/// @param lane_width distance between the two lines, metres (> 0; 3.7 on US highways)
/// Throws InputError when two lane lines cannot be found.
GroundFit fit_ground_from_lanes(const std::uint8_t* bgr, int width, int height, int stride, const CameraModel& intrinsics,
                                double lane_width);

} // namespace lanemap::loc
