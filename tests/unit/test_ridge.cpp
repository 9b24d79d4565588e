// The ridge detector's steps on synthetic images with known answers.
#include "lanemap/localizer/ridge.hpp"

#include "ridge/ridge_impl.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace lanemap::loc;
constexpr double kPi = 3.14159265358979323846;

// A bright bar of the given width (px) through (cx, cy) at angle (radians, image axes), antialiased by
// 4x4 supersampling, on a flat background.
GreyImage bar(int w, int h, double cx, double cy, double angle, double width, int bg = 90, int fg = 170, double length = 1e9) {
    GreyImage img(w, h);
    const double nx = -std::sin(angle), ny = std::cos(angle), ax = std::cos(angle), ay = std::sin(angle);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double cover = 0;
            for (int sy = 0; sy < 4; ++sy)
                for (int sx = 0; sx < 4; ++sx) {
                    const double px = x + (sx + 0.5) / 4 - 0.5 - cx, py = y + (sy + 0.5) / 4 - 0.5 - cy;
                    const double across = px * nx + py * ny, along = px * ax + py * ay;
                    cover += (std::fabs(across) <= width / 2 && std::fabs(along) <= length / 2) ? 1.0 / 16 : 0.0;
                }
            img.at(x, y) = static_cast<std::uint8_t>(std::lround(bg + cover * (fg - bg)));
        }
    return img;
}

double distance_to_line(const RidgePoint& p, double cx, double cy, double angle) {
    return std::fabs(-(p.x - cx) * std::sin(angle) + (p.y - cy) * std::cos(angle));
}

double angle_error(double a, double b) {
    double d = std::fmod(std::fabs(a - b), kPi);
    return std::min(d, kPi - d);
}

TEST(Ridge, RatioMapIsZeroOnAUniformGradient) {
    GreyImage img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) img.at(x, y) = static_cast<std::uint8_t>(40 + 2 * x + y);
    const auto r = ratio_map(img.view(), ridge::Params{});
    for (float v : r) ASSERT_EQ(v, 0.0f);
    RidgeOptions o;
    o.levels = 3;
    EXPECT_TRUE(detect_ridges(img.view(), nullptr, o).empty());
}

// The CPU's row-buffered 5x5 pass and the per-pixel one the GPU runs (ridge_impl.hpp's ratio_at) give
// the same floats everywhere, so the two engines start the cascade from the same ratio map.
TEST(Ridge, RowBufferedRatioPassEqualsThePerPixelOne) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> noise(0, 255);
    GreyImage img = bar(97, 61, 48, 30, 0.3, 3.0, 60, 200);
    for (auto& v : img.pixels) v = static_cast<std::uint8_t>((v + noise(rng) / 4) & 255);
    ridge::Params p;
    p.min_laplacian = 1.0f, p.min_ratio = 0.1f;
    const auto r = ratio_map(img.view(), p);
    int positive = 0;
    for (int y = 2; y < img.height - 2; ++y)
        for (int x = 2; x < img.width - 2; ++x) {
            const float at = ridge::ratio_at(img.pixels.data(), img.width, x, y, p.min_laplacian, p.min_ratio, p.gradient_floor);
            ASSERT_EQ(r[static_cast<std::size_t>(y) * img.width + x], at) << x << "," << y;
            positive += at > 0;
        }
    EXPECT_GT(positive, 100);
}

TEST(Ridge, NothingOnFlatImageOrStepEdge) {
    GreyImage flat(64, 64, 128);
    RidgeOptions o;
    o.levels = 3;
    EXPECT_TRUE(detect_ridges(flat.view(), nullptr, o).empty());
    GreyImage step(64, 64, 60);
    for (int y = 0; y < 64; ++y)
        for (int x = 32; x < 64; ++x) step.at(x, y) = 200;
    EXPECT_TRUE(detect_ridges(step.view(), nullptr, o).empty());
}

TEST(Ridge, HessianOfAParabola) {
    // I = 0.5 * (a x^2 + 2 b x y + c y^2): the 9x9 kernels give exactly (a, b, c).
    GreyImage img(21, 21);
    for (int y = 0; y < 21; ++y)
        for (int x = 0; x < 21; ++x) {
            const double dx = x - 10, dy = y - 10;
            img.at(x, y) = static_cast<std::uint8_t>(std::lround(128 + 0.5 * (-1.0 * dx * dx + 2 * 0.25 * dx * dy + 0.5 * dy * dy)));
        }
    float hxx, hxy, hyy;
    hessian_at(img.view(), 10, 10, &hxx, &hxy, &hyy);
    EXPECT_NEAR(hxx, -1.0, 0.05);
    EXPECT_NEAR(hxy, 0.25, 0.05);
    EXPECT_NEAR(hyy, 0.5, 0.05);
}

