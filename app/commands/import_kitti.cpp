// lanemap import-kitti: a real KITTI raw drive as a drive log that `lanemap localize` replays.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/localizer/kitti_import.hpp"

#include <nlohmann/json.hpp>
#include <osmium/util/progress_bar.hpp>

#include <cmath>
#include <numbers>
#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class ImportKittiCommand : public Command {
public:
    std::string name() const override { return "import-kitti"; }
    std::string synopsis() const override {
        return "DRIVE_DIR -o LOGDIR [--camera 0|1|2|3] [--calib DIR] [--map MAP] [--gnss MODEL] [--seed S] [--copy]";
    }
    std::string description() const override {
        return "Turn a KITTI raw drive (synced+rectified) into a drive log with truth.\n\n"
               "DRIVE_DIR is e.g. 2011_09_26/2011_09_26_drive_0001_sync; the day's calibration files\n"
               "(calib_cam_to_cam.txt, calib_imu_to_velo.txt, calib_velo_to_cam.txt) are read from its parent\n"
               "folder unless --calib names another. LOGDIR gets the frames of the camera (linked, or copied with\n"
               "--copy), camera.yaml (intrinsics of the rectified camera; height, pitch, roll, yaw and offsets\n"
               "from the chain camera <- Velodyne <- IMU, the IMU 0.93 m above the road as KITTI's set-up drawing\n"
               "gives), ground_truth.csv from the RTK OXTS poses (the lane from --map when given) and OXTS records\n"
               "whose position is the truth degraded by the GNSS model (default: the fit to the real comma2k19\n"
               "drive, as `lanemap simulate` uses), speed and yaw rate with the fitted odometry errors. Seeded.";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("LOGDIR", "the log directory to write"),
                {"camera", 0, "N", "which camera: 0, 1 (grey), 2, 3 (colour); default 0"},
                {"calib", 0, "DIR", "folder of the calibration files (default: the drive's parent)"},
                {"map", 0, "MAP", "a lane map to find the true lane on (SpatiaLite or MBTiles)"},
                {"gnss", 0, "MODEL", "GNSS error model (default real; see simulate --help)"},
                {"seed", 0, "S", "random seed of the GNSS and odometry errors (default 1)"},
                {"copy", 0, "", "copy the frames instead of linking them"},
                {"overwrite", 0, "", "replace LOGDIR if it is a log lanemap wrote"},
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        drive_ = one_positional(args, "DRIVE_DIR");
        out_ = required_output(args, "LOGDIR");
        if (const auto c = args.get("camera")) opt_.camera = static_cast<int>(parse_integer(*c, "--camera", 0, 3));
        opt_.calib_dir = args.get("calib").value_or("");
        opt_.map = args.get("map").value_or("");
        if (const auto s = args.get("seed")) opt_.seed = static_cast<std::uint64_t>(parse_integer(*s, "--seed", 0));
        opt_.gnss = loc::parse_gnss_model(args.get("gnss").value_or("real"));
        opt_.copy_frames = args.has("copy");
        opt_.overwrite = args.has("overwrite");
        check_output(out_, args, {drive_, opt_.calib_dir, opt_.map});
        progress_ = show_progress(args);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        osmium::ProgressBar bar(1000, progress_);
        const auto r = loc::import_kitti(drive_, out_, opt_, [&](int done, int total) { bar.update(static_cast<std::size_t>(1000.0 * done / total)); });
        bar.done();
        const double deg = 180.0 / std::numbers::pi;
        if (json_) {
            nlohmann::ordered_json j{{"log", out_}, {"frames", r.frames}, {"length_m", r.length_m}, {"duration_s", r.duration_s},
                                     {"gnss_rms_m", r.gnss_rms}, {"gnss_model", opt_.gnss.source}, {"lanes_found", r.lanes_found},
                                     {"camera", {{"width", r.camera.image_width}, {"height", r.camera.image_height}, {"fx", r.camera.fx},
                                                 {"height_m", r.camera.mount_height}, {"pitch_deg", r.camera.pitch * deg}, {"roll_deg", r.camera.roll * deg},
                                                 {"yaw_deg", r.camera.yaw * deg}, {"x_offset_m", r.camera.x_offset}, {"y_offset_m", r.camera.y_offset}}}};
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr,
                         "lanemap: %s: %d frames, %.0f m in %.1f s; camera %dx%d f=%.1f px, %.2f m up, pitch %.2f deg, roll %.2f deg, yaw %.2f deg; "
                         "GNSS error RMS %.2f m (%s)%s\n",
                         out_.c_str(), r.frames, r.length_m, r.duration_s, r.camera.image_width, r.camera.image_height, r.camera.fx,
                         r.camera.mount_height, r.camera.pitch * deg, r.camera.roll * deg, r.camera.yaw * deg, r.gnss_rms, opt_.gnss.source.c_str(),
                         opt_.map.empty() ? "" : ("; true lane found on " + std::to_string(r.lanes_found) + " frames").c_str());
        }
        return 0;
    }

private:
    std::string drive_, out_;
    loc::KittiImportOptions opt_;
    bool progress_ = false, quiet_ = false, json_ = false;
};

} // namespace

std::unique_ptr<Command> make_import_kitti_command() { return std::make_unique<ImportKittiCommand>(); }

} // namespace lanemap::cli
