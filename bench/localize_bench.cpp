// bench/localize, part one: ICP milliseconds per frame for 2,000 points and 200 segments (goal <= 0.3
// ms) on a curved four-lane road; the script adds end-to-end frames per second on a simulated log.
#include "lanemap/localizer/icp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace lanemap::loc;

namespace {

double now_ms() { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

} // namespace

int main() {
    // 200 segments: a four-lane road (5 lines) of 40 x 2.5 m pieces, slightly curved.
    std::vector<IcpSegment> segs;
    for (int line = 0; line < 5; ++line) {
        const double y = -7.0 + 3.5 * line;
        for (int k = 0; k < 40; ++k) {
            const double x0 = -20 + 2.5 * k, x1 = x0 + 2.5;
            segs.push_back({{x0, y + 0.002 * x0 * x0}, {x1, y + 0.002 * x1 * x1}});
        }
    }
    // 2,000 points on them from 5 to 35 m ahead of a pose, with noise.
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0, 0.03);
    std::uniform_int_distribution<std::size_t> pick(0, segs.size() - 1);
    std::uniform_real_distribution<double> u(0, 1);
    const Pose2 truth{4.0, 0.2, 0.01};
    std::vector<IcpPoint> pts;
    while (pts.size() < 2000) {
        const auto& s = segs[pick(rng)];
        const Eigen::Vector2d w = s.a + u(rng) * (s.b - s.a);
        const double dx = w.x() - truth.x, dy = w.y() - truth.y, c = std::cos(truth.theta), sn = std::sin(truth.theta);
        const double vx = c * dx + sn * dy, vy = -sn * dx + c * dy;
        if (vx < 5 || vx > 35) continue;
        const Eigen::Vector2d d = s.b - s.a;
        pts.push_back({{vx + n(rng), vy + n(rng)}, std::atan2(d.y(), d.x()) - truth.theta, 1.0});
    }
    const Pose2 start{4.5, -0.3, 0.02};
    const Eigen::Matrix3d prior = Eigen::Vector3d(1.0, 1.0, 100.0).asDiagonal();
    IcpResult r;
    std::vector<double> t;
    for (int i = 0; i < 300; ++i) {
        const double t0 = now_ms();
        r = icp_register(pts, segs, start, start, prior);
        t.push_back(now_ms() - t0);
    }
    std::sort(t.begin(), t.end());
    // Error across and along the road (x is along it): the slight curve constrains "along" weakly.
    std::printf("ICP, %zu points, %zu segments: %.3f ms median (p90 %.3f), %d iterations, %d matched; error across %.1f mm, along %.0f mm, heading %.3f deg\n",
                pts.size(), segs.size(), t[t.size() / 2], t[t.size() * 9 / 10], r.iterations, r.matched, 1000 * std::fabs(r.pose.y - truth.y - 0.004 * truth.x * (r.pose.x - truth.x)),
                1000 * std::fabs(r.pose.x - truth.x), (r.pose.theta - truth.theta) * 180 / 3.14159265358979);
    std::printf("goal: <= 0.3 ms\n");
    return 0;
}
