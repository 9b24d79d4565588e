// CPU and CUDA give the same points: the TuSimple frames (image plane) and rendered and real frames in
// the bird's-eye view, on every device present. Without a GPU (CI) it skips with a message.
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/birdseye.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/ridge_engine.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/map/error.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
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

// The CPU's AVX2 loops (taken where the CPU has AVX2) and its plain ones give the same bytes and
// floats: the bird's-eye grid and its mask byte for byte, the ratio map bit for bit, every detection
// exactly. Rendered frames with per-frame roll and pitch, and the TuSimple frames where present.
TEST(DeviceParity, CpuVectorAndPlainLoopsAgree) {
    if (!cpu_vector_available()) GTEST_SKIP() << "this CPU has no AVX2: only the plain loops run";
    const auto cam = camera();
    std::vector<RasterImage> frames;
    for (int seed = 0; seed < 4; ++seed) frames.push_back(render(cam, seed));
    const fs::path t = fs::path(LANEMAP_DATA_DIR) / "camera" / "tusimple";
    std::vector<RasterImage> plane;
    for (int i = 0; fs::exists(t) && i < 6; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%04d_image.png", i);
        plane.push_back(load_bgr((t / name).string()));
    }
    struct Run {
        std::vector<std::vector<Detection>> ground, image;
        std::vector<std::uint8_t> grey, valid;
        std::vector<float> ratio;
    };
    auto run = [&](bool vector) {
        set_cpu_vector(vector);
        Run r;
        DetectorOptions o;
        Detector d(o, cam);
        for (std::size_t i = 0; i < frames.size(); ++i) {
            const auto& f = frames[i];
            r.ground.push_back(d.detect(f.pixels.data(), f.width, f.height, f.stride(), 0.003 * (int(i) - 2), 0.004 * (int(i) - 1.5)));
        }
        BirdsEye b;
        const GroundHomography g(cam);
        warp_birdseye(frames[1].pixels.data(), frames[1].width, frames[1].height, frames[1].stride(), g.warp(o.birdseye), o.birdseye, b);
        r.grey = b.grey.pixels, r.valid = b.valid;
        r.ratio = ratio_map(b.grey.view(), o.ridge.params);
        Detector p(o);
        for (const auto& f : plane) r.image.push_back(p.detect(f.pixels.data(), f.width, f.height, f.stride()));
        return r;
    };
    const Run a = run(true), b = run(false);
    set_cpu_vector(true);
    EXPECT_TRUE(a.grey == b.grey) << "bird's-eye grey differs";
    EXPECT_TRUE(a.valid == b.valid) << "bird's-eye mask differs";
    ASSERT_EQ(a.ratio.size(), b.ratio.size());
    EXPECT_EQ(std::memcmp(a.ratio.data(), b.ratio.data(), a.ratio.size() * sizeof(float)), 0) << "ratio map differs";
    auto same = [](const std::vector<Detection>& x, const std::vector<Detection>& y, const std::string& what) {
        ASSERT_EQ(x.size(), y.size()) << what;
        std::size_t diff = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            diff += std::memcmp(&x[i].u, &y[i].u, 6 * sizeof(float)) != 0 || x[i].chain != y[i].chain || x[i].level != y[i].level;
        EXPECT_EQ(diff, 0u) << what;
    };
    std::size_t points = 0;
    for (std::size_t i = 0; i < a.ground.size(); ++i) same(a.ground[i], b.ground[i], "rendered frame " + std::to_string(i)), points += a.ground[i].size();
    for (std::size_t i = 0; i < a.image.size(); ++i) same(a.image[i], b.image[i], "TuSimple frame " + std::to_string(i)), points += a.image[i].size();
    EXPECT_GT(points, 1200u);
    std::printf("%zu frames, %zu points: AVX2 and plain loops agree\n", a.ground.size() + a.image.size(), points);
}

// The AVX2 Hessian sums in another order than ridge::hessian9; its sums are of integers below 2^24,
// so it must give the same floats. Every pixel of images at the extremes: noise of 0 and 255 only,
// full-range noise, and flat black with single bright pixels (zeros, signs of zero).
TEST(DeviceParity, CpuVectorHessianIsExact) {
    if (!cpu_vector_available()) GTEST_SKIP() << "this CPU has no AVX2: only the plain loops run";
    unsigned state = 12345;
    auto next = [&] { return state = state * 1664525u + 1013904223u; };
    std::size_t compared = 0, differing = 0;
    for (int kind = 0; kind < 3; ++kind) {
        GreyImage img(97, 61);
        for (auto& p : img.pixels) {
            const unsigned r = next() >> 24;
            p = static_cast<std::uint8_t>(kind == 0 ? (r & 1 ? 255 : 0) : kind == 1 ? r : (r < 8 ? 255 : 0));
        }
        for (int y = 4; y < img.height - 5; ++y)
            for (int x = 4; x < img.width - 4; ++x) {
                float a[5], b[5];
                set_cpu_vector(true);
                hessian_at(img.view(), x, y, &a[0], &a[1], &a[2], &a[3], &a[4]);
                set_cpu_vector(false);
                hessian_at(img.view(), x, y, &b[0], &b[1], &b[2], &b[3], &b[4]);
                differing += std::memcmp(a, b, sizeof a) != 0;
                ++compared;
            }
    }
    set_cpu_vector(true);
    EXPECT_EQ(differing, 0u) << "of " << compared << " pixels";
    EXPECT_GT(compared, 10000u);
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
