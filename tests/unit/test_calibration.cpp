// Camera calibration on the Udacity chessboard photos, and the camera file round trip.
#include "lanemap/localizer/calibration.hpp"
#include "lanemap/map/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <unistd.h>

using namespace lanemap;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> photos() {
    std::vector<std::string> out;
    const fs::path dir = fs::path(LANEMAP_DATA_DIR) / "camera" / "udacity" / "camera_cal";
    if (!fs::exists(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}
} // namespace

TEST(Calibration, UdacityChessboards) {
    const auto images = photos();
    if (images.empty()) GTEST_SKIP() << "shared data missing: camera/udacity/camera_cal";
    const auto r = loc::calibrate_chessboard(images, 9, 6, 0.025);
    std::printf("RMS reprojection error %.3f px from %zu of %zu photos; fx=%.1f fy=%.1f cx=%.1f cy=%.1f k1=%.3f\n", r.rms,
                r.used.size(), images.size(), r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, r.camera.distortion[0]);
    // Sub-pixel corners on 1280x720 photos: a good calibration stays under 1 px.
    EXPECT_LT(r.rms, 1.0);
    EXPECT_GE(r.used.size(), 12u);
    EXPECT_EQ(r.camera.image_width, 1280);
    EXPECT_EQ(r.camera.image_height, 720);
    EXPECT_NEAR(r.camera.fx, 1157.0, 40.0); // the value published with the data set, about 1156
    EXPECT_NEAR(r.camera.cx, 640.0, 60.0);
    EXPECT_LT(r.camera.distortion[0], -0.1); // a wide lens: barrel distortion
}

TEST(Calibration, TooFewBoardsIsAnError) {
    const auto images = photos();
    if (images.empty()) GTEST_SKIP() << "shared data missing: camera/udacity/camera_cal";
    // A 12x12 board is on none of them.
    EXPECT_THROW(loc::calibrate_chessboard({images[0], images[1], images[2]}, 12, 12, 0.025), InputError);
    EXPECT_THROW(loc::calibrate_chessboard({"/nonexistent.jpg"}, 9, 6, 0.025), InputError);
    EXPECT_THROW(loc::calibrate_chessboard(images, 9, 6, -1.0), InputError);
}

TEST(CameraModel, YamlRoundTrip) {
    loc::CameraModel c;
    c.image_width = 1280, c.image_height = 720;
    c.fx = 1000.5, c.fy = 1001.25, c.cx = 640.25, c.cy = 360.75;
    c.distortion = {-0.25, 0.05, 0.001, -0.002, 0.01};
    c.mount_height = 1.42, c.pitch = 0.03, c.roll = -0.01, c.yaw = 0.002, c.x_offset = 1.8, c.y_offset = 0.1;
    const fs::path path = fs::temp_directory_path() / ("lanemap-cam-" + std::to_string(::getpid()) + ".yaml");
    c.save(path.string());
    const auto d = loc::CameraModel::load(path.string());
    EXPECT_EQ(d.image_width, 1280);
    EXPECT_DOUBLE_EQ(d.fx, 1000.5);
    EXPECT_DOUBLE_EQ(d.cy, 360.75);
    EXPECT_DOUBLE_EQ(d.distortion[4], 0.01);
    EXPECT_DOUBLE_EQ(d.mount_height, 1.42);
    EXPECT_DOUBLE_EQ(d.pitch, 0.03);
    EXPECT_DOUBLE_EQ(d.y_offset, 0.1);
    fs::remove(path);
    EXPECT_THROW(loc::CameraModel::load(path.string()), InputError);
}
