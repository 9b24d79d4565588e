// The ICP on synthetic point sets with a known transform.
#include "lanemap/localizer/icp.hpp"
#include "lanemap/localizer/localizer.hpp"

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

namespace {

using namespace lanemap::loc;
constexpr double kPi = 3.14159265358979323846;

// A road along x (lines at y = -5.25, -1.75, 1.75, 5.25) and a cross street along y at x = 40
// (lines at x = 38, 42), in 10 m segments.
std::vector<IcpSegment> map_segments(bool cross = true) {
    std::vector<IcpSegment> s;
    for (double y : {-5.25, -1.75, 1.75, 5.25})
        for (double x = -20; x < 80; x += 10) s.push_back({{x, y}, {x + 10, y}});
    if (cross)
        for (double x : {38.0, 42.0})
            for (double y = 6; y < 40; y += 10) s.push_back({{x, y}, {x, y + 10}});
    return s;
}

// What the camera sees from `truth`: points on the lines from 5 to 35 m ahead, in the vehicle frame.
std::vector<IcpPoint> observe(const std::vector<IcpSegment>& segs, const Pose2& truth, double noise, std::mt19937& rng) {
    std::normal_distribution<double> n(0, noise);
    std::vector<IcpPoint> pts;
    const double c = std::cos(truth.theta), s = std::sin(truth.theta);
    for (const auto& seg : segs) {
        const Eigen::Vector2d d = seg.b - seg.a;
        const double len = d.norm();
        for (double t = 0; t < len; t += 0.1) {
            const Eigen::Vector2d w = seg.a + d * (t / len);
            const double dx = w.x() - truth.x, dy = w.y() - truth.y;
            const double vx = c * dx + s * dy, vy = -s * dx + c * dy;
            if (vx < 5 || vx > 35 || std::fabs(vy) > 8) continue;
            pts.push_back(IcpPoint::at({vx + n(rng), vy + n(rng)}, std::atan2(d.y(), d.x()) - truth.theta));
        }
    }
    return pts;
}

Eigen::Matrix3d weak_prior() { return Eigen::Vector3d(1 / 4.0, 1 / 4.0, 1 / 0.01).asDiagonal(); }

TEST(Icp, ConvergesToTheTruth) {
    std::mt19937 rng(1);
    const auto segs = map_segments();
    const Pose2 truth{10.0, 0.3, 0.02};
    const auto pts = observe(segs, truth, 0.02, rng);
    ASSERT_GT(pts.size(), 500u);
    const Pose2 start{10.8, -0.4, 0.035};
    const auto r = icp_register(pts, segs, start, start, weak_prior());
    EXPECT_NEAR(r.pose.x, truth.x, 0.05);
    EXPECT_NEAR(r.pose.y, truth.y, 0.01);
    EXPECT_NEAR(r.pose.theta, truth.theta, 0.001);
    EXPECT_GT(r.matched, 400);
    EXPECT_LT(r.residual_rms, 0.04);
    // The cross street pins the position along the road too.
    EXPECT_GT(r.weak_ratio, 0.01);
}

TEST(Icp, FallsBackToThePriorWithoutMatches) {
    std::mt19937 rng(2);
    const Pose2 prior{3.0, 4.0, 0.5};
    const auto r = icp_register({}, map_segments(), prior, prior, weak_prior());
    EXPECT_EQ(r.matched, 0);
    EXPECT_NEAR(r.pose.x, 3.0, 1e-9);
    EXPECT_NEAR(r.pose.y, 4.0, 1e-9);
    EXPECT_NEAR(r.pose.theta, 0.5, 1e-9);
    // Points that match nothing (far from every line, wrong direction) change nothing either.
    std::vector<IcpPoint> stray;
    for (int i = 0; i < 100; ++i) stray.push_back(IcpPoint::at({10.0 + i * 0.1, 0.0}, kPi / 2));
    const auto r2 = icp_register(stray, map_segments(false), prior, prior, weak_prior());
    EXPECT_NEAR(r2.pose.x, 3.0, 1e-6);
    EXPECT_NEAR(r2.pose.y, 4.0, 1e-6);
}

TEST(Icp, ReportsTheUnconstrainedDirectionOnAStraightRoad) {
    std::mt19937 rng(3);
    const auto segs = map_segments(false);
    const Pose2 truth{5.0, -0.2, 0.0};
    const auto pts = observe(segs, truth, 0.02, rng);
    // The prior is 2 m off along the road and 0.5 m across it.
    const Pose2 prior{7.0, 0.3, 0.0};
    const auto r = icp_register(pts, segs, prior, prior, weak_prior());
    EXPECT_LT(r.weak_ratio, 1e-3);
    EXPECT_GT(std::fabs(r.weak_direction.x()), 0.999); // along x, the road
    EXPECT_NEAR(r.pose.y, truth.y, 0.01);              // across: the map decides
    EXPECT_NEAR(r.pose.x, prior.x, 0.01);              // along: the prior stays
    EXPECT_GT(r.covariance(0, 0), 100 * r.covariance(1, 1));
}

TEST(Icp, RobustToOutliers) {
    std::mt19937 rng(4);
    const auto segs = map_segments();
    const Pose2 truth{12.0, 0.1, -0.01};
    auto pts = observe(segs, truth, 0.02, rng);
    std::uniform_real_distribution<double> ux(5, 35), uy(-8, 8), ua(-0.3, 0.3);
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i < n / 5; ++i) pts.push_back(IcpPoint::at({ux(rng), uy(rng)}, ua(rng)));
    const auto r = icp_register(pts, segs, {12.4, 0.5, 0.0}, {12.4, 0.5, 0.0}, weak_prior());
    EXPECT_NEAR(r.pose.y, truth.y, 0.02);
    EXPECT_NEAR(r.pose.theta, truth.theta, 0.002);
}

