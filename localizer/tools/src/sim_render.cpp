#include "sim_render.hpp"

#include "sim_noise.hpp"

#include "lanemap/localizer/ground.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <thread>

namespace lanemap::loc::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A solid as this frame sees it: its axes, its reach on the ground with its shadow, its image box.
struct Posed {
    const Solid* s;
    double c, sn;       ///< cos, sin of its heading
    Point2 reach_c;     ///< centre and radius of a circle holding its footprint and its shadow
    double reach_r;
    int u0, v0, u1, v1; ///< pixels it can cover (inclusive); u0 > u1 when it is out of view
};

struct Hit {
    double t = std::numeric_limits<double>::infinity();
    const Posed* p = nullptr;
    int axis = 0;       ///< 0 length, 1 width, 2 up
    double sign = 1;
    double x = 0, y = 0, z = 0; ///< hit point in the solid's own frame
};

// Slab test of a ray (world frame origin o, direction d) against a posed solid.
void hit_solid(const Posed& P, const double o[3], const double d[3], Hit& best) {
    const Solid& s = *P.s;
    const double rx = o[0] - s.c.x, ry = o[1] - s.c.y;
    const double lo[3] = {rx * P.c + ry * P.sn, -rx * P.sn + ry * P.c, o[2]};
    const double ld[3] = {d[0] * P.c + d[1] * P.sn, -d[0] * P.sn + d[1] * P.c, d[2]};
    const double mn[3] = {-0.5 * s.length, -0.5 * s.width, s.lift}, mx[3] = {0.5 * s.length, 0.5 * s.width, s.lift + s.height};
    double t0 = 0, t1 = best.t;
    int axis = -1;
    double sign = 1;
    for (int a = 0; a < 3; ++a) {
        if (std::fabs(ld[a]) < 1e-12) {
            if (lo[a] < mn[a] || lo[a] > mx[a]) return;
            continue;
        }
        double ta = (mn[a] - lo[a]) / ld[a], tb = (mx[a] - lo[a]) / ld[a];
        double sg = -1;
        if (ta > tb) std::swap(ta, tb), sg = 1;
        if (ta > t0) t0 = ta, axis = a, sign = sg;
        t1 = std::min(t1, tb);
        if (t0 > t1) return;
    }
    if (axis < 0 || t0 <= 0 || t0 >= best.t) return;
    best = {t0, &P, axis, sign, lo[0] + t0 * ld[0], lo[1] + t0 * ld[1], lo[2] + t0 * ld[2]};
}

// Grey of a solid where the ray hit it, in full light of the nominal exposure.
double shade_solid(const Hit& h, const Sun& sun, bool real) {
    const Solid& s = *h.p->s;
    // The face's normal in the world: the length axis, the width axis or up.
    double n[3] = {0, 0, 0};
    if (h.axis == 0) n[0] = h.p->c * h.sign, n[1] = h.p->sn * h.sign;
    else if (h.axis == 1) n[0] = -h.p->sn * h.sign, n[1] = h.p->c * h.sign;
    else n[2] = h.sign;
    const double lambert = std::max(0.0, n[0] * sun.dir[0] + n[1] * sun.dir[1] + n[2] * sun.dir[2]);
    const double light = sun.shade + (1 - sun.shade) * std::min(1.5, lambert / std::max(sun.dir[2], 0.2));
    if (s.kind != Solid::Kind::car) {
        const double bark = s.kind == Solid::Kind::trunk ? 12 * value_noise(h.z / 0.1, (h.x + h.y) / 0.05, s.key) : 0;
        return (s.tone + bark) * light;
    }
    if (!real) return h.axis == 2 ? 190 : s.tone;
    const double zr = (h.z - s.lift) / s.height;
    if (h.axis == 2) return s.tone * light * 1.05; // the roof
    const double along = h.axis == 0 ? std::fabs(h.y) / (0.5 * s.width) : std::fabs(h.x) / (0.5 * s.length);
    if (zr > 0.6 && zr < 0.93 && along < 0.8) return 55 + 150 * (zr - 0.6) / 0.33 * (0.6 + 0.4 * sun.shade); // glass mirrors the sky
    if (zr > 0.44 && zr < 0.48) return 235;                                                                  // chrome, a door's crease
    if (h.axis == 1 && zr < 0.32 && std::fabs(std::fabs(h.x) - 0.3 * s.length) < 0.34) return 22;         // tyres
    if (h.axis == 0 && zr > 0.5 && zr < 0.58 && along > 0.6) return 70;                                      // lamps
    return s.tone * light;
}

} // namespace

