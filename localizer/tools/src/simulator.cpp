#include "lanemap/localizer/simulator.hpp"

#include "lanemap/map/output_guard.hpp"

#include "lanemap/localizer/odometry_model.hpp"

#include "sim_noise.hpp"
#include "sim_render.hpp"
#include "sim_scene.hpp"

#include "lanemap/localizer/angles.hpp"

#include "lanemap/localizer/drive_log.hpp"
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

namespace lanemap::loc {

namespace fs = std::filesystem;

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
    // A log over the map is refused before the scene is built (that takes a while on a long route).
    refuse_output_over_input(out_dir, {world}, log_input_names());
    std::mt19937_64 rng(o.seed * 7919 + 13);
    std::normal_distribution<double> n01(0, 1);
    // Odometry errors as the real drive's (odometry_model.hpp): a wheel-speed scale and a gyro bias
    // for the whole drive (drawn apart, so the rest of the log does not change with them), and noise.
    const OdometryModel odo = default_odometry_model();
    const auto [speed_scale, gyro_bias] = draw_drive_errors(odo, o.seed);
    // A real map lies off the paint by a field that changes over tens of metres and by each line's
    // own error (its lane drawn too wide or narrow; KITTI 0001's OSM map: 0.2-0.5 m, quartiles of
    // map minus paint -0.42 / +0.07 m): half the error each, as RMS.
    const sim::Scene scene(store, proj, route, o.seed, o.realistic, o.distractors, o.map_error_m / std::sqrt(2.0));
    // The common part: the world is the map moved by a field over 60 m. The frames are rendered in the
    // map's frame as they are (a shift of the whole scene moves the car with it); the truth and the
    // GNSS fixes are where the car really is.
    const sim::DisplacementField map_error(o.map_error_m / std::sqrt(2.0), 60.0, o.seed * 0x2545F4914F6CDD1Dull + 5);
    sim::Camera camera(scene, cam, o.seed);
    // Write under a temporary name; move into place when complete. An existing directory is replaced
    // only when it is a log lanemap wrote, and never when it is (or holds) the map.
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
        const double car_tone = o.realistic ? 30 + 180 * std::fabs(std::sin(1.7 * static_cast<double>(o.seed))) : 35;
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
            sim::FramePose fp{k, t, r.p, r.heading, roll, pitch, speed, {}};
            if (o.distractors) {
                // A car ahead in the lane, 17-25 m away.
                const auto cr = route_at(route, s + 21 + 4 * std::sin(2 * kPi * t / 15));
                sim::Solid car{sim::Solid::Kind::car, cr.p, cr.heading, 4.3, 1.8, 1.5, o.realistic ? 0.18 : 0.0, car_tone, 1};
                fp.movers.push_back(car);
            }
            camera.render(fp, img);
            char name[32];
            std::snprintf(name, sizeof name, "%010d", k);
            save_png((tmp / "image_02" / "data" / (std::string(name) + ".png")).string(), img);
            // The OXTS record: GNSS position with the model's error, IMU angles and rates with small noise.
            const auto e = gnss.next(dt);
            gss += e[0] * e[0] + e[1] * e[1];
            // The paint (and the car that drives by it) lies off the map's lines by the map's error.
            const Point2 off = map_error(r.p);
            const Point2 true_p{r.p.x + off.x, r.p.y + off.y};
            const LonLat truth_ll = proj.reverse(true_p);
            const LonLat fix = proj.reverse({true_p.x + e[0], true_p.y + e[1]});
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
