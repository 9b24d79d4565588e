#include "lanemap/localizer/ground_calibration.hpp"

#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/ground.hpp"
#include "lanemap/map/error.hpp"

#include <cmath>
#include <string>

namespace lanemap::loc {

GroundFit fit_ground_from_lanes(const std::uint8_t* bgr, int width, int height, int stride, const CameraModel& intrinsics,
                                double lane_width) {
    if (!(lane_width > 0)) throw InputError("lane width must be positive, got " + std::to_string(lane_width));
    CameraModel cam = intrinsics.for_image(width, height);
    // Image-plane detection, then every point undistorted (lines are straight only without the lens).
    Detector detector{DetectorOptions{}};
    const auto dets = detector.detect(bgr, width, height, stride);
    std::vector<OrientedPoint> pts;
    for (const auto& d : dets) {
        const auto a = undistort_point(cam, d.u, d.v);
        const auto b = undistort_point(cam, d.u + std::cos(d.angle), d.v + std::sin(d.angle));
        const double x = cam.fx * a[0] + cam.cx, y = cam.fy * a[1] + cam.cy;
        pts.push_back({x, y, std::atan2(cam.fy * (b[1] - a[1]), cam.fx * (b[0] - a[0])), d.strength});
    }
    HoughOptions ho;
    ho.max_lines = 8;
    const auto lines = hough_lines(pts, ho);
    // The ego lane: of the lines leaning towards the image centre, the nearest on each side where they
    // cross a row low in the image.
    const double row = cam.cy + 0.8 * (height - cam.cy);
    double max_w = 0;
    for (const auto& l : lines) max_w = std::max(max_w, l.weight);
    const Line2* left = nullptr;
    const Line2* right = nullptr;
    double best_l = -1e300, best_r = 1e300;
    for (const auto& l : lines) {
        if (std::fabs(l.dy) < 0.3 || l.weight < 0.1 * max_w) continue;
        const double u = l.px + (row - l.py) * l.dx / l.dy;
        const double lean = l.dx / l.dy; // du/dv: a left line runs up and to the right, so negative
        if (u < width / 2.0 && lean < 0 && u > best_l) best_l = u, left = &l;
        if (u >= width / 2.0 && lean > 0 && u < best_r) best_r = u, right = &l;
    }
    if (!left || !right) throw InputError("cannot find the two lines of the lane in the frame (" + std::to_string(lines.size()) + " lines found)");
    GroundFit fit;
    fit.left = *left, fit.right = *right;
    double vu, vv;
    if (!intersect(*left, *right, &vu, &vv) || vv > row) throw InputError("the lane lines do not meet above the road");
    fit.vanishing_point = {vu, vv};
    const double xv = (vu - cam.cx) / cam.fx, yv = (vv - cam.cy) / cam.fy;
    cam.roll = 0;
    cam.pitch = std::atan(-yv);
    cam.yaw = std::atan(xv * std::cos(cam.pitch));
    cam.x_offset = cam.y_offset = 0;
    // Lane width seen from a height of 1 m, then scaled.
    cam.mount_height = 1.0;
    const GroundHomography unit(cam);
    auto ground_at = [&](const Line2& l, double v) {
        const double u = l.px + (v - l.py) * l.dx / l.dy;
        return unit.normalized_to_ground((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy);
    };
    const double v1 = row, v2 = vv + 0.5 * (row - vv);
    const auto a1 = ground_at(*left, v1), a2 = ground_at(*left, v2), b1 = ground_at(*right, v1), b2 = ground_at(*right, v2);
    if (!a1 || !a2 || !b1 || !b2) throw InputError("the lane lines do not reach the ground");
    Line2 gl;
    gl.px = (*a1)[0], gl.py = (*a1)[1];
    const double dx = (*a2)[0] - (*a1)[0], dy = (*a2)[1] - (*a1)[1], n = std::hypot(dx, dy);
    gl.dx = dx / n, gl.dy = dy / n;
    const double unit_width = 0.5 * (std::fabs(gl.distance((*b1)[0], (*b1)[1])) + std::fabs(gl.distance((*b2)[0], (*b2)[1])));
    cam.mount_height = lane_width / unit_width;
    fit.camera = cam;
    return fit;
}

} // namespace lanemap::loc