// The registration re-fused with the map's own error: a map of no error leaves it as it is; a map
// whose direction is unknown leaves the prior's heading; in between the pose lies between the two.
TEST(Icp, MapErrorMovesTheFusedPoseTowardsThePrior) {
    const Pose2 prior{10, 20, 0.3};
    Eigen::Matrix3d prior_info = Eigen::Matrix3d::Zero();
    prior_info.diagonal() << 1 / 0.25, 1 / 0.25, 1 / (0.003 * 0.003);
    Eigen::Matrix3d meas_info = Eigen::Matrix3d::Zero();
    meas_info.diagonal() << 400, 1 / 0.01, 1 / (0.001 * 0.001);
    IcpResult r;
    const Eigen::Matrix3d post = prior_info + meas_info;
    r.covariance = post.inverse();
    r.pose = {10.4, 19.8, 0.31};
    auto fused = [&](double across, double heading) {
        IcpResult q = r;
        Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
        m.diagonal() << across * across, across * across, heading * heading;
        fuse_with_map_error(q, prior, prior_info, m);
        return q;
    };
    const IcpResult exact = fused(1e-6, 1e-9);
    EXPECT_NEAR(exact.pose.x, r.pose.x, 1e-6);
    EXPECT_NEAR(exact.pose.y, r.pose.y, 1e-6);
    EXPECT_NEAR(exact.pose.theta, r.pose.theta, 1e-9);
    const IcpResult unknown = fused(1e-6, 10.0);
    EXPECT_NEAR(unknown.pose.theta, prior.theta, 1e-6);
    EXPECT_NEAR(unknown.pose.x, r.pose.x, 1e-6); // the position still follows the lines
    const IcpResult some = fused(0.1, 0.005);
    EXPECT_GT(some.pose.x, prior.x);
    EXPECT_LT(some.pose.x, r.pose.x);
    EXPECT_GT(some.covariance(2, 2), r.covariance(2, 2));
}

} // namespace

TEST(Icp, ASolidRunDoesNotMatchADashedLine) {
    // A one-way road of two lanes: a solid edge line right (y = -1.75), the dashed line between the
    // lanes (y = 1.75), a solid edge line left (y = 5.25). The car is in the right lane and sees its
    // own lane's two lines: the solid edge as one long run, the dashed line as dashes.
    std::vector<IcpSegment> segs;
    for (double x = -20; x < 80; x += 10) {
        segs.push_back({{x, -1.75}, {x + 10, -1.75}, false});
        segs.push_back({{x, 1.75}, {x + 10, 1.75}, true});
        segs.push_back({{x, 5.25}, {x + 10, 5.25}, false});
    }
    std::vector<IcpPoint> pts;
    for (double x = 5; x < 35; x += 0.1) {
        pts.push_back(IcpPoint::at({x, -1.75}, 0.0, 1.0, true)); // the solid run
        if (std::fmod(x, 9.0) < 3.0) pts.push_back(IcpPoint::at({x, 1.75}, 0.0, 1.0, false)); // 3 m dashes
    }
    const Pose2 truth{0, 0, 0}, alias{0, 3.5, 0}; // the car's lines a lane to the left fit the map too
    const Eigen::Matrix3d prior = weak_prior();
    const auto at_truth = icp_register(pts, segs, truth, truth, prior);
    const auto at_alias = icp_register(pts, segs, alias, alias, prior);
    EXPECT_NEAR(at_truth.pose.y, 0.0, 0.01);
    EXPECT_EQ(at_truth.matched, static_cast<int>(pts.size()));
    // A lane over, the solid run would lie on the dashed line: it matches nothing there (its points
    // are farther than the initial range from the other lines), so the alias costs more.
    EXPECT_LT(at_alias.matched, static_cast<int>(pts.size()) / 2);
    EXPECT_GT(at_alias.cost, at_truth.cost + 1.0);
    // Without the runs' evidence the two fit alike: the lanes cannot be told apart by the lines.
    for (auto& p : pts) p.solid = false;
    const auto blind_truth = icp_register(pts, segs, truth, truth, prior);
    const auto blind_alias = icp_register(pts, segs, alias, alias, prior);
    EXPECT_EQ(blind_alias.matched, blind_truth.matched);
    EXPECT_NEAR(blind_alias.cost, blind_truth.cost, 1e-6);
}
