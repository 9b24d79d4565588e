#include "lanemap/localizer/simulator.hpp"

#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/output_guard.hpp"

#include "lanemap/localizer/odometry_model.hpp"

#include "lanemap/localizer/angles.hpp"

#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/localizer/route.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>
#include <unordered_map>

namespace lanemap::loc {
namespace {

namespace fs = std::filesystem;

// One straight piece of a painted line: where the dashes are and how wide it is.
struct PaintSeg {
    Point2 a, b;
    double s0 = 0;        ///< arclength of a along its marking
    double width = 0.12;
    bool dashed = false;
    double offset = 0;    ///< lateral shift (double lines: +-0.1)
};

class PaintIndex {
public:
    explicit PaintIndex(std::vector<PaintSeg> segs) : segs_(std::move(segs)) {
        for (std::size_t i = 0; i < segs_.size(); ++i) {
            const auto& s = segs_[i];
            cells_.insert(s.a.x, s.a.y, s.b.x, s.b.y, static_cast<int>(i));
        }
    }
    /// Paint cover in [0, 1] at world point p for a pixel footprint fp (metres).
    double cover(double px, double py, double fp) const {
        const std::vector<int>* ids = cells_.at(px, py);
        if (!ids) return 0;
        double best = 0;
        for (int i : *ids) {
            const auto& s = segs_[static_cast<std::size_t>(i)];
            const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y, len2 = dx * dx + dy * dy;
            if (len2 <= 0) continue;
            const double len = std::sqrt(len2);
            const double t = ((px - s.a.x) * dx + (py - s.a.y) * dy) / len2;
            if (t < 0 || t > 1) continue;
            const double n = (-(px - s.a.x) * dy + (py - s.a.y) * dx) / len - s.offset;
            double c = std::clamp(0.5 + (0.5 * s.width - std::fabs(n)) / fp, 0.0, 1.0);
            if (c <= 0) continue;
            if (s.dashed) {
                // 3 m of paint every 12 m (dashes of lane lines on many roads), soft ends.
                const double along = std::fmod(s.s0 + t * len, 12.0);
                c *= std::clamp(std::min(along, 3.0 - along) / fp + 0.5, 0.0, 1.0);
            }
            best = std::max(best, c);
        }
        return best;
    }

private:
    std::vector<PaintSeg> segs_;
    SegmentCells cells_{2.0, 0.5}; ///< 2 m cells, paint up to 0.5 m beside its segment
};

PaintIndex paint_from(const Store& store, const LocalProjection& proj) {
    std::vector<PaintSeg> segs;
    store.for_each_marking([&](const Marking& m) {
        if (m.style == MarkingStyle::none || m.geometry.size() < 2) return;
        const double width = m.kind == MarkingKind::border ? 0.15 : 0.12;
        std::vector<std::pair<double, bool>> parts; // offset, dashed
        switch (m.style) {
        case MarkingStyle::solid: parts = {{0, false}}; break;
        case MarkingStyle::dashed: parts = {{0, true}}; break;
        case MarkingStyle::double_solid: parts = {{-0.1, false}, {0.1, false}}; break;
        case MarkingStyle::solid_dashed: parts = {{0.1, false}, {-0.1, true}}; break;
        case MarkingStyle::dashed_solid: parts = {{0.1, true}, {-0.1, false}}; break;
        case MarkingStyle::none: break;
        }
        double s = 0;
        Point2 prev = proj.forward(m.geometry[0]);
        for (std::size_t i = 1; i < m.geometry.size(); ++i) {
            const Point2 cur = proj.forward(m.geometry[i]);
            for (const auto& [off, dashed] : parts) segs.push_back({prev, cur, s, width, dashed, off});
            s += std::hypot(cur.x - prev.x, cur.y - prev.y);
            prev = cur;
        }
    });
    return PaintIndex(std::move(segs));
}

// A stable texture value in [-1, 1] for a world cell.
double hash01(long long x, long long y, std::uint64_t seed) {
    std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^ seed;
    h ^= h >> 29, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 32;
    return static_cast<double>(h & 0xFFFFFF) / static_cast<double>(0xFFFFFF) * 2.0 - 1.0;
}

struct Shadow {
    Point2 c;
    double r;
};

} // namespace

CameraModel default_sim_camera() {
    CameraModel c;
    c.image_width = 640, c.image_height = 360;
    c.fx = c.fy = 520, c.cx = 320, c.cy = 180;
    c.mount_height = 1.4, c.pitch = 2.0 * kPi / 180, c.x_offset = 1.5;
    return c;
}

SimResult simulate(const std::string& world, const std::string& out_dir, const SimOptions& o, const std::function<void(int, int)>& progress) {
    if (o.frames < 1) throw InputError("--frames must be at least 1");
    if (!(o.rate_hz > 0)) throw InputError("the frame rate must be positive");
    const Store store = Store::open(world, Store::Mode::read_only);
    const Box b = store.bounds();
    if (!b.valid()) throw InputError("map '" + world + "' is empty");
    const LocalProjection proj(LonLat{0.5 * (b.min_lon + b.max_lon), 0.5 * (b.min_lat + b.max_lat)});
    const CameraModel cam = o.camera.fx > 0 ? o.camera : default_sim_camera();
    const double dt = 1.0 / o.rate_hz;
    RouteOptions ro;
    ro.seed = o.seed, ro.waypoints = o.route, ro.cruise_speed = o.cruise_speed;
    ro.length_m = o.frames * dt * o.cruise_speed + 50;
    const auto route = plan_route(store, proj, ro);
    const PaintIndex paint = paint_from(store, proj);
    std::mt19937_64 rng(o.seed * 7919 + 13);
    std::normal_distribution<double> n01(0, 1);
    // Odometry errors as the real drive's (odometry_model.hpp): a wheel-speed scale and a gyro bias
    // for the whole drive (drawn apart, so the rest of the log does not change with them), and noise.
    const OdometryModel odo = default_odometry_model();
    const auto [speed_scale, gyro_bias] = draw_drive_errors(odo, o.seed);
    std::vector<Shadow> shadows;
    if (o.distractors)
        for (double s = 20; s < route.back().s; s += 25 + 20 * std::fabs(n01(rng))) {
            const auto r = route_at(route, s);
            const double side = n01(rng) > 0 ? 1 : -1;
            shadows.push_back({{r.p.x - std::sin(r.heading) * side * (2 + 3 * std::fabs(n01(rng))), r.p.y + std::cos(r.heading) * side * 3}, 1.5 + std::fabs(n01(rng))});
        }
    // Write under a temporary name; move into place when complete. An existing directory is replaced
    // only when it is a log lanemap wrote, and never when it is (or holds) the map.
    refuse_output_over_input(out_dir, {world}, log_input_names());
    AtomicDir out(out_dir, o.overwrite, is_lanemap_log);
    try {
        const fs::path tmp(out.temp_path());
        fs::create_directories(tmp / "image_02" / "data");
        fs::create_directories(tmp / "oxts" / "data");
        cam.save((tmp / "camera.yaml").string());
        std::ofstream img_ts(tmp / "image_02" / "timestamps.txt"), oxts_ts(tmp / "oxts" / "timestamps.txt");
        GnssError gnss(o.gnss, o.seed * 31 + 7);
        std::vector<TruthRow> truth;
        SimResult res;
        double s = 0, prev_heading = route.front().heading, prev_speed = route.front().speed, gss = 0;
        RasterImage img;
        img.width = cam.image_width, img.height = cam.image_height, img.channels = 3;
        img.pixels.resize(static_cast<std::size_t>(img.width) * img.height * 3);
        for (int k = 0; k < o.frames; ++k) {
            const double t = k * dt;
            const RouteSample r = route_at(route, s);
            // At the end of the route the car brakes to a stop and waits.
            const double to_end = route.back().s - s;
            const double speed = std::min(r.speed, std::sqrt(std::max(0.0, 2 * 1.5 * to_end)));
            const double accel = k == 0 ? 0 : (speed - prev_speed) / dt;
            const double dh = wrap_pi(r.heading - prev_heading);
            const double yaw_rate = k == 0 ? r.curvature * speed : dh / dt;
            // Suspension: braking dips the nose, curves lean the body out, the road shakes a little.
            const double pitch = 0.006 * -accel + 0.0015 * std::sin(2 * kPi * t / 1.3) + 0.0007 * n01(rng);
            const double roll = 0.005 * speed * yaw_rate + 0.001 * std::sin(2 * kPi * t / 2.1);
            const double gain = 1.0 + 0.2 * std::sin(2 * kPi * t / 20.0); // clouds, tunnels, the sun
            // Render: every pixel below the horizon sees the ground.
            const GroundHomography g(cam, roll, pitch);
            const auto& R = g.rotation();
            const double c = std::cos(r.heading), sn = std::sin(r.heading);
            const double horizon = g.horizon_row();
            for (int v = 0; v < img.height; ++v) {
                std::uint8_t* row = img.row(v);
                for (int u = 0; u < img.width; ++u) {
                    double grey = 175 + 20 * (static_cast<double>(v) / img.height); // sky and scenery
                    // OpenCV's convention, as the camera file says: pixel (u, v) is centred on (u, v).
                    const double xn = (u - cam.cx) / cam.fx, yn = (v - cam.cy) / cam.fy;
                    const double ray[3] = {R[0] * xn + R[3] * yn + R[6], R[1] * xn + R[4] * yn + R[7], R[2] * xn + R[5] * yn + R[8]};
                    if (v > horizon + 1 && ray[2] < -1e-6) {
                        const double sc = cam.mount_height / -ray[2];
                        const double gx = cam.x_offset + sc * ray[0], gy = cam.y_offset + sc * ray[1];
                        const double wx = r.p.x + c * gx - sn * gy, wy = r.p.y + sn * gx + c * gy;
                        const double fp = std::max(0.01, sc / cam.fx * 1.2);
                        grey = 92 + 7 * hash01(static_cast<long long>(std::floor(wx * 8)), static_cast<long long>(std::floor(wy * 8)), o.seed) +
                               4 * hash01(static_cast<long long>(std::floor(wx)), static_cast<long long>(std::floor(wy)), o.seed + 1);
                        const double p = paint.cover(wx, wy, fp);
                        grey += p * (200 - grey);
                        for (const auto& sh : shadows)
                            if (std::hypot(wx - sh.c.x, wy - sh.c.y) < sh.r) grey *= 0.6;
                    }
                    grey = std::clamp(grey * gain + 2.5 * n01(rng), 0.0, 255.0);
                    std::uint8_t* q = row + 3 * u;
                    q[0] = static_cast<std::uint8_t>(grey * 0.95), q[1] = static_cast<std::uint8_t>(grey), q[2] = static_cast<std::uint8_t>(grey);
                }
            }
            if (o.distractors) {
                // Poles beside the road every 30 m (bright verticals), and a car 18-25 m ahead.
                auto project = [&](double gx, double gy, double gz, double* pu, double* pv) {
                    const double d[3] = {gx - cam.x_offset, gy - cam.y_offset, gz - cam.mount_height};
                    const double pc[3] = {R[0] * d[0] + R[1] * d[1] + R[2] * d[2], R[3] * d[0] + R[4] * d[1] + R[5] * d[2], R[6] * d[0] + R[7] * d[1] + R[8] * d[2]};
                    if (pc[2] < 0.5) return false;
                    *pu = cam.fx * pc[0] / pc[2] + cam.cx, *pv = cam.fy * pc[1] / pc[2] + cam.cy;
                    return true;
                };
                auto fill = [&](double u0, double v0, double u1, double v1, int grey) {
                    for (int v = std::max(0, static_cast<int>(v0)); v < std::min(img.height, static_cast<int>(v1)); ++v)
                        for (int u = std::max(0, static_cast<int>(u0)); u < std::min(img.width, static_cast<int>(u1)); ++u) {
                            std::uint8_t* q = img.row(v) + 3 * u;
                            q[0] = q[1] = q[2] = static_cast<std::uint8_t>(grey);
                        }
                };
                const double first = std::ceil(s / 30.0) * 30.0;
                for (double ps = first; ps < s + 60; ps += 30) {
                    const auto pr = route_at(route, ps);
                    const double wx = pr.p.x - std::sin(pr.heading) * 6.5, wy = pr.p.y + std::cos(pr.heading) * 6.5;
                    const double gx = c * (wx - r.p.x) + sn * (wy - r.p.y), gy = -sn * (wx - r.p.x) + c * (wy - r.p.y);
                    double u0, v0, u1, v1;
                    if (project(gx, gy, 0, &u0, &v0) && project(gx, gy, 5, &u1, &v1)) {
                        const double w = std::max(2.0, 0.15 * cam.fx / std::max(gx, 1.0));
                        fill(u0 - w / 2, v1, u0 + w / 2, v0, 215);
                    }
                }
                const double ahead = 21 + 4 * std::sin(2 * kPi * t / 15);
                const auto cr = route_at(route, s + ahead);
                const double gx = c * (cr.p.x - r.p.x) + sn * (cr.p.y - r.p.y), gy = -sn * (cr.p.x - r.p.x) + c * (cr.p.y - r.p.y);
                double ul, vb, ur, vt;
                if (project(gx, gy + 0.9, 0, &ul, &vb) && project(gx, gy - 0.9, 1.5, &ur, &vt)) {
                    fill(ul, vt, ur, vb, 35);
                    fill(ul, vt, ur, vt + 2, 190); // a bright roof edge: a horizontal line, not paint
                }
            }
            char name[32];
            std::snprintf(name, sizeof name, "%010d", k);
            save_png((tmp / "image_02" / "data" / (std::string(name) + ".png")).string(), img);
            // The OXTS record: GNSS position with the model's error, IMU angles and rates with small noise.
            const auto e = gnss.next(dt);
            gss += e[0] * e[0] + e[1] * e[1];
            const LonLat truth_ll = proj.reverse(r.p);
            const LonLat fix = proj.reverse({r.p.x + e[0], r.p.y + e[1]});
            Oxts ox;
            ox.f[0] = fix.lat, ox.f[1] = fix.lon, ox.f[2] = 400;
            ox.f[3] = roll + 0.0005 * n01(rng), ox.f[4] = pitch + 0.0005 * n01(rng);
            ox.f[5] = r.heading + 0.003 * n01(rng); // a fused heading, about 0.2 deg of noise
            ox.f[6] = speed * std::sin(r.heading), ox.f[7] = speed * std::cos(r.heading);
            ox.f[8] = speed * speed_scale + odo.speed_noise * n01(rng), ox.f[9] = 0, ox.f[10] = 0;
            ox.f[14] = accel, ox.f[15] = speed * yaw_rate;
            ox.f[22] = yaw_rate + gyro_bias + odo.gyro_noise * n01(rng);
            ox.f[23] = o.gnss.stated_accuracy();
            ox.f[24] = 0.05, ox.f[25] = 4, ox.f[26] = 10, ox.f[27] = 5, ox.f[28] = 5, ox.f[29] = 6;
            {
                std::ofstream f(tmp / "oxts" / "data" / (std::string(name) + ".txt"));
                f.precision(12);
                for (int i = 0; i < 30; ++i) f << (i ? " " : "") << ox.f[static_cast<std::size_t>(i)];
                f << "\n";
                f.close();
                if (!f) out.fail_write(errno);
            }
            img_ts << kitti_timestamp(t) << "\n";
            oxts_ts << kitti_timestamp(t) << "\n";
            truth.push_back({k, t, truth_ll.lat, truth_ll.lon, r.heading, r.s, r.lane, r.lane_width});
            prev_heading = r.heading, prev_speed = speed;
            s += speed * dt;
            if (progress) progress(k + 1, o.frames);
            check_interrupted();
        }
        img_ts.close(), oxts_ts.close();
        if (!img_ts || !oxts_ts) out.fail_write(errno);
        write_truth((tmp / "ground_truth.csv").string(), truth);
        write_log_marker(tmp.string(), "simulate", {{"source", "simulated"}, {"map", fs::path(world).filename().string()}, {"seed", o.seed}, {"frames", o.frames}});
        out.commit();
        res.frames = o.frames;
        res.length_m = s;
        res.gnss_rms = std::sqrt(gss / o.frames);
        return res;
    } catch (const std::exception&) {
        out.rethrow_write_failure(); // a full disk names the log, not a file inside its temporary
    }
}

} // namespace lanemap::loc
