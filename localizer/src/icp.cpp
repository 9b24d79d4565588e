#include "lanemap/localizer/icp.hpp"
#include "lanemap/localizer/angles.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lanemap::loc {
namespace {


// Segments bucketed on a dense grid over their bounding box so that a point looks at a few of them.
class SegmentGrid {
public:
    /// Buckets `segs` (kept by reference until the next rebuild) into cells of `cell` metres. The
    /// buffers keep their capacity from call to call: a fresh allocation per frame costs more in page
    /// faults than the whole match.
    void rebuild(const std::vector<IcpSegment>& segs, double cell) {
        segs_ = &segs, cell_ = cell;
        dir_.clear(), len_.clear(), entries_.clear();
        nx_ = ny_ = 0;
        if (segs.empty()) return;
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const auto& s : segs) {
            x0 = std::min({x0, s.a.x(), s.b.x()}), x1 = std::max({x1, s.a.x(), s.b.x()});
            y0 = std::min({y0, s.a.y(), s.b.y()}), y1 = std::max({y1, s.a.y(), s.b.y()});
        }
        ox_ = x0, oy_ = y0;
        nx_ = static_cast<int>((x1 - x0) / cell) + 1, ny_ = static_cast<int>((y1 - y0) / cell) + 1;
        // Guard against a degenerate spread (a map of the whole world): cap the grid.
        while (static_cast<long>(nx_) * ny_ > 4'000'000) cell_ *= 2, nx_ = static_cast<int>((x1 - x0) / cell_) + 1, ny_ = static_cast<int>((y1 - y0) / cell_) + 1;
        start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
        auto& entries = entries_; // cell, segment
        for (std::size_t i = 0; i < segs.size(); ++i) {
            const auto& s = segs[i];
            const int cx0 = kx(std::min(s.a.x(), s.b.x())), cx1 = kx(std::max(s.a.x(), s.b.x()));
            const int cy0 = ky(std::min(s.a.y(), s.b.y())), cy1 = ky(std::max(s.a.y(), s.b.y()));
            for (int y = cy0; y <= cy1; ++y)
                for (int x = cx0; x <= cx1; ++x) entries.push_back({y * nx_ + x, static_cast<int>(i)});
            const Eigen::Vector2d d = s.b - s.a;
            const double len = d.norm();
            dir_.push_back(len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d::UnitX());
            len_.push_back(len);
        }
        for (const auto& e : entries) ++start_[static_cast<std::size_t>(e.first) + 1];
        for (std::size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
        items_.resize(entries.size());
        fill_.assign(start_.begin(), start_.end() - 1);
        auto& fill = fill_;
        for (const auto& e : entries) items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.first)]++)] = e.second;
    }
    // Nearest segment within range whose direction (unit d) agrees; -1 when none. A hint (the
    // segment this point matched before, or -1) that agrees bounds the search by its own distance:
    // the same answer (up to a tie between equally near segments), found in fewer cells.
    int nearest(const Eigen::Vector2d& p, const Eigen::Vector2d& d, double range, double max_sin, double* dist, int hint = -1,
                bool solid = false) const {
        if (!segs_ || segs_->empty()) return -1;
        int best = -1;
        double best_abs = range;
        if (hint >= 0) {
            const double n = distance(p, d, hint, max_sin, solid);
            if (std::fabs(n) < best_abs) best_abs = std::fabs(n), best = hint, *dist = n, range = best_abs;
        }
        const int x0 = std::max(0, kx(p.x() - range)), x1 = std::min(nx_ - 1, kx(p.x() + range));
        const int y0 = std::max(0, ky(p.y() - range)), y1 = std::min(ny_ - 1, ky(p.y() + range));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
                for (int k = start_[c]; k < start_[c + 1]; ++k) {
                    const int i = items_[static_cast<std::size_t>(k)];
                    // Only the segment's own stretch (with a little slack): past its ends the line
                    // does not exist.
                    const double n = distance(p, d, i, max_sin, solid);
                    if (std::fabs(n) < best_abs) best_abs = std::fabs(n), best = i, *dist = n;
                }
            }
        return best;
    }
    const Eigen::Vector2d& dir(int i) const { return dir_[static_cast<std::size_t>(i)]; }
    // Signed distance from p to segment i when their directions agree and p lies along it; else huge.
    // A point of a solid run (longer than any dash) is not on a dashed line.
    double distance(const Eigen::Vector2d& p, const Eigen::Vector2d& d, int i, double max_sin, bool solid = false) const {
        if (solid && (*segs_)[static_cast<std::size_t>(i)].dashed) return 1e300;
        const auto& u = dir_[static_cast<std::size_t>(i)];
        if (std::fabs(d.x() * u.y() - d.y() * u.x()) > max_sin) return 1e300;
        const Eigen::Vector2d q = p - (*segs_)[static_cast<std::size_t>(i)].a;
        const double t = q.dot(u);
        if (t < -0.05 || t > len_[static_cast<std::size_t>(i)] + 0.05) return 1e300;
        return -q.x() * u.y() + q.y() * u.x();
    }

