// The GNSS error model: the fit from the real drive, and the generator's statistics.
#include "lanemap/localizer/gnss_model.hpp"
#include "lanemap/localizer/localizer.hpp"
#include "lanemap/localizer/odometry_model.hpp"

#include "lanemap/map/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace {

using namespace lanemap::loc;

TEST(Gnss, FitFromTheRealDrive) {
    const auto dir = std::filesystem::path(LANEMAP_DATA_DIR) / "gnss" / "comma2k19-example1";
    if (!std::filesystem::exists(dir / "gnss_ublox.csv")) GTEST_SKIP() << "no comma2k19 drive at " << dir << " (shared data missing)";
    const auto fit = fit_gnss_model(dir.string());
    std::printf("%d fixes over %.1f s, RMS %.2f m: sigma_white %.3f m, fast bias %.3f m (tau %.1f s), slow bias %.3f m\n", fit.fixes,
                fit.duration_s, fit.rms_error, fit.model.sigma_white, fit.model.sigma_bias, fit.model.tau, fit.model.sigma_slow);
    EXPECT_GT(fit.fixes, 400);
    // The built-in default is this fit.
    const auto d = default_gnss_model();
    EXPECT_NEAR(d.sigma_white, fit.model.sigma_white, 0.01);
    EXPECT_NEAR(d.sigma_bias, fit.model.sigma_bias, 0.01);
    EXPECT_NEAR(d.tau, fit.model.tau, 0.1);
    EXPECT_NEAR(d.sigma_slow, fit.model.sigma_slow, 0.01);
    // The model's total matches the drive's error.
    const double total = std::sqrt(2 * (d.sigma_white * d.sigma_white + d.sigma_bias * d.sigma_bias + d.sigma_slow * d.sigma_slow));
    EXPECT_NEAR(total, fit.rms_error, 0.1);
}

TEST(Odometry, FitFromTheRealDrive) {
    const auto dir = std::filesystem::path(LANEMAP_DATA_DIR) / "gnss" / "comma2k19-example1";
    if (!std::filesystem::exists(dir / "can_speed.csv")) GTEST_SKIP() << "no comma2k19 drive at " << dir << " (shared data missing)";
    const auto fit = fit_odometry_model(dir.string());
    std::printf("speed: scale %.4f, noise %.3f m/s (%d samples); yaw rate: bias %+.5f rad/s, noise %.4f rad/s over 0.1 s (%d samples)\n",
                fit.speed_scale, fit.model.speed_noise, fit.speed_samples, fit.gyro_bias, fit.model.gyro_noise, fit.gyro_samples);
    EXPECT_GT(fit.speed_samples, 3000);
    EXPECT_GT(fit.gyro_samples, 5000);
    // The built-in default is this fit.
    const auto d = default_odometry_model();
    EXPECT_NEAR(d.speed_scale_error, fit.model.speed_scale_error, 0.0005);
    EXPECT_NEAR(d.speed_noise, fit.model.speed_noise, 0.002);
    EXPECT_NEAR(d.gyro_bias, fit.model.gyro_bias, 0.00005);
    EXPECT_NEAR(d.gyro_noise, fit.model.gyro_noise, 0.0005);
    // The localizer assumes no better odometry than this car had.
    const LocalizeOptions o;
    EXPECT_GE(o.speed_error, d.speed_scale_error);
    EXPECT_GE(o.gyro_bias, d.gyro_bias);
    EXPECT_GE(o.yaw_rate_noise, d.gyro_noise);
}

TEST(Gnss, GeneratorHasTheModelsStatistics) {
    const GnssModel m{0.2, 1.0, 5.0, 0.0, 300.0, "test"};
    GnssError g(m, 42);
    double ss = 0, sd = 0;
    const int n = 200000;
    std::array<double, 2> prev = g.next(0.1);
    for (int i = 0; i < n; ++i) {
        const auto e = g.next(0.1);
        ss += e[0] * e[0];
        sd += (e[0] - prev[0]) * (e[0] - prev[0]);
        prev = e;
    }
    // Total variance sigma_b^2 + sigma_w^2; first differences 2 sigma_w^2 + the bias's step variance.
    EXPECT_NEAR(std::sqrt(ss / n), std::sqrt(1.0 + 0.04), 0.05);
    const double step = 1.0 * 1.0 * (1 - std::exp(-2 * 0.1 / 5.0));
    EXPECT_NEAR(sd / n, 2 * 0.04 + step, 0.01);
    EXPECT_THROW(parse_gnss_model("1,2"), lanemap::InputError);
    EXPECT_THROW(parse_gnss_model("1,2,0"), lanemap::InputError);
    EXPECT_NEAR(parse_gnss_model("0.1,0.5,3").tau, 3.0, 1e-12);
}

} // namespace
