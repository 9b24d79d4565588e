#include "sim_scene.hpp"

#include "sim_noise.hpp"
#include "sim_segment.hpp"

#include "lanemap/map/geometry.hpp"

#include "lanemap/map/store.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanemap::loc::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Seg {
    Point2 a, b;
};

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Distance along the ray p + t n (t in (0.3, reach)) to the first border line that runs with the road
// (within 25 deg of `heading`); a negative value when there is none (a junction area, open ground).
double edge_along(const std::vector<Seg>& borders, const SegmentCells& cells, Point2 p, Point2 n, double heading, double reach) {
    double best = std::numeric_limits<double>::infinity();
    const double hx = std::cos(heading), hy = std::sin(heading);
    cells.for_each_near(p.x + n.x * reach / 2, p.y + n.y * reach / 2, reach / 2 + 0.5, [&](const std::vector<int>& ids) {
        for (int id : ids) {
            const Seg& s = borders[static_cast<std::size_t>(id)];
            const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y, len = std::hypot(dx, dy);
            if (len < 1e-6 || std::fabs(cross(hx, hy, dx / len, dy / len)) > std::sin(25 * kPi / 180)) continue;
            const double den = cross(n.x, n.y, dx, dy);
            if (std::fabs(den) < 1e-9) continue;
            const double t = cross(s.a.x - p.x, s.a.y - p.y, dx, dy) / den;
            const double w = cross(s.a.x - p.x, s.a.y - p.y, n.x, n.y) / den;
            if (t > 0.3 && t < reach && w >= 0 && w <= 1) best = std::min(best, t);
        }
    });
    return std::isfinite(best) ? best : -1.0;
}

double car_tone(double r) {
    // Car colours in grey: white, black, silver and grey, the rest (KITTI's Karlsruhe, any car park).
    if (r < 0.25) return 200 + 30 * (r / 0.25);
    if (r < 0.45) return 22 + 20 * ((r - 0.25) / 0.2);
    if (r < 0.85) return 100 + 70 * ((r - 0.45) / 0.4);
    return 55 + 50 * ((r - 0.85) / 0.15);
}

} // namespace

Point2 Sun::shadow_of_height(double h) const {
    const double z = std::max(dir[2], 0.05);
    return {-dir[0] / z * h, -dir[1] / z * h};
}

bool in_shadow(const Solid& s, const Sun& sun, Point2 p) {
    const Point2 v = sun.shadow_of_height(s.lift + s.height);
    const double c = std::cos(s.heading), sn = std::sin(s.heading);
    const double qx = p.x - s.c.x, qy = p.y - s.c.y;
    double lo = 0, hi = 1;
    const double axes[2][3] = {{c, sn, 0.5 * s.length}, {-sn, c, 0.5 * s.width}};
    for (const auto& ax : axes) {
        const double q = qx * ax[0] + qy * ax[1], ve = v.x * ax[0] + v.y * ax[1], a = ax[2];
        if (std::fabs(ve) < 1e-9) {
            if (std::fabs(q) > a) return false;
            continue;
        }
        double l0 = (q - a) / ve, l1 = (q + a) / ve;
        if (l0 > l1) std::swap(l0, l1);
        lo = std::max(lo, l0), hi = std::min(hi, l1);
        if (lo > hi) return false;
    }
    return true;
}

