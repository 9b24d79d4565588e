#pragma once
// The camera: intrinsics, distortion, and where it sits on the vehicle. Read and written as OpenCV
// FileStorage YAML, the format calibration tools already produce.
#include <array>
#include <string>

namespace lanemap::loc {

struct CameraModel {
    int image_width = 0, image_height = 0; ///< pixels
    double fx = 0, fy = 0, cx = 0, cy = 0; ///< pinhole intrinsics, pixels
    std::array<double, 5> distortion{}; ///< k1, k2, p1, p2, k3 (OpenCV's plumb-bob model)
    // Camera-to-vehicle extrinsics. Vehicle frame: x forward, y left, z up, origin on the ground
    // below the rear axle.
    double mount_height = 1.5; ///< camera height above the ground, metres, > 0
    double pitch = 0.0;    ///< radians, positive looking down
    double roll = 0.0;     ///< radians
    double yaw = 0.0;      ///< radians, positive to the left
    double x_offset = 0.0; ///< metres forward of the vehicle origin
    double y_offset = 0.0; ///< metres left of it

    /// The model for frames of width x height pixels: a file may be for another size (a resized
    /// recording), so the intrinsics scale with the width.
    CameraModel for_image(int width, int height) const;

    /// Throws lanemap::InputError when the file is missing or lacks the intrinsics.
    static CameraModel load(const std::string& path);
    /// Writes atomically.
    void save(const std::string& path) const;
};

} // namespace lanemap::loc
