#include "lanemap/localizer/ground.hpp"

#include "lanemap/map/error.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace lanemap::loc {

int BirdsEyeSpec::width() const { return static_cast<int>(std::lround(2.0 * half_width / resolution)) + 1; }
int BirdsEyeSpec::height() const { return static_cast<int>(std::lround((x_max - x_min) / resolution)) + 1; }

std::array<double, 2> BirdsEyeSpec::to_ground(double col, double row) const {
    return {x_max - row * resolution, half_width - col * resolution};
}

std::array<double, 9> camera_rotation(double roll, double pitch, double yaw) {
    // Level camera looking along the vehicle's x: x_cam = -y, y_cam = -z, z_cam = x.
    const double r0[9] = {0, -1, 0, 0, 0, -1, 1, 0, 0};
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    // Roll right side down turns the scene counter-clockwise in the image: rotate by -roll.
    const double cr = std::cos(-roll), sr = std::sin(-roll);
    const double ry[9] = {cy, 0, sy, 0, 1, 0, -sy, 0, cy};
    const double rx[9] = {1, 0, 0, 0, cp, -sp, 0, sp, cp};
    const double rz[9] = {cr, -sr, 0, sr, cr, 0, 0, 0, 1};
    auto mul = [](const double* a, const double* b, double* out) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    };
    double t1[9], t2[9];
    std::array<double, 9> out{};
    mul(ry, r0, t1);
    mul(rx, t1, t2);
    mul(rz, t2, out.data());
    return out;
}

GroundHomography::GroundHomography(const CameraModel& camera, double vehicle_roll, double vehicle_pitch) : camera_(camera) {
    if (!(camera.fx > 0 && camera.fy > 0)) throw InputError("camera has no intrinsics (fx, fy must be positive)");
    if (!(camera.mount_height > 0)) throw InputError("camera_height must be positive, got " + std::to_string(camera.mount_height));
    R_ = camera_rotation(camera.roll + vehicle_roll, camera.pitch + vehicle_pitch, camera.yaw);
    const double c[3] = {camera.x_offset, camera.y_offset, camera.mount_height};
    for (int i = 0; i < 3; ++i) t_[i] = -(R_[3 * i] * c[0] + R_[3 * i + 1] * c[1] + R_[3 * i + 2] * c[2]);
}

std::optional<std::array<double, 2>> GroundHomography::ground_to_normalized(double x, double y) const {
    const double px = R_[0] * x + R_[1] * y + t_[0];
    const double py = R_[3] * x + R_[4] * y + t_[1];
    const double pz = R_[6] * x + R_[7] * y + t_[2];
    if (pz < 0.1) return std::nullopt;
    return std::array<double, 2>{px / pz, py / pz};
}

std::optional<std::array<double, 2>> GroundHomography::ground_to_image(double x, double y) const {
    const auto n = ground_to_normalized(x, y);
    if (!n) return std::nullopt;
    const auto& d = camera_.distortion;
    const double xn = (*n)[0], yn = (*n)[1], r2 = xn * xn + yn * yn;
    const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double xd = xn * radial + 2 * d[2] * xn * yn + d[3] * (r2 + 2 * xn * xn);
    const double yd = yn * radial + d[2] * (r2 + 2 * yn * yn) + 2 * d[3] * xn * yn;
    return std::array<double, 2>{camera_.fx * xd + camera_.cx, camera_.fy * yd + camera_.cy};
}

std::array<double, 2> undistort_point(const CameraModel& camera, double u, double v) {
    const auto& d = camera.distortion;
    const double xd = (u - camera.cx) / camera.fx, yd = (v - camera.cy) / camera.fy;
    double x = xd, y = yd;
    // Fixed-point iteration, as cv::undistortPoints does; converges for the distortions cameras have.
    for (int i = 0; i < 20; ++i) {
        const double r2 = x * x + y * y;
        const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
        const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
        const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
        x = (xd - dx) / radial;
        y = (yd - dy) / radial;
    }
    return {x, y};
}

std::optional<std::array<double, 2>> GroundHomography::image_to_ground(double u, double v) const {
    const auto n = undistort_point(camera_, u, v);
    return normalized_to_ground(n[0], n[1]);
}

std::optional<std::array<double, 2>> GroundHomography::normalized_to_ground(double xn, double yn) const {
    const std::array<double, 2> n{xn, yn};
    // Ray in the camera frame (n.x, n.y, 1) -> vehicle frame: R^T * ray; camera centre C.
    const double ray[3] = {n[0], n[1], 1.0};
    double dv[3];
    for (int j = 0; j < 3; ++j) dv[j] = R_[j] * ray[0] + R_[3 + j] * ray[1] + R_[6 + j] * ray[2];
    if (dv[2] >= -1e-9) return std::nullopt;
    const double s = camera_.mount_height / -dv[2];
    return std::array<double, 2>{camera_.x_offset + s * dv[0], camera_.y_offset + s * dv[1]};
}

ridge::WarpParams GroundHomography::warp(const BirdsEyeSpec& spec) const {
    // Ground (x, y) = (x_max - r * res, half_width - c * res); P = R * (x, y, 0) + t is linear in (c, r).
    ridge::WarpParams w{};
    const double res = spec.resolution;
    w.ax = static_cast<float>(-R_[1] * res), w.ay = static_cast<float>(-R_[4] * res), w.az = static_cast<float>(-R_[7] * res);
    w.bx = static_cast<float>(-R_[0] * res), w.by = static_cast<float>(-R_[3] * res), w.bz = static_cast<float>(-R_[6] * res);
    w.dx = static_cast<float>(R_[0] * spec.x_max + R_[1] * spec.half_width + t_[0]);
    w.dy = static_cast<float>(R_[3] * spec.x_max + R_[4] * spec.half_width + t_[1]);
    w.dz = static_cast<float>(R_[6] * spec.x_max + R_[7] * spec.half_width + t_[2]);
    w.fx = static_cast<float>(camera_.fx), w.fy = static_cast<float>(camera_.fy);
    w.cx = static_cast<float>(camera_.cx), w.cy = static_cast<float>(camera_.cy);
    const auto& d = camera_.distortion;
    w.k1 = static_cast<float>(d[0]), w.k2 = static_cast<float>(d[1]), w.p1 = static_cast<float>(d[2]);
    w.p2 = static_cast<float>(d[3]), w.k3 = static_cast<float>(d[4]);
    w.src_width = camera_.image_width, w.src_height = camera_.image_height;
    // Where r (1 + k1 r^2 + k2 r^4 + k3 r^6) stops growing: beyond it the model folds back (a
    // barrel lens, k1 < 0, at r = 1.18 for k1 = -0.24), and the ground there is not in the image.
    w.max_r2 = std::numeric_limits<float>::infinity();
    for (double r = 0.01; r <= 3.0; r += 0.01) {
        const double r2 = r * r, slope = 1 + 3 * d[0] * r2 + 5 * d[1] * r2 * r2 + 7 * d[4] * r2 * r2 * r2;
        if (slope <= 0.05) {
            w.max_r2 = static_cast<float>((r - 0.01) * (r - 0.01));
            break;
        }
    }
    return w;
}

double GroundHomography::horizon_row() const {
    // The vanishing point of the vehicle's forward direction: R * (1, 0, 0).
    const double py = R_[3], pz = R_[6];
    if (pz <= 1e-9) return -1e9;
    return camera_.fy * (py / pz) + camera_.cy;
}

} // namespace lanemap::loc
