#pragma once
// The ground plane seen by the camera: the ground homography from the calibration plus the vehicle's
// roll and pitch of the moment, and the bird's-eye grid that the detector searches.
#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/ridge_params.hpp"

#include <array>
#include <optional>

namespace lanemap::loc {

/// The bird's-eye view: a metric grid on the ground in the vehicle frame (x forward, y left).
/// Row 0 is the far edge (x = x_max), column 0 the left edge (y = +half_width).
struct BirdsEyeSpec {
    double resolution = 0.05; ///< metres per pixel, > 0
    double x_min = 5.0;       ///< nearest distance, metres ahead of the vehicle origin
    double x_max = 35.0;      ///< farthest distance, metres, > x_min
    double half_width = 8.0;  ///< metres each side, > 0

    int width() const;  ///< columns
    int height() const; ///< rows
    /// Ground point (metres) of a (sub)pixel position.
    std::array<double, 2> to_ground(double col, double row) const;
};

/// Ground-to-image geometry for one frame. Angles of the vehicle come from the IMU (radians; roll
/// positive right side down, pitch positive nose down, the OXTS conventions) and add to the mount's.
class GroundHomography {
public:
    GroundHomography(const CameraModel& camera, double vehicle_roll = 0.0, double vehicle_pitch = 0.0);

    /// Undistorted normalised camera coordinates of ground point (x, y) in the vehicle frame, metres;
    /// nullopt when it is behind the camera.
    std::optional<std::array<double, 2>> ground_to_normalized(double x, double y) const;
    /// Image pixel (distortion applied) of a ground point; nullopt behind the camera.
    std::optional<std::array<double, 2>> ground_to_image(double x, double y) const;
    /// Ground point under an image pixel (distortion removed); nullopt above the horizon.
    std::optional<std::array<double, 2>> image_to_ground(double u, double v) const;
    /// Ground point along undistorted normalised camera coordinates; nullopt above the horizon.
    std::optional<std::array<double, 2>> normalized_to_ground(double xn, double yn) const;
    /// The per-pixel warp parameters of a bird's-eye grid (see ridge_impl.hpp).
    ridge::WarpParams warp(const BirdsEyeSpec& spec) const;
    /// Row of the horizon at the image centre column, pixels (undistorted).
    double horizon_row() const;

    const CameraModel& camera() const { return camera_; }
    /// Camera-from-vehicle rotation, row major.
    const std::array<double, 9>& rotation() const { return R_; }

private:
    CameraModel camera_;
    std::array<double, 9> R_{};
    std::array<double, 3> t_{}; ///< -R * camera position
};

/// Camera-from-vehicle rotation for the given angles (radians), row major: yaw about the vertical,
/// then pitch about the camera's x axis, then roll about its optical axis.
std::array<double, 9> camera_rotation(double roll, double pitch, double yaw);

/// Undistort one image pixel to normalised coordinates (iterative inverse of the plumb-bob model).
std::array<double, 2> undistort_point(const CameraModel& camera, double u, double v);

} // namespace lanemap::loc
