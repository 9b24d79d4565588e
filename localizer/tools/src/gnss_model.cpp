#include "lanemap/localizer/gnss_model.hpp"

#include "drive_csv.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace lanemap::loc {
using drive_csv::stddev;

GnssModel default_gnss_model() {
    // fit_gnss_model("../shared/data/gnss/comma2k19-example1"), 2026-12-14; test_gnss checks it.
    return {0.075, 0.149, 5.8, 1.023, 300.0, "comma2k19 Example_1 u-blox fixes minus fused pose (fitted)"};
}

GnssFit fit_gnss_model(const std::string& dir) {
    namespace fs = std::filesystem;
    const auto fixes = drive_csv::read((fs::path(dir) / "gnss_ublox.csv").string(), 3);
    const auto fused = drive_csv::read_fused_pose(dir);
    const auto& ft = fused.t;
    const auto& fe = fused.east;
    const auto& fn = fused.north;
    const LocalProjection proj(LonLat{fused.lon0, fused.lat0});
    std::vector<double> ee, en, times;
    for (const auto& r : fixes) {
        const double t = r[0];
        const auto it = std::lower_bound(ft.begin(), ft.end(), t);
        if (it == ft.begin() || it == ft.end()) continue;
        const std::size_t j = static_cast<std::size_t>(it - ft.begin());
        const double a = (t - ft[j - 1]) / (ft[j] - ft[j - 1]);
        const double e = fe[j - 1] + a * (fe[j] - fe[j - 1]), n = fn[j - 1] + a * (fn[j] - fn[j - 1]);
        const auto p = proj.forward({r[2], r[1]});
        ee.push_back(p.x - e), en.push_back(p.y - n), times.push_back(t);
    }
    if (ee.size() < 50) throw InputError("'" + dir + "': fewer than 50 fixes overlap the fused pose");
    GnssFit fit;
    fit.fixes = static_cast<int>(ee.size());
    fit.duration_s = times.back() - times.front();
    const double dt = fit.duration_s / static_cast<double>(ee.size() - 1);
    double ss = 0;
    for (std::size_t i = 0; i < ee.size(); ++i) ss += ee[i] * ee[i] + en[i] * en[i];
    fit.rms_error = std::sqrt(ss / static_cast<double>(ee.size()));
    double sw = 0, sb = 0, tau = 0, slow = 0;
    for (const auto* axis : {&ee, &en}) {
        const auto& v = *axis;
        double vm = 0;
        for (double x : v) vm += x;
        vm /= static_cast<double>(v.size());
        slow += vm * vm;
        std::vector<double> d;
        for (std::size_t i = 1; i < v.size(); ++i) d.push_back(v[i] - v[i - 1]);
        sw += stddev(d) / std::sqrt(2.0);
        // The bias: a centred 2 s moving average.
        const int half = std::max(1, static_cast<int>(std::lround(1.0 / dt)));
        std::vector<double> b;
        for (int i = half; i + half < static_cast<int>(v.size()); ++i) {
            double m = 0;
            for (int k = -half; k <= half; ++k) m += v[static_cast<std::size_t>(i + k)];
            b.push_back(m / (2 * half + 1));
        }
        sb += stddev(b);
        double mean = 0;
        for (double x : b) mean += x;
        mean /= static_cast<double>(b.size());
        double c0 = 0;
        for (double x : b) c0 += (x - mean) * (x - mean);
        double lag_tau = static_cast<double>(b.size()) * dt;
        for (std::size_t lag = 1; lag < b.size() / 2; ++lag) {
            double c = 0;
            for (std::size_t i = 0; i + lag < b.size(); ++i) c += (b[i] - mean) * (b[i + lag] - mean);
            if (c / c0 < std::exp(-1.0)) {
                lag_tau = static_cast<double>(lag) * dt;
                break;
            }
        }
        tau += lag_tau;
    }
    fit.model = {sw / 2, sb / 2, tau / 2, std::sqrt(slow / 2), 300.0, "fitted from " + dir};
    return fit;
}

GnssModel parse_gnss_model(const std::string& spec) {
    if (spec.empty() || spec == "real") return default_gnss_model();
    if (spec == "none") return {0.0, 0.0, 1.0, 0.0, 300.0, "none"};
    if (std::filesystem::is_directory(spec)) return fit_gnss_model(spec).model;
    GnssModel m;
    char extra = 0;
    const int n = std::sscanf(spec.c_str(), "%lf,%lf,%lf,%lf,%lf%c", &m.sigma_white, &m.sigma_bias, &m.tau, &m.sigma_slow, &m.tau_slow, &extra);
    if (n < 3 || n > 5 || m.sigma_white < 0 || m.sigma_bias < 0 || !(m.tau > 0) || m.sigma_slow < 0 || !(m.tau_slow > 0))
        throw InputError("--gnss '" + spec + "' is not real, none, a directory, or SIGMA_W,SIGMA_B,TAU[,SIGMA_SLOW[,TAU_SLOW]] (m, s; tau > 0)");
    m.source = "given: " + spec;
    return m;
}

GnssError::GnssError(const GnssModel& model, std::uint64_t seed) : m_(model), rng_(seed) {
    bias_ = {m_.sigma_bias * n_(rng_), m_.sigma_bias * n_(rng_)};
    slow_ = {m_.sigma_slow * n_(rng_), m_.sigma_slow * n_(rng_)};
}

std::array<double, 2> GnssError::next(double dt) {
    const double phi = std::exp(-std::max(dt, 0.0) / m_.tau);
    const double q = m_.sigma_bias * std::sqrt(std::max(0.0, 1 - phi * phi));
    for (auto& b : bias_) b = phi * b + q * n_(rng_);
    const double phs = std::exp(-std::max(dt, 0.0) / m_.tau_slow);
    const double qs = m_.sigma_slow * std::sqrt(std::max(0.0, 1 - phs * phs));
    for (auto& b : slow_) b = phs * b + qs * n_(rng_);
    return {slow_[0] + bias_[0] + m_.sigma_white * n_(rng_), slow_[1] + bias_[1] + m_.sigma_white * n_(rng_)};
}

} // namespace lanemap::loc
