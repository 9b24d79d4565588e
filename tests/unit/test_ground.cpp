// Ground geometry: the homography, the bird's-eye warp and the extrinsics from a straight-lane frame,
// on synthetic frames with known answers and on the real Udacity frames.
#include "lanemap/localizer/birdseye.hpp"
#include "lanemap/localizer/calibration.hpp"
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/ground_calibration.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/localizer/lines.hpp"

#include "ridge/ridge_impl.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

using namespace lanemap::loc;
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

CameraModel test_camera() {
    CameraModel c;
    c.image_width = 1280, c.image_height = 720;
    c.fx = c.fy = 1000, c.cx = 640, c.cy = 360;
    c.mount_height = 1.5, c.pitch = 0.05, c.yaw = 0.01;
    return c;
}

// A synthetic frame: grey asphalt, two white lines of 15 cm at y = +-half, ahead of the car.
RasterImage render_lanes(const CameraModel& cam, double half, double roll = 0, double pitch = 0) {
    const GroundHomography g(cam, roll, pitch);
    RasterImage img;
    img.width = cam.image_width, img.height = cam.image_height;
    img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 3, 40);
    for (int v = 0; v < img.height; ++v)
        for (int u = 0; u < img.width; ++u) {
            double cover = 0;
            for (int s = 0; s < 4; ++s) {
                // Pixel (u, v) is centred on (u, v) (OpenCV): samples a quarter pixel around it.
                const auto p = g.image_to_ground(u - 0.25 + 0.5 * (s % 2), v - 0.25 + 0.5 * (s / 2));
                if (!p) continue;
                cover += 0.25 * (std::fabs(std::fabs((*p)[1]) - half) < 0.075 && (*p)[0] < 80 ? 1.0 : 0.0);
            }
            const auto px = static_cast<std::uint8_t>(70 + cover * 150);
            std::uint8_t* q = img.row(v) + 3 * u;
            q[0] = q[1] = q[2] = px;
        }
    return img;
}

TEST(Ground, ProjectsAndBackProjects) {
    auto cam = test_camera();
    cam.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
    const GroundHomography g(cam, 0.01, -0.02);
    for (double x : {5.0, 12.0, 40.0})
        for (double y : {-4.0, 0.0, 2.5}) {
            const auto uv = g.ground_to_image(x, y);
            ASSERT_TRUE(uv);
            const auto back = g.image_to_ground((*uv)[0], (*uv)[1]);
            ASSERT_TRUE(back);
            EXPECT_NEAR((*back)[0], x, 1e-6 * x * x);
            EXPECT_NEAR((*back)[1], y, 1e-6 * x * x);
        }
    // Straight ahead at the horizon for a level camera; below it when pitched down.
    auto level = test_camera();
    level.pitch = 0, level.yaw = 0;
    EXPECT_NEAR(GroundHomography(level).horizon_row(), 360.0, 1e-9);
    EXPECT_LT(GroundHomography(test_camera()).horizon_row(), 360.0);
    // Nose down raises the horizon in the image just like a camera pitched down.
    EXPECT_LT(GroundHomography(level, 0, 0.02).horizon_row(), 360.0);
    EXPECT_FALSE(g.ground_to_image(-3, 0)); // behind the camera
}

TEST(Ground, RollTurnsTheImage) {
    auto cam = test_camera();
    cam.pitch = 0, cam.yaw = 0;
    // Right side down (positive roll): a point on the right of the road appears higher than the one on the left.
    const GroundHomography g(cam, 0.05, 0);
    const auto left = g.ground_to_image(10, 3), right = g.ground_to_image(10, -3);
    ASSERT_TRUE(left && right);
    EXPECT_LT((*right)[1], (*left)[1]);
}

TEST(Ground, WarpMatchesTheHomography) {
    const auto cam = test_camera();
    const GroundHomography g(cam);
    BirdsEyeSpec spec;
    const auto w = g.warp(spec);
    for (double c : {0.0, 100.0, 320.0})
        for (double r : {0.0, 300.0, 599.0}) {
            float u, v;
            const auto xy = spec.to_ground(c, r);
            const auto ref = g.ground_to_image(xy[0], xy[1]);
            if (!ridge::ground_to_image(w, static_cast<float>(c), static_cast<float>(r), &u, &v)) continue;
            ASSERT_TRUE(ref);
            EXPECT_NEAR(u, (*ref)[0], 0.05);
            EXPECT_NEAR(v, (*ref)[1], 0.05);
        }
}

