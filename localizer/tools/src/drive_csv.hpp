#pragma once
// Reading a comma2k19-style drive (CSV tables of numbers): shared by the GNSS and odometry fits.
#include <string>
#include <vector>

namespace lanemap::loc::drive_csv {

/// The rows of a CSV file of numbers after its header; each row at least min_cols wide, at least
/// 20 rows. Throws InputError naming the file and line.
std::vector<std::vector<double>> read(const std::string& path, std::size_t min_cols);

/// Sample standard deviation (n - 1).
double stddev(const std::vector<double>& v);

/// pose_fused.csv in a local east/north frame at its first position: times (s), east, north (m),
/// and the horizontal velocity east, north (m/s) from its ECEF velocity.
struct FusedPose {
    double lon0 = 0, lat0 = 0; ///< the frame's origin, degrees
    std::vector<double> t, east, north, ve, vn;
};
FusedPose read_fused_pose(const std::string& dir);

/// Linear interpolation of v (sampled at increasing times ts) at t; false outside.
bool interpolate(const std::vector<double>& ts, const std::vector<double>& v, double t, double* out);

} // namespace lanemap::loc::drive_csv
