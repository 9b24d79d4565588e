#include "lanemap/localizer/detector.hpp"

#include "lanemap/localizer/angles.hpp"
#include "lanemap/localizer/ground.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace lanemap::loc {
namespace {


// Level 0 finds lines about 1..4 px wide; each level doubles that.
int levels_for(double max_width_px) {
    int levels = 1;
    while (levels < 4 && 4.0 * (1 << (levels - 1)) < max_width_px) ++levels;
    return levels;
}

/// The upper median (element size / 2 in order); 0 for none. Reorders v.
double median_of(std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

/// A point set's principal axis: centroid, unit direction and extent along it.
struct Axis {
    double mx = 0, my = 0, ux = 1, uy = 0, length = 0;
};

Axis principal_axis(const std::vector<std::array<double, 2>>& pts) {
    Axis a;
    if (pts.empty()) return a;
    for (const auto& q : pts) a.mx += q[0], a.my += q[1];
    a.mx /= static_cast<double>(pts.size()), a.my /= static_cast<double>(pts.size());
    double cxx = 0, cxy = 0, cyy = 0;
    for (const auto& q : pts) cxx += (q[0] - a.mx) * (q[0] - a.mx), cxy += (q[0] - a.mx) * (q[1] - a.my), cyy += (q[1] - a.my) * (q[1] - a.my);
    const double th = 0.5 * std::atan2(2 * cxy, cxx - cyy);
    a.ux = std::cos(th), a.uy = std::sin(th);
    double lo = 1e30, hi = -1e30;
    for (const auto& q : pts) {
        const double t = (q[0] - a.mx) * a.ux + (q[1] - a.my) * a.uy;
        lo = std::min(lo, t), hi = std::max(hi, t);
    }
    a.length = hi - lo;
    return a;
}

struct ChainLine {
    int id;
    double mx, my, ax, ay, length;
    double median_strength;
    double median_vp_sine; ///< median |sin| between the points' directions and their rays to the VP
    int level;             ///< the points' median pyramid level
};

std::vector<ChainLine> chain_lines(const std::vector<RidgePoint>& points, const std::array<double, 2>* vp = nullptr) {
    std::map<int, std::vector<const RidgePoint*>> by_chain;
    for (const auto& p : points)
        if (p.chain >= 0) by_chain[p.chain].push_back(&p);
    std::vector<ChainLine> lines;
    std::vector<std::array<double, 2>> xy;
    for (const auto& [id, pts] : by_chain) {
        xy.clear();
        for (const auto* p : pts) xy.push_back({p->x, p->y});
        const Axis axis = principal_axis(xy);
        std::vector<float> st;
        std::vector<int> levels;
        for (const auto* p : pts) st.push_back(p->strength), levels.push_back(p->level);
        std::nth_element(st.begin(), st.begin() + static_cast<long>(st.size() / 2), st.end());
        std::nth_element(levels.begin(), levels.begin() + static_cast<long>(levels.size() / 2), levels.end());
        double vp_sine = 0;
        if (vp) {
            std::vector<double> sines;
            for (const auto* p : pts) {
                const double tx = (*vp)[0] - p->x, ty = (*vp)[1] - p->y, tn = std::hypot(tx, ty);
                sines.push_back(tn > 0 ? std::fabs(std::cos(p->angle) * ty - std::sin(p->angle) * tx) / tn : 0.0);
            }
            vp_sine = median_of(sines);
        }
        lines.push_back({id, axis.mx, axis.my, axis.ux, axis.uy, axis.length, st[st.size() / 2], vp_sine, levels[levels.size() / 2]});
    }
    return lines;
}

// Image plane: what is paint on the ground lies below the horizon, looks longer the nearer it is, and
// (for lane lines) points at the vanishing point. Chains failing that are scenery, vehicles, texture.
void filter_by_perspective(std::vector<RidgePoint>& pts, const std::array<double, 2>& vp, const DetectorOptions& o) {
    const auto lines = chain_lines(pts, &vp);
    std::vector<char> keep(lines.empty() ? 0 : static_cast<std::size_t>(lines.back().id) + 1, 0);
    const double max_off = std::sin(o.max_vp_angle_deg * kPi / 180.0);
    const double max_axis_off = std::sin(o.max_vp_axis_angle_deg * kPi / 180.0);
    for (const auto& l : lines) {
        const double below = l.my - vp[1];
        if (below < o.horizon_margin_px) continue;
        if (l.length < o.perspective_length * below) continue;
        if (l.median_strength < o.min_chain_strength) continue;
        // The points' own directions, not the chain's axis: a short dash's axis is poorly defined. A
        // chain long against its points' scale (above the finest level) has a good axis, though, where
        // the points of a wide dash seen at a coarse level turn towards its ends (TuSimple 0002's near
        // right dash: its points 16 degrees off the vanishing point, its axis 5): then the axis, held
        // to a tighter angle, may vouch for it.
        const double tx = vp[0] - l.mx, ty = vp[1] - l.my, tn = std::hypot(tx, ty);
        const double axis_sine = tn > 0 ? std::fabs(l.ax * ty - l.ay * tx) / tn : 1.0;
        const bool long_axis = l.level >= 1 && l.length >= o.axis_length_scales * static_cast<double>(1 << l.level);
        if (l.median_vp_sine > max_off && !(long_axis && axis_sine <= max_axis_off)) continue;
        keep[static_cast<std::size_t>(l.id)] = 1;
    }
    // On flat ground a point's lateral offset is camera height * (u - u_vp) / (v - v_vp): a corridor
    // of corridor_heights camera heights each side holds the road; walls and rails lie outside it.
    std::erase_if(pts, [&](const RidgePoint& p) {
        if (p.chain < 0 || !keep[static_cast<std::size_t>(p.chain)]) return true;
        const double below = p.y - vp[1];
        if (below <= 0 || std::fabs(p.x - vp[0]) > o.corridor_heights * below) return true;
        // Level k sees lines 2^k..2^(k+2) px wide; paint at this row is width_per_row * below wide.
        const double lo = static_cast<double>(1 << p.level), hi = 4.0 * lo;
        return hi < o.width_per_row[0] * below || lo > o.width_per_row[1] * below;
    });
}

// Bird's-eye: chains at least 3 m long lying along a ray from the camera's foot point (fx, fy) and
// starting beyond `near`: the ground image of something upright (see
// DetectorOptions::upright_tolerance_m). The chain's axis from its points' positions: their own
// directions are biased on the widening streak an upright thing makes.
void drop_upright(std::vector<Detection>& dets, double fx, double fy, double near, double tolerance) {
    struct Acc {
        std::vector<std::array<double, 2>> p;
        double near = 1e30;
    };
    std::map<int, Acc> acc;
    for (const auto& d : dets) {
        if (d.chain < 0) continue;
        auto& a = acc[d.chain];
        const double x = d.x - fx, y = d.y - fy;
        a.p.push_back({x, y});
        a.near = std::min(a.near, std::hypot(x, y));
    }
    std::set<int> upright;
    for (const auto& [id, a] : acc) {
        if (a.p.size() < 3 || a.near <= near) continue;
        const Axis axis = principal_axis(a.p);
        // Distance from the foot point (the origin here) to the chain's axis through its centroid.
        const double off = std::fabs(axis.mx * axis.uy - axis.my * axis.ux);
        if (axis.length >= 3.0 && off < tolerance + 0.01 * std::hypot(axis.mx, axis.my)) upright.insert(id);
    }
    if (!upright.empty()) std::erase_if(dets, [&](const Detection& d) { return d.chain >= 0 && upright.count(d.chain); });
}

// Paint lies on the road surface: keep chains whose flanks are alike (symmetry), or which stand well
// above even the brighter one (paint beside a shadow), and smooth along the chain (roughness); see
// DetectorOptions::min_flank_symmetry, min_paint_contrast and max_flank_roughness.
void filter_by_surroundings(std::vector<RidgePoint>& pts, double min_symmetry, double max_roughness, double min_contrast) {
    if (min_symmetry <= 0 && max_roughness >= 1e9) return;
    std::map<int, std::vector<const RidgePoint*>> by_chain;
    for (const auto& p : pts)
        if (p.chain >= 0) by_chain[p.chain].push_back(&p);
    std::set<int> drop;
    std::vector<std::array<double, 2>> xy;
    std::vector<double> sym, contrast, rough, weber;
    for (auto& [id, v] : by_chain) {
        xy.clear();
        for (const auto* p : v) xy.push_back({p->x, p->y});
        const Axis axis = principal_axis(xy);
        std::sort(v.begin(), v.end(), [&](const RidgePoint* a, const RidgePoint* b) {
            return a->x * axis.ux + a->y * axis.uy < b->x * axis.ux + b->y * axis.uy;
        });
        sym.clear(), contrast.clear(), rough.clear(), weber.clear();
        double prev_lo = 0, prev_hi = 0;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const RidgePoint& p = *v[i];
            const double lo = std::min(p.flank_minus, p.flank_plus), hi = std::max(p.flank_minus, p.flank_plus);
            contrast.push_back(p.centre - hi);
            weber.push_back((p.centre - hi) / std::max(1.0, static_cast<double>(p.centre)));
            sym.push_back((p.centre - hi) / std::max(1.0, p.centre - lo));
            if (i > 0) rough.push_back(0.5 * (std::fabs(lo - prev_lo) + std::fabs(hi - prev_hi)));
            prev_lo = lo, prev_hi = hi;
        }
        const double s = median_of(sym), c = median_of(contrast), r = median_of(rough);
        if ((s < min_symmetry && median_of(weber) < min_contrast) || r > max_roughness * std::max(1.0, c)) drop.insert(id);
    }
    if (!drop.empty()) std::erase_if(pts, [&](const RidgePoint& p) { return p.chain >= 0 && drop.count(p.chain); });
}

} // namespace

