#include "network_parts.hpp"

#include "polygon_union.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lanemap::gen::net {

double metres_between(LonLat a, LonLat b) {
    const double k = 6378137.0 * std::numbers::pi / 180.0;
    return std::hypot((a.lon - b.lon) * k * std::cos(a.lat * std::numbers::pi / 180.0), (a.lat - b.lat) * k);
}

/// The edge's first `reach` metres seen from the given end, without the node itself.
std::vector<LonLat> neighbour_line(const Edge& e, bool at_start, double reach) {
    std::vector<LonLat> out;
    const auto n = e.coords.size();
    LonLat prev = at_start ? e.coords.front() : e.coords.back();
    double acc = 0.0;
    for (std::size_t k = 1; k < n && acc < reach; ++k) {
        const LonLat p = at_start ? e.coords[k] : e.coords[n - 1 - k];
        const double d = metres_between(p, prev);
        if (d <= 1e-3) continue;
        acc += d;
        out.push_back(p);
        prev = p;
    }
    return out;
}

/// The edge from the given end outward, in the frame, until `reach` metres of it are taken.
Polyline outward_line(const Edge& e, bool at_start, const LocalProjection& proj, double reach) {
    Polyline out;
    double acc = 0.0;
    const std::size_t n = e.coords.size();
    for (std::size_t k = 0; k < n && acc < reach; ++k) {
        const Point2 p = proj.forward(at_start ? e.coords[k] : e.coords[n - 1 - k]);
        if (!out.empty()) acc += std::hypot(p.x - out.back().x, p.y - out.back().y);
        out.push_back(p);
    }
    return remove_duplicates(out);
}

/// The carriageway between the offsets `left` and `right` of the line, as a closed ring.
Polyline carriageway(const Polyline& line, double left, double right) {
    Polyline ring = offset_polyline(line, left);
    const Polyline r = offset_polyline(line, right);
    ring.insert(ring.end(), r.rbegin(), r.rend());
    ring.push_back(ring.front());
    return ring;
}

/// Degrees between two road ends leaving the same node, from their first 5 m.
double arm_angle(const Edge& a, bool a_start, const Edge& b, bool b_start) {
    const LonLat node = a_start ? a.coords.front() : a.coords.back();
    const LocalProjection proj(node);
    auto dir = [&](const Edge& e, bool at_start) { return outward_line(e, at_start, proj, 5.0).back(); };
    const Point2 u = dir(a, a_start), v = dir(b, b_start);
    const double nu = std::hypot(u.x, u.y), nv = std::hypot(v.x, v.y);
    if (nu < 1e-6 || nv < 1e-6) return 180.0;
    return std::acos(std::clamp((u.x * v.x + u.y * v.y) / (nu * nv), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

/// How far right the lines move at `s` metres along a way of length `total` (placement:start/end):
/// centre_offset - the OSM line's position interpolated between start and end.
double placement_shift(const LaneLayout& l, double s, double total) {
    if (l.centre_offset_start == l.centre_offset && l.centre_offset_end == l.centre_offset) return 0.0;
    const double f = total > 0.0 ? std::clamp(s / total, 0.0, 1.0) : 0.0;
    return l.centre_offset - (l.centre_offset_start + f * (l.centre_offset_end - l.centre_offset_start));
}

/// Marking offsets seen in the traversal direction (leaving the node when `leaving`).
std::vector<double> traversal_offsets(const LaneLayout& l, bool own_direction, double shift) {
    std::vector<double> out;
    for (const auto& m : l.markings) out.push_back(own_direction ? m.offset + shift : -(m.offset + shift));
    std::sort(out.begin(), out.end());
    return out;
}

bool same_offsets(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::abs(a[i] - b[i]) > 0.01) return false;
    }
    return true;
}

double taper_shift(const std::vector<double>& before, const std::vector<double>& after) {
    double shift = 0.0;
    for (double x : after) {
        double best = 1e9;
        for (double y : before) best = std::min(best, std::abs(x - y));
        shift = std::max(shift, best);
    }
    return shift;
}

double degrees_between(Point2 a, Point2 b) {
    return std::acos(std::clamp(a.x * b.x + a.y * b.y, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

/// Offset point at arclength s along the line.
Point2 offset_point(const Polyline& line, double s, double off) {
    const Point2 p = point_at(line, s);
    // Direction of the segment holding s.
    double acc = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const double l = std::hypot(line[i + 1].x - line[i].x, line[i + 1].y - line[i].y);
        if ((acc + l >= s || i + 2 == line.size()) && l > 0.0) {
            const double tx = (line[i + 1].x - line[i].x) / l, ty = (line[i + 1].y - line[i].y) / l;
            return {p.x + ty * off, p.y - tx * off};
        }
        acc += l;
    }
    return p;
}

bool inside_ring(const Polyline& r, Point2 p) {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
        if ((r[i].y > p.y) != (r[j].y > p.y) && p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x) {
            in = !in;
        }
    }
    return in;
}

/// The crossing of the line with the ring farthest along the line.
std::optional<Point2> last_intersection(const Polyline& line, const Polyline& ring) {
    // The ring's box first: most of a road lies far outside it.
    double x0 = ring[0].x, x1 = x0, y0 = ring[0].y, y1 = y0;
    for (const auto& p : ring) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    std::optional<Point2> best;
    double best_s = -1.0, acc = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const Point2 a = line[i], b = line[i + 1];
        const double l = std::hypot(b.x - a.x, b.y - a.y);
        if (std::max(a.x, b.x) >= x0 && std::min(a.x, b.x) <= x1 && std::max(a.y, b.y) >= y0 && std::min(a.y, b.y) <= y1) {
            for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
                if (auto x = segment_intersection(a, b, ring[k], ring[k + 1])) {
                    const double s = acc + std::hypot(x->x - a.x, x->y - a.y);
                    if (s > best_s) best_s = s, best = x;
                }
            }
        }
        acc += l;
    }
    return best;
}

