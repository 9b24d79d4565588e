#pragma once
// The pose (x, y, heading; local metres, radians) and the GNSS's slow bias (east, north metres: fix
// minus position) as one Gaussian: the prior's Kalman update with a fix and the OXTS heading, and the
// bias's update from what a frame then did to the pose (see LocalizeOptions::gnss_slow_share).
#include <Eigen/Dense>

namespace lanemap::loc {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

/// The bias beside the pose: its mean, covariance and covariance with the pose (rows bias, columns
/// x, y, heading).
struct GnssBias {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    Eigen::Matrix<double, 2, 3> pose_cov = Eigen::Matrix<double, 2, 3>::Zero();

    /// At the first fix, whose position is the pose: a bias of sigma `s_slow` metres per axis, the
    /// pose's position off the opposite way (anticorrelated).
    static GnssBias at_first_fix(double s_slow);
    /// Over a step of `dt` seconds in which the pose moved with Jacobian `J`: the bias wanders back
    /// towards zero (first-order Gauss-Markov, correlation `tau` seconds > 0, stationary `s_slow`).
    void predict(const Eigen::Matrix3d& J, double dt, double tau, double s_slow);
    /// The joint state (x, y, heading, bias east, bias north) around `pose` with covariance `P`.
    Mat5 joint_cov(const Eigen::Matrix3d& P) const;
    Vec5 joint_mean(const Eigen::Vector3d& pose) const;
    /// After the frame: the pose went from `prior` (the joint prior mu, S's pose, heading wrapped) to
    /// `pose` with covariance `pose_cov_after`. With `learn` the bias follows that move across the
    /// new heading only (the update of a joint Gaussian from a new marginal of the pose, projected
    /// across the road: along it paint aliases); without, it stays as the fix left it. Its
    /// correlation with the new pose is kept to what keeps the pair a covariance.
    void after_frame(const Vec5& mu, const Mat5& S, const Eigen::Vector3d& prior, const Eigen::Vector3d& pose,
                     const Eigen::Matrix3d& pose_cov_after, bool learn);
};

/// One Kalman update (Joseph form) of the joint state (s0, S0) with the heading measured as
/// `heading_innovation` radians off the prediction (variance `heading_var`) and, with `with_fix`,
/// a fix whose position minus (predicted position + bias) is `fix_innovation` metres, variance
/// `fix_var` per axis. Returns the mean; S the covariance.
Vec5 update_pose_bias(const Vec5& s0, const Mat5& S0, double heading_innovation, double heading_var, bool with_fix,
                      const Eigen::Vector2d& fix_innovation, double fix_var, Mat5& S);

} // namespace lanemap::loc