std::optional<std::array<double, 2>> estimate_vanishing_point(const std::vector<RidgePoint>& points, int width, int height) {
    // Hough-style vote: each linked point's direction is a line through it; the vanishing point is where
    // most strength passes within a few degrees. Near-horizontal points (stop lines, shadows, car
    // bumpers) are left out: they pass through every point of their own row.
    struct Voter {
        float x, y, c, s, w;
    };
    std::vector<Voter> voters;
    for (const auto& p : points) {
        if (p.chain < 0) continue;
        const float c = std::cos(p.angle), s = std::sin(p.angle);
        if (std::fabs(s) < 0.25f) continue;
        voters.push_back({p.x, p.y, c, s, p.strength});
    }
    if (voters.size() < 20) return std::nullopt;
    const double tol = std::sin(3.0 * kPi / 180.0);
    // slack: half a grid cell, so a coarse grid cannot step over the crossing of two lines.
    auto score = [&](double u, double v, double slack) {
        double total = 0;
        for (const auto& q : voters) {
            const double tx = u - q.x, ty = v - q.y;
            if (ty > -4) continue; // the vanishing point lies above the paint
            const double tn = std::hypot(tx, ty);
            if (std::fabs(q.c * ty - q.s * tx) <= tol * tn + slack) total += q.w;
        }
        return total;
    };
    // Coarse grid over the upper image, then two refinements around the best cell.
    double best_u = 0, best_v = 0, best = -1;
    double step = 32.0;
    for (double v = 0; v <= 0.75 * height; v += step)
        for (double u = 0; u <= width; u += step)
            if (const double sc = score(u, v, 0.71 * step); sc > best) best = sc, best_u = u, best_v = v;
    for (int round = 0; round < 2; ++round) {
        const double cu = best_u, cv = best_v, prev = step;
        step /= 4;
        best = -1;
        for (double v = cv - prev; v <= cv + prev; v += step)
            for (double u = cu - prev; u <= cu + prev; u += step)
                if (const double sc = score(u, v, 0.71 * step); sc > best) best = sc, best_u = u, best_v = v;
    }
    if (best <= 0) return std::nullopt;
    return std::array<double, 2>{best_u, best_v};
}

