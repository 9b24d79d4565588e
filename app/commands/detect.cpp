// lanemap detect: lane-marking points in camera images (the ridge detector).
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/output_guard.hpp"

#include <cerrno>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace lanemap::cli {
namespace {

namespace fs = std::filesystem;

void write_csv(const std::string& path, const std::vector<loc::Detection>& dets) {
    write_text_file(path, [&](std::FILE* f) {
        std::fprintf(f, "u,v,x,y,angle,strength\n");
        for (const auto& d : dets) {
            if (std::isnan(d.x))
                std::fprintf(f, "%.2f,%.2f,,,%.4f,%.2f\n", d.u, d.v, d.angle, d.strength);
            else
                std::fprintf(f, "%.2f,%.2f,%.3f,%.3f,%.4f,%.2f\n", d.u, d.v, d.x, d.y, d.angle, d.strength);
        }
    });
}

void paint(loc::RasterImage& img, int u, int v, int radius, const std::uint8_t* colour) {
    for (int y = v - radius; y <= v + radius; ++y)
        for (int x = u - radius; x <= u + radius; ++x) {
            if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
            std::uint8_t* p = img.row(y) + static_cast<std::size_t>(x) * img.channels;
            for (int c = 0; c < img.channels; ++c) p[c] = colour[c];
        }
}

class DetectCommand : public Command {
public:
    std::string name() const override { return "detect"; }
    std::string synopsis() const override { return "IMAGE... [--calib CAM.yaml] -o POINTS.csv [--overlay OUT.png] [--mask OUT.png]"; }
    std::string description() const override {
        return "Find lane-marking points in camera images with the ridge detector.\n\n"
               "With --calib the image is projected to the ground (bird's-eye view) and x,y are metres in the\n"
               "vehicle frame (x ahead, y left); without it the detector works in the image plane below the\n"
               "horizon and x,y are empty. POINTS.csv columns: u,v (image pixels), x,y (metres), angle\n"
               "(radians: the line's direction, in the vehicle frame with --calib, else in the image with y\n"
               "down), strength (ridge contrast, grey levels per px^2). IMAGE may be a directory; with more\n"
               "than one image, -o, --overlay and --mask name directories that get NAME.csv, NAME.png.";
    }
    std::vector<OptionSpec> options() const override {
        return {{"calib", 0, "CAM.yaml", "camera model (OpenCV YAML, from `lanemap calibrate`)"},
                output_option("POINTS.csv", "the points (a directory for several images)"),
                {"overlay", 0, "OUT.png", "the image with the points drawn on it"},
                {"mask", 0, "OUT.png", "a binary mask of the detected pixels"},
                {"horizon", 0, "ROW", "image plane: ignore rows above ROW (default: estimated from the lines)"},
                {"resolution", 0, "M", "bird's-eye grid, metres per pixel (default 0.05)"},
                {"range", 0, "NEAR,FAR", "bird's-eye extent ahead, metres (default 5,35)"},
                {"half-width", 0, "M", "bird's-eye extent to each side, metres (default 8)"},
                {"device", 0, "cpu|cuda|auto", "where the pixel work runs (default auto: the GPU when there is one)"},
                {"overwrite", 0, "", "replace existing outputs"},
                quiet_option(),
                json_option("a per-image summary")};
    }
    void setup(const Args& args) override {
        images_ = loc::image_files(args.positional());
        if (images_.empty()) throw UsageError("no IMAGE given");
        for (const auto& i : images_)
            if (!fs::is_regular_file(i)) throw InputError("image '" + i + "' does not exist");
        output_ = required_output(args, "POINTS.csv");
        overlay_ = args.get("overlay").value_or("");
        mask_ = args.get("mask").value_or("");
        many_ = images_.size() > 1;
        if (many_) {
            for (const std::string* d : {&output_, &overlay_, &mask_})
                if (!d->empty() && fs::exists(*d) && !fs::is_directory(*d))
                    throw UsageError("with several images '" + *d + "' must be a directory");
        }
        inputs_ = images_;
        if (const auto c = args.get("calib")) inputs_.push_back(*c);
        refuse_same_outputs({output_, overlay_, mask_});
        if (!many_) {
            // Every output checked before the first is written: no CSV left behind when the overlay
            // cannot be written.
            for (const std::string* f : {&output_, &overlay_, &mask_})
                if (!f->empty()) {
                    check_output(*f, args, inputs_);
                    AtomicFile::check_target(*f);
                }
        }
        overwrite_ = args.has("overwrite");
        if (const auto c = args.get("calib")) camera_ = loc::CameraModel::load(*c);
        if (const auto h = args.get("horizon")) options_.horizon_row = static_cast<int>(parse_integer(*h, "--horizon", std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
        if (const auto r = args.get("resolution")) options_.birdseye.resolution = parse_positive(*r, "--resolution");
        if (const auto w = args.get("half-width")) options_.birdseye.half_width = parse_positive(*w, "--half-width");
        if (const auto r = args.get("range")) {
            double a = 0, b = 0;
            if (std::sscanf(r->c_str(), "%lf,%lf", &a, &b) != 2 || !(a >= 0) || !(b > a))
                throw UsageError("--range '" + *r + "' is not NEAR,FAR with 0 <= NEAR < FAR (metres)");
            options_.birdseye.x_min = a, options_.birdseye.x_max = b;
        }
        if (camera_ && options_.birdseye.width() * static_cast<double>(options_.birdseye.height()) > 4e7)
            throw UsageError("the bird's-eye grid is too large; raise --resolution or shrink --range/--half-width");
        options_.device = loc::parse_device(args.get("device").value_or("auto"));
        loc::require_device(options_.device);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        if (many_)
            for (const std::string* d : {&output_, &overlay_, &mask_})
                if (!d->empty()) fs::create_directories(*d);
        loc::Detector detector(options_, camera_);
        nlohmann::ordered_json summary = nlohmann::ordered_json::array();
        double total_ms = 0;
        std::size_t done = 0;
        try {
            for (const auto& path : images_) {
                detect_one(detector, path, summary, total_ms);
                ++done;
            }
        } catch (const Error& e) {
            if (done == 0) throw;
            throw InputError(std::string(e.what()) + " (the outputs of the " + std::to_string(done) + " image(s) before it, up to '" +
                             fs::path(images_[done - 1]).stem().string() + "', are written; the rest are not)");
        }
        if (json_) std::cout << summary.dump(2) << "\n";
        else if (!quiet_ && many_) std::fprintf(stderr, "lanemap: %zu images, %.1f ms per image\n", images_.size(), total_ms / static_cast<double>(images_.size()));
        return 0;
    }

private:
    void detect_one(loc::Detector& detector, const std::string& path, nlohmann::ordered_json& summary, double& total_ms) {
        const auto img = loc::load_bgr(path);
        const auto t0 = std::chrono::steady_clock::now();
        const auto dets = detector.detect(img.pixels.data(), img.width, img.height, img.stride());
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        total_ms += ms;
        const std::string stem = fs::path(path).stem().string();
        const std::string csv = many_ ? (fs::path(output_) / (stem + ".csv")).string() : output_;
        const std::string ovl = overlay_.empty() ? "" : many_ ? (fs::path(overlay_) / (stem + ".png")).string() : overlay_;
        const std::string msk = mask_.empty() ? "" : many_ ? (fs::path(mask_) / (stem + ".png")).string() : mask_;
        if (many_)
            for (const std::string* f : {&csv, &ovl, &msk}) {
                if (f->empty()) continue;
                refuse_output_over_input(*f, inputs_);
                if (!overwrite_ && fs::exists(*f)) throw InputError("'" + *f + "' exists (use --overwrite to replace it)");
            }
        write_csv(csv, dets);
        if (!overlay_.empty()) {
            loc::RasterImage ov = img;
            for (const auto& d : dets) {
                const unsigned h = static_cast<unsigned>(d.chain) * 2654435761u;
                const std::uint8_t col[3] = {static_cast<std::uint8_t>(64 + (h >> 8) % 192), static_cast<std::uint8_t>(64 + (h >> 16) % 192), 255};
                paint(ov, static_cast<int>(std::lround(d.u)), static_cast<int>(std::lround(d.v)), 1, col);
            }
            save_png(ovl, ov);
        }
        if (!mask_.empty()) {
            loc::RasterImage m;
            m.width = img.width, m.height = img.height, m.channels = 1;
            m.pixels.assign(static_cast<std::size_t>(m.width) * m.height, 0);
            const std::uint8_t white[1] = {255};
            for (const auto& d : dets) paint(m, static_cast<int>(std::lround(d.u)), static_cast<int>(std::lround(d.v)), 0, white);
            save_png(msk, m);
        }
        summary.push_back({{"image", path}, {"points", dets.size()}, {"ms", ms}, {"device", detector.device_name()},
                           {"horizon_row", detector.has_camera() ? nlohmann::ordered_json() : nlohmann::ordered_json(detector.last_horizon())}});
        if (!quiet_ && !json_) std::fprintf(stderr, "lanemap: %s: %zu points (%.1f ms)\n", path.c_str(), dets.size(), ms);
    }

    std::vector<std::string> images_, inputs_;
    std::string output_, overlay_, mask_;
    bool many_ = false, overwrite_ = false, quiet_ = false, json_ = false;
    std::optional<loc::CameraModel> camera_;
    loc::DetectorOptions options_;
};

} // namespace

std::unique_ptr<Command> make_detect_command() { return std::make_unique<DetectCommand>(); }

} // namespace lanemap::cli
