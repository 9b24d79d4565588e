#include "lanemap/localizer/pose_bias.hpp"

#include "lanemap/localizer/angles.hpp"

#include <cmath>

namespace lanemap::loc {

GnssBias GnssBias::at_first_fix(double s_slow) {
    GnssBias b;
    b.cov = Eigen::Matrix2d::Identity() * (s_slow * s_slow);
    b.pose_cov.leftCols<2>() = -b.cov;
    return b;
}

void GnssBias::predict(const Eigen::Matrix3d& J, double dt, double tau, double s_slow) {
    const double phi = std::exp(-dt / std::max(tau, 1e-3));
    mean *= phi;
    cov = phi * phi * cov + Eigen::Matrix2d::Identity() * ((1 - phi * phi) * s_slow * s_slow);
    pose_cov = phi * pose_cov * J.transpose();
}

Mat5 GnssBias::joint_cov(const Eigen::Matrix3d& P) const {
    Mat5 S;
    S << P, pose_cov.transpose(), pose_cov, cov;
    return S;
}

Vec5 GnssBias::joint_mean(const Eigen::Vector3d& pose) const { return (Vec5() << pose, mean).finished(); }

void GnssBias::after_frame(const Vec5& mu, const Mat5& S, const Eigen::Vector3d& prior, const Eigen::Vector3d& pose,
                           const Eigen::Matrix3d& pose_cov_after, bool learn) {
    const Eigen::Matrix3d prior_cov = S.topLeftCorner<3, 3>();
    const Eigen::Matrix<double, 2, 3> G = S.bottomLeftCorner<2, 3>() * prior_cov.inverse();
    Eigen::Matrix2d B = S.bottomRightCorner<2, 2>();
    mean = mu.tail<2>();
    if (learn) {
        const Eigen::Vector2d u(-std::sin(pose.z()), std::cos(pose.z()));
        const Eigen::Matrix2d A = u * u.transpose();
        const Eigen::Vector3d d(pose.x() - prior.x(), pose.y() - prior.y(), wrap_pi(pose.z() - prior.z()));
        mean += A * (G * d);
        B -= A * (G * (prior_cov - pose_cov_after) * G.transpose()) * A;
    }
    const Eigen::Matrix2d C = G * pose_cov_after * G.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * ((B - C) + (B - C).transpose()));
    cov = C + es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
    pose_cov = G * pose_cov_after;
}

Vec5 update_pose_bias(const Vec5& s0, const Mat5& S0, double heading_innovation, double heading_var, bool with_fix,
                      const Eigen::Vector2d& fix_innovation, double fix_var, Mat5& S) {
    const int m = with_fix ? 3 : 1;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, 5), R = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd innov(m);
    H(0, 2) = 1, R(0, 0) = heading_var, innov(0) = heading_innovation;
    if (with_fix) {
        H(1, 0) = H(1, 3) = H(2, 1) = H(2, 4) = 1;
        R(1, 1) = R(2, 2) = fix_var;
        innov(1) = fix_innovation.x(), innov(2) = fix_innovation.y();
    }
    const Eigen::MatrixXd K = S0 * H.transpose() * (H * S0 * H.transpose() + R).inverse();
    const Mat5 IKH = Mat5::Identity() - K * H;
    S = IKH * S0 * IKH.transpose() + K * R * K.transpose(); // Joseph form: stays symmetric
    return s0 + K * innov;
}

} // namespace lanemap::loc
