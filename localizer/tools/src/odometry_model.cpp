#include "lanemap/localizer/odometry_model.hpp"

#include "drive_csv.hpp"

#include "lanemap/map/error.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

namespace lanemap::loc {

OdometryModel default_odometry_model() {
    // fit_odometry_model("../shared/data/gnss/comma2k19-example1"), 2026-12-14; test_gnss checks it.
    return {0.0081, 0.051, 0.00057, 0.0113, "comma2k19 Example_1 CAN speed and gyro against the fused pose (fitted)"};
}

DriveOdometryErrors draw_drive_errors(const OdometryModel& model, std::uint64_t seed) {
    std::mt19937_64 rng(seed * 104729 + 7);
    std::normal_distribution<double> n01(0, 1);
    DriveOdometryErrors e;
    e.speed_scale = 1 + model.speed_scale_error * n01(rng);
    e.gyro_bias = model.gyro_bias * n01(rng);
    return e;
}

OdometryFit fit_odometry_model(const std::string& dir) {
    namespace fs = std::filesystem;
    const auto can = drive_csv::read((fs::path(dir) / "can_speed.csv").string(), 2);
    const auto gyro = drive_csv::read((fs::path(dir) / "imu_gyro.csv").string(), 4);
    const auto pose = drive_csv::read_fused_pose(dir);
    std::vector<double> speed, heading;
    for (std::size_t i = 0; i < pose.t.size(); ++i) {
        speed.push_back(std::hypot(pose.ve[i], pose.vn[i]));
        double h = std::atan2(pose.vn[i], pose.ve[i]);
        if (!heading.empty()) h = heading.back() + std::remainder(h - heading.back(), 2 * std::acos(-1.0)); // unwrapped
        heading.push_back(h);
    }
    OdometryFit fit;
    // Speed: CAN = scale * fused + noise.
    double num = 0, den = 0;
    std::vector<std::array<double, 2>> pairs;
    for (const auto& r : can) {
        double fs_ = 0;
        if (!drive_csv::interpolate(pose.t, speed, r[0], &fs_) || fs_ < 2.0) continue;
        pairs.push_back({r[1], fs_});
        num += r[1] * fs_, den += fs_ * fs_;
    }
    if (pairs.size() < 100) throw InputError("'" + dir + "': fewer than 100 CAN speeds overlap the fused pose above 2 m/s");
    fit.speed_scale = num / den;
    std::vector<double> res;
    for (const auto& [c, f] : pairs) res.push_back(c - fit.speed_scale * f);
    fit.speed_samples = static_cast<int>(pairs.size());
    // Yaw rate: the fused heading differenced over 0.5 s (its samples are 20 Hz: 5 either side).
    std::vector<double> yt, yr;
    for (std::size_t i = 5; i + 5 < heading.size(); ++i) {
        if (speed[i] < 2.0) continue;
        yt.push_back(pose.t[i]);
        yr.push_back((heading[i + 5] - heading[i - 5]) / (pose.t[i + 5] - pose.t[i - 5]));
    }
    std::vector<double> gt, d;
    for (const auto& r : gyro) {
        double y = 0;
        if (!drive_csv::interpolate(yt, yr, r[0], &y)) continue;
        gt.push_back(r[0]), d.push_back(-r[3] - y); // w_down is clockwise seen from above
    }
    if (d.size() < 100) throw InputError("'" + dir + "': fewer than 100 gyro samples overlap the fused pose");
    double mean = 0;
    for (double x : d) mean += x;
    mean /= static_cast<double>(d.size());
    // Averaged over 0.1 s, as a 10 Hz record carries it.
    std::vector<double> avg;
    for (std::size_t i = 0; i < d.size();) {
        std::size_t k = i;
        double s = 0;
        while (k < d.size() && gt[k] - gt[i] < 0.1) s += d[k++];
        avg.push_back(s / static_cast<double>(k - i));
        i = k;
    }
    fit.gyro_bias = mean;
    fit.gyro_samples = static_cast<int>(d.size());
    fit.model = {std::abs(fit.speed_scale - 1.0), drive_csv::stddev(res), std::abs(mean), drive_csv::stddev(avg), "fitted from " + dir};
    return fit;
}

} // namespace lanemap::loc
