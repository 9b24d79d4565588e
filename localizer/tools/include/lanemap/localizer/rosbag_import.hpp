#pragma once
// A ROS 1 bag as a lanemap drive log (drive_log.hpp), read with ROS's own bag reader
// (rosbag_storage, Debian's librosbag-storage-dev): the frames of one image topic (sensor_msgs/Image
// or CompressedImage) as PNGs, and for each frame an OXTS record from the other topics at the frame's
// time: position and fix status from a NavSatFix topic, attitude and yaw rate from an Imu topic (its
// orientation in ENU, rates in the body frame), the forward speed from a TwistStamped topic or else
// from the fixes' track; the intrinsics from a CameraInfo topic when given. A bag has no truth and no
// mounting of the camera: the camera file given (--camera CAM.yaml) holds that.
#include "lanemap/localizer/camera_model.hpp"

#include <functional>
#include <string>

namespace lanemap::loc {

/// Whether this build reads bags (librosbag-storage-dev was found).
bool rosbag_supported();

struct RosbagImportOptions {
    std::string image_topic;       ///< sensor_msgs/Image or sensor_msgs/CompressedImage; required
    std::string navsat_topic;      ///< sensor_msgs/NavSatFix; required
    std::string imu_topic;         ///< sensor_msgs/Imu; optional (without: level, yaw along the track)
    std::string twist_topic;       ///< geometry_msgs/TwistStamped; optional (without: speed from the fixes)
    std::string camera_info_topic; ///< sensor_msgs/CameraInfo; optional (intrinsics from it)
    std::string camera;            ///< CAM.yaml with the camera's mounting (and intrinsics); required
    bool overwrite = false;        ///< replace LOGDIR when it is a log lanemap wrote
};

struct RosbagImportResult {
    int frames = 0;
    int frames_without_fix = 0; ///< frames where the NavSatFix said no fix, or none was within 1 s
    double duration_s = 0;
    std::string encoding;       ///< of the image topic's first frame
    bool intrinsics_from_camera_info = false;
    CameraModel camera;
};

/// Imports `bag` into `out_dir` (written under a temporary name, moved into place when complete).
/// Throws InputError for a bag that cannot be read, a topic that is not in it or has another type, an
/// image encoding that is not understood, a message that ends early, or a drive without frames.
RosbagImportResult import_rosbag(const std::string& bag, const std::string& out_dir, const RosbagImportOptions& options,
                                 const std::function<void(int, int)>& progress = {});

} // namespace lanemap::loc
