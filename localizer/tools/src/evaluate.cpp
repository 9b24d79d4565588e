#include "lanemap/localizer/evaluate.hpp"

#include "csv_table.hpp"
#include "lanemap/localizer/angles.hpp"

#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/map_source.hpp"
#include "lanemap/localizer/icp.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace lanemap::loc {
namespace {


struct TrajIn {
    double lat, lon, heading, weak_ratio, gnss_lat, gnss_lon;
    bool icp_used = false;  ///< absent in old trajectories: false
    std::string fallback;   ///< why the prior stood (empty: the registration was used)
    double time = 0, x = 0, y = 0;
    bool gnss_fix = true, gnss_rejected = false; ///< absent in older trajectories: a fix, used
    double map_offset = std::numeric_limits<double>::quiet_NaN();
    double unmapped_line = std::numeric_limits<double>::quiet_NaN();
};

std::map<int, TrajIn> read_traj(const std::string& path) {
    const csv::Table t = csv::read(path, "trajectory ");
    auto col = [&](const std::string& name) {
        const auto c = t.column(name);
        if (!c) throw InputError("'" + path + "' has no column '" + name + "' (not a lanemap trajectory)");
        return *c;
    };
    const std::size_t cf = col("frame"), clat = col("lat"), clon = col("lon"), ch = col("heading"), cw = col("weak_ratio"), cgl = col("gnss_lat"),
                      cgo = col("gnss_lon");
    const auto cu = t.column("icp_used"), cfb = t.column("fallback"), ct = t.column("time"), cx = t.column("x"), cy = t.column("y");
    const auto cfix = t.column("gnss_fix"), crej = t.column("gnss_rejected"), coff = t.column("map_offset"),
               cun = t.column("unmapped_line");
    std::map<int, TrajIn> out;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        if (t.rows[r].size() < t.header.size()) throw InputError("'" + path + "' line " + std::to_string(t.lines[r]) + " is short");
        // Only the columns used are numbers to check; each must be finite, within its range.
        const double frame = t.number(r, cf, 1e9);
        TrajIn in{t.number(r, clat, 90), t.number(r, clon, 180), t.number(r, ch, 100), t.number(r, cw, 1e12), t.number(r, cgl, 90),
                  t.number(r, cgo, 180), false, {}};
        if (cu) in.icp_used = t.number(r, *cu, 1) != 0;
        if (cfb) in.fallback = t.rows[r][*cfb];
        if (ct) in.time = t.number(r, *ct, 1e9);
        if (cx && cy) in.x = t.number(r, *cx, 1e8), in.y = t.number(r, *cy, 1e8);
        if (cfix) in.gnss_fix = t.number(r, *cfix, 1) != 0;
        if (crej) in.gnss_rejected = t.number(r, *crej, 1) != 0;
        if (coff && !t.rows[r][*coff].empty()) in.map_offset = t.number(r, *coff, 1e3);
        if (cun && !t.rows[r][*cun].empty()) in.unmapped_line = t.number(r, *cun, 1e3);
        out[static_cast<int>(frame)] = in;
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
    std::vector<TrajRow> rows;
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
        lat.push_back(b), lon.push_back(a);
        if (r.gnss_fix) glat.push_back(gb), glon.push_back(ga);
        hd.push_back(wrap_pi(r.heading - t.heading) * 180 / kPi);
        (r.weak_ratio > 0.05 ? lon_c : lon_u).push_back(a);
        in_lane += std::fabs(b) < 0.5 * t.lane_width;
        e.diverged += std::fabs(b) > 1.0;
        e.icp_used += r.icp_used ? 1 : 0;
        if (!r.icp_used && !r.fallback.empty()) ++e.fallbacks[r.fallback];
        if (r.fallback == "lane_from_gnss" || r.fallback == "lane_from_lines") ++e.lane_moves[r.fallback];
        gnss_in_lane += r.gnss_fix && std::fabs(gb) < 0.5 * t.lane_width;
        // A frame without a fix holds the last one: no GNSS error to show.
        const double nan = std::numeric_limits<double>::quiet_NaN();
        e.s.push_back(t.s), e.lat_err.push_back(b), e.lon_err.push_back(a), e.gnss_lat_err.push_back(r.gnss_fix ? gb : nan),
            e.gnss_lon_err.push_back(r.gnss_fix ? ga : nan);
        e.distance_m = t.s;
        e.frame.push_back(t.frame), e.time.push_back(t.time), e.gnss_fix.push_back(r.gnss_fix), e.gnss_rejected.push_back(r.gnss_rejected);
        e.fallback.push_back(r.fallback);
        e.gnss_without_fix += !r.gnss_fix, e.gnss_rejected_frames += r.gnss_rejected, e.map_disagrees += r.fallback == "map_disagrees";
        TrajRow row;
        row.frame = t.frame, row.time = r.time, row.lat = r.lat, row.lon = r.lon, row.x = r.x, row.y = r.y, row.map_offset = r.map_offset;
        row.unmapped_line = r.unmapped_line;
        row.fallback = r.fallback == "map_disagrees" ? Fallback::map_disagrees : Fallback::none;
        rows.push_back(row);
    }
    e.findings = map_findings(rows);
    if (lat.empty()) throw InputError("no frame of '" + traj_csv + "' is in '" + truth_csv + "'");
    e.frames = static_cast<int>(lat.size());
    e.lateral = error_stats(lat), e.longitudinal = error_stats(lon), e.heading_deg = error_stats(hd);
    e.longitudinal_constrained = error_stats(lon_c), e.longitudinal_unconstrained = error_stats(lon_u);
    e.gnss_lateral = error_stats(glat), e.gnss_longitudinal = error_stats(glon);
    e.right_lane = static_cast<double>(in_lane) / e.frames;
    e.gnss_right_lane = glat.empty() ? 0.0 : static_cast<double>(gnss_in_lane) / static_cast<double>(glat.size());
    e.icp_used /= e.frames;
    return e;
}

