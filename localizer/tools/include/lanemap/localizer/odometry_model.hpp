#pragma once
// What wheel speed and a yaw-rate gyro get wrong, fitted from a real drive against its fused pose:
// the simulator draws a drive's odometry errors from it, and the localizer's odometry noise is set
// no lower than it.
#include <cstdint>
#include <string>

namespace lanemap::loc {

struct OdometryModel {
    double speed_scale_error = 0; ///< wheel-speed scale error of a drive (|scale - 1|), fraction
    double speed_noise = 0;       ///< per-sample speed noise, m/s
    double gyro_bias = 0;         ///< yaw-rate bias, rad/s (its magnitude)
    double gyro_noise = 0;        ///< yaw-rate noise averaged over 0.1 s (one 10 Hz record), rad/s
    std::string source;
};

/// The model fitted from comma2k19 Example_1 (see fit_odometry_model; test_gnss re-fits it).
OdometryModel default_odometry_model();

struct OdometryFit {
    OdometryModel model;
    double speed_scale = 1;  ///< CAN speed / fused speed (least squares)
    double gyro_bias = 0;    ///< signed, rad/s (counter-clockwise positive)
    int speed_samples = 0, gyro_samples = 0;
};

/// Fits from a comma2k19-style directory: can_speed.csv (t_boot_s, speed_mps), imu_gyro.csv
/// (t_boot_s, w_forward, w_right, w_down) and pose_fused.csv (ECEF position and velocity). Speed:
/// CAN against the fused horizontal speed (above 2 m/s), scale by least squares and the residual's
/// spread. Yaw rate: -w_down against the fused heading's rate (the velocity's direction differenced
/// over 0.5 s), bias the mean residual, noise the spread of the residual averaged over 0.1 s. Throws
/// InputError.
OdometryFit fit_odometry_model(const std::string& dir);

/// One drive's lasting odometry errors drawn from the model: the wheel-speed scale (1 + error) and the
/// gyro bias (rad/s). Seeded apart from everything else a drive draws, so the rest of a log does not
/// change with them; the simulator and import-kitti draw the same for the same seed.
struct DriveOdometryErrors {
    double speed_scale = 1.0, gyro_bias = 0.0;
};
DriveOdometryErrors draw_drive_errors(const OdometryModel& model, std::uint64_t seed);

} // namespace lanemap::loc
