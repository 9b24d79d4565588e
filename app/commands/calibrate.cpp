// lanemap calibrate: camera intrinsics and distortion from chessboard photos.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/localizer/calibration.hpp"
#include "lanemap/localizer/image_io.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class CalibrateCommand : public Command {
public:
    std::string name() const override { return "calibrate"; }
    std::string synopsis() const override { return "--chessboard COLSxROWS --square M IMAGES... -o CAM.yaml"; }
    std::string description() const override {
        return "Calibrate a camera from chessboard photos: intrinsics and distortion as OpenCV YAML.\n\n"
               "IMAGES are files or directories (their .jpg/.jpeg/.png files). COLSxROWS counts inner corners\n"
               "(9x6 for a 10x7 board). Photos without the whole board are skipped and listed. The RMS\n"
               "reprojection error is printed. Extrinsics (camera_height, pitch, roll, yaw, offsets) are\n"
               "written with defaults for you to edit.";
    }
    std::vector<OptionSpec> options() const override {
        return {{"chessboard", 0, "COLSxROWS", "inner corners of the board (required)"},
                {"square", 0, "M", "side of a square, metres (required)"},
                {"output", 'o', "CAM.yaml", "the camera file to write"},
                {"overwrite", 0, "", "replace CAM.yaml if it exists"},
                quiet_option(),
                json_option("the result")};
    }
    void setup(const Args& args) override {
        const auto board = args.get("chessboard");
        if (!board) throw UsageError("missing --chessboard COLSxROWS");
        if (std::sscanf(board->c_str(), "%dx%d", &cols_, &rows_) != 2) throw UsageError("--chessboard '" + *board + "' is not COLSxROWS");
        const auto sq = args.get("square");
        if (!sq) throw UsageError("missing --square M");
        try {
            square_ = std::stod(*sq);
        } catch (const std::exception&) {
            throw UsageError("--square '" + *sq + "' is not a number");
        }
        const auto out = args.get("output");
        if (!out) throw UsageError("missing -o CAM.yaml");
        output_ = *out;
        refuse_existing(output_, args);
        images_ = loc::image_files(args.positional());
        if (images_.empty()) throw UsageError("no IMAGES given");
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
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
    int cols_ = 0, rows_ = 0;
    double square_ = 0;
    std::string output_;
    std::vector<std::string> images_;
    bool quiet_ = false, json_ = false;
};

} // namespace

std::unique_ptr<Command> make_calibrate_command() { return std::make_unique<CalibrateCommand>(); }

} // namespace lanemap::cli
