#pragma once
// Trajectory against truth: lateral, longitudinal and heading error (in the frame of the true pose),
// the share of frames in the right lane, the same for the raw GNSS fixes, and a plot.
#include <string>
#include <vector>

namespace lanemap::loc {

struct ErrorStats {
    double rms = 0, p95 = 0, max = 0;
    int n = 0;
};

struct Evaluation {
    int frames = 0;
    double distance_m = 0;
    ErrorStats lateral, longitudinal, heading_deg;
    /// Longitudinal error where the map constrained it (the ICP's weak ratio above 0.05: curves,
    /// crossings) and where it did not (straight roads: GNSS and odometry alone).
    ErrorStats longitudinal_constrained, longitudinal_unconstrained;
    double right_lane = 0; ///< share of frames with |lateral error| under half the lane width
    ErrorStats gnss_lateral, gnss_longitudinal;
    double gnss_right_lane = 0;
    std::vector<double> s, lat_err, lon_err, gnss_lat_err, gnss_lon_err; ///< per frame, for plots
};

/// Reads TRAJ.csv (traj_header columns) and ground_truth.csv; frames are matched by number.
/// Throws InputError.
Evaluation evaluate_trajectory(const std::string& traj_csv, const std::string& truth_csv);

/// Error over distance: lateral and longitudinal panels, localizer and GNSS. Writes a PNG atomically.
void plot_evaluation(const Evaluation& e, const std::string& png, const std::string& title);

ErrorStats error_stats(std::vector<double> abs_errors);

} // namespace lanemap::loc