private:
    int kx(double v) const { return std::clamp(static_cast<int>(std::floor((v - ox_) / cell_)), -1, nx_); }
    int ky(double v) const { return std::clamp(static_cast<int>(std::floor((v - oy_) / cell_)), -1, ny_); }
    const std::vector<IcpSegment>* segs_ = nullptr;
    double cell_ = 1.0, ox_ = 0, oy_ = 0;
    int nx_ = 0, ny_ = 0;
    std::vector<int> start_, items_, fill_;
    std::vector<std::pair<int, int>> entries_;
    std::vector<Eigen::Vector2d> dir_;
    std::vector<double> len_;
};

struct Match {
    int point, segment;
};

/// One match as the cost sees it. With n the segment's normal, p the point (vehicle frame) and a a
/// point of the segment, the residual n . (R(theta) p + t - a) is linear in (tx, ty, cos, sin):
/// r = nx tx + ny ty + alpha cos + beta sin - c0, alpha = n . p, beta = n . (-py, px), c0 = n . a,
/// and dr/dtheta = beta cos - alpha sin. Kept per match so an LM iteration touches 6 numbers a point.
struct Row {
    double nx, ny, alpha, beta, c0, w;
};

/// What one registration needs besides its inputs, kept per thread between calls (see rebuild).
struct Scratch {
    SegmentGrid grid;
    std::vector<Match> matches;
    std::vector<int> last;
    std::vector<Row> rows;
    std::vector<char> used;
};

} // namespace