Scene::Scene(const Store& store, const LocalProjection& proj, const std::vector<RouteSample>& route, std::uint64_t seed, bool real, bool distractors,
             double line_error_m, double paint_share)
    : paint_(paint_from(store, proj, real, seed, line_error_m, paint_share)), seed_(seed), real_(real), distractors_(distractors) {
    const std::uint64_t k = mix64(seed + 0x51ED);
    auto u01 = [&](std::uint64_t a, std::uint64_t b = 0) { return unit(mix64(a * 1315423911ull + b), k); };
    // The sun: most drives in sunshine (hard shadows, ambient 35-50 % of the light), some overcast.
    if (real) {
        const bool sunny = u01(1) < 0.75;
        const double elev = (sunny ? 28 + 32 * u01(2) : 65) * kPi / 180, az = 2 * kPi * u01(3);
        sun_.dir = {std::cos(elev) * std::cos(az), std::cos(elev) * std::sin(az), std::sin(elev)};
        sun_.shade = sunny ? 0.35 + 0.15 * u01(4) : 0.85;
        asphalt_tone_ = 80 + 35 * u01(5);
    } else {
        const double elev = 60 * kPi / 180;
        sun_.dir = {std::cos(elev), 0, std::sin(elev)};
        sun_.shade = 0.6;
    }
    if (route.empty() || !distractors) return;
    const double length = route.back().s;

    if (!real) {
        // The first simulator's distractors: round shadows beside the route, poles 6.5 m to the left.
        std::uint64_t i = 0;
        for (double s = 20; s < length; s += 25 + 20 * u01(10, i), ++i) {
            const auto r = route_at(route, s);
            const double side = u01(11, i) < 0.5 ? 1 : -1, off = side * (2 + 3 * u01(12, i));
            crowns_.push_back({{r.p.x - std::sin(r.heading) * off, r.p.y + std::cos(r.heading) * off}, 1.5 + u01(13, i), 0});
        }
        for (double s = 0; s < length + 60; s += 30) {
            const auto r = route_at(route, std::min(s, length));
            Solid pole{Solid::Kind::pole, {r.p.x - std::sin(r.heading) * 6.5, r.p.y + std::cos(r.heading) * 6.5}, r.heading, 0.15, 0.15, 5.0, 0, 215, 0};
            solids_.push_back(pole);
        }
    } else {
        // The carriageway's edges along the route: the first border line each side that runs with it.
        std::vector<Seg> borders;
        SegmentCells border_cells(4.0, 0.0);
        store.for_each_marking([&](const Marking& m) {
            if (m.kind != MarkingKind::border || m.geometry.size() < 2) return;
            Point2 prev = proj.forward(m.geometry[0]);
            for (std::size_t i = 1; i < m.geometry.size(); ++i) {
                const Point2 cur = proj.forward(m.geometry[i]);
                border_cells.insert(prev.x, prev.y, cur.x, cur.y, static_cast<int>(borders.size()));
                borders.push_back({prev, cur});
                prev = cur;
            }
        });
        const int track_side = u01(20) < 0.5 ? 1 : -1;
        struct Station {
            RouteSample r;
            double edge[2];
        };
        std::vector<Station> st;
        for (double s = 0; s <= length; s += 1.0) {
            const auto r = route_at(route, s);
            Station x{r, {-1, -1}};
            for (int i = 0; i < 2; ++i) {
                const double side = i == 0 ? 1 : -1;
                x.edge[i] = edge_along(borders, border_cells, r.p, {-std::sin(r.heading) * side, std::cos(r.heading) * side}, r.heading, 20);
            }
            st.push_back(x);
        }
        // What lies beside the road changes every 50 m: a parking strip (more often on the right),
        // the pavement's width, trees; a tram track on one side for 200 m blocks.
        auto layout = [&](int i, double s) {
            const std::uint64_t stretch = static_cast<std::uint64_t>(s / 50), block = static_cast<std::uint64_t>(s / 200);
            Band b;
            b.side = i == 0 ? 1 : -1;
            const bool parking = u01(30 + i, stretch) < (b.side < 0 ? 0.45 : 0.25);
            b.kerb = parking ? 2.1 : 0.25;
            b.walk = 1.8 + 1.7 * u01(32 + i, stretch);
            b.track = b.side == track_side && !parking && u01(34, block) < 0.6;
            b.verge = !b.track;
            return b;
        };
        for (std::size_t j = 0; j + 1 < st.size(); ++j)
            for (int i = 0; i < 2; ++i) {
                const double e0 = st[j].edge[i], e1 = st[j + 1].edge[i];
                if (e0 < 0 || e1 < 0 || std::fabs(e0 - e1) > 0.5) continue;
                Band b = layout(i, st[j].r.s);
                const double side = b.side;
                const auto& r0 = st[j].r;
                const auto& r1 = st[j + 1].r;
                b.a = {r0.p.x - std::sin(r0.heading) * side * e0, r0.p.y + std::cos(r0.heading) * side * e0};
                b.b = {r1.p.x - std::sin(r1.heading) * side * e1, r1.p.y + std::cos(r1.heading) * side * e1};
                b.s0 = r0.s;
                // Indexed along its middle (7 m out) so the 8 m margin covers the 15 m it shades.
                const double ox = -std::sin(r0.heading) * side * 7, oy = std::cos(r0.heading) * side * 7;
                band_cells_.insert(b.a.x + ox, b.a.y + oy, b.b.x + ox, b.b.y + oy, static_cast<int>(bands_.size()));
                bands_.push_back(b);
                const std::uint64_t slot = static_cast<std::uint64_t>(j) * 2 + static_cast<std::uint64_t>(i);
                const double hx = std::cos(r0.heading), hy = std::sin(r0.heading), nx = -hy * side, ny = hx * side;
                auto at_u = [&](double u) { return Point2{b.a.x + nx * u, b.a.y + ny * u}; };
                // Parked cars in the parking strip, one slot every 6 m, most taken.
                if (b.kerb > 1 && j % 6 == 0 && u01(40, slot) < 0.7) {
                    const double len = 4.0 + 0.8 * u01(41, slot);
                    solids_.push_back({Solid::Kind::car, at_u(b.kerb - 1.05), r0.heading + 0.02 * (u01(42, slot) - 0.5), len, 1.75 + 0.15 * u01(43, slot),
                                       1.4 + 0.2 * u01(44, slot), 0.18, car_tone(u01(45, slot)), mix64(slot + seed)});
                }
                // Trees in the pavement's outer part every 10-14 m where the stretch has them, each with
                // its crown's shadow thrown by the sun; lamp posts on the kerb every 30 m.
                const std::uint64_t stretch = static_cast<std::uint64_t>(r0.s / 50);
                if (!b.track && u01(50 + i, stretch) < 0.65 && j % 12 == static_cast<std::size_t>(u01(52, slot) * 3)) {
                    const Point2 base = at_u(b.kerb + 0.6 + b.walk - 0.5);
                    solids_.push_back({Solid::Kind::trunk, base, r0.heading, 0.35, 0.35, 3.2, 0, 45 + 25 * u01(53, slot), slot});
                    const Point2 off = sun_.shadow_of_height(6.5 + 2 * u01(54, slot));
                    crowns_.push_back({{base.x + off.x, base.y + off.y}, 2.2 + 1.5 * u01(55, slot), mix64(slot * 7 + seed)});
                }
                if (j % 30 == 0 && u01(56, slot) < 0.7)
                    solids_.push_back({Solid::Kind::pole, at_u(b.kerb + 0.5), r0.heading, 0.16, 0.16, 5 + 3 * u01(57, slot), 0, 140 + 60 * u01(58, slot), slot});
            }
        // Crack sealant: dark strokes 2-12 m long, mostly along the road, some across it, some beside a
        // lane line (the joints between paving passes); repair patches of other asphalt.
        std::uint64_t n = 0;
        for (double s = 3; s < length; s += 3 + 7 * u01(60, n), ++n) {
            const auto& x = st[std::min(st.size() - 1, static_cast<std::size_t>(s))];
            const double left = x.edge[0] > 0 ? x.edge[0] - 0.3 : 4, right = x.edge[1] > 0 ? x.edge[1] - 0.3 : 4;
            double off = -right + (left + right) * u01(61, n);
            const double kind = u01(62, n);
            double dir = x.r.heading + (kind < 0.6 ? 0.08 * (u01(63, n) - 0.5) : kind < 0.85 ? kPi / 2 + 0.3 * (u01(63, n) - 0.5) : 2 * kPi * u01(63, n));
            if (kind < 0.2) off = (u01(64, n) < 0.5 ? 1 : -1) * (0.5 * x.r.lane_width + 0.2 + 0.2 * u01(65, n));
            Point2 p{x.r.p.x - std::sin(x.r.heading) * off, x.r.p.y + std::cos(x.r.heading) * off};
            const double width = 0.03 + 0.06 * u01(66, n), tone = 32 + 25 * u01(67, n);
            const int pieces = 4 + static_cast<int>(16 * u01(68, n));
            for (int q = 0; q < pieces; ++q) {
                dir += 0.35 * (u01(69, n * 64 + static_cast<std::uint64_t>(q)) - 0.5);
                const double l = 0.3 + 0.5 * u01(70, n * 64 + static_cast<std::uint64_t>(q));
                const Point2 e{p.x + std::cos(dir) * l, p.y + std::sin(dir) * l};
                stroke_cells_.insert(p.x, p.y, e.x, e.y, static_cast<int>(strokes_.size()));
                strokes_.push_back({p, e, width, tone});
                p = e;
            }
            if (u01(71, n) < 0.25) {
                const double along = 1.5 + 4.5 * u01(72, n), half = 0.4 + 1.1 * u01(73, n);
                const double po = -right + (left + right) * u01(74, n);
                const Point2 c{x.r.p.x - std::sin(x.r.heading) * po, x.r.p.y + std::cos(x.r.heading) * po};
                const Point2 a{c.x - std::cos(x.r.heading) * along / 2, c.y - std::sin(x.r.heading) * along / 2};
                const Point2 b{c.x + std::cos(x.r.heading) * along / 2, c.y + std::sin(x.r.heading) * along / 2};
                patch_cells_.insert(a.x, a.y, b.x, b.y, static_cast<int>(patches_.size()));
                patches_.push_back({a, b, half, (u01(75, n) < 0.6 ? -1 : 1) * (6 + 12 * u01(76, n))});
            }
        }
    }
    for (std::size_t i = 0; i < crowns_.size(); ++i) crown_cells_.insert(crowns_[i].c.x, crowns_[i].c.y, crowns_[i].c.x, crowns_[i].c.y, static_cast<int>(i));
}

