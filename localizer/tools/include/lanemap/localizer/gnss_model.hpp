#pragma once
// A GNSS position error model: white noise plus two wandering biases (first-order Gauss-Markov, per
// axis): a fast one of seconds and a slow one longer than any short drive, and its fit from a real drive
// (fix minus fused pose).
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace lanemap::loc {

struct GnssModel {
    double sigma_white = 0.0; ///< per-fix noise, metres per axis
    double sigma_bias = 0.0;  ///< stationary standard deviation of the bias, metres per axis
    double tau = 1.0;         ///< correlation time of the bias, seconds (> 0)
    double sigma_slow = 0.0;  ///< the slow bias, metres per axis
    double tau_slow = 300.0;  ///< its correlation time, seconds (> 0)
    std::string source;       ///< where the numbers come from
    /// The position accuracy a receiver with these errors states (OXTS pos_accuracy), metres.
    double stated_accuracy() const { return std::hypot(sigma_slow + sigma_bias, sigma_white); }
};

/// The model fitted from comma2k19 Example_1 (see fit_gnss_model; tests re-fit it from the data).
GnssModel default_gnss_model();

struct GnssFit {
    GnssModel model;
    int fixes = 0;
    double duration_s = 0;
    double rms_error = 0; ///< horizontal RMS of fix minus fused, metres
};

/// Fits the model from a comma2k19-style directory: gnss_ublox.csv (t_boot_s, lat_deg, lon_deg, ...)
/// and pose_fused.csv (t_boot_s, ecef_x_m, ecef_y_m, ecef_z_m, ...). The error is the fix minus the
/// fused pose interpolated to the fix time, east and north. White noise from first differences
/// (var(de) = 2 sigma_w^2); the fast bias from a 2 s centred moving average (its standard deviation, and
/// the lag where its autocorrelation falls below 1/e); the slow bias from the mean error (a drive of a
/// minute cannot show its correlation time, which stays at 300 s). Throws InputError.
GnssFit fit_gnss_model(const std::string& dir);

/// "real" (the default model), "none", "SIGMA_W,SIGMA_B,TAU[,SIGMA_SLOW[,TAU_SLOW]]" (metres and
/// seconds) or a directory to fit from. Throws InputError.
GnssModel parse_gnss_model(const std::string& spec);

/// Draws errors from a model at successive fix times.
class GnssError {
public:
    GnssError(const GnssModel& model, std::uint64_t seed);
    /// The error (east, north) metres of the next fix, dt seconds after the previous one.
    std::array<double, 2> next(double dt);

private:
    GnssModel m_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> n_{0.0, 1.0};
    std::array<double, 2> bias_{}, slow_{};
};

} // namespace lanemap::loc
