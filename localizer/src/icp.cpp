#include "lanemap/localizer/icp.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace lanemap::loc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Segments bucketed on a grid so that a point looks at a few of them, not all.
class SegmentGrid {
public:
    SegmentGrid(const std::vector<IcpSegment>& segs, double cell) : segs_(segs), cell_(cell) {
        for (std::size_t i = 0; i < segs.size(); ++i) {
            const auto& s = segs[i];
            const int x0 = key(std::min(s.a.x(), s.b.x())), x1 = key(std::max(s.a.x(), s.b.x()));
            const int y0 = key(std::min(s.a.y(), s.b.y())), y1 = key(std::max(s.a.y(), s.b.y()));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) cells_[pack(x, y)].push_back(static_cast<int>(i));
            const Eigen::Vector2d d = s.b - s.a;
            const double len = d.norm();
            dir_.push_back(len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d::UnitX());
            len_.push_back(len);
        }
    }
    // Nearest segment within range whose direction agrees; -1 when none. dist: signed along the normal.
    int nearest(const Eigen::Vector2d& p, double dir_angle, double range, double max_sin, double* dist) const {
        const Eigen::Vector2d d(std::cos(dir_angle), std::sin(dir_angle));
        int best = -1;
        double best_abs = range;
        const int x0 = key(p.x() - range), x1 = key(p.x() + range), y0 = key(p.y() - range), y1 = key(p.y() + range);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const auto it = cells_.find(pack(x, y));
                if (it == cells_.end()) continue;
                for (int i : it->second) {
                    const auto& u = dir_[static_cast<std::size_t>(i)];
                    if (std::fabs(d.x() * u.y() - d.y() * u.x()) > max_sin) continue;
                    const auto& s = segs_[static_cast<std::size_t>(i)];
                    const double t = (p - s.a).dot(u);
                    // Only the segment's own stretch (with a little slack): past its ends the line
                    // does not exist.
                    if (t < -0.05 || t > len_[static_cast<std::size_t>(i)] + 0.05) continue;
                    const double n = -(p - s.a).x() * u.y() + (p - s.a).y() * u.x();
                    if (std::fabs(n) < best_abs) best_abs = std::fabs(n), best = i, *dist = n;
                }
            }
        return best;
    }
    const Eigen::Vector2d& dir(int i) const { return dir_[static_cast<std::size_t>(i)]; }

private:
    int key(double v) const { return static_cast<int>(std::floor(v / cell_)); }
    static long long pack(int x, int y) { return (static_cast<long long>(x) << 32) ^ static_cast<unsigned>(y); }
    const std::vector<IcpSegment>& segs_;
    double cell_;
    std::unordered_map<long long, std::vector<int>> cells_;
    std::vector<Eigen::Vector2d> dir_;
    std::vector<double> len_;
};

struct Match {
    int point, segment;
};

} // namespace

double wrap_pi(double t) {
    while (t > kPi) t -= 2 * kPi;
    while (t <= -kPi) t += 2 * kPi;
    return t;
}

