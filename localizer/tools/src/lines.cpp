#include "lanemap/localizer/lines.hpp"
#include "lanemap/localizer/angles.hpp"

#include <algorithm>
#include <cmath>

namespace lanemap::loc {
namespace {


// Total least squares line through weighted points.
Line2 fit(const std::vector<const OrientedPoint*>& pts) {
    Line2 l;
    double w = 0, mx = 0, my = 0;
    for (const auto* p : pts) w += p->weight, mx += p->weight * p->x, my += p->weight * p->y;
    mx /= w, my /= w;
    double cxx = 0, cxy = 0, cyy = 0;
    for (const auto* p : pts) {
        const double dx = p->x - mx, dy = p->y - my;
        cxx += p->weight * dx * dx, cxy += p->weight * dx * dy, cyy += p->weight * dy * dy;
    }
    const double th = 0.5 * std::atan2(2 * cxy, cxx - cyy);
    l.px = mx, l.py = my, l.dx = std::cos(th), l.dy = std::sin(th), l.weight = w, l.inliers = pts.size();
    double lo = 1e300, hi = -1e300;
    for (const auto* p : pts) {
        const double t = (p->x - mx) * l.dx + (p->y - my) * l.dy;
        lo = std::min(lo, t), hi = std::max(hi, t);
    }
    l.extent = hi - lo;
    return l;
}

} // namespace

bool intersect(const Line2& a, const Line2& b, double* x, double* y) {
    const double den = a.dx * b.dy - a.dy * b.dx;
    if (std::fabs(den) < 1e-12) return false;
    const double t = ((b.px - a.px) * b.dy - (b.py - a.py) * b.dx) / den;
    *x = a.px + t * a.dx, *y = a.py + t * a.dy;
    return true;
}

std::vector<Line2> hough_lines(std::vector<OrientedPoint> points, const HoughOptions& o) {
    std::vector<Line2> out;
    const double astep = 0.5 * kPi / 180.0, tol = o.angle_tolerance * kPi / 180.0;
    const int na = static_cast<int>(std::lround(kPi / astep));
    for (int round = 0; round < o.max_lines && points.size() >= o.min_inliers; ++round) {
        double rmax = 0;
        for (const auto& p : points) rmax = std::max(rmax, std::hypot(p.x, p.y));
        const int nr = static_cast<int>(2 * rmax / o.rho_step) + 3;
        std::vector<double> acc(static_cast<std::size_t>(na) * nr, 0.0);
        const int span = static_cast<int>(std::ceil(tol / astep));
        for (const auto& p : points) {
            // The line's normal angle; rho = x cos(t) + y sin(t) for t in [0, pi).
            const double normal = p.angle + kPi / 2;
            const int centre = static_cast<int>(std::lround(normal / astep));
            for (int k = centre - span; k <= centre + span; ++k) {
                int a = k % na;
                if (a < 0) a += na;
                const double t = a * astep;
                const int r = static_cast<int>(std::lround((p.x * std::cos(t) + p.y * std::sin(t) + rmax) / o.rho_step)) + 1;
                if (r >= 0 && r < nr) acc[static_cast<std::size_t>(a) * nr + r] += p.weight;
            }
        }
        const auto best = static_cast<std::size_t>(std::max_element(acc.begin(), acc.end()) - acc.begin());
        if (acc[best] <= 0) break;
        const double t = static_cast<double>(best / static_cast<std::size_t>(nr)) * astep;
        const double rho = (static_cast<double>(best % static_cast<std::size_t>(nr)) - 1) * o.rho_step - rmax;
        Line2 guess;
        guess.dx = -std::sin(t), guess.dy = std::cos(t), guess.px = rho * std::cos(t), guess.py = rho * std::sin(t);
        // Refit twice on the points near the current line whose directions agree.
        Line2 line = guess;
        std::vector<const OrientedPoint*> in;
        for (int it = 0; it < 2; ++it) {
            in.clear();
            for (const auto& p : points)
                if (std::fabs(line.distance(p.x, p.y)) <= o.inlier_distance &&
                    std::fabs(std::sin(p.angle - std::atan2(line.dy, line.dx))) <= std::sin(2 * tol))
                    in.push_back(&p);
            if (in.size() < o.min_inliers) break;
            line = fit(in);
        }
        if (in.size() < o.min_inliers) break;
        out.push_back(line);
        std::erase_if(points, [&](const OrientedPoint& p) { return std::fabs(line.distance(p.x, p.y)) <= o.inlier_distance; });
    }
    return out;
}

} // namespace lanemap::loc