/// A closed ring without repeated points and without spikes (a vertex whose neighbours coincide).
Polyline remove_spikes(Polyline r) {
    if (r.size() >= 2 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
    bool changed = true;
    while (changed && r.size() >= 3) {
        changed = false;
        for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
            const Point2 a = r[(i + r.size() - 1) % r.size()], b = r[i], c = r[(i + 1) % r.size()];
            if ((a.x == b.x && a.y == b.y) || (a.x == c.x && a.y == c.y)) {
                r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
                changed = true;
            }
        }
    }
    if (!r.empty()) r.push_back(r.front());
    return r;
}

/// The ring without points closer than 1 cm, made valid if that is needed.
Polyline clean_ring(Polyline ring) {
    ring = remove_duplicates(ring, 0.01);
    if (ring.size() >= 2) ring.back() = ring.front();
    if (ring.size() >= 4 && is_valid_polygon(ring)) return ring;
    Polyline fixed = remove_duplicates(union_outline({ring}), 0.01);
    if (fixed.size() >= 2) fixed.back() = fixed.front();
    return fixed.size() >= 4 ? fixed : ring;
}


/// The offset line of `piece` computed on before + piece + after and cut where the piece begins and
/// ends. At a bevelled join the owner keeps both bevel points, the other piece only its own.
Polyline offset_through(const Polyline& piece, const Polyline& before, const Polyline& after, double d,
                        const OffsetOptions& oo, bool own_start, bool own_end) {
    // The node's arclength must come out exactly as offset_polyline counts it: no merging of points
    // here, so the windows leave out anything within a millimetre of the piece's ends.
    auto far = [](Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y) > 1e-3; };
    Polyline ext;
    for (const auto& p : before) {
        if (far(p, piece.front()) && (ext.empty() || far(p, ext.back()))) ext.push_back(p);
    }
    const std::size_t first = ext.size();
    ext.insert(ext.end(), piece.begin(), piece.end());
    const std::size_t last = ext.size() - 1;
    for (const auto& p : after) {
        if (far(p, piece.back()) && far(p, ext.back())) ext.push_back(p);
    }
    double s0 = 0.0, s1 = 0.0, acc = 0.0;
    for (std::size_t i = 1; i < ext.size(); ++i) {
        // Summed exactly as offset_polyline sums it (sqrt, not hypot), so the comparisons below hold.
        const double dx = ext[i].x - ext[i - 1].x, dy = ext[i].y - ext[i - 1].y;
        acc += std::sqrt(dx * dx + dy * dy);
        if (i == first) s0 = acc;
        if (i == last) s1 = acc;
    }
    if (last == 0) s1 = 0.0;
    const auto v = offset_polyline_with_arclength(ext, d, oo);
    constexpr double eps = 1e-7;
    Polyline out;
    std::vector<Point2> start, end;
    for (const auto& [p, sv] : v) {
        if (std::abs(sv - s0) <= eps && !before.empty()) start.push_back(p);
    }
    if (before.empty()) {
        for (const auto& [p, sv] : v) {
            if (sv <= eps) start.push_back(p);
        }
    } else if (start.empty()) {
        // The join at the node was cut away with a fold: the piece starts at the first vertex past
        // the node, where the other piece ends.
    } else if (!own_start && start.size() > 1) {
        start.erase(start.begin(), start.end() - 1);
    }
    out.insert(out.end(), start.begin(), start.end());
    for (const auto& [p, sv] : v) {
        if (sv > s0 + eps && sv < s1 - eps) out.push_back(p);
    }
    for (const auto& [p, sv] : v) {
        if (std::abs(sv - s1) <= eps) end.push_back(p);
    }
    if (!after.empty() && end.empty()) {
        for (const auto& [p, sv] : v) {
            if (sv > s1 + eps) {
                end.push_back(p); // the first vertex past the node, where the other piece starts
                break;
            }
        }
    } else if (!after.empty() && !own_end && end.size() > 1) {
        end.resize(1);
    }
    out.insert(out.end(), end.begin(), end.end());
    return remove_reversals(remove_duplicates(out, 1e-6), std::max(0.5, std::abs(d)));
}

} // namespace lanemap::gen::net
