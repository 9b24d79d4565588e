#include "lanemap/map/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace lanemap {
namespace {

Point2 sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 add(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
Point2 mul(Point2 a, double k) { return {a.x * k, a.y * k}; }
double dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
double cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }
// sqrt, not hypot: hypot guards against overflow we cannot have here and costs several times more.
double norm(Point2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
double dist(Point2 a, Point2 b) { return norm(sub(a, b)); }

/// Unit normal to the right of the direction a->b.
Point2 right_normal(Point2 a, Point2 b) {
    const Point2 t = sub(b, a);
    const double l = norm(t);
    return {t.y / l, -t.x / l};
}

/// Where segment cd meets segment ab, if it does: the crossing point, or for collinear overlapping
/// segments the first point of cd that lies on ab (else the first point of ab on cd).
std::optional<Point2> intersect(Point2 a, Point2 b, Point2 c, Point2 d) {
    const Point2 r = sub(b, a);
    const Point2 s = sub(d, c);
    const double den = cross(r, s);
    const Point2 ac = sub(c, a);
    const double rr = dot(r, r);
    if (std::abs(den) <= 1e-12 * std::max(1.0, rr)) {
        // Parallel. Only collinear overlaps count (the loop of a reversal along a straight road).
        if (rr <= 0.0 || std::abs(cross(ac, r)) > 1e-9 * std::sqrt(rr) * std::max(1.0, norm(ac))) return std::nullopt;
        const double tc = dot(ac, r) / rr;
        const double td = dot(sub(d, a), r) / rr;
        if (std::max(tc, td) < 0.0 || std::min(tc, td) > 1.0) return std::nullopt;
        if (tc >= 0.0 && tc <= 1.0) return c;
        return (std::min(tc, td) <= 0.0) ? a : b;
    }
    const double t = cross(ac, s) / den;
    const double u = cross(ac, r) / den;
    if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) return std::nullopt;
    return add(a, mul(r, t));
}

/// Offset vertex with the source arclength it came from, for loop detection.
struct Vertex {
    Point2 p;
    double s;
};

/// Emits the join at vertex p between the incoming right normal n0 and outgoing n1.
void emit_join(std::vector<Vertex>& out, Point2 p, Point2 n0, Point2 n1, double d, double s,
               double miter_limit) {
    const Point2 m = add(n0, n1);
    const double mlen = norm(m);
    const double cos_half = mlen / 2.0; // cos of half the turning angle between the normals
    if (cos_half > 1.0 - 1e-12) {
        out.push_back({add(p, mul(n1, d)), s});
        return;
    }
    if (mlen > 1e-9 && 1.0 / cos_half <= miter_limit) {
        out.push_back({add(p, mul(m, d / (mlen * cos_half))), s});
        return;
    }
    out.push_back({add(p, mul(n0, d)), s});
    out.push_back({add(p, mul(n1, d)), s});
}

/// Drops offset vertices that lie closer to the source line than the offset (the inner side of bends
/// tighter than the offset folds back over the source). Source segments are searched within the
/// arclength window a fold can span. First and last vertices stay. Where vertices were dropped, the
/// offset segments on either side of the gap meet at their crossing when they have one (the corner
/// of the inner side), rather than a chord cutting across it; the crossing takes the arclength of
/// the dropped vertex nearest to it, so a join at a way split keeps its place.
std::vector<Vertex> drop_too_close(const std::vector<Vertex>& v, const Polyline& src, const std::vector<double>& s,
                                   double d) {
    const double window = std::numbers::pi * std::abs(d) + 1e-6;
    const double limit = std::abs(d) * (1.0 - 1e-6) - 1e-9;
    std::vector<Vertex> out;
    out.reserve(v.size());
    std::size_t lo = 0, last_kept = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
        bool close = false;
        if (k != 0 && k + 1 != v.size()) {
            while (lo + 1 < src.size() && s[lo + 1] < v[k].s - window) ++lo;
            for (std::size_t i = lo; i + 1 < src.size() && s[i] <= v[k].s + window; ++i) {
                if (distance_to_segment(v[k].p, src[i], src[i + 1]) < limit) {
                    close = true;
                    break;
                }
            }
        }
        if (close) continue;
        if (k > last_kept + 1) {
            if (auto x = intersect(v[last_kept].p, v[last_kept + 1].p, v[k - 1].p, v[k].p)) {
                std::size_t nearest = last_kept + 1;
                for (std::size_t j = last_kept + 2; j < k; ++j) {
                    if (dist(v[j].p, *x) < dist(v[nearest].p, *x)) nearest = j;
                }
                out.push_back({*x, v[nearest].s});
            }
        }
        out.push_back(v[k]);
        last_kept = k;
    }
    return out;
}

