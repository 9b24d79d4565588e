#pragma once
// The simulator: a drive with known truth on a lane map, written as a KITTI-layout log (drive_log.hpp).
// Camera frames are ray-cast from a scene built around the route (sim_scene.hpp): the map's marking
// lines painted on the road and what real streets add to them; pitch and roll follow the suspension;
// IMU, speed and GNSS carry noise, GNSS with the fitted error model.
#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/gnss_model.hpp"
#include "lanemap/localizer/sim_faults.hpp"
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
    bool distractors = true;          ///< shadows, poles, trees, cars, crack sealant, a tram track
    /// Frames as hard as a real camera's (sim_scene.hpp, sim_render.hpp): textured asphalt with repair
    /// patches and crack sealant, worn paint with real dash lengths, kerbs, pavements, a tram track,
    /// trees and their shadows, parked cars, clouds, auto-exposure, motion and lens blur, sensor noise.
    /// false: the first simulator's clean frames (flat asphalt, perfect paint), for comparison.
    bool realistic = true;
    /// How far the world's paint lies off the map's lines, metres RMS: a smooth field over 60 m, so a
    /// drive on an OSM-derived map meets the error a real one does (KITTI 0001: median 0.32 m). The
    /// localizer, given the map, sees it as the map's error; 0 (the default): the map is the world.
    double map_error_m = 0.0;
    SimFaults faults;                 ///< faults built into the drive (sim_faults.hpp); none by default
    /// A log simulated before of the same drive (map, seed, frames, scene, camera, map error): its
    /// frames are taken instead of rendered again, for faults that leave the world as it was (GNSS,
    /// IMU, dropped frames, the given map). InputError when it is not that drive or has not every frame.
    std::string frames_from;
    bool overwrite = false;           ///< replace an existing log lanemap wrote (never anything else)
};

/// 640x360, f = 520 px, 1.4 m up, pitched 2 degrees down, 1.5 m ahead of the rear axle, no distortion.
CameraModel default_sim_camera();

struct SimResult {
    int frames = 0;
    double length_m = 0;
    double gnss_rms = 0; ///< horizontal RMS of the simulated fixes, metres
    int dropped = 0;     ///< frames left out of the log (the frames_dropped fault)
    double hidden = 0;   ///< mean share of the road hidden by vehicles (the occlusion fault)
};

/// Simulates on `world` (a lane map file) and writes the log to `out_dir` (created; written under a
/// temporary name and renamed when complete). progress(done, total) is called per frame.
SimResult simulate(const std::string& world, const std::string& out_dir, const SimOptions& options,
                   const std::function<void(int, int)>& progress = {});

} // namespace lanemap::loc
