#pragma once
// The simulator: a drive with known truth on a lane map, written as a KITTI-layout log (drive_log.hpp).
// Camera frames are rendered from the map's marking lines (dashes by style, real widths) over textured
// asphalt, with slow lighting changes, shadows and distractors (poles, a vehicle ahead); pitch and roll
// follow the suspension; IMU, speed and GNSS carry noise, GNSS with the fitted error model.
#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/gnss_model.hpp"
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lanemap::loc {

struct SimOptions {
    int frames = 300;
    double rate_hz = 10.0;            ///< frames per second (KITTI: 10)
    std::uint64_t seed = 1;
    std::vector<LonLat> route;        ///< waypoints; empty: a random drive
    GnssModel gnss = default_gnss_model();
    CameraModel camera;               ///< image size, intrinsics, mount; see default_sim_camera()
    double cruise_speed = 12.0;       ///< m/s
    bool distractors = true;          ///< shadows, poles, a vehicle ahead
    bool overwrite = false;           ///< replace an existing log lanemap wrote (never anything else)
};

/// 640x360, f = 520 px, 1.4 m up, pitched 2 degrees down, 1.5 m ahead of the rear axle, no distortion.
CameraModel default_sim_camera();

struct SimResult {
    int frames = 0;
    double length_m = 0;
    double gnss_rms = 0; ///< horizontal RMS of the simulated fixes, metres
};

/// Simulates on `world` (a lane map file) and writes the log to `out_dir` (created; written under a
/// temporary name and renamed when complete). progress(done, total) is called per frame.
SimResult simulate(const std::string& world, const std::string& out_dir, const SimOptions& options,
                   const std::function<void(int, int)>& progress = {});

} // namespace lanemap::loc