/// Cuts out the loops the inner side of a tight bend makes: where two segments close together along
/// the source cross, the vertices between them go and the crossing point stays.
std::vector<Vertex> cut_loops(std::vector<Vertex> v, double d) {
    const double window = 2.0 * std::numbers::pi * std::abs(d) + 1e-6;
    std::vector<Vertex> out;
    out.reserve(v.size());
    std::size_t i = 0;
    while (i + 1 < v.size()) {
        out.push_back(v[i]);
        bool cut = false;
        // Farthest crossing first, so nested loops go in one cut.
        std::size_t jmax = i + 2;
        while (jmax + 1 < v.size() && v[jmax + 1].s - v[i + 1].s <= window) ++jmax;
        for (std::size_t j = jmax; j >= i + 2 && j + 1 < v.size(); --j) {
            if (auto x = intersect(v[i].p, v[i + 1].p, v[j].p, v[j + 1].p)) {
                out.push_back({*x, v[i].s});
                i = j + 1;
                cut = true;
                break;
            }
        }
        if (!cut) ++i;
    }
    if (i < v.size()) out.push_back(v[i]);
    return out;
}

} // namespace

Polyline remove_reversals(Polyline out, double max_length) {
    for (bool changed = true; changed && out.size() > 2;) {
        changed = false;
        for (std::size_t k = 1; k + 1 < out.size(); ++k) {
            const Point2 a = sub(out[k], out[k - 1]), b = sub(out[k + 1], out[k]);
            const double la = norm(a), lb = norm(b);
            if (std::min(la, lb) < max_length && dot(a, b) < -0.5 * la * lb) {
                // A short hook at an end (the cut end of an offset line folded over a bend) goes with
                // its end point, so the line ends where it turned; elsewhere the turning point goes.
                std::size_t drop = k;
                if (k + 2 == out.size() && lb < la) drop = k + 1;
                else if (k == 1 && la < lb) drop = 0;
                out.erase(out.begin() + static_cast<std::ptrdiff_t>(drop));
                changed = true;
                break;
            }
        }
    }
    return out;
}

Polyline remove_duplicates(const Polyline& line, double tolerance) {
    Polyline out;
    out.reserve(line.size());
    for (const auto& p : line) {
        if (out.empty() || dist(out.back(), p) >= tolerance) out.push_back(p);
    }
    // A ring whose closing node fell within tolerance of its predecessor keeps its exact closure.
    if (line.size() >= 4 && dist(line.front(), line.back()) < tolerance && out.size() >= 2) {
        out.back() = out.front();
    }
    return out;
}

double length(const Polyline& line) {
    double l = 0.0;
    for (std::size_t i = 1; i < line.size(); ++i) l += dist(line[i - 1], line[i]);
    return l;
}

bool is_closed(const Polyline& line) { return line.size() >= 4 && dist(line.front(), line.back()) < 1e-3; }

