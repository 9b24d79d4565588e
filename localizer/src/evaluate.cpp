#include "lanemap/localizer/evaluate.hpp"
#include "lanemap/localizer/angles.hpp"

#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/icp.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace lanemap::loc {
namespace {


struct TrajIn {
    double lat, lon, heading, weak_ratio, gnss_lat, gnss_lon;
};

std::map<int, TrajIn> read_traj(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError("cannot read trajectory '" + path + "'");
    std::string line;
    std::getline(f, line);
    std::vector<std::string> cols;
    {
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cols.push_back(c);
    }
    auto col = [&](const std::string& name) {
        const auto it = std::find(cols.begin(), cols.end(), name);
        if (it == cols.end()) throw InputError("'" + path + "' has no column '" + name + "' (not a lanemap trajectory)");
        return static_cast<std::size_t>(it - cols.begin());
    };
    const std::size_t cf = col("frame"), clat = col("lat"), clon = col("lon"), ch = col("heading"), cw = col("weak_ratio"), cgl = col("gnss_lat"),
                      cgo = col("gnss_lon");
    std::map<int, TrajIn> out;
    int n = 1;
    while (std::getline(f, line)) {
        ++n;
        if (line.empty()) continue;
        std::vector<double> v;
        std::stringstream ss(line);
        std::string c;
        try {
            while (std::getline(ss, c, ',')) v.push_back(std::stod(c));
        } catch (const std::exception&) {
            throw InputError("'" + path + "' line " + std::to_string(n) + ": '" + c + "' is not a number");
        }
        if (v.size() < cols.size()) throw InputError("'" + path + "' line " + std::to_string(n) + " is short");
        out[static_cast<int>(v[cf])] = {v[clat], v[clon], v[ch], v[cw], v[cgl], v[cgo]};
    }
    return out;
}

} // namespace

ErrorStats error_stats(std::vector<double> v) {
    ErrorStats s;
    s.n = static_cast<int>(v.size());
    if (v.empty()) return s;
    double ss = 0;
    for (double x : v) ss += x * x, s.max = std::max(s.max, std::fabs(x));
    s.rms = std::sqrt(ss / static_cast<double>(v.size()));
    for (auto& x : v) x = std::fabs(x);
    std::sort(v.begin(), v.end());
    s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1)];
    return s;
}

Evaluation evaluate_trajectory(const std::string& traj_csv, const std::string& truth_csv) {
    const auto traj = read_traj(traj_csv);
    const auto truth = read_truth(truth_csv);
    if (truth.empty()) throw InputError("'" + truth_csv + "' has no rows");
    const LocalProjection proj(LonLat{truth[0].lon, truth[0].lat});
    Evaluation e;
    std::vector<double> lat, lon, hd, lon_c, lon_u, glat, glon;
    int in_lane = 0, gnss_in_lane = 0;
    for (const auto& t : truth) {
        const auto it = traj.find(t.frame);
        if (it == traj.end()) continue;
        const auto& r = it->second;
        const Point2 pt = proj.forward({t.lon, t.lat}), pe = proj.forward({r.lon, r.lat}), pg = proj.forward({r.gnss_lon, r.gnss_lat});
        const double c = std::cos(t.heading), s = std::sin(t.heading);
        auto split = [&](const Point2& p, double* along, double* across) {
            const double dx = p.x - pt.x, dy = p.y - pt.y;
            *along = c * dx + s * dy, *across = -s * dx + c * dy;
        };
        double a, b, ga, gb;
        split(pe, &a, &b);
        split(pg, &ga, &gb);
        lat.push_back(b), lon.push_back(a), glat.push_back(gb), glon.push_back(ga);
        hd.push_back(wrap_pi(r.heading - t.heading) * 180 / kPi);
        (r.weak_ratio > 0.05 ? lon_c : lon_u).push_back(a);
        in_lane += std::fabs(b) < 0.5 * t.lane_width;
        gnss_in_lane += std::fabs(gb) < 0.5 * t.lane_width;
        e.s.push_back(t.s), e.lat_err.push_back(b), e.lon_err.push_back(a), e.gnss_lat_err.push_back(gb), e.gnss_lon_err.push_back(ga);
        e.distance_m = t.s;
    }
    if (lat.empty()) throw InputError("no frame of '" + traj_csv + "' is in '" + truth_csv + "'");
    e.frames = static_cast<int>(lat.size());
    e.lateral = error_stats(lat), e.longitudinal = error_stats(lon), e.heading_deg = error_stats(hd);
    e.longitudinal_constrained = error_stats(lon_c), e.longitudinal_unconstrained = error_stats(lon_u);
    e.gnss_lateral = error_stats(glat), e.gnss_longitudinal = error_stats(glon);
    e.right_lane = static_cast<double>(in_lane) / e.frames;
    e.gnss_right_lane = static_cast<double>(gnss_in_lane) / e.frames;
    return e;
}

void plot_evaluation(const Evaluation& e, const std::string& png, const std::string& title) {
    const int W = 1000, H = 560, left = 70, right = 20, top = 40, gap = 50;
    const int ph = (H - top - gap - 40) / 2;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(img, title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
    const double smax = e.s.empty() ? 1.0 : std::max(1.0, e.s.back());
    auto panel = [&](int y0, const std::vector<double>& loc, const std::vector<double>& gnss, const std::string& name) {
        double m = 0.1;
        for (double v : gnss) m = std::max(m, std::fabs(v));
        for (double v : loc) m = std::max(m, std::fabs(v));
        m *= 1.1;
        cv::rectangle(img, {left, y0}, {W - right, y0 + ph}, {0, 0, 0}, 1);
        auto X = [&](double s) { return left + static_cast<int>((W - left - right) * s / smax); };
        auto Y = [&](double v) { return y0 + ph / 2 - static_cast<int>(v / m * ph / 2); };
        cv::line(img, {left, Y(0)}, {W - right, Y(0)}, {200, 200, 200}, 1);
        for (const auto& [vals, colour] : {std::pair{&gnss, cv::Scalar(40, 120, 230)}, std::pair{&loc, cv::Scalar(160, 60, 0)}})
            for (std::size_t i = 1; i < vals->size(); ++i)
                cv::line(img, {X(e.s[i - 1]), Y((*vals)[i - 1])}, {X(e.s[i]), Y((*vals)[i])}, colour, 1, cv::LINE_AA);
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s error, m (+-%.2f)", name.c_str(), m);
        cv::putText(img, buf, {left + 5, y0 + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    };
    panel(top, e.lat_err, e.gnss_lat_err, "lateral");
    panel(top + ph + gap, e.lon_err, e.gnss_lon_err, "longitudinal");
    char legend[160];
    std::snprintf(legend, sizeof legend, "distance %.0f m   blue: lanemap (lateral RMS %.3f m)   orange: GNSS (lateral RMS %.2f m)", smax, e.lateral.rms,
                  e.gnss_lateral.rms);
    cv::putText(img, legend, {left, H - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    RasterImage out;
    out.width = W, out.height = H, out.channels = 3;
    out.pixels.assign(img.data, img.data + static_cast<std::size_t>(W) * H * 3);
    save_png(png, out);
}

} // namespace lanemap::loc
