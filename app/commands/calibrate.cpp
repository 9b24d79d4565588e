// lanemap calibrate: camera intrinsics and distortion from chessboard photos.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/localizer/calibration.hpp"
#include "lanemap/localizer/ground_calibration.hpp"
#include "lanemap/localizer/image_io.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <numbers>
#include <iostream>

namespace lanemap::cli {
namespace {

class CalibrateCommand : public Command {
public:
    std::string name() const override { return "calibrate"; }
    std::string synopsis() const override {
        return "--chessboard COLSxROWS --square M IMAGES... -o CAM.yaml\n"
               "       lanemap calibrate --ground IMAGE --lane-width M --calib CAM.yaml -o CAM_OUT.yaml";
    }
    std::string description() const override {
        return "Calibrate a camera from chessboard photos: intrinsics and distortion as OpenCV YAML.\n\n"
               "IMAGES are files or directories (their .jpg/.jpeg/.png files). COLSxROWS counts inner corners\n"
               "(9x6 for a 10x7 board). Photos without the whole board are skipped and listed. The RMS\n"
               "reprojection error is printed. Extrinsics (camera_height, pitch, roll, yaw, offsets) are\n"
               "written with defaults for you to edit.\n\n"
               "With --ground, the extrinsics instead: from one frame of a straight road with the car along\n"
               "its lane, the lane's two lines give the vanishing point (pitch and yaw) and the known lane\n"
               "width gives the camera height; roll is set to 0. The intrinsics come from --calib.";
    }
    std::vector<OptionSpec> options() const override {
        return {{"chessboard", 0, "COLSxROWS", "inner corners of the board"},
                {"square", 0, "M", "side of a square, metres"},
                {"ground", 0, "IMAGE", "a straight-road frame: fit the extrinsics"},
                {"lane-width", 0, "M", "with --ground: width of the lane, metres (e.g. 3.7)"},
                {"calib", 0, "CAM.yaml", "with --ground: the intrinsics"},
                output_option("CAM.yaml", "the camera file to write"),
                overwrite_option("CAM.yaml"),
                quiet_option(),
                json_option("the result")};
    }
    void setup(const Args& args) override {
        const auto out0 = args.get("output");
        if (!out0) throw UsageError("missing -o CAM.yaml");
        if (const auto g = args.get("ground")) {
            ground_ = *g;
            const auto lw = args.get("lane-width");
            const auto cal = args.get("calib");
            if (!lw) throw UsageError("--ground needs --lane-width M");
            if (!cal) throw UsageError("--ground needs --calib CAM.yaml (the intrinsics)");
            lane_width_ = parse_positive(*lw, "--lane-width");
            intrinsics_ = loc::CameraModel::load(*cal);
            output_ = *out0;
            check_output(output_, args, {ground_, *cal});
            if (!args.positional().empty()) throw UsageError("--ground takes no other IMAGES");
            quiet_ = args.has("quiet");
            json_ = args.has("json");
            return;
        }
        const auto board = args.get("chessboard");
        if (!board) throw UsageError("missing --chessboard COLSxROWS (or --ground IMAGE)");
        // Inner corners per row and column: a real board has a few to a few dozen (OpenCV's corner
        // search grows with their product and never ends on absurd sizes).
        char extra = 0;
        if (std::sscanf(board->c_str(), "%dx%d%c", &cols_, &rows_, &extra) != 2 || cols_ < 2 || rows_ < 2 || cols_ > 100 || rows_ > 100)
            throw UsageError("--chessboard '" + printable(*board) + "' is not COLSxROWS with 2 to 100 inner corners each");
        const auto sq = args.get("square");
        if (!sq) throw UsageError("missing --square M");
        square_ = parse_positive(*sq, "--square");
        if (square_ > 10) throw UsageError("--square '" + printable(*sq) + "' is not a square size in metres (0 to 10)");
        output_ = *out0;
        images_ = loc::image_files(args.positional());
        check_output(output_, args, images_);
        if (images_.empty()) throw UsageError("no IMAGES given");
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        if (!ground_.empty()) return run_ground();
        const auto r = loc::calibrate_chessboard(images_, cols_, rows_, square_);
        r.camera.save(output_);
        if (json_) {
            nlohmann::ordered_json j{{"output", output_}, {"rms_px", r.rms}, {"used", r.used}, {"skipped", r.skipped},
                                     {"fx", r.camera.fx}, {"fy", r.camera.fy}, {"cx", r.camera.cx}, {"cy", r.camera.cy},
                                     {"distortion", r.camera.distortion}};
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: RMS reprojection error %.3f px from %zu images (%zu without the full board)\n",
                         output_.c_str(), r.rms, r.used.size(), r.skipped.size());
        }
        return 0;
    }

private:
    int run_ground() {
        const auto img = loc::load_bgr(ground_);
        const auto fit = loc::fit_ground_from_lanes(img.pixels.data(), img.width, img.height, img.stride(), intrinsics_, lane_width_);
        fit.camera.save(output_);
        constexpr double deg = 180.0 / std::numbers::pi;
        if (json_) {
            nlohmann::ordered_json j{{"output", output_}, {"pitch_deg", fit.camera.pitch * deg}, {"yaw_deg", fit.camera.yaw * deg},
                                     {"camera_height_m", fit.camera.mount_height},
                                     {"vanishing_point", {fit.vanishing_point[0], fit.vanishing_point[1]}}};
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: pitch %.2f deg, yaw %.2f deg, camera height %.2f m (vanishing point %.1f, %.1f)\n",
                         output_.c_str(), fit.camera.pitch * deg, fit.camera.yaw * deg, fit.camera.mount_height,
                         fit.vanishing_point[0], fit.vanishing_point[1]);
        }
        return 0;
    }

    std::string ground_;
    double lane_width_ = 0;
    loc::CameraModel intrinsics_;
    int cols_ = 0, rows_ = 0;
    double square_ = 0;
    std::string output_;
    std::vector<std::string> images_;
    bool quiet_ = false, json_ = false;
};

} // namespace

std::unique_ptr<Command> make_calibrate_command() { return std::make_unique<CalibrateCommand>(); }

} // namespace lanemap::cli
