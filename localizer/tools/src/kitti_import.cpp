#include "lanemap/localizer/kitti_import.hpp"

#include "lanemap/localizer/angles.hpp"
#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/map_source.hpp"
#include "lanemap/localizer/odometry_model.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/output_guard.hpp"
#include "lanemap/map/projection.hpp"

#include "lanemap/localizer/log_files.hpp"

#include <cerrno>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace lanemap::loc {
namespace fs = std::filesystem;

KittiCalibFile::KittiCalibFile(const std::string& path) : path_(path) {
    std::ifstream f(path);
    if (!f) throw InputError("calibration file '" + path + "' does not exist (give its folder with --calib DIR)");
    std::string line;
    int n = 0;
    while (std::getline(f, line)) {
        ++n;
        const auto colon = line.find(':');
        if (colon == std::string::npos) continue;
        const std::string key = line.substr(0, colon);
        if (key == "calib_time") continue; // a date, not numbers
        std::istringstream ss(line.substr(colon + 1));
        std::vector<double> v;
        std::string tok;
        while (ss >> tok) {
            char* end = nullptr;
            const double d = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end != '\0' || !std::isfinite(d))
                throw InputError("calibration file '" + path + "' line " + std::to_string(n) + ": '" + tok + "' is not a finite number");
            v.push_back(d);
        }
        values_[key] = std::move(v);
    }
}

const std::vector<double>& KittiCalibFile::get(const std::string& key, std::size_t count) const {
    const auto it = values_.find(key);
    if (it == values_.end()) throw InputError("calibration file '" + path_ + "' has no '" + key + "'");
    if (it->second.size() != count)
        throw InputError("calibration file '" + path_ + "': '" + key + "' has " + std::to_string(it->second.size()) + " numbers, not " + std::to_string(count));
    return it->second;
}

namespace {

Eigen::Matrix3d mat3(const std::vector<double>& v) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = v[static_cast<std::size_t>(i)];
    return m;
}

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

/// Lanemap's level camera axes seen from the vehicle (x_cam = -y, y_cam = -z, z_cam = x).
Eigen::Matrix3d level_camera() {
    Eigen::Matrix3d r0;
    r0 << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    return r0;
}

/// The lane of a pose from the map's lines around it: lines that run within 20 degrees of the heading,
/// their offsets across the car (left positive); the lane is the count of lines right of the car less
/// one (0 = the rightmost lane), the width the gap between the nearest line each side.
std::pair<int, double> lane_at(const std::vector<MapSegment>& segs, const LocalProjection& proj, Point2 p, double heading) {
    const double c = std::cos(heading), s = std::sin(heading);
    std::vector<double> offsets;
    for (const auto& seg : segs) {
        const Point2 a = proj.forward(seg.a), b = proj.forward(seg.b);
        const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
        if (len < 0.5) continue;
        const double cosang = (dx * c + dy * s) / len;
        if (std::fabs(cosang) < std::cos(20 * kPi / 180)) continue;
        // Where the car's cross-line meets the segment.
        const double along_a = (a.x - p.x) * c + (a.y - p.y) * s, along_b = (b.x - p.x) * c + (b.y - p.y) * s;
        if ((along_a > 0) == (along_b > 0)) continue;
        const double t = along_a / (along_a - along_b);
        const double qx = a.x + t * dx, qy = a.y + t * dy;
        const double off = -(qx - p.x) * s + (qy - p.y) * c;
        if (std::fabs(off) < 12) offsets.push_back(off);
    }
    std::sort(offsets.begin(), offsets.end());
    std::vector<double> lines;
    for (double o : offsets)
        if (lines.empty() || o - lines.back() > 0.3) lines.push_back(o);
    double left = 1e9, right = -1e9;
    int right_count = 0;
    for (double o : lines) {
        if (o > 0) left = std::min(left, o);
        else right = std::max(right, o), ++right_count;
    }
    const double w = left - right;
    if (right_count == 0 || left > 1e8 || !(w > 2.0 && w < 6.0)) return {-1, 3.5};
    return {right_count - 1, w};
}

} // namespace