TEST(Ground, BirdsEyeDetectionInMetres) {
    // Lines at y = +-1.75 m: detections in the bird's-eye view must come back there, along x.
    const auto cam = test_camera();
    const auto img = render_lanes(cam, 1.75);
    Detector det(DetectorOptions{}, cam);
    const auto d = det.detect(img.pixels.data(), img.width, img.height, img.stride());
    ASSERT_GT(d.size(), 500u);
    std::size_t near_line = 0, along = 0;
    for (const auto& p : d) {
        near_line += std::fabs(std::fabs(p.y) - 1.75) < 0.05;
        along += std::fabs(p.angle) < 1.0 * kPi / 180;
        EXPECT_LT(std::fabs(p.angle), 3.0 * kPi / 180) << p.x << " " << p.y;
    }
    EXPECT_GT(static_cast<double>(near_line), 0.98 * static_cast<double>(d.size()));
    EXPECT_GT(static_cast<double>(along), 0.9 * static_cast<double>(d.size()));
}

TEST(Ground, UprightPoleIsNotPaint) {
    // A 12 cm pole standing 15 m ahead and 4 m to the left, drawn up from its foot to the top of the
    // image: on the ground plane it is a streak along the ray from the camera. The lane lines stay, the
    // pole goes (and is found without the filter, so the test can fail).
    const auto cam = test_camera();
    auto img = render_lanes(cam, 1.75);
    const GroundHomography g(cam, 0, 0);
    const auto foot = g.ground_to_image(15.0, 4.0), side = g.ground_to_image(15.0, 3.88);
    ASSERT_TRUE(foot && side);
    const int u0 = static_cast<int>(std::lround((*side)[0])), u1 = static_cast<int>(std::lround((*foot)[0]));
    for (int v = 0; v <= static_cast<int>((*foot)[1]); ++v)
        for (int u = std::min(u0, u1); u <= std::max(u0, u1); ++u) {
            std::uint8_t* q = img.row(v) + 3 * u;
            q[0] = q[1] = q[2] = 230;
        }
    auto on_pole = [](const std::vector<Detection>& d) {
        std::size_t n = 0;
        for (const auto& p : d) n += p.x > 14.5 && std::fabs(p.y / p.x - 4.0 / 15.0) < 0.02;
        return n;
    };
    DetectorOptions keep_all;
    keep_all.upright_tolerance_m = 0;
    Detector plain(keep_all, cam);
    EXPECT_GT(on_pole(plain.detect(img.pixels.data(), img.width, img.height, img.stride())), 20u);
    Detector det(DetectorOptions{}, cam);
    const auto d = det.detect(img.pixels.data(), img.width, img.height, img.stride());
    EXPECT_EQ(on_pole(d), 0u);
    std::size_t near_line = 0;
    for (const auto& p : d) near_line += std::fabs(std::fabs(p.y) - 1.75) < 0.05;
    EXPECT_GT(near_line, 500u);
}

TEST(Ground, BirdsEyeFollowsImuPitch) {
    // The same road seen with the nose 1 degree down: given that pitch the lines stay at +-1.75 m.
    const auto cam = test_camera();
    const double pitch = kPi / 180;
    const auto img = render_lanes(cam, 1.75, 0.0, pitch);
    Detector det(DetectorOptions{}, cam);
    auto d = det.detect(img.pixels.data(), img.width, img.height, img.stride(), 0.0, pitch);
    ASSERT_GT(d.size(), 500u);
    for (const auto& p : d) EXPECT_LT(std::fabs(std::fabs(p.y) - 1.75), 0.06);
    // Ignoring it, the far ends splay out.
    d = det.detect(img.pixels.data(), img.width, img.height, img.stride());
    double worst = 0;
    for (const auto& p : d) worst = std::max(worst, std::fabs(std::fabs(p.y) - 1.75));
    EXPECT_GT(worst, 0.2);
}