std::vector<std::pair<Point2, double>> offset_polyline_with_arclength(const Polyline& line, double d,
                                                                     const OffsetOptions& options) {
    std::vector<std::pair<Point2, double>> result;
    if (line.size() < 2 || d == 0.0) {
        double acc = 0.0;
        for (std::size_t i = 0; i < line.size(); ++i) {
            if (i) acc += dist(line[i - 1], line[i]);
            result.push_back({line[i], acc});
        }
        return result;
    }
    const bool closed = is_closed(line);
    const std::size_t n = line.size();
    std::vector<Vertex> v;
    v.reserve(n + n / 4 + 2);
    std::vector<double> s(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + dist(line[i - 1], line[i]);

    if (closed) {
        emit_join(v, line[0], right_normal(line[n - 2], line[n - 1]), right_normal(line[0], line[1]), d, 0.0,
                  options.miter_limit);
    } else {
        v.push_back({add(line[0], mul(right_normal(line[0], line[1]), d)), 0.0});
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
        emit_join(v, line[i], right_normal(line[i - 1], line[i]), right_normal(line[i], line[i + 1]), d, s[i],
                  options.miter_limit);
    }
    if (closed) {
        // Close on the very point the ring started from (the join, or the first bevel point).
        const Point2 start = v.front().p;
        v.push_back({start, s[n - 1]});
    } else {
        v.push_back({add(line[n - 1], mul(right_normal(line[n - 2], line[n - 1]), d)), s[n - 1]});
    }
    if (options.remove_loops) {
        v = drop_too_close(v, line, s, d);
        if (v.size() >= 4) v = cut_loops(std::move(v), d);
    }

    result.reserve(v.size());
    for (const auto& x : v) result.push_back({x.p, x.s});
    return result;
}

Polyline offset_polyline(const Polyline& line, double d, const OffsetOptions& options) {
    if (line.size() < 2 || d == 0.0) return line;
    const auto v = offset_polyline_with_arclength(line, d, options);
    Polyline out;
    out.reserve(v.size());
    for (const auto& [p, s] : v) {
        if (out.empty() || dist(out.back(), p) >= 1e-6) out.push_back(p);
    }
    if (out.size() < 2) { // everything collapsed: keep a degenerate but two-point line
        out = {v.front().first, v.back().first};
    }
    // A fold left at a cut end is at most about the offset long.
    return remove_reversals(out, std::max(0.5, std::abs(d)));
}

Polyline clip_ring_to_rect(const Polyline& ring, Point2 mn, Point2 mx) {
    Polyline pts = ring;
    if (pts.size() >= 2 && pts.front().x == pts.back().x && pts.front().y == pts.back().y) pts.pop_back();
    // Each side in turn: keep what lies inside it, adding the crossings.
    for (int side = 0; side < 4 && !pts.empty(); ++side) {
        auto inside = [&](Point2 p) {
            switch (side) {
            case 0: return p.x >= mn.x;
            case 1: return p.x <= mx.x;
            case 2: return p.y >= mn.y;
            default: return p.y <= mx.y;
            }
        };
        auto cross = [&](Point2 a, Point2 b) {
            const double t = side == 0 ? (mn.x - a.x) / (b.x - a.x) : side == 1 ? (mx.x - a.x) / (b.x - a.x) : side == 2 ? (mn.y - a.y) / (b.y - a.y) : (mx.y - a.y) / (b.y - a.y);
            Point2 c{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
            // Exactly on the side, whatever the rounding.
            if (side == 0) c.x = mn.x;
            else if (side == 1) c.x = mx.x;
            else if (side == 2) c.y = mn.y;
            else c.y = mx.y;
            return c;
        };
        Polyline out;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const Point2 cur = pts[i], prev = pts[(i + pts.size() - 1) % pts.size()];
            const bool ci = inside(cur), pi = inside(prev);
            if (ci) {
                if (!pi) out.push_back(cross(prev, cur));
                out.push_back(cur);
            } else if (pi) {
                out.push_back(cross(prev, cur));
            }
        }
        pts = std::move(out);
    }
    if (pts.size() < 3) return {};
    pts.push_back(pts.front());
    return pts;
}

Polyline simplify(const Polyline& line, double tolerance) {
    if (line.size() <= 2 || !(tolerance > 0)) return line;
    std::vector<char> keep(line.size(), 0);
    keep.front() = keep.back() = 1;
    // A closed ring: split at the vertex farthest from its start, so both halves have distinct ends.
    std::vector<std::pair<std::size_t, std::size_t>> stack;
    const bool closed = line.front().x == line.back().x && line.front().y == line.back().y;
    if (closed) {
        std::size_t far = 0;
        double best = -1;
        for (std::size_t i = 1; i + 1 < line.size(); ++i)
            if (const double d = std::hypot(line[i].x - line[0].x, line[i].y - line[0].y); d > best) best = d, far = i;
        keep[far] = 1;
        stack = {{0, far}, {far, line.size() - 1}};
    } else {
        stack = {{0, line.size() - 1}};
    }
    while (!stack.empty()) {
        const auto [a, b] = stack.back();
        stack.pop_back();
        double best = -1;
        std::size_t at = a;
        for (std::size_t i = a + 1; i < b; ++i)
            if (const double d = distance_to_segment(line[i], line[a], line[b]); d > best) best = d, at = i;
        if (best > tolerance) {
            keep[at] = 1;
            stack.push_back({a, at});
            stack.push_back({at, b});
        }
    }
    Polyline out;
    for (std::size_t i = 0; i < line.size(); ++i)
        if (keep[i]) out.push_back(line[i]);
    return out;
}

double twice_signed_area(const Polyline& ring) {
    double a = 0;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) a += ring[i].x * ring[i + 1].y - ring[i + 1].x * ring[i].y;
    if (ring.size() >= 2 && !(ring.front().x == ring.back().x && ring.front().y == ring.back().y))
        a += ring.back().x * ring.front().y - ring.front().x * ring.back().y;
    return a;
}