CameraModel kitti_camera(const std::string& calib_dir, int camera, double imu_height) {
    if (camera < 0 || camera > 3) throw InputError("--camera must be 0, 1, 2 or 3, not " + std::to_string(camera));
    const fs::path dir(calib_dir);
    const KittiCalibFile c2c((dir / "calib_cam_to_cam.txt").string());
    const KittiCalibFile i2v((dir / "calib_imu_to_velo.txt").string());
    const KittiCalibFile v2c((dir / "calib_velo_to_cam.txt").string());
    char key[16];
    std::snprintf(key, sizeof key, "P_rect_%02d", camera);
    const auto& P = c2c.get(key, 12);
    std::snprintf(key, sizeof key, "S_rect_%02d", camera);
    const auto& S = c2c.get(key, 2);
    const Eigen::Matrix3d R_rect = mat3(c2c.get("R_rect_00", 9));
    const Eigen::Matrix3d R_iv = mat3(i2v.get("R", 9)), R_vc = mat3(v2c.get("R", 9));
    const Eigen::Vector3d T_iv = vec3(i2v.get("T", 3)), T_vc = vec3(v2c.get("T", 3));
    CameraModel cam;
    cam.fx = P[0], cam.fy = P[5], cam.cx = P[2], cam.cy = P[6];
    if (!(cam.fx > 0 && cam.fy > 0)) throw InputError("calibration file '" + c2c.path() + "': focal lengths of camera " + std::to_string(camera) + " are not positive");
    cam.image_width = static_cast<int>(std::lround(S[0])), cam.image_height = static_cast<int>(std::lround(S[1]));
    if (cam.image_width <= 0 || cam.image_height <= 0 || cam.image_width > 20000 || cam.image_height > 20000)
        throw InputError("calibration file '" + c2c.path() + "': image size of camera " + std::to_string(camera) + " is out of range");
    // P_rect_0N = K [I | t]: rectified camera N sits at -t in rectified camera 0's frame.
    const Eigen::Matrix3d K = (Eigen::Matrix3d() << P[0], P[1], P[2], P[4], P[5], P[6], P[8], P[9], P[10]).finished();
    const Eigen::Vector3d t_n = K.inverse() * Eigen::Vector3d(P[3], P[7], P[11]);
    // Rectified camera N from IMU: p_n = R p_imu + t.
    const Eigen::Matrix3d R = R_rect * R_vc * R_iv;
    const Eigen::Vector3d t = R_rect * (R_vc * T_iv + T_vc) + t_n;
    const Eigen::Vector3d centre = -R.transpose() * t; // in the IMU frame (x forward, y left, z up)
    cam.x_offset = centre.x(), cam.y_offset = centre.y(), cam.mount_height = imu_height + centre.z();
    // Angles of camera_rotation (ground.hpp): R = Rz(-roll) Rx(pitch) Ry(yaw) R0.
    const Eigen::Matrix3d M = R * level_camera().transpose();
    cam.pitch = std::asin(std::clamp(M(2, 1), -1.0, 1.0));
    cam.yaw = std::atan2(-M(2, 0), M(2, 2));
    cam.roll = -std::atan2(-M(0, 1), M(1, 1));
    if (!(cam.mount_height > 0.3 && cam.mount_height < 5))
        throw InputError("calibration in '" + calib_dir + "' puts camera " + std::to_string(camera) + " " + std::to_string(cam.mount_height) + " m above the road");
    return cam;
}