TEST(Ground, ExtrinsicsFromASyntheticStraightRoad) {
    auto cam = test_camera();
    cam.pitch = 0.04, cam.yaw = -0.015, cam.mount_height = 1.6;
    const auto img = render_lanes(cam, 1.85);
    CameraModel intr = cam;
    intr.pitch = intr.yaw = 0, intr.mount_height = 1;
    if (const char* dbg = std::getenv("LANEMAP_DEBUG_DIR")) save_png(std::string(dbg) + "/synthetic_lanes.png", img);
    GroundFit fit;
    try {
        fit = fit_ground_from_lanes(img.pixels.data(), img.width, img.height, img.stride(), intr, 3.7);
    } catch (const std::exception& e) {
        FAIL() << e.what();
    }
    EXPECT_NEAR(fit.camera.pitch, 0.04, 0.002);
    EXPECT_NEAR(fit.camera.yaw, -0.015, 0.002);
    EXPECT_NEAR(fit.camera.mount_height, 1.6, 0.05);
}

TEST(Ground, ExtrinsicsFromTheUdacityStraightLanes) {
    const fs::path dir = fs::path(LANEMAP_DATA_DIR) / "camera" / "udacity";
    if (!fs::exists(dir / "test_images" / "straight_lines1.jpg")) GTEST_SKIP() << "no Udacity frames at " << dir << " (shared data missing)";
    const auto cal = calibrate_chessboard(image_files({(dir / "camera_cal").string()}), 9, 6, 0.025);
    const auto one = load_bgr((dir / "test_images" / "straight_lines1.jpg").string());
    const auto fit = fit_ground_from_lanes(one.pixels.data(), one.width, one.height, one.stride(), cal.camera, 3.7);
    std::printf("straight_lines1: pitch %.2f deg, yaw %.2f deg, height %.2f m, vanishing point (%.1f, %.1f)\n",
                fit.camera.pitch * 180 / kPi, fit.camera.yaw * 180 / kPi, fit.camera.mount_height, fit.vanishing_point[0],
                fit.vanishing_point[1]);
    // A car camera: nearly level (this one looks a little up: the horizon is below the image centre),
    // nearly straight, 1-2 m up.
    EXPECT_LT(std::fabs(fit.camera.pitch), 0.1);
    EXPECT_LT(std::fabs(fit.camera.yaw), 0.05);
    EXPECT_GT(fit.camera.mount_height, 0.9);
    EXPECT_LT(fit.camera.mount_height, 2.2);
    // Check on the other frame: in its bird's-eye view the two lane lines are parallel, along the car,
    // one lane width apart.
    const auto two = load_bgr((dir / "test_images" / "straight_lines2.jpg").string());
    DetectorOptions o;
    o.birdseye.x_min = 6, o.birdseye.x_max = 30, o.birdseye.half_width = 4;
    Detector det(o, fit.camera);
    const auto d = det.detect(two.pixels.data(), two.width, two.height, two.stride());
    std::vector<OrientedPoint> pts;
    for (const auto& p : d) pts.push_back({p.x, p.y, p.angle, p.strength});
    HoughOptions ho;
    ho.rho_step = 0.05, ho.inlier_distance = 0.15;
    const auto lines = hough_lines(pts, ho);
    const Line2* left = nullptr;
    const Line2* right = nullptr;
    for (const auto& l : lines) {
        if (std::fabs(l.dx) < 0.95) continue; // along x
        if (l.py > 0 && (!left || l.py < left->py)) left = &l;
        if (l.py < 0 && (!right || l.py > right->py)) right = &l;
    }
    ASSERT_TRUE(left && right);
    const double angle = std::asin(std::fabs(left->dx * right->dy - left->dy * right->dx)) * 180 / kPi;
    const double width = std::fabs(left->distance(right->px, right->py));
    std::printf("straight_lines2 bird's-eye: lines %.2f deg apart, %.2f m apart\n", angle, width);
    EXPECT_LT(angle, 1.5);
    EXPECT_NEAR(width, 3.7, 0.3);
}

} // namespace