IcpResult icp_register(const std::vector<IcpPoint>& points, const std::vector<IcpSegment>& segments, const Pose2& initial,
                       const Pose2& prior, const Eigen::Matrix3d& prior_info, const IcpOptions& o) {
    IcpResult res;
    thread_local Scratch scratch;
    SegmentGrid& grid = scratch.grid;
    grid.rebuild(segments, 1.0);
    double wsum = 0;
    for (const auto& q : points) wsum += q.weight;
    const double wscale = wsum > o.effective_points ? o.effective_points / wsum : 1.0;
    const double max_sin = std::sin(o.angle_tolerance_deg * kPi / 180.0);
    Eigen::Vector3d x(initial.x, initial.y, initial.theta);
    const Eigen::Vector3d xp(prior.x, prior.y, prior.theta);
    double range = o.initial_range;
    auto& matches = scratch.matches;
    // Coarse to fine: the search and its re-matches use every stride-th point (weighted by the stride),
    // the last iterations all of them. Points along a line are redundant; the answer is the same.
    std::size_t stride = points.size() > 800 ? points.size() / 500 : 1;
    const std::size_t coarse_stride = stride;
    // Matches for a pose: nearest agreeing segment per point. Each point's last match (or, for a
    // point the coarse passes skipped, its coarse neighbour's) bounds the next search.
    auto& last = scratch.last;
    last.assign(points.size(), -1);
    auto match = [&](const Eigen::Vector3d& pose, double r) {
        matches.clear();
        const double c = std::cos(pose.z()), s = std::sin(pose.z());
        for (std::size_t i = 0; i < points.size(); i += stride) {
            const auto& q = points[i];
            const Eigen::Vector2d w(c * q.p.x() - s * q.p.y() + pose.x(), s * q.p.x() + c * q.p.y() + pose.y());
            const Eigen::Vector2d d(c * q.dir.x() - s * q.dir.y(), s * q.dir.x() + c * q.dir.y());
            double dist = 0;
            // The previous point of this pass (points come chain by chain) when this one has none.
            int hint = last[i] >= 0 ? last[i] : last[i - i % coarse_stride];
            if (hint < 0 && i >= stride) hint = last[i - stride];
            const int seg = grid.nearest(w, d, r, max_sin, &dist, hint, q.solid);
            last[i] = seg;
            if (seg >= 0) matches.push_back({static_cast<int>(i), seg});
        }
    };
    // The matches as rows of the linear residual, refreshed with every match.
    auto& rows = scratch.rows;
    auto make_rows = [&] {
        rows.clear();
        rows.reserve(matches.size());
        for (const auto& m : matches) {
            const auto& q = points[static_cast<std::size_t>(m.point)];
            const Eigen::Vector2d u = grid.dir(m.segment);
            const double nx = -u.y(), ny = u.x();
            const auto& a = segments[static_cast<std::size_t>(m.segment)].a;
            rows.push_back({nx, ny, nx * q.p.x() + ny * q.p.y(), -nx * q.p.y() + ny * q.p.x(), nx * a.x() + ny * a.y(),
                            wscale * static_cast<double>(stride) * q.weight});
        }
    };
    match(x, range);
    while (static_cast<int>(matches.size() * stride) < o.min_matches && range < o.max_range) {
        range = std::min(2 * range, o.max_range);
        match(x, range);
    }
    res.range = range;
    // Graduated robustness: the Huber threshold starts at the matching range (far matches pull at full
    // strength while the pose is far off) and halves on every re-match down to options.huber.
    double huber = std::max(o.huber, 0.5 * range);
    // Robust cost and normal equations at a pose for the current matches.
    auto build = [&](const Eigen::Vector3d& pose, Eigen::Matrix3d* H, Eigen::Vector3d* g, Eigen::Matrix3d* Hm) {
        double cost = 0;
        double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0, g0 = 0, g1 = 0, g2 = 0;
        const double c = std::cos(pose.z()), s = std::sin(pose.z()), tx = pose.x(), ty = pose.y();
        for (const Row& m : rows) {
            const double r = m.nx * tx + m.ny * ty + m.alpha * c + m.beta * s - m.c0;
            // The seed's Jacobian: d/dt = n, d/dtheta = n . (dR/dtheta p).
            const double jt = m.beta * c - m.alpha * s;
            const double a = std::fabs(r);
            const bool in = a <= huber;
            const double wgt = in ? m.w : m.w * huber / a;
            cost += m.w * (in ? 0.5 * r * r : huber * (a - 0.5 * huber));
            const double wx = wgt * m.nx, wy = wgt * m.ny, wt = wgt * jt;
            h00 += wx * m.nx, h01 += wx * m.ny, h02 += wx * jt, h11 += wy * m.ny, h12 += wy * jt, h22 += wt * jt;
            g0 += wx * r, g1 += wy * r, g2 += wt * r;
        }
        Eigen::Matrix3d h;
        h << h00, h01, h02, h01, h11, h12, h02, h12, h22;
        const Eigen::Vector3d gg(g0, g1, g2);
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
    make_rows();
    double cost = build(x, &H, &g, &Hm);
    // Damping from the spectrum of J^T J (Nielsen's rule for the start and the updates).
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig0(H);
    double mu = 1e-6 * std::max(eig0.eigenvalues().maxCoeff(), 1e-9);
    double nu = 2;
    int it = 0, rematches = 0;
    auto lm = [&](int max_it, bool may_rematch) {
    for (int k = 0; k < max_it && it < o.max_iterations; ++k, ++it) {
        const Eigen::Matrix3d A = H + mu * Eigen::Matrix3d(H.diagonal().cwiseMax(1e-9).asDiagonal());
        const Eigen::Vector3d step = A.ldlt().solve(-g);
        if (!step.allFinite()) break;
        // Converged: the step is below the tolerance (at the optimum the gain is rounding noise and
        // would only be rejected over and over).
        if (step.head<2>().norm() < o.tolerance && std::fabs(step.z()) < 0.1 * o.tolerance) {
            ++it;
            break;
        }
        const Eigen::Vector3d xn = x + step;
        Eigen::Matrix3d Hn, Hmn;
        Eigen::Vector3d gn;
        const double cn = build(xn, &Hn, &gn, &Hmn);
        const double predicted = -(step.dot(g) + 0.5 * step.dot(H * step));
        const double rho = predicted > 0 ? (cost - cn) / predicted : -1;
        if (rho > 0) {
            const double gain = cost - cn;
            x = xn, H = Hn, g = gn, Hm = Hmn, cost = cn;
            mu *= std::max(1.0 / 3.0, 1 - std::pow(2 * rho - 1, 3));
            nu = 2;
            // Re-match after a real move (the ICP step), up to 4 times; then the matches stay and the LM
            // finishes on them. Stop when a step gains less than 1e-4 of the cost: what is left
            // is motion along the direction the map hardly constrains, well inside its uncertainty.
            const bool moved = step.head<2>().norm() > 0.01 || std::fabs(step.z()) > 0.0005 || huber > o.huber;
            if (may_rematch && moved && rematches < 4) {
                ++rematches;
                // Re-matching near the solution: a point's line is within a few Huber widths now,
                // a shorter reach looks at fewer cells and segments.
                match(x, std::min(range, std::max(0.5, 4 * huber)));
                make_rows();
                huber = std::max(o.huber, 0.5 * huber);
                cost = build(x, &H, &g, &Hm);
            } else if (gain < 1e-4 * cost) {
                ++it;
                break;
            }
        } else {
            mu *= nu;
            nu *= 2;
            if (mu > 1e12) break;
        }
    }
    };
    lm(o.max_iterations, true);
    if (stride > 1) {
        // Fine: every point, matched near the coarse solution, a few iterations on those matches.
        stride = 1;
        match(x, std::min(range, std::max(0.5, 4 * huber)));
        make_rows();
        cost = build(x, &H, &g, &Hm);
        mu = 1e-6 * std::max(H.diagonal().maxCoeff(), 1e-9), nu = 2;
        lm(3, false);
    }
    res.pose = {x.x(), x.y(), wrap_pi(x.z())};
    res.iterations = it;
    res.matched = static_cast<int>(matches.size());
    {
        double unmatched = 0;
        auto& used = scratch.used;
        used.assign(points.size(), 0);
        for (const auto& m : matches) used[static_cast<std::size_t>(m.point)] = 1;
        const double a = o.initial_range;
        const double per = a <= o.huber ? 0.5 * a * a : o.huber * (a - 0.5 * o.huber);
        for (std::size_t i = 0; i < points.size(); ++i)
            if (!used[i]) unmatched += wscale * points[i].weight * per;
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
