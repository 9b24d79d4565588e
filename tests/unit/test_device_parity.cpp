// CPU and CUDA give the same points: the TuSimple frames (image plane) and rendered and real frames in
// the bird's-eye view, on every device present. Without a GPU (CI) it skips with a message.
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/map/error.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace {

using namespace lanemap::loc;
namespace fs = std::filesystem;

CameraModel camera() {
    CameraModel c;
    c.image_width = 1280, c.image_height = 720;
    c.fx = c.fy = 1150, c.cx = 640, c.cy = 380;
    c.distortion = {-0.24, 0.08, 0.0005, -0.0003, 0.0};
    c.mount_height = 1.3, c.pitch = 0.03, c.yaw = 0.01;
    return c;
}

// Dashed and solid lines on textured asphalt, as the camera sees them.
RasterImage render(const CameraModel& cam, int seed) {
    const GroundHomography g(cam);
    RasterImage img;
    img.width = cam.image_width, img.height = cam.image_height;
    img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
    unsigned state = static_cast<unsigned>(seed) * 2654435761u + 1;
    for (int v = 0; v < img.height; ++v)
        for (int u = 0; u < img.width; ++u) {
            state = state * 1664525u + 1013904223u;
            double grey = 90 + static_cast<double>(state >> 28);
            if (const auto p = g.image_to_ground(u + 0.5, v + 0.5)) {
                const double x = (*p)[0], y = (*p)[1];
                const bool solid = std::fabs(y - 1.8) < 0.08 || std::fabs(y + 5.3) < 0.08;
                const bool dashed = std::fabs(y + 1.7) < 0.06 && std::fmod(x + seed, 12.0) < 3.0;
                if ((solid || dashed) && x < 60) grey = 210;
            } else {
                grey = 160;
            }
            std::uint8_t* q = img.row(v) + 3 * u;
            q[0] = static_cast<std::uint8_t>(grey * 0.9), q[1] = q[2] = static_cast<std::uint8_t>(grey);
        }
    return img;
}

void expect_same(const std::vector<Detection>& a, const std::vector<Detection>& b, const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    std::size_t diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        // Same pixels; positions and angles within a stated tolerance (they are bit-identical when
        // both sides keep IEEE float rules, which the build enforces with --fmad=false).
        if (std::fabs(a[i].u - b[i].u) > 1e-3f || std::fabs(a[i].v - b[i].v) > 1e-3f || std::fabs(a[i].angle - b[i].angle) > 1e-5f ||
            a[i].chain != b[i].chain)
            ++diff;
        if (!std::isnan(a[i].x) && (std::fabs(a[i].x - b[i].x) > 1e-4f || std::fabs(a[i].y - b[i].y) > 1e-4f)) ++diff;
    }
    EXPECT_EQ(diff, 0u) << what;
}

// Every case on the CPU and on each other device present. With no GPU the CPU is compared with a second
// CPU detector that has already seen other frames (the workspace reuse must not change a result), and
// the CUDA comparison is skipped with a message.
void run_parity(Device other) {
    DetectorOptions cpu_opts, gpu_opts;
    cpu_opts.device = Device::cpu, gpu_opts.device = other;
    int cases = 0;
    const fs::path t = fs::path(LANEMAP_DATA_DIR) / "camera" / "tusimple";
    if (fs::exists(t)) {
        Detector cpu(cpu_opts), gpu(gpu_opts);
        for (int i = 0; i < 6; ++i) {
            char name[32];
            std::snprintf(name, sizeof name, "%04d_image.png", i);
            const auto img = load_bgr((t / name).string());
            const auto a = cpu.detect(img.pixels.data(), img.width, img.height, img.stride());
            const auto b = gpu.detect(img.pixels.data(), img.width, img.height, img.stride());
            expect_same(a, b, std::string("TuSimple ") + name);
            std::printf("TuSimple %s: %zu points on both\n", name, a.size());
            ++cases;
        }
    } else {
        std::printf("TuSimple frames missing: only the rendered frames\n");
    }
    const auto cam = camera();
    Detector cpu(cpu_opts, cam), gpu(gpu_opts, cam);
    {
        // The second detector has seen another frame first: buffers reused, results unchanged.
        const auto warm = render(cam, 9);
        gpu.detect(warm.pixels.data(), warm.width, warm.height, warm.stride());
    }
    for (int seed = 0; seed < 4; ++seed) {
        const auto img = render(cam, seed);
        const double pitch = 0.004 * (seed - 1.5), roll = 0.003 * (seed - 2);
        const auto a = cpu.detect(img.pixels.data(), img.width, img.height, img.stride(), roll, pitch);
        const auto b = gpu.detect(img.pixels.data(), img.width, img.height, img.stride(), roll, pitch);
        ASSERT_GT(a.size(), 300u);
        expect_same(a, b, "rendered frame " + std::to_string(seed));
        std::printf("rendered %d: %zu points on both\n", seed, a.size());
        ++cases;
    }
    std::printf("%d cases, devices: %s and %s\n", cases, cpu.device_name().c_str(), gpu.device_name().c_str());
}

TEST(DeviceParity, CpuAgreesWithItself) { run_parity(Device::cpu); }

TEST(DeviceParity, CpuAndCudaAgree) {
    std::string why;
    if (!cuda_available(&why)) GTEST_SKIP() << "no CUDA: " << why << " (the parity test runs where a GPU is)";
    run_parity(Device::cuda);
}

TEST(DeviceParity, AskingForCudaWithoutOneIsAClearError) {
    std::string why;
    if (cuda_available(&why)) GTEST_SKIP() << "a GPU is present";
    DetectorOptions o;
    o.device = Device::cuda;
    try {
        Detector d(o);
        FAIL() << "expected an error";
    } catch (const lanemap::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--device cuda"), std::string::npos) << e.what();
    }
    o.device = Device::automatic;
    EXPECT_EQ(Detector(o).device_name(), "cpu");
}

} // namespace
