// The ridge detector on the six real TuSimple frames (image plane, no calibration): pixel precision and
// lane recall against the ground-truth masks, printed per frame, with floors.
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/image_io.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

namespace {

namespace fs = std::filesystem;
using namespace lanemap::loc;

const fs::path kDir = fs::path(LANEMAP_DATA_DIR) / "camera" / "tusimple";

struct FrameScore {
    std::size_t detections = 0, precise = 0;
    int lanes = 0, found = 0;
    double precision() const { return detections ? static_cast<double>(precise) / static_cast<double>(detections) : 0.0; }
    double recall() const { return lanes ? static_cast<double>(found) / lanes : 0.0; }
};

cv::Mat as_mat(const RasterImage& m) { return cv::Mat(m.height, m.width, CV_8UC1, const_cast<std::uint8_t*>(m.pixels.data())); }

// Precision: a detection is right within 3 px of a mask pixel. Recall: a lane is found when detections lie
// within 5 px of it on at least 20 % of the rows it spans (the masks bridge the gaps between dashes).
FrameScore score(const std::vector<Detection>& dets, const RasterImage& binary, const RasterImage& instance) {
    FrameScore s;
    cv::Mat dist;
    cv::Mat background = as_mat(binary) == 0;
    cv::distanceTransform(background, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    s.detections = dets.size();
    for (const auto& d : dets) {
        const int u = std::clamp(static_cast<int>(std::lround(d.u)), 0, binary.width - 1);
        const int v = std::clamp(static_cast<int>(std::lround(d.v)), 0, binary.height - 1);
        if (dist.at<float>(v, u) <= 3.0f) ++s.precise;
    }
    std::map<int, int> ids;
    for (auto px : instance.pixels)
        if (px) ++ids[px];
    for (const auto& [id, count] : ids) {
        if (count < 50) continue; // anti-aliasing fringes, not lanes
        ++s.lanes;
        cv::Mat lane_bg = as_mat(instance) != id, ld;
        cv::distanceTransform(lane_bg, ld, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        int rows = 0, covered = 0;
        std::vector<char> row_hit(static_cast<std::size_t>(instance.height), 0);
        for (const auto& d : dets) {
            const int u = static_cast<int>(std::lround(d.u)), v = static_cast<int>(std::lround(d.v));
            if (u < 0 || v < 0 || u >= instance.width || v >= instance.height) continue;
            if (ld.at<float>(v, u) > 5.0f) continue;
            // Count it for the lane row nearest to it: rows within 5 px above and below.
            for (int r = std::max(0, v - 5); r <= std::min(instance.height - 1, v + 5); ++r) row_hit[static_cast<std::size_t>(r)] |= 1;
        }
        for (int r = 0; r < instance.height; ++r) {
            bool on = false;
            for (int c = 0; c < instance.width && !on; ++c) on = instance.pixels[static_cast<std::size_t>(r) * instance.width + c] == id;
            if (!on) continue;
            ++rows;
            covered += row_hit[static_cast<std::size_t>(r)];
        }
        // A hit covers the rows within 5 px of it, so count rows hit by detections near the lane, capped:
        // half of that window would overstate, so take covered rows over spanned rows as is.
        if (rows > 0 && covered >= 0.2 * rows) ++s.found;
    }
    return s;
}

struct Totals {
    double precision = 0, recall = 0, min_precision = 1, min_recall = 1;
};

// The six frames, scaled by `scale` (image by area averaging, masks by nearest neighbour), scored.
Totals run_frames(double scale, const char* label) {
    Detector det(DetectorOptions{});
    Totals t;
    int frames = 0;
    std::printf("%s\nframe  points  precision  lanes  found  recall  horizon\n", label);
    for (int i = 0; i < 6; ++i) {
        char name[16];
        std::snprintf(name, sizeof name, "%04d", i);
        auto img = load_bgr((kDir / (std::string(name) + "_image.png")).string());
        auto binary = load_grey((kDir / (std::string(name) + "_gt_binary.png")).string());
        auto instance = load_grey((kDir / (std::string(name) + "_gt_instance.png")).string());
        if (scale != 1.0) {
            auto resize = [&](RasterImage& m, int type, int interp) {
                cv::Mat src(m.height, m.width, type, m.pixels.data()), dst;
                cv::resize(src, dst, cv::Size(), scale, scale, interp);
                RasterImage out;
                out.width = dst.cols, out.height = dst.rows, out.channels = m.channels;
                out.pixels.assign(dst.data, dst.data + dst.total() * dst.elemSize());
                m = std::move(out);
            };
            resize(img, CV_8UC3, cv::INTER_AREA);
            resize(binary, CV_8UC1, cv::INTER_NEAREST);
            resize(instance, CV_8UC1, cv::INTER_NEAREST);
        }
        const auto dets = det.detect(img.pixels.data(), img.width, img.height, img.stride());
        const auto s = score(dets, binary, instance);
        // LANEMAP_DEBUG_DIR=DIR writes each frame with the truth (green) and the detections (red).
        if (const char* dbg = std::getenv("LANEMAP_DEBUG_DIR")) {
            RasterImage ov = img;
            for (int k = 0; k < ov.width * ov.height; ++k)
                if (instance.pixels[static_cast<std::size_t>(k)]) ov.pixels[3 * static_cast<std::size_t>(k) + 1] = 255;
            for (const auto& d : dets) {
                const int u = static_cast<int>(std::lround(d.u)), v = static_cast<int>(std::lround(d.v));
                if (u < 0 || v < 0 || u >= ov.width || v >= ov.height) continue;
                std::uint8_t* p = ov.row(v) + 3 * u;
                p[0] = 0, p[1] = 0, p[2] = 255;
            }
            save_png(std::string(dbg) + "/" + name + (scale != 1.0 ? "-scaled" : "") + ".png", ov);
        }
        std::printf("%s  %6zu  %9.3f  %5d  %5d  %6.3f  %7d\n", name, s.detections, s.precision(), s.lanes, s.found, s.recall(), det.last_horizon());
        t.precision += s.precision(), t.recall += s.recall(), ++frames;
        t.min_precision = std::min(t.min_precision, s.precision()), t.min_recall = std::min(t.min_recall, s.recall());
    }
    t.precision /= frames, t.recall /= frames;
    std::printf("mean   precision %.3f (min %.3f)  recall %.3f (min %.3f)\n", t.precision, t.min_precision, t.recall, t.min_recall);
    return t;
}

TEST(TuSimple, PrecisionAndRecall) {
    if (!fs::exists(kDir)) GTEST_SKIP() << "no TuSimple frames at " << kDir << " (shared data missing)";
    const Totals t = run_frames(1.0, "1280x720");
    // Measured 2026-12-21: precision 0.80, recall 0.76 (see localizer/README.md for why not 0.9: the
    // annotated lanes follow slab seams where the paint is off them, and dashed lanes show paint on
    // few rows). The floors sit a little below so float differences between machines do not fail.
    EXPECT_GE(t.precision, 0.72);
    EXPECT_GE(t.recall, 0.70);
    EXPECT_GE(t.min_precision, 0.50);
}

// The same frames at half size (640x360), as a cheaper camera or a downscaled stream gives them: the
// issue asks for the same figures at both sizes. Measured 2026-12-21: precision 0.86 (min 0.66),
// recall 0.76 (min 0.50); the floors sit a little below.
TEST(TuSimple, PrecisionAndRecallAtHalfSize) {
    if (!fs::exists(kDir)) GTEST_SKIP() << "no TuSimple frames at " << kDir << " (shared data missing)";
    const Totals t = run_frames(0.5, "640x360");
    EXPECT_GE(t.precision, 0.78);
    EXPECT_GE(t.recall, 0.70);
    EXPECT_GE(t.min_precision, 0.55);
}

} // namespace