Camera::Camera(const Scene& scene, const CameraModel& model, std::uint64_t seed) : scene_(scene), cam_(model), seed_(seed) {}

void Camera::render(const FramePose& f, RasterImage& img) {
    const int W = cam_.image_width, H = cam_.image_height;
    img.width = W, img.height = H, img.channels = 3;
    img.pixels.resize(static_cast<std::size_t>(W) * H * 3);
    radiance_.assign(static_cast<std::size_t>(W) * H, 0.f);
    depth_.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
    const bool real = scene_.real();
    const Sun& sun = scene_.sun();
    const GroundHomography g(cam_, f.roll, f.pitch);
    const auto& R = g.rotation();
    const double c = std::cos(f.heading), sn = std::sin(f.heading);
    const double horizon = g.horizon_row();
    const double cam_w[3] = {f.p.x + c * cam_.x_offset - sn * cam_.y_offset, f.p.y + sn * cam_.x_offset + c * cam_.y_offset, cam_.mount_height};
    // Camera coordinates of a world point, for the solids' image boxes.
    auto to_cam = [&](double wx, double wy, double wz, std::array<double, 3>& pc) {
        const double dx = wx - cam_w[0], dy = wy - cam_w[1];
        const double v[3] = {c * dx + sn * dy, -sn * dx + c * dy, wz - cam_w[2]};
        pc = {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2], R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
    };
    std::vector<Posed> posed;
    auto pose_solid = [&](const Solid& s) {
        const double rx = s.c.x - f.p.x, ry = s.c.y - f.p.y;
        if (rx * rx + ry * ry > 120.0 * 120.0 || c * rx + sn * ry < -15) return;
        Posed P{&s, std::cos(s.heading), std::sin(s.heading), {}, 0, W, H, -1, -1};
        const Point2 sh = sun.shadow_of_height(s.lift + s.height);
        P.reach_c = {s.c.x + sh.x / 2, s.c.y + sh.y / 2};
        P.reach_r = 0.5 * std::hypot(s.length, s.width) + 0.5 * std::hypot(sh.x, sh.y) + 0.1;
        bool any_front = false, any_behind = false;
        for (int k = 0; k < 8; ++k) {
            const double lx = (k & 1 ? 0.5 : -0.5) * s.length, ly = (k & 2 ? 0.5 : -0.5) * s.width, z = k & 4 ? s.lift + s.height : s.lift;
            std::array<double, 3> pc{};
            to_cam(s.c.x + P.c * lx - P.sn * ly, s.c.y + P.sn * lx + P.c * ly, z, pc);
            if (pc[2] < 0.2) {
                any_behind = true;
                continue;
            }
            any_front = true;
            const double u = cam_.fx * pc[0] / pc[2] + cam_.cx, v = cam_.fy * pc[1] / pc[2] + cam_.cy;
            P.u0 = std::min(P.u0, static_cast<int>(std::floor(u)) - 1), P.u1 = std::max(P.u1, static_cast<int>(std::ceil(u)) + 1);
            P.v0 = std::min(P.v0, static_cast<int>(std::floor(v)) - 1), P.v1 = std::max(P.v1, static_cast<int>(std::ceil(v)) + 1);
        }
        if (any_behind && any_front) P.u0 = 0, P.u1 = W - 1, P.v0 = 0, P.v1 = H - 1; // straddles the camera: test everywhere
        P.u0 = std::max(P.u0, 0), P.v0 = std::max(P.v0, 0), P.u1 = std::min(P.u1, W - 1), P.v1 = std::min(P.v1, H - 1);
        posed.push_back(P);
    };
    for (const Solid& s : scene_.solids()) pose_solid(s);
    for (const Solid& s : f.movers) pose_solid(s);

    // Light on the scene this frame: clouds pass over a sunny drive; the first simulator's slow swell.
    double illum = 1.0 + 0.2 * std::sin(2 * kPi * f.t / 20.0);
    if (real) {
        const double cloud = std::clamp((value_noise(f.t / 6.0, 0.5, seed_ + 91) - 0.35) / 0.2, 0.0, 1.0);
        illum = (1.0 + 0.1 * std::sin(2 * kPi * f.t / 17.0)) * (1 - 0.4 * cloud * (sun.shade < 0.8 ? 1 : 0));
    }

    const Solid* movers_begin = f.movers.data();
    const Solid* movers_end = movers_begin + f.movers.size();
    const int threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 8);
    std::vector<std::array<long, 2>> seen(static_cast<std::size_t>(threads), {0, 0}); // ground pixels within range, of them hidden
    auto rows = [&](int va, int vb, int band_index) {
        auto& count = seen[static_cast<std::size_t>(band_index)];
        for (int v = va; v < vb; ++v)
            for (int u = 0; u < W; ++u) {
                const std::size_t i = static_cast<std::size_t>(v) * W + u;
                const double xn = (u - cam_.cx) / cam_.fx, yn = (v - cam_.cy) / cam_.fy;
                const double rv[3] = {R[0] * xn + R[3] * yn + R[6], R[1] * xn + R[4] * yn + R[7], R[2] * xn + R[5] * yn + R[8]};
                const double d[3] = {c * rv[0] - sn * rv[1], sn * rv[0] + c * rv[1], rv[2]};
                Hit hit;
                if (v > horizon + 1 && d[2] < -1e-6) hit.t = cam_.mount_height / -d[2]; // the ground, unless a solid is nearer
                const double t_ground = hit.t;
                for (const Posed& P : posed)
                    if (u >= P.u0 && u <= P.u1 && v >= P.v0 && v <= P.v1) hit_solid(P, cam_w, d, hit);
                if (std::isfinite(t_ground) && t_ground * std::hypot(d[0], d[1]) < kRoadRange) {
                    ++count[0];
                    if (hit.p && hit.p->s >= movers_begin && hit.p->s < movers_end) ++count[1];
                }
                double grey;
                if (hit.p) {
                    grey = shade_solid(hit, sun, real);
                    depth_[i] = static_cast<float>(hit.t);
                } else if (std::isfinite(t_ground)) {
                    const double wx = cam_w[0] + t_ground * d[0], wy = cam_w[1] + t_ground * d[1];
                    const double fp = std::max(0.01, t_ground / cam_.fx * 1.2);
                    grey = scene_.ground(wx, wy, fp);
                    for (const Posed& P : posed) {
                        const double dx = wx - P.reach_c.x, dy = wy - P.reach_c.y;
                        if (dx * dx + dy * dy > P.reach_r * P.reach_r) continue;
                        if (in_shadow(*P.s, sun, {wx, wy})) {
                            // Under a car the ground is dark even without sun.
                            const Solid& s = *P.s;
                            const double lx = (wx - s.c.x) * P.c + (wy - s.c.y) * P.sn, ly = -(wx - s.c.x) * P.sn + (wy - s.c.y) * P.c;
                            const bool under = s.kind == Solid::Kind::car && std::fabs(lx) < 0.5 * s.length && std::fabs(ly) < 0.5 * s.width;
                            grey *= under ? std::min(0.35, sun.shade) : sun.shade;
                            break;
                        }
                    }
                    depth_[i] = static_cast<float>(t_ground);
                } else if (real) {
                    // The skyline: trees and buildings up to 5-15 deg, sky above.
                    const double az = std::atan2(d[1], d[0]), el = std::atan2(d[2], std::hypot(d[0], d[1]));
                    const double line = 0.09 + 0.08 * value_noise(az * 6, 0.5, seed_ + 93) + 0.03 * value_noise(az * 40, 0.5, seed_ + 94);
                    grey = el < line ? 85 + 45 * value_noise(az * 90, el * 90, seed_ + 95) + 25 * value_noise(az * 400, el * 400, seed_ + 96) : 262;
                } else {
                    grey = 175 + 20 * (static_cast<double>(v) / H);
                }
                if (real && sun.shade < 0.8) {
                    // Veiling glare from a sun near the view.
                    const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                    const double cosang = (d[0] * sun.dir[0] + d[1] * sun.dir[1] + d[2] * sun.dir[2]) / dl;
                    grey += 70 * std::exp(-(1 - cosang) / 0.04);
                }
                radiance_[i] = static_cast<float>(grey * illum);
            }
    };
    {
        std::vector<std::thread> pool;
        const int band = (H + threads - 1) / threads;
        for (int k = 1; k < threads; ++k) pool.emplace_back(rows, std::min(H, k * band), std::min(H, (k + 1) * band), k);
        rows(0, std::min(H, band), 0);
        for (auto& t : pool) t.join();
    }
    long ground = 0, hidden = 0;
    for (const auto& n : seen) ground += n[0], hidden += n[1];
    hidden_share_ = ground ? static_cast<double>(hidden) / static_cast<double>(ground) : 0.0;

    // Auto-exposure: aims the ground's mean at a mid grey, a third of the way per frame.
    double gain = 1.0, t_exp = 0.0;
    if (real) {
        double sum = 0;
        std::size_t n = 0;
        for (int v = std::max(0, static_cast<int>(horizon) + 5); v < H; v += 4)
            for (int u = 0; u < W; u += 4) sum += radiance_[static_cast<std::size_t>(v) * W + u], ++n;
        const double mean = n ? sum / static_cast<double>(n) : 100.0;
        const double want = std::clamp(105.0 / std::max(mean, 1.0), 0.3, 4.0);
        gain_ = f.index == 0 ? want : gain_ * std::pow(want / gain_, 0.35);
        gain = gain_;
        t_exp = std::clamp(0.004 * gain, 0.001, 0.015); // a darker scene is exposed longer
    }
    work_.resize(radiance_.size()); // every pixel is written where it is used
    const std::vector<float>* picture = &radiance_;
    if (real && f.speed > 0.5) {
        // Motion blur: a point moves away from the vanishing point during the exposure, by its
        // distance from it times speed x exposure / depth.
        const double fwd[3] = {R[0], R[3], R[6]};
        const double vpu = cam_.fx * fwd[0] / fwd[2] + cam_.cx, vpv = cam_.fy * fwd[1] / fwd[2] + cam_.cy;
        for (int v = 0; v < H; ++v)
            for (int u = 0; u < W; ++u) {
                const std::size_t i = static_cast<std::size_t>(v) * W + u;
                const double z = depth_[i], du = u - vpu, dv = v - vpv;
                const double len = std::isfinite(z) ? std::min(6.0, std::hypot(du, dv) * f.speed * t_exp / std::max(z, 0.5)) : 0.0;
                if (len < 0.5) {
                    work_[i] = radiance_[i];
                    continue;
                }
                const int steps = static_cast<int>(std::ceil(len)) + 1;
                const double r = std::hypot(du, dv);
                double acc = 0;
                for (int k = 0; k < steps; ++k) {
                    const double a = len * k / (steps - 1) / r;
                    const int su = std::clamp(static_cast<int>(std::lround(u - du * a)), 0, W - 1), sv = std::clamp(static_cast<int>(std::lround(v - dv * a)), 0, H - 1);
                    acc += radiance_[static_cast<std::size_t>(sv) * W + su];
                }
                work_[i] = static_cast<float>(acc / steps);
            }
        // The lens: a binomial 3x3 blur (about 0.7 px), as a real lens at f/2-f/4 and the sensor's
        // own spread.
        radiance_.swap(work_);
        for (int v = 0; v < H; ++v)
            for (int u = 0; u < W; ++u) {
                double acc = 0;
                for (int dv = -1; dv <= 1; ++dv)
                    for (int du = -1; du <= 1; ++du) {
                        const int su = std::clamp(u + du, 0, W - 1), sv = std::clamp(v + dv, 0, H - 1);
                        acc += radiance_[static_cast<std::size_t>(sv) * W + su] * (du ? 1 : 2) * (dv ? 1 : 2);
                    }
                work_[static_cast<std::size_t>(v) * W + u] = static_cast<float>(acc / 16);
            }
        picture = &work_;
    }
    const double r2max = cam_.cx * cam_.cx + cam_.cy * cam_.cy;
    for (int v = 0; v < H; ++v) {
        std::uint8_t* row = img.row(v);
        for (int u = 0; u < W; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * W + u;
            double val = (*picture)[i] * gain;
            const std::uint64_t key = (static_cast<std::uint64_t>(f.index) << 40) ^ (static_cast<std::uint64_t>(v) << 20) ^ static_cast<std::uint64_t>(u);
            if (real) {
                val *= 1 - 0.25 * ((u - cam_.cx) * (u - cam_.cx) + (v - cam_.cy) * (v - cam_.cy)) / r2max; // vignetting
                val += std::sqrt(0.35 * std::max(val, 0.0) + 1.5 * 1.5) * gauss(key, seed_ + 97);      // shot and read noise
            } else {
                val += 2.5 * gauss(key, seed_ + 97);
            }
            const double grey = std::clamp(val, 0.0, 255.0);
            std::uint8_t* q = row + 3 * u;
            q[0] = static_cast<std::uint8_t>(grey * 0.95), q[1] = static_cast<std::uint8_t>(grey), q[2] = static_cast<std::uint8_t>(grey);
        }
    }
}

} // namespace lanemap::loc::sim