std::vector<Polyline> clip_to_rect(const Polyline& line, Point2 mn, Point2 mx) {
    std::vector<Polyline> parts;
    Polyline cur;
    auto flush = [&] {
        if (cur.size() >= 2) parts.push_back(std::move(cur));
        cur.clear();
    };
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const Point2 a = line[i];
        const Point2 b = line[i + 1];
        double t0 = 0.0, t1 = 1.0;
        const double dx = b.x - a.x, dy = b.y - a.y;
        const double p[4] = {-dx, dx, -dy, dy};
        const double q[4] = {a.x - mn.x, mx.x - a.x, a.y - mn.y, mx.y - a.y};
        bool inside = true;
        for (int k = 0; k < 4 && inside; ++k) {
            if (p[k] == 0.0) {
                if (q[k] < 0.0) inside = false;
            } else {
                const double t = q[k] / p[k];
                if (p[k] < 0.0) t0 = std::max(t0, t);
                else t1 = std::min(t1, t);
                if (t0 > t1) inside = false;
            }
        }
        if (!inside) {
            flush();
            continue;
        }
        const Point2 c0{a.x + t0 * dx, a.y + t0 * dy};
        const Point2 c1{a.x + t1 * dx, a.y + t1 * dy};
        if (cur.empty()) cur.push_back(c0);
        else if (t0 > 0.0) { // re-entered: a new part
            flush();
            cur.push_back(c0);
        }
        cur.push_back(c1);
        if (t1 < 1.0) flush();
    }
    flush();
    return parts;
}

std::optional<Point2> segment_intersection(Point2 a, Point2 b, Point2 c, Point2 d) { return intersect(a, b, c, d); }

double distance_to_segment(Point2 p, Point2 a, Point2 b) {
    const Point2 ab = sub(b, a);
    const double l2 = dot(ab, ab);
    double t = l2 > 0.0 ? dot(sub(p, a), ab) / l2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return dist(p, add(a, mul(ab, t)));
}

double distance_to_polyline(const Polyline& line, Point2 p) {
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) best = std::min(best, distance_to_segment(p, line[i], line[i + 1]));
    return best;
}