KittiImportResult import_kitti(const std::string& drive_dir, const std::string& out_dir, const KittiImportOptions& o,
                               const std::function<void(int, int)>& progress) {
    std::error_code ec;
    if (!fs::is_directory(drive_dir, ec)) throw InputError("drive '" + drive_dir + "' is not a directory");
    const fs::path drive = fs::absolute(drive_dir).lexically_normal();
    fs::path drive_name = drive.filename().empty() ? drive.parent_path() : drive;
    const std::string calib = o.calib_dir.empty() ? drive_name.parent_path().string() : o.calib_dir;
    KittiImportResult res;
    res.camera = kitti_camera(calib, o.camera);
    char cam_dir[16];
    std::snprintf(cam_dir, sizeof cam_dir, "image_%02d", o.camera);
    const auto images = detail::stream_files(drive_name / cam_dir / "data", ".png", "drive", "the frames of camera " + std::to_string(o.camera));
    if (images.empty()) throw InputError("drive '" + drive_dir + "' has no frames in " + std::string(cam_dir) + "/data");
    const auto image_times = detail::nonempty_lines(drive_name / cam_dir / "timestamps.txt", "drive");
    const auto oxts_files = detail::stream_files(drive_name / "oxts" / "data", ".txt", "drive", "the OXTS records");
    const auto oxts_times = detail::nonempty_lines(drive_name / "oxts" / "timestamps.txt", "drive");
    if (images.size() != image_times.size() || images.size() != oxts_files.size() || oxts_files.size() != oxts_times.size())
        throw InputError("drive '" + drive_dir + "': " + std::to_string(images.size()) + " frames, " + std::to_string(image_times.size()) +
                         " frame timestamps, " + std::to_string(oxts_files.size()) + " OXTS records and " + std::to_string(oxts_times.size()) +
                         " OXTS timestamps do not pair up");
    for (std::size_t i = 0; i < images.size(); ++i)
        if (images[i].stem() != oxts_files[i].stem())
            throw InputError("drive '" + drive_dir + "': frame '" + images[i].filename().string() + "' has no OXTS record of its number");
    std::vector<double> t(images.size());
    std::vector<Oxts> truth(images.size());
    for (std::size_t i = 0; i < images.size(); ++i) {
        t[i] = parse_kitti_timestamp(image_times[i]);
        if (i > 0 && !(t[i] > t[i - 1] && t[i] - t[i - 1] < 5.0))
            throw InputError("drive '" + drive_dir + "': frame timestamp " + std::to_string(i + 1) + " '" + image_times[i] +
                             "' is not 0 to 5 s after the one before");
        const double to = parse_kitti_timestamp(oxts_times[i]);
        if (std::fabs(to - t[i]) > 0.05)
            throw InputError("drive '" + drive_dir + "': OXTS record " + std::to_string(i) + " is " + std::to_string(to - t[i]) + " s from its frame");
        truth[i] = read_oxts_record(oxts_files[i].string());
    }

    // The true lane, from the map when one is given.
    std::unique_ptr<MapSource> map;
    if (!o.map.empty()) map = open_map_source(o.map);
    const LocalProjection proj({truth[0].lon(), truth[0].lat()});

    std::vector<std::string> inputs{drive_dir, calib};
    if (!o.map.empty()) inputs.push_back(o.map);
    refuse_output_over_input(out_dir, inputs, log_input_names());
    AtomicDir out(out_dir, o.overwrite, is_lanemap_log);
    try {
        const fs::path tmp(out.temp_path());
        fs::create_directories(tmp / cam_dir / "data");
        fs::create_directories(tmp / "oxts" / "data");
        res.camera.save((tmp / "camera.yaml").string());
        std::ofstream img_ts(tmp / cam_dir / "timestamps.txt"), oxts_ts(tmp / "oxts" / "timestamps.txt");
        // The same draws as the simulator's: GNSS from the fitted model, odometry errors from the fitted
        // model (a wheel-speed scale and a gyro bias for the drive, and noise per record).
        GnssError gnss(o.gnss, o.seed * 31 + 7);
        const OdometryModel odo = default_odometry_model();
        std::mt19937_64 rng(o.seed * 7919 + 13);
        std::normal_distribution<double> n01(0, 1);
        const auto [speed_scale, gyro_bias] = draw_drive_errors(odo, o.seed);
        std::vector<TruthRow> rows;
        double s = 0, gss = 0;
        Point2 prev{};
        for (std::size_t i = 0; i < images.size(); ++i) {
            const Oxts& tr = truth[i];
            const Point2 p = proj.forward({tr.lon(), tr.lat()});
            if (i > 0) s += std::hypot(p.x - prev.x, p.y - prev.y);
            prev = p;
            const std::string name = images[i].filename().string();
            const fs::path dst = tmp / cam_dir / "data" / name;
            if (o.copy_frames) fs::copy_file(images[i], dst);
            else fs::create_symlink(fs::absolute(images[i]), dst);
            const auto e = gnss.next(i == 0 ? 0.1 : t[i] - t[i - 1]);
            gss += e[0] * e[0] + e[1] * e[1];
            const LonLat fix = proj.reverse({p.x + e[0], p.y + e[1]});
            Oxts ox = tr;
            ox.f[0] = fix.lat, ox.f[1] = fix.lon;
            ox.f[3] = tr.roll() + 0.0005 * n01(rng), ox.f[4] = tr.pitch() + 0.0005 * n01(rng);
            ox.f[5] = wrap_pi(tr.yaw() + 0.003 * n01(rng)); // a fused heading of about 0.2 deg, as simulated
            ox.f[8] = tr.vf() * speed_scale + odo.speed_noise * n01(rng);
            ox.f[22] = tr.wu() + gyro_bias + odo.gyro_noise * n01(rng);
            ox.f[23] = o.gnss.stated_accuracy();
            if (!write_oxts_record((tmp / "oxts" / "data" / (images[i].stem().string() + ".txt")).string(), ox, 14)) out.fail_write(errno);
            img_ts << image_times[i] << "\n";
            oxts_ts << oxts_times[i] << "\n";
            TruthRow row{static_cast<int>(i), t[i] - t[0], tr.lat(), tr.lon(), tr.yaw(), s, 0, 3.5};
            if (map) {
                const auto [lane, width] = lane_at(map->segments_near({tr.lon(), tr.lat()}, 15.0), proj, p, tr.yaw());
                if (lane >= 0) {
                    row.lane = lane, row.lane_width = width;
                    ++res.lanes_found;
                }
            }
            rows.push_back(row);
            if (progress) progress(static_cast<int>(i + 1), static_cast<int>(images.size()));
            check_interrupted();
        }
        img_ts.close(), oxts_ts.close();
        if (!img_ts || !oxts_ts) out.fail_write(errno);
        write_truth((tmp / "ground_truth.csv").string(), rows);
        write_log_marker(tmp.string(), "import-kitti",
                         {{"source", "KITTI raw drive (Geiger et al., IJRR 2013; CC BY-NC-SA 3.0)"},
                          {"drive", drive.string()},
                          {"calibration", calib},
                          {"camera", o.camera},
                          {"frames", o.copy_frames ? "copied" : "linked"},
                          {"imu_height_m", kKittiImuHeight},
                          {"imu_height_source", "KITTI set-up drawing, IJRR 2013 Fig. 3 (GPS/IMU 0.93 m above the road)"},
                          {"truth", "OXTS RT3003 RTK GNSS/INS poses (about 3 cm)"},
                          {"gnss", o.gnss.source},
                          {"seed", o.seed}});
        out.commit();
        res.frames = static_cast<int>(images.size());
        res.length_m = s;
        res.duration_s = t.back() - t.front();
        res.gnss_rms = std::sqrt(gss / static_cast<double>(images.size()));
        return res;
    } catch (const std::exception&) {
        out.rethrow_write_failure(); // a full disk names the log, not a file inside its temporary
    }
}

} // namespace lanemap::loc