TEST(Ridge, SharedTapsMatchTheKernels) {
    // smooth5/deriv5/second5 and hessian9 (written for both CPU and GPU) against the kernel tables.
    const float v[5] = {3, 17, 40, 22, 9};
    float s = 0, d1 = 0, d2 = 0;
    for (int i = 0; i < 5; ++i) s += ridge::kS5[i] * v[i], d1 += ridge::kD1_5[i] * v[i], d2 += ridge::kD2_5[i] * v[i];
    EXPECT_FLOAT_EQ(ridge::smooth5(v[0], v[1], v[2], v[3], v[4]), s);
    EXPECT_FLOAT_EQ(ridge::deriv5(v[0], v[1], v[2], v[3], v[4]), d1);
    EXPECT_FLOAT_EQ(ridge::second5(v[0], v[1], v[2], v[3], v[4]), d2);
    std::mt19937 rng(3);
    GreyImage img(9, 9);
    for (auto& px : img.pixels) px = static_cast<std::uint8_t>(rng() % 256);
    double hxx = 0, hxy = 0, hyy = 0, gx = 0, gy = 0;
    for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) {
            const double p = img.at(i, j);
            hxx += ridge::kD2_9[i] * ridge::kS9[j] * p, hyy += ridge::kS9[i] * ridge::kD2_9[j] * p;
            hxy += ridge::kD1_9[i] * ridge::kD1_9[j] * p;
            gx += ridge::kD1_9[i] * ridge::kS9[j] * p, gy += ridge::kS9[i] * ridge::kD1_9[j] * p;
        }
    float a, b, c, e, f;
    ridge::hessian9(img.pixels.data() + 4 * 9 + 4, 9, &a, &b, &c, &e, &f);
    EXPECT_NEAR(a, hxx, 1e-4);
    EXPECT_NEAR(b, hxy, 1e-4);
    EXPECT_NEAR(c, hyy, 1e-4);
    EXPECT_NEAR(e, gx, 1e-4);
    EXPECT_NEAR(f, gy, 1e-4);
}

TEST(Ridge, EigenTestRejectsBlobsAndDarkLines) {
    float nx, ny, s, t;
    ridge::Params p;
    EXPECT_TRUE(ridge::ridge_eigen(1, 0, -10, 0, -0.5f, p, &nx, &ny, &s, &t));
    EXPECT_NEAR(nx, 1.0, 1e-6);
    EXPECT_NEAR(s, 10.0, 1e-5);
    EXPECT_NEAR(t, 0.1, 1e-6);
    EXPECT_FALSE(ridge::ridge_eigen(0, 0, -10, 0, -9, p, &nx, &ny, &s, &t)); // a blob
    EXPECT_FALSE(ridge::ridge_eigen(0, 0, 10, 0, 0.5f, p, &nx, &ny, &s, &t)); // a dark line
    EXPECT_FALSE(ridge::ridge_eigen(20, 0, -10, 0, 0, p, &nx, &ny, &s, &t)); // the bright side of an edge
}

struct BarCase {
    double width, angle_deg;
    int levels;
};

class BarTest : public ::testing::TestWithParam<BarCase> {};

TEST_P(BarTest, FoundAtItsCentreAndOrientation) {
    const auto c = GetParam();
    const double angle = c.angle_deg * kPi / 180;
    // Big enough for the coarsest level to see the bar over a good length.
    const int size = std::max(160, static_cast<int>(16 * c.width));
    const double cx = size / 2 + 0.3, cy = size / 2 - 0.4;
    const auto img = bar(size, size, cx, cy, angle, c.width);
    RidgeOptions o;
    o.levels = c.levels;
    const auto pts = detect_ridges(img.view(), nullptr, o);
    int finest = 9, coarsest = 0;
    for (const auto& p : pts) finest = std::min(finest, p.level), coarsest = std::max(coarsest, p.level);
    const double length = (size - 10.0) / std::max(std::fabs(std::cos(angle)), std::fabs(std::sin(angle)));
    // Found along most of its length (the coarsest level loses 5 of its pixels at each border).
    ASSERT_GT(static_cast<double>(pts.size()), 0.5 * length / (1 << coarsest)) << "width " << c.width;
    double worst_d = 0, worst_a = 0;
    for (const auto& p : pts) {
        worst_d = std::max(worst_d, distance_to_line(p, cx, cy, angle));
        worst_a = std::max(worst_a, angle_error(p.angle, angle));
    }
    // Within half a pixel of the level it was found at, and 3 degrees.
    EXPECT_LT(worst_d, 0.5 * (1 << coarsest) + 0.25) << "width " << c.width;
    EXPECT_LT(worst_a * 180 / kPi, 3.0) << "width " << c.width;
    // One line, one pixel wide: about one point per pixel of its level along it (diagonal steps leave
    // a few pairs).
    EXPECT_LT(static_cast<double>(pts.size()), 1.3 * length / (1 << finest)) << "width " << c.width;
}

INSTANTIATE_TEST_SUITE_P(Widths, BarTest,
                         ::testing::Values(BarCase{2, 0, 1}, BarCase{2, 30, 1}, BarCase{3, 90, 1}, BarCase{3, -60, 2},
                                           BarCase{6, 20, 2}, BarCase{10, 45, 3}, BarCase{20, -15, 4}));

TEST(Ridge, NoisyTextureGivesNoChains) {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0, 8);
    GreyImage img(200, 200);
    for (auto& px : img.pixels) px = static_cast<std::uint8_t>(std::clamp(110.0 + noise(rng), 0.0, 255.0));
    RidgeOptions o;
    o.levels = 3;
    o.min_chain_length = 15;
    const auto pts = detect_ridges(img.view(), nullptr, o);
    EXPECT_LT(pts.size(), 40u);
}

TEST(Ridge, MaskedPixelsAreNotSearched) {
    const auto img = bar(100, 100, 50, 50, 0.3, 3);
    std::vector<std::uint8_t> valid(100 * 100, 1);
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 50; ++x) valid[static_cast<std::size_t>(y) * 100 + x] = 0;
    RidgeOptions o;
    const auto pts = detect_ridges(img.view(), valid.data(), o);
    ASSERT_FALSE(pts.empty());
    for (const auto& p : pts) EXPECT_GE(p.x, 53.5f);
}

} // namespace
