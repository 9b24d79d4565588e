// lanemap import-rosbag: a ROS 1 bag as a drive log that `lanemap localize` replays.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/localizer/rosbag_import.hpp"

#include <nlohmann/json.hpp>
#include <osmium/util/progress_bar.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class ImportRosbagCommand : public Command {
public:
    std::string name() const override { return "import-rosbag"; }
    std::string synopsis() const override {
        return "BAG -o LOGDIR --image-topic T --navsat-topic T --camera CAM.yaml [--imu-topic T] [--twist-topic T] [--camera-info-topic T]";
    }
    std::string description() const override {
        return "Turn a ROS 1 bag into a drive log (read with ROS's own bag reader, librosbag-storage).\n\n"
               "Each message of --image-topic (sensor_msgs/Image: mono8, mono16, rgb8, bgr8, rgba8, bgra8,\n"
               "bayer_*8; or sensor_msgs/CompressedImage) becomes a frame; its OXTS record is taken at the frame's\n"
               "time from the other topics: position and fix status from --navsat-topic (sensor_msgs/NavSatFix,\n"
               "its covariance as the stated accuracy), roll, pitch, yaw and the yaw rate from --imu-topic\n"
               "(sensor_msgs/Imu, orientation in ENU; without it level, heading along the fixes' track), the\n"
               "forward speed from --twist-topic (geometry_msgs/TwistStamped; without it from the fixes), and the\n"
               "intrinsics from --camera-info-topic (sensor_msgs/CameraInfo). A bag holds no mounting of the\n"
               "camera and no truth: --camera CAM.yaml gives the mounting (and the intrinsics, if no camera info),\n"
               "and the log has no ground_truth.csv. Times are the messages' header stamps (the recording time\n"
               "where a stamp is unset).";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("LOGDIR", "the log directory to write"),
                {"image-topic", 0, "T", "the camera's images (sensor_msgs/Image or CompressedImage)"},
                {"navsat-topic", 0, "T", "the GNSS fixes (sensor_msgs/NavSatFix)"},
                {"imu-topic", 0, "T", "attitude and rates (sensor_msgs/Imu)"},
                {"twist-topic", 0, "T", "the car's speed (geometry_msgs/TwistStamped)"},
                {"camera-info-topic", 0, "T", "the intrinsics (sensor_msgs/CameraInfo)"},
                {"camera", 0, "CAM.yaml", "the camera's mounting on the car (lanemap calibrate --ground writes one)"},
                {"overwrite", 0, "", "replace LOGDIR if it is a log lanemap wrote"},
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        bag_ = one_positional(args, "BAG");
        out_ = required_output(args, "LOGDIR");
        opt_.image_topic = args.get("image-topic").value_or("");
        opt_.navsat_topic = args.get("navsat-topic").value_or("");
        opt_.imu_topic = args.get("imu-topic").value_or("");
        opt_.twist_topic = args.get("twist-topic").value_or("");
        opt_.camera_info_topic = args.get("camera-info-topic").value_or("");
        opt_.camera = args.get("camera").value_or("");
        if (opt_.image_topic.empty()) throw UsageError("--image-topic is required");
        if (opt_.navsat_topic.empty()) throw UsageError("--navsat-topic is required");
        if (opt_.camera.empty()) throw UsageError("--camera CAM.yaml is required (the camera's mounting on the car; a bag does not hold it)");
        if (!loc::rosbag_supported()) throw InputError("this lanemap was built without ROS bag support (install librosbag-storage-dev and build again)");
        opt_.overwrite = args.has("overwrite");
        check_output(out_, args, {bag_, opt_.camera});
        progress_ = show_progress(args);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        osmium::ProgressBar bar(1000, progress_);
        const auto r = loc::import_rosbag(bag_, out_, opt_, [&](int done, int total) { bar.update(static_cast<std::size_t>(1000.0 * done / std::max(total, 1))); });
        bar.done();
        if (json_) {
            nlohmann::ordered_json j{{"log", out_}, {"frames", r.frames}, {"duration_s", r.duration_s}, {"frames_without_fix", r.frames_without_fix},
                                     {"encoding", r.encoding}, {"intrinsics_from_camera_info", r.intrinsics_from_camera_info},
                                     {"camera", {{"width", r.camera.image_width}, {"height", r.camera.image_height}, {"fx", r.camera.fx}, {"fy", r.camera.fy}}}};
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: %d frames (%s) in %.1f s, %d without a fix; camera %dx%d f=%.1f px%s\n", out_.c_str(), r.frames, r.encoding.c_str(),
                         r.duration_s, r.frames_without_fix, r.camera.image_width, r.camera.image_height, r.camera.fx,
                         r.intrinsics_from_camera_info ? " (from the camera info)" : "");
        }
        return 0;
    }

private:
    std::string bag_, out_;
    loc::RosbagImportOptions opt_;
    bool progress_ = false, quiet_ = false, json_ = false;
};

} // namespace

std::unique_ptr<Command> make_import_rosbag_command() { return std::make_unique<ImportRosbagCommand>(); }

} // namespace lanemap::cli