ErrorStats longitudinal_after_across(const Evaluation& e, const std::string& map_path, const std::string& truth_csv, double window_m) {
    const auto source = open_map_source(map_path);
    const auto truth = read_truth(truth_csv);
    std::vector<double> seen_at; // distances driven where a line across was in view, ascending
    const double min_cos_across = std::cos(60.0 * kPi / 180.0); // |cos| of the angle to the heading
    for (const auto& t : truth) {
        const LocalProjection proj(LonLat{t.lon, t.lat});
        const double c = std::cos(t.heading), sn = std::sin(t.heading);
        bool seen = false;
        for (const auto& g : source->segments_near({t.lon, t.lat}, 25.0, true)) {
            if (!g.across) continue;
            const Point2 a = proj.forward(g.a), b = proj.forward(g.b);
            const double dx = b.x - a.x, dy = b.y - a.y, n = std::hypot(dx, dy);
            if (n <= 0 || std::fabs(c * dx + sn * dy) / n > min_cos_across) continue;
            // The segment's middle in the vehicle frame (x ahead, y left).
            const double mx = 0.5 * (a.x + b.x), my = 0.5 * (a.y + b.y);
            const double ahead = c * mx + sn * my, left = -sn * mx + c * my;
            seen = seen || (ahead >= 3.0 && ahead <= 20.0 && std::fabs(left) <= 5.0 + 0.5 * n);
        }
        if (seen) seen_at.push_back(t.s);
    }
    std::vector<double> lon;
    for (std::size_t k = 0; k < e.s.size(); ++k) {
        const auto it = std::upper_bound(seen_at.begin(), seen_at.end(), e.s[k]);
        if (it != seen_at.begin() && e.s[k] - *std::prev(it) <= window_m) lon.push_back(e.lon_err[k]);
    }
    return error_stats(lon);
}