Detector::Detector(DetectorOptions options, std::optional<CameraModel> camera)
    : options_(options), camera_(std::move(camera)), engine_(make_engine(options.device)) {}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

std::string Detector::device_name() const { return engine_->name(); }

std::vector<Detection> Detector::detect(const std::uint8_t* bgr, int width, int height, int stride, double roll, double pitch) {
    if (!camera_) return detect_image_plane(bgr, width, height, stride);
    const auto& spec = options_.birdseye;
    const CameraModel cam = camera_->for_image(width, height);
    const GroundHomography ground(cam, roll, pitch);
    RidgeOptions ro = options_.ridge;
    const int lane_levels = levels_for(options_.max_width_m / spec.resolution);
    ro.levels = std::max(lane_levels, options_.max_across_width_m > 0 ? levels_for(options_.max_across_width_m / spec.resolution) : 1);
    ro.min_chain_length = static_cast<float>(options_.min_length_m / spec.resolution);
    std::vector<RidgePoint>& pts = points_;
    pts.clear();
    engine_->warp_detect_levels(bgr, width, height, stride, ground.warp(spec), spec, ro.params, ro.levels, birdseye_, pts);
    if (ro.levels > lane_levels) {
        // The wide levels are for paint across the road: in the bird's-eye image (rows ahead, columns
        // left) a line across the heading runs along the rows, pixel direction near 0 or pi.
        const double min_cos = std::cos(options_.max_across_angle_deg * kPi / 180.0);
        std::erase_if(pts, [&](const RidgePoint& p) { return p.level >= lane_levels && std::fabs(std::cos(p.angle)) < min_cos; });
    }
    finish_ridges(pts, ro);
    filter_by_surroundings(pts, options_.min_flank_symmetry, options_.max_flank_roughness, options_.min_paint_contrast);
    std::vector<Detection> out;
    out.reserve(pts.size());
    for (const auto& p : pts) {
        Detection d;
        const auto g = spec.to_ground(p.x, p.y);
        d.x = static_cast<float>(g[0]), d.y = static_cast<float>(g[1]);
        // Pixel direction (cos a, sin a): a column step is -y, a row step is -x.
        d.angle = static_cast<float>(wrap_half_turn(std::atan2(-std::cos(p.angle), -std::sin(p.angle))));
        d.strength = p.strength;
        d.chain = p.chain;
        d.level = p.level;
        if (const auto uv = ground.ground_to_image(g[0], g[1])) d.u = static_cast<float>((*uv)[0]), d.v = static_cast<float>((*uv)[1]);
        out.push_back(d);
    }
    if (options_.upright_tolerance_m > 0) drop_upright(out, cam.x_offset, cam.y_offset, spec.x_min + 1.0, options_.upright_tolerance_m);
    return out;
}

