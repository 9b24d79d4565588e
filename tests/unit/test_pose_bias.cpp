// The pose and the GNSS's slow bias as one Gaussian (pose_bias.hpp): the Kalman update against the
// information fusion it replaces, what the bias learns from registrations, and that the pair stays
// a covariance.
#include "lanemap/localizer/pose_bias.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace lanemap::loc;

TEST(PoseBias, WithoutABiasTheUpdateIsTheInformationFusion) {
    // A bias of zero size: the pose's update must be the plain fusion of prediction, fix and heading.
    Eigen::Matrix3d P;
    P << 0.8, 0.1, 0.02, 0.1, 0.5, -0.01, 0.02, -0.01, 0.003;
    const GnssBias none = GnssBias::at_first_fix(0.0);
    const Eigen::Vector3d x(10.0, -4.0, 0.3);
    const Eigen::Vector2d z(10.6, -4.5);
    const double fix_var = 2.0, heading_var = 0.005 * 0.005, heading_meas = 0.31;
    Mat5 S;
    const Vec5 mu = update_pose_bias(none.joint_mean(x), none.joint_cov(P), heading_meas - x.z(), heading_var, true, z - x.head<2>(), fix_var, S);
    const Eigen::Matrix3d fix_info = Eigen::Vector3d(1 / fix_var, 1 / fix_var, 0).asDiagonal();
    const Eigen::Matrix3d head_info = Eigen::Vector3d(0, 0, 1 / heading_var).asDiagonal();
    const Eigen::Matrix3d info = P.inverse() + fix_info + head_info;
    const Eigen::Vector3d zz(z.x(), z.y(), heading_meas);
    const Eigen::Vector3d expect = info.ldlt().solve(P.inverse() * x + (fix_info + head_info) * zz);
    EXPECT_LT((mu.head<3>() - expect).norm(), 1e-9);
    EXPECT_LT((S.topLeftCorner<3, 3>() - info.inverse()).norm(), 1e-9);
    EXPECT_LT(mu.tail<2>().norm(), 1e-12); // nothing moved the bias
}

// A straight road along x (heading 0): 200 frames of a fix off by a constant bias, the lines holding
// the car across the road (y) at the truth, nothing along it.
GnssBias drive(bool learn, Eigen::Vector3d* pose_out = nullptr) {
    const Eigen::Vector2d true_bias(0.8, -0.6);
    const double s_slow = 1.0, fix_var = 0.15 * 0.15 * 50, heading_var = 0.005 * 0.005;
    GnssBias b = GnssBias::at_first_fix(s_slow);
    Eigen::Vector3d pose(true_bias.x(), true_bias.y(), 0.0); // the first fix: the truth (0, 0) plus the bias
    Eigen::Matrix3d P = Eigen::Vector3d(1.17 * 1.17, 1.17 * 1.17, heading_var).asDiagonal();
    for (int k = 0; k < 200; ++k) {
        const Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
        if (k > 0) {
            b.predict(J, 0.1, 300.0, s_slow);
            P += Eigen::Vector3d(0.01 * 0.01, 0.005 * 0.005, 1e-8).asDiagonal();
        }
        Mat5 S;
        const Vec5 mu = update_pose_bias(b.joint_mean(pose), b.joint_cov(P), 0.0, heading_var, k > 0, true_bias - pose.head<2>() - b.mean,
                                         fix_var, S);
        // The registration: across the road at the truth, to 2 cm; along it nothing.
        Eigen::Vector3d after = mu.head<3>();
        Eigen::Matrix3d after_cov = S.topLeftCorner<3, 3>();
        after.y() = 0.0;
        after_cov.row(1).setZero(), after_cov.col(1).setZero();
        after_cov(1, 1) = 0.02 * 0.02;
        b.after_frame(mu, S, mu.head<3>(), after, after_cov, learn);
        pose = after, P = after_cov;
    }
    if (pose_out) *pose_out = pose;
    return b;
}

TEST(PoseBias, LearntAcrossTheRoadNotAlong) {
    Eigen::Vector3d pose;
    const GnssBias b = drive(true, &pose);
    EXPECT_NEAR(b.mean.y(), -0.6, 0.05) << "across the road the bias is the fix less the registered pose";
    // Its steady state: the fixes' rest (0.15 m over 5 s) against the bias's own wander.
    EXPECT_LT(std::sqrt(b.cov(1, 1)), 0.2);
    EXPECT_GT(std::sqrt(b.cov(0, 0)), 0.7) << "along the road nothing tells the bias from the pose";
    EXPECT_NEAR(pose.y(), 0.0, 1e-9);
}