nlohmann::ordered_json fault_figures(const Evaluation& e, const nlohmann::ordered_json& faults) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    const std::size_t n = e.time.size();
    auto lateral_in = [&](auto&& in) {
        std::vector<double> v;
        int lane = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (in(i)) v.push_back(e.lat_err[i]), lane += std::fabs(e.lat_err[i]) < 1.75;
        const ErrorStats st = error_stats(v);
        return nlohmann::ordered_json{{"frames", st.n}, {"lateral_rms_m", st.rms}, {"lateral_max_m", st.max},
                                      {"right_lane", st.n ? static_cast<double>(lane) / st.n : 0.0}};
    };
    if (faults.contains("gnss_outage"))
        for (const auto& w : faults["gnss_outage"]) {
            const double from = w.value("from_s", 0.0), to = w.value("to_s", 0.0);
            auto j = lateral_in([&](std::size_t i) { return e.time[i] >= from && e.time[i] < to; });
            // How far the pose steps when fixes return: the largest change of the error from one
            // frame to the next over the 10 s after.
            double step = 0;
            for (std::size_t i = 1; i < n; ++i)
                if (e.time[i] >= to && e.time[i] < to + 10)
                    step = std::max(step, std::hypot(e.lat_err[i] - e.lat_err[i - 1], e.lon_err[i] - e.lon_err[i - 1]));
            j["from_s"] = from, j["to_s"] = to, j["return_step_max_m"] = step;
            out["gnss_outage"].push_back(j);
        }
    if (faults.contains("gnss_jump"))
        for (const auto& w : faults["gnss_jump"]) {
            const double at = w.value("at_s", 0.0), to = w.value("to_s", at);
            auto j = lateral_in([&](std::size_t i) { return e.time[i] >= at && e.time[i] < to + 5; });
            double flagged = -1;
            int refused = 0;
            for (std::size_t i = 0; i < n; ++i) {
                if (e.time[i] < at - 1e-6 || e.time[i] >= to) continue;
                refused += e.gnss_rejected[i];
                if (flagged < 0 && e.gnss_rejected[i]) flagged = e.time[i] - at;
            }
            j["at_s"] = at, j["metres"] = w.value("metres", 0.0), j["refused_frames"] = refused;
            j["flagged_after_s"] = flagged >= 0 ? nlohmann::ordered_json(flagged) : nlohmann::ordered_json();
            out["gnss_jump"].push_back(j);
        }
    if (faults.contains("map_shift")) {
        const auto& m = faults["map_shift"];
        const double from = m.value("from_m", 0.0), to = m.value("to_m", 0.0), shift = m.value("metres", 0.0);
        auto j = lateral_in([&](std::size_t i) { return e.s[i] >= from && e.s[i] < to; });
        // The finding that covers most of the stretch.
        double best = 0;
        const MapFinding* found = nullptr;
        for (const auto& f : e.findings) {
            if (f.kind != "map_offset") continue;
            double cover = 0;
            for (std::size_t i = 0; i < n; ++i)
                cover += e.frame[i] >= f.from_frame && e.frame[i] <= f.to_frame && e.s[i] >= from && e.s[i] < to;
            if (cover > best) best = cover, found = &f;
        }
        j["metres"] = shift, j["from_m"] = from, j["to_m"] = to, j["lines"] = m.value("lines", -1);
        j["stretch_share_found"] = j["frames"].get<int>() ? best / j["frames"].get<int>() : 0.0;
        if (found) j["offset_m"] = found->offset_m, j["offset_error_m"] = found->offset_m - shift;
        out["map_shift"] = j;
    }
    if (faults.contains("restriped")) {
        // Right lane as seen: the truth is the world's, so the figures over the stretch are the
        // lateral error against where the car is, whatever lines the map draws there.
        const auto& m = faults["restriped"];
        const double from = m.value("from_m", 0.0), to = m.value("to_m", 0.0);
        auto j = lateral_in([&](std::size_t i) { return e.s[i] >= from && e.s[i] < to; });
        int disagrees = 0, used = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (e.s[i] >= from && e.s[i] < to) disagrees += e.fallback[i] == "map_disagrees", used += e.fallback[i].empty();
        j["lanes"] = m.value("lanes", 0), j["from_m"] = from, j["to_m"] = to;
        j["registered_frames"] = used, j["map_disagrees_frames"] = disagrees;
        // The report's findings of lines the map lacks over the stretch.
        int covered = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (e.s[i] < from || e.s[i] >= to) continue;
            bool in = false;
            for (const auto& f : e.findings) in = in || (f.kind == "line_not_in_map" && e.frame[i] >= f.from_frame && e.frame[i] <= f.to_frame);
            covered += in;
        }
        j["stretch_share_found"] = j["frames"].get<int>() ? static_cast<double>(covered) / j["frames"].get<int>() : 0.0;
        out["restriped"] = j;
    }
    return out;
}