std::vector<Detection> Detector::detect_image_plane(const std::uint8_t* bgr, int width, int height, int stride) {
    const GreyImage grey = to_grey(bgr, width, height, stride);
    RidgeOptions ro = options_.ridge;
    // Near the camera a marking is tens of pixels wide, at the horizon one: search every level.
    ro.levels = options_.image_plane_levels;
    std::vector<std::uint8_t> valid;
    int horizon = options_.horizon_row;
    if (horizon >= 0) {
        valid.assign(static_cast<std::size_t>(width) * height, 1);
        std::fill(valid.begin(), valid.begin() + static_cast<long>(std::min(horizon, height)) * width, 0);
    }
    std::vector<RidgePoint> pts;
    engine_->detect_levels(grey.view(), valid.empty() ? nullptr : valid.data(), ro.params, ro.levels, pts);
    finish_ridges(pts, ro);
    std::optional<std::array<double, 2>> vp;
    if (horizon < 0) {
        vp = estimate_vanishing_point(pts, width, height);
        if (vp) horizon = static_cast<int>(std::lround((*vp)[1]));
    }
    if (vp) filter_by_perspective(pts, *vp, options_);
    last_horizon_ = horizon;
    std::vector<Detection> out;
    out.reserve(pts.size());
    for (const auto& p : pts) {
        Detection d;
        d.u = p.x, d.v = p.y, d.angle = p.angle, d.strength = p.strength, d.chain = p.chain, d.level = p.level;
        out.push_back(d);
    }
    return out;
}

} // namespace lanemap::loc
