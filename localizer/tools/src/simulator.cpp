#include "lanemap/localizer/simulator.hpp"

#include "lanemap/map/output_guard.hpp"

#include "lanemap/localizer/odometry_model.hpp"

#include "sim_given_map.hpp"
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
#include <iterator>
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

namespace {

// The frames of `base` are this drive's when the log says it was simulated on a map of the same name
// with the same seed, frames, scene and map error, without faults on the world, and has the same camera.
void check_same_drive(const std::string& base, const std::string& world, const SimOptions& o, const CameraModel& cam) {
    const SimFaults& f = o.faults;
    if (f.paint_share < 1 || f.occlusion_share > 0 || f.frame_jitter_ms > 0)
        throw InputError("--frames-from: the faults paint, occlusion and frame_jitter change the frames; they must be rendered");
    std::ifstream mf(fs::path(base) / kLogMarker);
    const auto m = nlohmann::ordered_json::parse(mf, nullptr, false);
    auto differs = [&](const char* key, const nlohmann::ordered_json& want) { return !m.is_object() || !m.contains(key) || m[key] != want; };
    const char* what = nullptr;
    if (!m.is_object()) what = "it has no readable lanemap-log.json";
    else if (differs("map", fs::path(world).filename().string())) what = "another map";
    else if (differs("seed", o.seed)) what = "another seed";
    else if (differs("frames", o.frames)) what = "another number of frames";
    else if (differs("scene", o.realistic ? "real" : "clean")) what = "another scene";
    else if (differs("map_error_m", o.map_error_m)) what = "another map error";
    else if (m.contains("faults") && m["faults"].is_object() &&
             (m["faults"].contains("paint") || m["faults"].contains("occlusion") || m["faults"].contains("frame_jitter")))
        what = "faults that changed its frames";
    else {
        const std::string tmp = (fs::temp_directory_path() / ("lanemap-cam-" + std::to_string(::getpid()) + ".yaml")).string();
        cam.save(tmp);
        std::ifstream a(tmp), b(fs::path(base) / "camera.yaml");
        const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
        fs::remove(tmp);
        if (sa != sb) what = "another camera";
    }
    if (what) throw InputError("--frames-from '" + base + "' is not this drive (" + what + ")");
}

void link_or_copy(const fs::path& from, const fs::path& to) {
    std::error_code ec;
    if (!fs::is_regular_file(from, ec)) throw InputError("--frames-from: '" + from.string() + "' is missing (the log lacks a frame)");
    fs::create_hard_link(from, to, ec);
    if (ec) fs::copy_file(from, to);
}

} // namespace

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
    refuse_output_over_input(out_dir, {world, o.frames_from}, log_input_names());
    std::mt19937_64 rng(o.seed * 7919 + 13);
    std::normal_distribution<double> n01(0, 1);
    // Odometry errors as the real drive's (odometry_model.hpp): a wheel-speed scale and a gyro bias
    // for the whole drive (drawn apart, so the rest of the log does not change with them), and noise.
    const OdometryModel odo = default_odometry_model();
    const auto [speed_scale, gyro_bias] = draw_drive_errors(odo, o.seed);
    // A real map lies off the paint by a field that changes over tens of metres and by each line's
    // own error (its lane drawn too wide or narrow; KITTI 0001's OSM map: 0.2-0.5 m, quartiles of
    // map minus paint -0.42 / +0.07 m): half the error each, as RMS.
    const SimFaults& faults = o.faults;
    const sim::Scene scene(store, proj, route, o.seed, o.realistic, o.distractors, o.map_error_m / std::sqrt(2.0), faults.paint_share);
    // The common part: the world is the map moved by a field over 60 m. The frames are rendered in the
    // map's frame as they are (a shift of the whole scene moves the car with it); the truth and the
    // GNSS fixes are where the car really is.
    const sim::DisplacementField map_error(o.map_error_m / std::sqrt(2.0), 60.0, o.seed * 0x2545F4914F6CDD1Dull + 5);
    sim::Camera camera(scene, cam, o.seed);
    if (!o.frames_from.empty()) check_same_drive(o.frames_from, world, o, cam);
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
        // Faults draw from their own stream, so a drive without them is the drive it always was.
        std::mt19937_64 fault_rng(o.seed * 104729 + 3);
        std::uniform_real_distribution<double> u01(0, 1);
        const double drive_m = std::min(route.back().s, o.frames * dt * o.cruise_speed);
        nlohmann::ordered_json fault_info = nlohmann::ordered_json::object();
        if (faults.map_faults()) fault_info = sim::write_given_map(world, (tmp / "given_map.sqlite").string(), proj, route, drive_m, faults);
        const double bias_phase = 2 * kPi * u01(fault_rng);
        std::vector<Point2> jump_offsets(faults.gnss_jumps.size(), Point2{0, 0});
        std::vector<bool> jump_started(faults.gnss_jumps.size(), false);
        double lead_gap = 12.0, hidden_sum = 0; // the occlusion fault's vehicles ahead: their distance, steered by what they hide
        Point2 last_fix{0, 0};
        bool had_fix = false;
        double s = 0, prev_heading = route.front().heading, prev_speed = route.front().speed, gss = 0;
        int fixes = 0;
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
            // A frame taken off its timestamp (frame_jitter): the camera sees the road where the car
            // was then, the record and the truth stay at the stamped time.
            if (faults.frame_jitter_ms > 0) {
                const double jitter = (2 * u01(fault_rng) - 1) * faults.frame_jitter_ms / 1000.0;
                const auto rj = route_at(route, s + speed * jitter);
                fp.p = rj.p, fp.heading = rj.heading, fp.t = t + jitter;
            }
            if (faults.occlusion_share > 0) {
                // Vehicles ahead (a van in the lane, another in the lane beside when much is to be
                // hidden), closer while they hide less of the road than asked and farther while more.
                const auto lr = route_at(route, s + lead_gap);
                fp.movers.push_back(sim::Solid{sim::Solid::Kind::car, lr.p, lr.heading, 6.0, 2.2, 2.6, 0.25, car_tone, 1});
                if (faults.occlusion_share > 0.25) {
                    const double side = r.lane_width;
                    fp.movers.push_back(sim::Solid{sim::Solid::Kind::car, {lr.p.x - std::sin(lr.heading) * side, lr.p.y + std::cos(lr.heading) * side},
                                                   lr.heading, 4.6, 1.9, 1.7, 0.2, 255 - car_tone, 2});
                }
            } else if (o.distractors) {
                // A car ahead in the lane, 17-25 m away.
                const auto cr = route_at(route, s + 21 + 4 * std::sin(2 * kPi * t / 15));
                sim::Solid car{sim::Solid::Kind::car, cr.p, cr.heading, 4.3, 1.8, 1.5, o.realistic ? 0.18 : 0.0, car_tone, 1};
                fp.movers.push_back(car);
            }
            // A dropped frame (frames_dropped) leaves no image and no record; the car drives on.
            const bool dropped = k > 0 && faults.frames_dropped > 0 && u01(fault_rng) < faults.frames_dropped;
            const bool rendered = !dropped && o.frames_from.empty();
            if (rendered || faults.occlusion_share > 0) camera.render(fp, img);
            if (faults.occlusion_share > 0) {
                const double h = camera.hidden_share();
                hidden_sum += h;
                lead_gap = std::clamp(lead_gap * std::pow(std::max(h, 0.01) / faults.occlusion_share, 0.5), 4.0, 60.0);
            }
            char name[32];
            std::snprintf(name, sizeof name, "%010d", k);
            const fs::path png = tmp / "image_02" / "data" / (std::string(name) + ".png");
            if (rendered) save_png(png.string(), img);
            else if (!dropped) link_or_copy(fs::path(o.frames_from) / "image_02" / "data" / png.filename(), png);
            // The OXTS record: GNSS position with the model's error, IMU angles and rates with small noise.
            const auto e = gnss.next(dt);
            // The paint (and the car that drives by it) lies off the map's lines by the map's error.
            const Point2 off = map_error(r.p);
            const Point2 true_p{r.p.x + off.x, r.p.y + off.y};
            const LonLat truth_ll = proj.reverse(true_p);
            Point2 fix_p{true_p.x + e[0], true_p.y + e[1]};
            // GNSS faults: a slow bias turning over kBiasPeriodS; a multipath jump across the road
            // that holds for kJumpSeconds; an outage, where the receiver has no solution (posmode 0)
            // and the record keeps the last fix.
            if (faults.gnss_bias_m > 0) {
                const double a = bias_phase + 2 * kPi * t / kBiasPeriodS;
                fix_p.x += faults.gnss_bias_m * std::cos(a), fix_p.y += faults.gnss_bias_m * std::sin(a);
            }
            for (std::size_t j = 0; j < faults.gnss_jumps.size(); ++j) {
                const auto& jp = faults.gnss_jumps[j];
                if (t < jp.at || t >= jp.at + kJumpSeconds) continue;
                if (!jump_started[j]) jump_offsets[j] = {-std::sin(r.heading) * jp.metres, std::cos(r.heading) * jp.metres}, jump_started[j] = true;
                fix_p.x += jump_offsets[j].x, fix_p.y += jump_offsets[j].y;
            }
            const bool no_fix = faults.no_fix_at(t);
            if (no_fix && had_fix) fix_p = last_fix;
            if (!no_fix) last_fix = fix_p, had_fix = true;
            const LonLat fix = proj.reverse(fix_p);
            Oxts ox;
            ox.f[0] = fix.lat, ox.f[1] = fix.lon, ox.f[2] = 400;
            ox.f[3] = roll + 0.0005 * n01(rng), ox.f[4] = pitch + 0.0005 * n01(rng);
            ox.f[5] = r.heading + 0.003 * n01(rng); // a fused heading, about 0.2 deg of noise
            ox.f[6] = speed * std::sin(r.heading), ox.f[7] = speed * std::cos(r.heading);
            ox.f[8] = speed * speed_scale + odo.speed_noise * n01(rng), ox.f[9] = 0, ox.f[10] = 0;
            ox.f[14] = accel, ox.f[15] = speed * yaw_rate;
            ox.f[22] = yaw_rate + gyro_bias + odo.gyro_noise * n01(rng) + faults.imu_bias;
            ox.f[23] = o.gnss.stated_accuracy();
            ox.f[24] = 0.05, ox.f[25] = 4, ox.f[26] = 10, ox.f[27] = 5, ox.f[28] = 5, ox.f[29] = 6;
            if (no_fix) ox.f[23] = 100, ox.f[26] = 0, ox.f[27] = 0; // no satellites, no position solution
            {
                const double ex = fix_p.x - true_p.x, ey = fix_p.y - true_p.y;
                if (!no_fix) gss += ex * ex + ey * ey, ++fixes;
            }
            truth.push_back({k, t, truth_ll.lat, truth_ll.lon, r.heading, r.s, r.lane, r.lane_width});
            prev_heading = r.heading, prev_speed = speed;
            s += speed * dt;
            if (progress) progress(k + 1, o.frames);
            check_interrupted();
            if (dropped) {
                ++res.dropped;
                continue;
            }
            if (!write_oxts_record((tmp / "oxts" / "data" / (std::string(name) + ".txt")).string(), ox, 12)) out.fail_write(errno);
            img_ts << kitti_timestamp(t) << "\n";
            oxts_ts << kitti_timestamp(t) << "\n";
        }
        img_ts.close(), oxts_ts.close();
        if (!img_ts || !oxts_ts) out.fail_write(errno);
        write_truth((tmp / "ground_truth.csv").string(), truth);
        nlohmann::ordered_json marker{{"source", "simulated"}, {"map", fs::path(world).filename().string()}, {"seed", o.seed}, {"frames", o.frames},
                                      {"scene", o.realistic ? "real" : "clean"}, {"map_error_m", o.map_error_m}};
        if (faults.any()) {
            // What each fault did and where, so that an evaluation can hold the localizer to it.
            nlohmann::ordered_json& fj = marker["faults"] = fault_info;
            fj["given"] = faults.specs;
            for (const auto& w : faults.gnss_outages) fj["gnss_outage"].push_back({{"from_s", w.from}, {"to_s", w.to}});
            for (const auto& jp : faults.gnss_jumps) fj["gnss_jump"].push_back({{"at_s", jp.at}, {"to_s", jp.at + kJumpSeconds}, {"metres", jp.metres}});
            if (faults.gnss_bias_m > 0) fj["gnss_bias"] = {{"metres", faults.gnss_bias_m}, {"period_s", kBiasPeriodS}};
            if (faults.paint_share < 1) fj["paint"] = {{"share", faults.paint_share}};
            if (faults.occlusion_share > 0) fj["occlusion"] = {{"share", faults.occlusion_share}, {"hidden", hidden_sum / o.frames}};
            if (faults.frames_dropped > 0) fj["frames_dropped"] = {{"share", faults.frames_dropped}, {"frames", res.dropped}};
            if (faults.frame_jitter_ms > 0) fj["frame_jitter"] = {{"ms", faults.frame_jitter_ms}};
            if (faults.imu_bias != 0) fj["imu_bias"] = {{"rad_s", faults.imu_bias}};
            if (faults.map_faults()) fj["given_map"] = "given_map.sqlite";
        }
        write_log_marker(tmp.string(), "simulate", marker);
        out.commit();
        res.frames = o.frames - res.dropped;
        res.length_m = s;
        res.gnss_rms = fixes ? std::sqrt(gss / fixes) : 0.0;
        res.hidden = hidden_sum / o.frames;
        return res;
    } catch (const std::exception&) {
        out.rethrow_write_failure(); // a full disk names the log, not a file inside its temporary
    }
}

} // namespace lanemap::loc