int DetectionCheck::frames_off(double off_m) const {
    int n = 0;
    for (const auto& f : frame_offsets) n += std::fabs(f.offset) > off_m; // NaN compares false
    return n;
}

DetectionCheck check_detections(const std::string& map_path, const std::string& log_dir, const std::string& truth_csv, int every, double within_m,
                                std::vector<CheckedPoint>* checked) {
    const auto log = read_log(log_dir);
    const auto truth = read_truth(truth_csv);
    if (truth.empty()) throw InputError("'" + truth_csv + "' has no rows");
    auto source = open_map_source(map_path);
    const LocalProjection proj(LonLat{truth[0].lon, truth[0].lat});
    LocalMap local(*source, proj);
    DetectorOptions dopt;
    Detector detector(dopt, log.camera);
    DetectionCheck out;
    out.within_m = within_m;
    std::vector<double> offsets, dists;
    long points = 0, within = 0, points_with_map = 0, within_shifted = 0, points_mapped = 0, within_mapped = 0;
    std::map<int, const LogFrame*> by_index; // the log's frames by number (bad ones may be left out)
    for (const auto& f : log.frames) by_index[f.index] = &f;
    for (const auto& t : truth) {
        if (t.frame % std::max(every, 1) != 0) continue;
        const auto fit = by_index.find(t.frame);
        if (fit == by_index.end()) continue;
        const auto& fr = *fit->second;
        const Point2 p = proj.forward({t.lon, t.lat});
        const auto& segs = local.around(p);
        const auto img = load_bgr(fr.image);
        const auto dets = detector.detect(img.pixels.data(), img.width, img.height, img.stride(), fr.oxts.roll(), fr.oxts.pitch());
        ++out.frames;
        const double c = std::cos(t.heading), s = std::sin(t.heading);
        bool near_map = false;
        for (const auto& seg : segs)
            if (std::hypot(0.5 * (seg.a.x() + seg.b.x()) - p.x, 0.5 * (seg.a.y() + seg.b.y()) - p.y) < 15 + 0.5 * (seg.b - seg.a).norm()) near_map = true;
        if (!near_map) ++out.frames_without_map;
        // The nearest map line to a ground point: distance and foot.
        auto nearest = [&](const Eigen::Vector2d& q, Eigen::Vector2d* foot) {
            double best = 1e9;
            for (const auto& seg : segs) {
                const Eigen::Vector2d ab = seg.b - seg.a;
                const double l2 = ab.squaredNorm();
                if (l2 < 1e-9) continue;
                const double u = std::clamp((q - seg.a).dot(ab) / l2, 0.0, 1.0);
                const Eigen::Vector2d f = seg.a + u * ab;
                const double dist = (q - f).norm();
                if (dist < best) best = dist, *foot = f;
            }
            return best;
        };
        const Eigen::Vector2d left(-s, c);
        std::vector<Eigen::Vector2d> ground;
        std::vector<double> frame_offsets;
        for (const auto& d : dets) {
            if (std::isnan(d.x)) continue;
            ++points;
            const Eigen::Vector2d q(p.x + c * d.x - s * d.y, p.y + s * d.x + c * d.y);
            ground.push_back(q);
            Eigen::Vector2d foot = Eigen::Vector2d::Zero();
            const double best = nearest(q, &foot);
            within += best < within_m;
            if (near_map) points_mapped++, within_mapped += best < within_m;
            if (checked) checked->push_back({t.frame, d.u, d.v, d.x, d.y, d.strength, best < 15 ? best : -1.0, best < 15 ? left.dot(foot - q) : 0.0});
            if (best < 1.5) {
                offsets.push_back(left.dot(foot - q));
                frame_offsets.push_back(offsets.back());
                dists.push_back(best);
            }
        }
        // The same with the paint moved onto the map by this frame's median offset: what is left off
        // the lines is the detector's, not the map's.
        out.frame_offsets.push_back({t.frame, t.lat, t.lon, t.s, static_cast<int>(frame_offsets.size()), std::numeric_limits<double>::quiet_NaN()});
        if (!frame_offsets.empty()) {
            std::nth_element(frame_offsets.begin(), frame_offsets.begin() + static_cast<long>(frame_offsets.size() / 2), frame_offsets.end());
            const double shift = frame_offsets[frame_offsets.size() / 2];
            if (frame_offsets.size() >= 20) out.frame_offsets.back().offset = shift;
            for (const auto& q : ground) {
                Eigen::Vector2d foot = Eigen::Vector2d::Zero();
                within_shifted += nearest(q + shift * left, &foot) < within_m;
            }
            points_with_map += static_cast<long>(ground.size());
        }
    }
    if (out.frames == 0) throw InputError("no frame of '" + log_dir + "' is in '" + truth_csv + "'");
    out.points_per_frame = static_cast<double>(points) / out.frames;
    out.share_within = points ? static_cast<double>(within) / static_cast<double>(points) : 0.0;
    out.share_within_mapped = points_mapped ? static_cast<double>(within_mapped) / static_cast<double>(points_mapped) : 0.0;
    out.share_within_map_offset = points_with_map ? static_cast<double>(within_shifted) / static_cast<double>(points_with_map) : 0.0;
    out.offset_points = static_cast<int>(offsets.size());
    auto quantile = [](std::vector<double> v, double q) {
        if (v.empty()) return 0.0;
        const auto k = static_cast<std::size_t>(std::clamp(q * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
        std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
        return v[k];
    };
    out.offset_median = quantile(offsets, 0.5), out.offset_p25 = quantile(offsets, 0.25), out.offset_p75 = quantile(offsets, 0.75);
    out.offset_abs_median = quantile(dists, 0.5);
    return out;
}

void plot_evaluation(const Evaluation& e, const std::string& png, const std::string& title) {
    const int W = 1000, H = 560, left = 70, right = 20, top = 40, gap = 50;
    const int ph = (H - top - gap - 40) / 2;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(img, title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
    const double smax = e.s.empty() ? 1.0 : std::max(1.0, e.s.back());
    auto panel = [&](int y0, const std::vector<double>& loc, const std::vector<double>& gnss, const std::string& name) {
        double m = 0.1;
        for (double v : gnss) m = std::isfinite(v) ? std::max(m, std::fabs(v)) : m;
        for (double v : loc) m = std::max(m, std::fabs(v));
        m *= 1.1;
        cv::rectangle(img, {left, y0}, {W - right, y0 + ph}, {0, 0, 0}, 1);
        auto X = [&](double s) { return left + static_cast<int>((W - left - right) * s / smax); };
        auto Y = [&](double v) { return y0 + ph / 2 - static_cast<int>(v / m * ph / 2); };
        cv::line(img, {left, Y(0)}, {W - right, Y(0)}, {200, 200, 200}, 1);
        for (const auto& [vals, colour] : {std::pair{&gnss, cv::Scalar(40, 120, 230)}, std::pair{&loc, cv::Scalar(160, 60, 0)}})
            for (std::size_t i = 1; i < vals->size(); ++i)
                if (std::isfinite((*vals)[i - 1]) && std::isfinite((*vals)[i])) // no line through an outage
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