IcpResult icp_register(const std::vector<IcpPoint>& points, const std::vector<IcpSegment>& segments, const Pose2& initial,
                       const Pose2& prior, const Eigen::Matrix3d& prior_info, const IcpOptions& o) {
    IcpResult res;
    const SegmentGrid grid(segments, 2.0);
    const double max_sin = std::sin(o.angle_tolerance_deg * kPi / 180.0);
    Eigen::Vector3d x(initial.x, initial.y, initial.theta);
    const Eigen::Vector3d xp(prior.x, prior.y, prior.theta);
    double range = o.initial_range;
    std::vector<Match> matches;
    // Matches for a pose: nearest agreeing segment per point.
    auto match = [&](const Eigen::Vector3d& pose, double r) {
        matches.clear();
        const double c = std::cos(pose.z()), s = std::sin(pose.z());
        for (std::size_t i = 0; i < points.size(); ++i) {
            const auto& q = points[i];
            const Eigen::Vector2d w(c * q.p.x() - s * q.p.y() + pose.x(), s * q.p.x() + c * q.p.y() + pose.y());
            double dist = 0;
            const int seg = grid.nearest(w, q.angle + pose.z(), r, max_sin, &dist);
            if (seg >= 0) matches.push_back({static_cast<int>(i), seg});
        }
    };
    match(x, range);
    while (static_cast<int>(matches.size()) < o.min_matches && range < o.max_range) {
        range = std::min(2 * range, o.max_range);
        match(x, range);
    }
    res.range = range;
    // Robust cost and normal equations at a pose for the current matches.
    auto build = [&](const Eigen::Vector3d& pose, Eigen::Matrix3d* H, Eigen::Vector3d* g, Eigen::Matrix3d* Hm) {
        double cost = 0;
        Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
        Eigen::Vector3d gg = Eigen::Vector3d::Zero();
        const double c = std::cos(pose.z()), s = std::sin(pose.z());
        for (const auto& m : matches) {
            const auto& q = points[static_cast<std::size_t>(m.point)];
            const auto& seg = segments[static_cast<std::size_t>(m.segment)];
            const Eigen::Vector2d u = grid.dir(m.segment);
            const Eigen::Vector2d n(-u.y(), u.x());
            const Eigen::Vector2d w(c * q.p.x() - s * q.p.y() + pose.x(), s * q.p.x() + c * q.p.y() + pose.y());
            const double r = n.dot(w - seg.a);
            // The seed's Jacobian: d/dt = n, d/dtheta = n . (dR/dtheta p).
            const Eigen::Vector3d J(n.x(), n.y(), n.x() * (-s * q.p.x() - c * q.p.y()) + n.y() * (c * q.p.x() - s * q.p.y()));
            const double a = std::fabs(r);
            const double huber_w = a <= o.huber ? 1.0 : o.huber / a;
            const double wgt = q.weight * huber_w;
            cost += q.weight * (a <= o.huber ? 0.5 * r * r : o.huber * (a - 0.5 * o.huber));
            h += wgt * J * J.transpose();
            gg += wgt * J * r;
        }
        if (Hm) *Hm = h;
        Eigen::Vector3d e = pose - xp;
        e.z() = wrap_pi(e.z());
        // The prior in the same units: point residuals are scaled by 1/point_sigma^2.
        const double k = o.point_sigma * o.point_sigma;
        cost += 0.5 * k * e.dot(prior_info * e);
        *H = h + k * prior_info;
        *g = gg + k * prior_info * e;
        return cost;
    };
    Eigen::Matrix3d H, Hm;
    Eigen::Vector3d g;
    double cost = build(x, &H, &g, &Hm);
    // Damping from the spectrum of J^T J (Nielsen's rule for the start and the updates).
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig0(H);
    double mu = 1e-4 * std::max(eig0.eigenvalues().maxCoeff(), 1e-9);
    double nu = 2;
    int it = 0;
    for (; it < o.max_iterations; ++it) {
        const Eigen::Matrix3d A = H + mu * Eigen::Matrix3d(H.diagonal().cwiseMax(1e-9).asDiagonal());
        const Eigen::Vector3d step = A.ldlt().solve(-g);
        if (!step.allFinite()) break;
        const Eigen::Vector3d xn = x + step;
        Eigen::Matrix3d Hn, Hmn;
        Eigen::Vector3d gn;
        const double cn = build(xn, &Hn, &gn, &Hmn);
        const double predicted = -(step.dot(g) + 0.5 * step.dot(H * step));
        const double rho = predicted > 0 ? (cost - cn) / predicted : -1;
        if (rho > 0) {
            x = xn, H = Hn, g = gn, Hm = Hmn, cost = cn;
            mu *= std::max(1.0 / 3.0, 1 - std::pow(2 * rho - 1, 3));
            nu = 2;
            // Re-match at the new pose (the ICP step), then keep refining.
            match(x, range);
            cost = build(x, &H, &g, &Hm);
            if (step.head<2>().norm() < o.tolerance && std::fabs(step.z()) < o.tolerance) {
                ++it;
                break;
            }
        } else {
            mu *= nu;
            nu *= 2;
            if (mu > 1e12) break;
        }
    }
    res.pose = {x.x(), x.y(), wrap_pi(x.z())};
    res.iterations = it;
    res.matched = static_cast<int>(matches.size());
    {
        double unmatched = 0;
        std::vector<char> used(points.size(), 0);
        for (const auto& m : matches) used[static_cast<std::size_t>(m.point)] = 1;
        const double a = o.initial_range;
        const double per = a <= o.huber ? 0.5 * a * a : o.huber * (a - 0.5 * o.huber);
        for (std::size_t i = 0; i < points.size(); ++i)
            if (!used[i]) unmatched += points[i].weight * per;
        res.cost = cost + unmatched;
    }
    // Residual RMS of the matched points.
    {
        double ss = 0;
        const double c = std::cos(x.z()), s = std::sin(x.z());
        for (const auto& m : matches) {
            const auto& q = points[static_cast<std::size_t>(m.point)];
            const Eigen::Vector2d u = grid.dir(m.segment);
            const Eigen::Vector2d n(-u.y(), u.x());
            const Eigen::Vector2d w(c * q.p.x() - s * q.p.y() + x.x(), s * q.p.x() + c * q.p.y() + x.y());
            const double r = n.dot(w - segments[static_cast<std::size_t>(m.segment)].a);
            ss += r * r;
        }
        res.residual_rms = matches.empty() ? 0 : std::sqrt(ss / static_cast<double>(matches.size()));
    }
    const double k = o.point_sigma * o.point_sigma;
    res.covariance = (H / k).inverse();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> tr(Hm.topLeftCorner<2, 2>());
    const double lmax = tr.eigenvalues()(1), lmin = tr.eigenvalues()(0);
    res.weak_direction = tr.eigenvectors().col(0);
    res.weak_ratio = lmax > 0 ? std::max(lmin, 0.0) / lmax : 0.0;
    return res;
}

} // namespace lanemap::loc