double Scene::asphalt(double x, double y, double fp) const {
    if (!real_)
        return 92 + 7 * hash11(static_cast<long long>(std::floor(x * 8)), static_cast<long long>(std::floor(y * 8)), seed_) +
               4 * hash11(static_cast<long long>(std::floor(x)), static_cast<long long>(std::floor(y)), seed_ + 1);
    // Aggregate grain (3 and 12 cm), blotches (0.6 m), wear and repairs (4 m) and the road's slow
    // change of tone (25 m): each octave fades where the pixel is larger than its wavelength.
    const double a = asphalt_tone_;
    return a * (1 + 0.09 * texture(x, y, 0.03, fp, seed_ + 11) + 0.06 * texture(x, y, 0.12, fp, seed_ + 12) + 0.05 * texture(x, y, 0.6, fp, seed_ + 13) +
                0.06 * texture(x, y, 4.0, fp, seed_ + 14) + 0.08 * texture(x, y, 25.0, fp, seed_ + 15));
}

double Scene::roadside(const Band& b, double u, double along, double x, double y, double fp) const {
    const double k = b.kerb;
    if (u < k + 0.3) // the gutter: concrete stones, dirt
        return 112 + 10 * texture(x, y, 0.05, fp, seed_ + 21) - 12 * std::clamp(1 - (u - k) / 0.3, 0.0, 1.0);
    if (u < k + 0.42) { // the kerb's face, turned to the road: lit when the sun is on the road's side
        const double ox = -(b.b.y - b.a.y) * b.side, oy = (b.b.x - b.a.x) * b.side, ol = std::hypot(ox, oy) + 1e-12;
        const double lit = std::max(0.0, -(ox * sun_.dir[0] + oy * sun_.dir[1]) / ol);
        return 150 * (sun_.shade + (1 - sun_.shade) * lit);
    }
    if (u < k + 0.6) // the kerb's top
        return 168 + 10 * texture(x, y, 0.1, fp, seed_ + 22);
    const double w0 = k + 0.6 + b.walk;
    if (u < w0) { // paving slabs of 0.3 m, each its own tone
        const long long i = static_cast<long long>(std::floor(along / 0.3)), j = static_cast<long long>(std::floor(u / 0.3));
        return 132 + 8 * hash11(i, j, seed_ + 23) * std::clamp(1 - fp / 0.3, 0.0, 1.0) + 8 * texture(x, y, 0.02, fp, seed_ + 24);
    }
    if (b.track) {
        if (u < w0 + 0.15) return 170; // the track bed's low kerb
        if (u < w0 + 7.5) {
            double g = 112 + 35 * texture(x, y, 0.04, fp, seed_ + 25) + 15 * texture(x, y, 0.15, fp, seed_ + 26);
            for (const double c : {w0 + 2.0, w0 + 5.3}) {
                if (std::fabs(u - c) < 1.3 && std::fmod(along, 0.6) < 0.24) g = 150 + 8 * texture(x, y, 0.05, fp, seed_ + 27);
                for (const double r : {c - 0.7175, c + 0.7175}) {
                    const double d = std::fabs(u - r);
                    // The rail's polished head (6.5 cm) and the dark web and foot beside it.
                    const double side = std::clamp(0.5 + (0.07 - d) / fp, 0.0, 1.0), head = std::clamp(0.5 + (0.0325 - d) / fp, 0.0, 1.0);
                    g += side * (45 - g);
                    g += head * (225 - g);
                }
            }
            return g;
        }
    }
    // A verge: grass and earth.
    return 72 + 25 * texture(x, y, 0.05, fp, seed_ + 28) + 15 * texture(x, y, 0.3, fp, seed_ + 29) + 10 * texture(x, y, 2.0, fp, seed_ + 30);
}