TEST(PoseBias, AFrameTeachesTheBiasAcrossItsHeadingOnlyAndOnlyWhenAsked) {
    // A prior after a fix (pose and bias correlated), then a registration that moves the pose 0.5 m
    // along and 0.4 m across a heading of 30 degrees and pins it.
    GnssBias b = GnssBias::at_first_fix(1.0);
    const double heading = 0.5236;
    const Eigen::Matrix3d P = Eigen::Vector3d(1.4, 1.4, 1e-4).asDiagonal();
    Mat5 S;
    const Vec5 mu = update_pose_bias(b.joint_mean({0, 0, heading}), b.joint_cov(P), 0.0, 1e-4, true, {0.5, -0.2}, 0.5, S);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading)), across(-std::sin(heading), std::cos(heading));
    const Eigen::Vector3d moved = mu.head<3>() + Eigen::Vector3d(0.5 * along.x() + 0.4 * across.x(), 0.5 * along.y() + 0.4 * across.y(), 0);
    const Eigen::Matrix3d pinned = Eigen::Vector3d(0.05, 0.05, 1e-5).asDiagonal();
    GnssBias kept = b, learnt = b;
    kept.after_frame(mu, S, mu.head<3>(), moved, pinned, false);
    learnt.after_frame(mu, S, mu.head<3>(), moved, pinned, true);
    EXPECT_EQ(kept.mean, Vec5(mu).tail<2>()) << "not asked: the bias as the fix left it";
    const Eigen::Vector2d step = learnt.mean - kept.mean;
    EXPECT_GT(std::fabs(step.dot(across)), 0.1) << "the move across is the fix's bias seen";
    EXPECT_NEAR(step.dot(along), 0.0, 1e-12) << "along the road the paint aliases: nothing learnt";
    EXPECT_LT(learnt.cov(0, 0) + learnt.cov(1, 1), kept.cov(0, 0) + kept.cov(1, 1));
}

TEST(PoseBias, StaysACovariance) {
    // The pose after a frame can be less certain than its prior (model error added): the joint
    // covariance must stay positive semi-definite all the same.
    GnssBias b = GnssBias::at_first_fix(1.0);
    const Eigen::Matrix3d P = Eigen::Vector3d(1.4, 1.4, 1e-4).asDiagonal();
    Mat5 S;
    const Vec5 mu = update_pose_bias(b.joint_mean({0, 0, 0}), b.joint_cov(P), 0.0, 1e-4, true, {0.5, -0.2}, 0.5, S);
    for (bool learn : {false, true}) {
        GnssBias c = b;
        const Eigen::Matrix3d bigger = S.topLeftCorner<3, 3>() + Eigen::Matrix3d::Identity() * 0.3;
        c.after_frame(mu, S, mu.head<3>(), mu.head<3>() + Eigen::Vector3d(0.1, 0.4, 0.0), bigger, learn);
        Eigen::SelfAdjointEigenSolver<Mat5> es(c.joint_cov(bigger));
        EXPECT_GT(es.eigenvalues().minCoeff(), -1e-12) << "learn " << learn;
    }
}

TEST(PoseBias, WandersBackToZero) {
    GnssBias b = GnssBias::at_first_fix(1.0);
    b.mean = {2.0, -1.0};
    b.cov = Eigen::Matrix2d::Identity() * 0.01;
    b.predict(Eigen::Matrix3d::Identity(), 300.0, 300.0, 1.0); // one correlation time
    EXPECT_NEAR(b.mean.x(), 2.0 * std::exp(-1.0), 1e-12);
    EXPECT_NEAR(b.cov(0, 0), 0.01 * std::exp(-2.0) + (1 - std::exp(-2.0)), 1e-12);
    b.predict(Eigen::Matrix3d::Identity(), 1e5, 300.0, 1.0);
    EXPECT_NEAR(b.mean.norm(), 0.0, 1e-9);
    EXPECT_NEAR(b.cov(1, 1), 1.0, 1e-9);
}

} // namespace