// The unit direction of the line at arclength s; at a vertex (within a centimetre) the bisector of
// the segments meeting there, so that a line at a bend stands square to both (a node is a vertex:
// taking either segment made the choice, and the line's angle, depend on rounding).
Point2 tangent_at(const Polyline& l, double s) {
    double acc = 0.0;
    std::optional<Point2> before;
    for (std::size_t i = 0; i + 1 < l.size(); ++i) {
        const double dx = l[i + 1].x - l[i].x, dy = l[i + 1].y - l[i].y, d = std::hypot(dx, dy);
        if (d <= 0.0) continue;
        const Point2 u{dx / d, dy / d};
        if (before && std::abs(s - acc) <= 0.01) {
            const double bx = before->x + u.x, by = before->y + u.y, b = std::hypot(bx, by);
            return b > 1e-9 ? Point2{bx / b, by / b} : u;
        }
        if (acc + d - 0.01 >= s || i + 2 == l.size()) return u;
        acc += d;
        before = u;
    }
    return {1.0, 0.0};
}

Point2 point_at(const Polyline& line, double s) {
    if (line.empty()) return {};
    if (s <= 0.0) return line.front();
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const double l = dist(line[i], line[i + 1]);
        if (s <= l && l > 0.0) return add(line[i], mul(sub(line[i + 1], line[i]), s / l));
        s -= l;
    }
    return line.back();
}

Polyline cut(const Polyline& line, double s0, double s1) {
    Polyline out;
    if (line.size() < 2 || s1 - s0 < 1e-6) return out;
    out.push_back(point_at(line, s0));
    double acc = 0.0;
    for (std::size_t i = 1; i < line.size(); ++i) {
        acc += dist(line[i - 1], line[i]);
        if (acc > s0 + 1e-9 && acc < s1 - 1e-9) out.push_back(line[i]);
        if (acc >= s1) break;
    }
    out.push_back(point_at(line, s1));
    return remove_duplicates(out, 1e-6);
}

double arclength_of(const Polyline& line, Point2 p) {
    double best = 1e300, best_s = 0.0, acc = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const Point2 ab = sub(line[i + 1], line[i]);
        const double l2 = dot(ab, ab);
        const double t = l2 > 0.0 ? std::clamp(dot(sub(p, line[i]), ab) / l2, 0.0, 1.0) : 0.0;
        const double dd = dist(p, add(line[i], mul(ab, t)));
        if (dd < best) best = dd, best_s = acc + t * std::sqrt(l2);
        acc += std::sqrt(l2);
    }
    return best_s;
}

std::optional<std::pair<double, Point2>> first_intersection(const Polyline& a, const Polyline& b) {
    double acc = 0.0;
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
        std::optional<Point2> best;
        double best_t = 2.0;
        for (std::size_t j = 0; j + 1 < b.size(); ++j) {
            if (auto x = intersect(a[i], a[i + 1], b[j], b[j + 1])) {
                const double l = dist(a[i], a[i + 1]);
                const double t = l > 0 ? dist(a[i], *x) / l : 0.0;
                if (t < best_t) best_t = t, best = x;
            }
        }
        if (best) return std::make_pair(acc + dist(a[i], *best), *best);
        acc += dist(a[i], a[i + 1]);
    }
    return std::nullopt;
}

Polyline convex_hull(std::vector<Point2> p) {
    std::sort(p.begin(), p.end(), [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    p.erase(std::unique(p.begin(), p.end(), [](Point2 a, Point2 b) { return dist(a, b) < 1e-9; }), p.end());
    if (p.size() < 3) {
        Polyline out = p;
        if (!out.empty()) out.push_back(out.front());
        return out;
    }
    Polyline h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(sub(h[k - 1], h[k - 2]), sub(p[i], h[k - 2])) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(sub(h[k - 1], h[k - 2]), sub(p[i - 1], h[k - 2])) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k); // last == first
    return h;
}

double ring_area(const Polyline& r) {
    double a = 0.0;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) a += cross(r[i], r[i + 1]);
    return a / 2.0;
}

} // namespace lanemap