double Scene::shadow_factor(double x, double y) const {
    const std::vector<int>* ids = crown_cells_.at(x, y);
    if (!ids) return 1.0;
    double f = 1.0;
    for (int id : *ids) {
        const Crown& c = crowns_[static_cast<std::size_t>(id)];
        const double d2 = ((x - c.c.x) * (x - c.c.x) + (y - c.c.y) * (y - c.c.y)) / (c.r * c.r);
        if (d2 > 1.6) continue;
        if (!real_) {
            if (d2 < 1) f = std::min(f, sun_.shade);
            continue;
        }
        // Foliage: a ragged edge and spots of sun through the leaves.
        const double density = 1 - d2 + 0.45 * value_noise(x / 0.5, y / 0.5, c.key) + 0.25 * value_noise(x / 0.15, y / 0.15, c.key + 1);
        const double in = std::clamp((density - 0.25) / 0.12, 0.0, 1.0);
        f = std::min(f, 1 - in * (1 - sun_.shade));
    }
    return f;
}

double Scene::ground(double x, double y, double fp) const {
    double g;
    const Band* band = nullptr;
    double u = 0, along = 0;
    if (const std::vector<int>* ids = bands_.empty() ? nullptr : band_cells_.at(x, y))
        for (int id : *ids) {
            const Band& b = bands_[static_cast<std::size_t>(id)];
            const auto o = on_segment(b.a, b.b, x, y);
            if (!o || o->t < -0.02 || o->t > 1.02) continue;
            const double uu = b.side * o->left;
            if (uu < 0 || uu > 15) continue;
            band = &b, u = uu, along = b.s0 + o->t * o->length;
            break;
        }
    if (band && u >= band->kerb) {
        g = roadside(*band, u, along, x, y, fp);
    } else {
        g = asphalt(x, y, fp);
        if (const std::vector<int>* ids = patches_.empty() ? nullptr : patch_cells_.at(x, y))
            for (int id : *ids) {
                const Patch& p = patches_[static_cast<std::size_t>(id)];
                const auto o = on_segment(p.a, p.b, x, y);
                if (!o) continue;
                const double t = o->t, len = o->length, n = std::fabs(o->left);
                if (t < 0 || t > 1 || n > p.half) continue;
                g += p.delta;
                // The patch's edge is sealed: a dark seam 5 cm wide.
                const double edge = std::min({n - p.half, -t * len, (t - 1) * len});
                const double seam = std::clamp(0.5 + (0.05 + edge) / fp, 0.0, 1.0);
                g += seam * (40 - g);
                break;
            }
        if (const std::vector<int>* ids = strokes_.empty() ? nullptr : stroke_cells_.at(x, y))
            for (int id : *ids) {
                const Stroke& s = strokes_[static_cast<std::size_t>(id)];
                const double d = distance_to_segment({x, y}, s.a, s.b);
                const double c = std::clamp(0.5 + (0.5 * s.width - d) / fp, 0.0, 1.0);
                g += c * (s.tone - g);
            }
        const auto p = paint_.at(x, y, fp);
        g += p.cover * (p.tone - g);
    }
    return g * shadow_factor(x, y);
}

} // namespace lanemap::loc::sim
