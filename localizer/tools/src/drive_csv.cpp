#include "drive_csv.hpp"
#include "csv_table.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"

#include <GeographicLib/Geocentric.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace lanemap::loc::drive_csv {

std::vector<std::vector<double>> read(const std::string& path, std::size_t min_cols) {
    const csv::Table t = csv::read(path);
    std::vector<std::vector<double>> rows;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        if (t.rows[r].size() < min_cols)
            throw InputError("'" + path + "' line " + std::to_string(t.lines[r]) + " has " + std::to_string(t.rows[r].size()) + " columns");
        std::vector<double> row;
        for (std::size_t c = 0; c < t.rows[r].size(); ++c) row.push_back(t.number(r, c, 1e300));
        rows.push_back(std::move(row));
    }
    if (rows.size() < 20) throw InputError("'" + path + "' has too few rows to fit a model");
    return rows;
}

double stddev(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

FusedPose read_fused_pose(const std::string& dir) {
    const auto rows = read((std::filesystem::path(dir) / "pose_fused.csv").string(), 4);
    const auto& earth = GeographicLib::Geocentric::WGS84();
    double lat0 = 0, lon0 = 0, h = 0;
    earth.Reverse(rows[0][1], rows[0][2], rows[0][3], lat0, lon0, h);
    const LocalProjection proj(LonLat{lon0, lat0});
    const double k = std::acos(-1.0) / 180.0;
    const double sl = std::sin(lat0 * k), cl = std::cos(lat0 * k), so = std::sin(lon0 * k), co = std::cos(lon0 * k);
    FusedPose p;
    p.lon0 = lon0, p.lat0 = lat0;
    for (const auto& r : rows) {
        double lat, lon;
        earth.Reverse(r[1], r[2], r[3], lat, lon, h);
        const auto q = proj.forward({lon, lat});
        p.t.push_back(r[0]), p.east.push_back(q.x), p.north.push_back(q.y);
        // ECEF velocity to east/north at the origin (the drive spans a few km: the frame hardly turns).
        const double vx = r.size() > 10 ? r[8] : 0, vy = r.size() > 10 ? r[9] : 0, vz = r.size() > 10 ? r[10] : 0;
        p.ve.push_back(-so * vx + co * vy);
        p.vn.push_back(-sl * co * vx - sl * so * vy + cl * vz);
    }
    return p;
}

bool interpolate(const std::vector<double>& ts, const std::vector<double>& v, double t, double* out) {
    const auto it = std::lower_bound(ts.begin(), ts.end(), t);
    if (it == ts.begin() || it == ts.end()) return false;
    const std::size_t j = static_cast<std::size_t>(it - ts.begin());
    const double a = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
    *out = v[j - 1] + a * (v[j] - v[j - 1]);
    return true;
}

} // namespace lanemap::loc::drive_csv
