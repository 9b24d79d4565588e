#pragma once
// A real KITTI raw drive as a lanemap drive log (drive_log.hpp): the rectified frames of one camera,
// the camera model from the day's calibration, the OXTS poses as the truth, and OXTS records whose
// position is that truth degraded by a GNSS error model (so that the localizer has a realistic prior
// and the RTK truth stays the judge).
//
// The camera's pose on the car comes from KITTI's chain rectified camera <- camera 0 <- Velodyne <-
// IMU (calib_cam_to_cam.txt, calib_velo_to_cam.txt, calib_imu_to_velo.txt). The vehicle frame of the
// log is the IMU's (x forward, y left, z up) moved down to the road: the OXTS positions are the IMU's,
// so the truth needs no lever arm. The IMU's height above the road is not in the calibration files; it
// is 0.93 m in KITTI's set-up drawing (Geiger, Lenz, Stiller, Urtasun: "Vision meets Robotics: the
// KITTI dataset", IJRR 2013, Fig. 3: Velodyne 1.73 m, cameras 1.65 m, GPS/IMU 0.93 m above the road).
#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/gnss_model.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace lanemap::loc {

/// KITTI's IMU height above the road, metres (IJRR 2013, Fig. 3).
inline constexpr double kKittiImuHeight = 0.93;

/// One KITTI calibration file: "key: numbers" lines. Throws InputError naming the file (and line) when
/// it is missing or a value is not a finite number; `get` throws naming the missing key or a count
/// other than `count`.
class KittiCalibFile {
public:
    explicit KittiCalibFile(const std::string& path);
    const std::vector<double>& get(const std::string& key, std::size_t count) const;
    const std::string& path() const { return path_; }

private:
    std::string path_;
    std::map<std::string, std::vector<double>> values_;
};

/// The camera model of rectified camera `camera` (0..3) on the car, from the three calibration files
/// in `calib_dir`: intrinsics from P_rect_0N (no distortion: the frames are rectified), the image
/// size from S_rect_0N, and height, pitch, roll, yaw and offsets from the chain above.
CameraModel kitti_camera(const std::string& calib_dir, int camera, double imu_height = kKittiImuHeight);

struct KittiImportOptions {
    int camera = 0;              ///< 0, 1 (grey), 2, 3 (colour)
    std::string calib_dir;       ///< empty: the drive folder's parent (KITTI's own layout)
    GnssModel gnss = default_gnss_model();
    std::uint64_t seed = 1;
    std::string map;             ///< a lane map (SpatiaLite or MBTiles) to find the true lane on; may be empty
    bool copy_frames = false;    ///< copy the PNGs instead of linking them
    bool overwrite = false;      ///< replace LOGDIR when it is a log lanemap wrote
};

struct KittiImportResult {
    int frames = 0;
    double length_m = 0, duration_s = 0;
    double gnss_rms = 0;         ///< horizontal RMS of the degraded fixes against the truth, metres
    int lanes_found = 0;         ///< frames whose true lane the map told (0 without a map)
    CameraModel camera;
};

/// Imports `drive_dir` (…/2011_09_26_drive_0001_sync) into `out_dir` (written under a temporary name
/// and moved into place when complete). Throws InputError on a missing calibration file, a drive
/// without frames, frames and OXTS records that do not pair up, or a bad record, naming the file.
KittiImportResult import_kitti(const std::string& drive_dir, const std::string& out_dir, const KittiImportOptions& options,
                               const std::function<void(int, int)>& progress = {});

} // namespace lanemap::loc
