// bench/localize, part one: ICP milliseconds per frame for 2,000 points and 200 segments (goal <= 0.3
// ms) on a curved four-lane road; the script adds end-to-end frames per second on a simulated log.
#include "lanemap/localizer/icp.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <numbers>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace lanemap::loc;

namespace {

double now_ms() { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// The baseline: a textbook point-to-line ICP. Every point searches every segment (direction within
/// 15 degrees, within its stretch, within 1.75 m), Gauss-Newton on (tx, ty, theta) with a Huber
/// weight and the same prior, re-matching every iteration, until the step is below 0.1 mm.
Pose2 textbook_icp(const std::vector<IcpPoint>& pts, const std::vector<IcpSegment>& segs, Pose2 x, const Pose2& prior,
                   const Eigen::Matrix3d& info, int* iterations) {
    const double max_sin = std::sin(15.0 * std::numbers::pi / 180.0), range = 1.75, huber = 0.1, k = 0.05 * 0.05;
    const double wscale = 50.0 / static_cast<double>(pts.size());
    for (*iterations = 1; *iterations <= 15; ++*iterations) {
        Eigen::Matrix3d H = k * info;
        const Eigen::Vector3d e(x.x - prior.x, x.y - prior.y, x.theta - prior.theta);
        Eigen::Vector3d g = k * info * e;
        const double c = std::cos(x.theta), s = std::sin(x.theta);
        for (const auto& q : pts) {
            const Eigen::Vector2d w(c * q.p.x() - s * q.p.y() + x.x, s * q.p.x() + c * q.p.y() + x.y);
            const Eigen::Vector2d d(c * q.dir.x() - s * q.dir.y(), s * q.dir.x() + c * q.dir.y());
            double best = range, r = 0;
            Eigen::Vector2d n;
            for (const auto& sg : segs) {
                const Eigen::Vector2d v = sg.b - sg.a;
                const double len = v.norm();
                const Eigen::Vector2d u = v / len;
                if (std::fabs(d.x() * u.y() - d.y() * u.x()) > max_sin) continue;
                const double t = (w - sg.a).dot(u);
                if (t < -0.05 || t > len + 0.05) continue;
                const Eigen::Vector2d nn(-u.y(), u.x());
                const double dist = nn.dot(w - sg.a);
                if (std::fabs(dist) < best) best = std::fabs(dist), r = dist, n = nn;
            }
            if (best >= range) continue;
            const Eigen::Vector3d J(n.x(), n.y(), n.x() * (-s * q.p.x() - c * q.p.y()) + n.y() * (c * q.p.x() - s * q.p.y()));
            const double wgt = wscale * q.weight * (std::fabs(r) <= huber ? 1.0 : huber / std::fabs(r));
            H += wgt * J * J.transpose();
            g += wgt * J * r;
        }
        const Eigen::Vector3d step = H.ldlt().solve(-g);
        x = {x.x + step.x(), x.y + step.y(), x.theta + step.z()};
        if (step.head<2>().norm() < 1e-4 && std::fabs(step.z()) < 1e-5) break;
    }
    return x;
}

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
        pts.push_back(IcpPoint::at({vx + n(rng), vy + n(rng)}, std::atan2(d.y(), d.x()) - truth.theta));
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
    std::vector<double> tb;
    Pose2 rb;
    int it_b = 0;
    for (int i = 0; i < 30; ++i) {
        const double t0 = now_ms();
        rb = textbook_icp(pts, segs, start, start, prior, &it_b);
        tb.push_back(now_ms() - t0);
    }
    std::sort(tb.begin(), tb.end());
    // Error across and along the road (x is along it): the slight curve constrains "along" weakly.
    std::printf("ICP, %zu points, %zu segments: %.3f ms median (p90 %.3f), %d iterations, %d matched; error across %.1f mm, along %.0f mm, heading %.3f deg\n",
                pts.size(), segs.size(), t[t.size() / 2], t[t.size() * 9 / 10], r.iterations, r.matched, 1000 * std::fabs(r.pose.y - truth.y - 0.004 * truth.x * (r.pose.x - truth.x)),
                1000 * std::fabs(r.pose.x - truth.x), (r.pose.theta - truth.theta) * 180 / std::numbers::pi);
    std::printf("baseline (textbook ICP: every point against every segment, Gauss-Newton, re-match each iteration): %.3f ms median, %d iterations; error across %.1f mm, along %.0f mm\n",
                tb[tb.size() / 2], it_b, 1000 * std::fabs(rb.y - truth.y - 0.004 * truth.x * (rb.x - truth.x)), 1000 * std::fabs(rb.x - truth.x));
    std::printf("lanemap ICP %.1fx faster than the baseline; goal: <= 0.3 ms\n", tb[tb.size() / 2] / t[t.size() / 2]);
    return 0;
}
