// Lines of paint the camera sees inside the carriageway that no map line explains (a road restriped
// with a lane more, a line the map lacks): for the localizer's per-frame `unmapped_line` and the
// report's `line_not_in_map` findings. Pure geometry over the frame's detections and the map's lines.
#include "lanemap/localizer/localizer.hpp"

#include "lanemap/localizer/angles.hpp"
#include "lanemap/map/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanemap::loc {

double unmapped_line(const std::vector<Detection>& detections, const std::vector<IcpSegment>& segments, const Pose2& pose,
                     const UnmappedLineOptions& o, int* on_lines) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (on_lines) *on_lines = 0;
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    // The map's lines near the car, in the vehicle frame, for the test that a line lies inside the road.
    std::vector<IcpSegment> near;
    for (const auto& g : segments) {
        auto to_vehicle = [&](const Eigen::Vector2d& p) {
            const Eigen::Vector2d d = p - Eigen::Vector2d(pose.x, pose.y);
            return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
        };
        const IcpSegment v{to_vehicle(g.a), to_vehicle(g.b)};
        if (std::max(v.a.x(), v.b.x()) < o.near_m - 1 || std::min(v.a.x(), v.b.x()) > o.far_m + 1) continue;
        if (std::min(std::fabs(v.a.y()), std::fabs(v.b.y())) > o.half_width_m + o.min_distance_m) continue;
        near.push_back(v);
    }
    // Points along the heading in the near field, farther than min_distance from every map line.
    std::vector<Eigen::Vector2d> off;
    for (const auto& d : detections) {
        if (d.x < o.near_m || d.x > o.far_m || std::fabs(d.y) > o.half_width_m) continue;
        if (std::fabs(wrap_half_turn(static_cast<double>(d.angle))) > o.max_angle_rad) continue;
        const Eigen::Vector2d q(d.x, d.y);
        double nearest = 1e9;
        for (const auto& g : near) nearest = std::min(nearest, distance_to_segment({q.x(), q.y()}, {g.a.x(), g.a.y()}, {g.b.x(), g.b.y()}));
        if (nearest > o.min_distance_m) off.push_back(q);
        if (on_lines && nearest <= o.on_line_m) ++*on_lines;
    }
    std::sort(off.begin(), off.end(), [](const auto& a, const auto& b) { return a.y() < b.y(); });
    double best = nan;
    for (std::size_t i = 0; i < off.size();) {
        std::size_t j = i + 1;
        while (j < off.size() && off[j].y() - off[j - 1].y() <= o.line_width_m) ++j;
        double x0 = 1e9, x1 = -1e9;
        for (std::size_t k = i; k < j; ++k) x0 = std::min(x0, off[k].x()), x1 = std::max(x1, off[k].x());
        if (static_cast<int>(j - i) >= o.min_points && x1 - x0 >= o.min_length_m) {
            const double y = off[i + (j - i) / 2].y(), x = 0.5 * (x0 + x1);
            // Inside the road: map lines cross x both left and right of it.
            bool left = false, right = false;
            for (const auto& g : near) {
                if ((g.a.x() - x) * (g.b.x() - x) > 0 || g.a.x() == g.b.x()) continue;
                const double gy = g.a.y() + (g.b.y() - g.a.y()) * (x - g.a.x()) / (g.b.x() - g.a.x());
                left = left || gy > y + o.min_distance_m, right = right || gy < y - o.min_distance_m;
            }
            if (left && right && !(std::fabs(y) >= std::fabs(best))) best = y;
        }
        i = j;
    }
    return best;
}

} // namespace lanemap::loc
