#pragma once
// Intrinsics and distortion from chessboard photos (OpenCV's calibrateCamera).
#include "lanemap/localizer/camera_model.hpp"

#include <string>
#include <vector>

namespace lanemap::loc {

struct CalibrationResult {
    CameraModel camera;
    double rms = 0.0;                 ///< RMS reprojection error, pixels
    std::vector<std::string> used;    ///< images whose corners were found
    std::vector<std::string> skipped; ///< images without a full chessboard, or of another size than most
};

/// @param images paths of photos of one camera (all the same size)
/// @param cols, rows inner corners of the chessboard (9x6 for the usual 10x7 board)
/// @param square side of a square, metres (> 0)
/// Throws InputError on unreadable images or fewer than 3 usable photos.
CalibrationResult calibrate_chessboard(const std::vector<std::string>& images, int cols, int rows, double square);

} // namespace lanemap::loc
