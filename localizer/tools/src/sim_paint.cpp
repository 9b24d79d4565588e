#include "sim_paint.hpp"

#include "sim_noise.hpp"
#include "sim_segment.hpp"

#include "lanemap/map/store.hpp"
#include "lanemap/map/transverse_lines.hpp"

#include <algorithm>
#include <cmath>

namespace lanemap::loc::sim {

DashPattern dash_pattern_for(std::uint64_t seed) {
    static constexpr DashPattern kPatterns[] = {{3.0, 6.0}, {6.0, 12.0}, {3.05, 9.15}};
    return kPatterns[mix64(seed * 0x2545F4914F6CDD1Dull + 77) % 3];
}

double paint_stretch_field(double x, double y, std::uint64_t seed) {
    return 0.7 * value_noise(x / 40.0, y / 40.0, seed + 0x9A1) + 0.3 * value_noise(x / 15.0, y / 15.0, seed + 0x9A2);
}

namespace {
/// How far paint reaches beside its segments (a zebra's band is metres deep), metres.
double reach_of(const std::vector<PaintSeg>& segs) {
    double r = 0.5;
    for (const auto& s : segs) r = std::max(r, std::fabs(s.offset) + 0.5 * s.width + 0.1);
    return r;
}
} // namespace

PaintIndex::PaintIndex(std::vector<PaintSeg> segs, DashPattern dashes, bool worn, std::uint64_t seed, double line_error_m, double present_share)
    : segs_(std::move(segs)), dashes_(dashes), worn_(worn), seed_(seed), line_error_(line_error_m), cells_(2.0, reach_of(segs_) + 3.0 * line_error_m) {
    for (std::size_t i = 0; i < segs_.size(); ++i) {
        const auto& s = segs_[i];
        cells_.insert(s.a.x, s.a.y, s.b.x, s.b.y, static_cast<int>(i));
    }
    if (present_share < 1) {
        // The threshold that leaves `present_share` of the painted metres: the field's quantile over
        // the lines, sampled every metre.
        std::vector<double> f;
        for (const auto& s : segs_) {
            const double len = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
            for (double t = 0; t < len; t += 1.0)
                f.push_back(paint_stretch_field(s.a.x + (s.b.x - s.a.x) * t / len, s.a.y + (s.b.y - s.a.y) * t / len, seed_));
        }
        if (!f.empty()) {
            const auto k = std::min(f.size() - 1, static_cast<std::size_t>((1.0 - present_share) * static_cast<double>(f.size())));
            std::nth_element(f.begin(), f.begin() + static_cast<long>(k), f.end());
            gone_below_ = present_share <= 0 ? 1e300 : f[k];
        }
    }
}

PaintIndex::Sample PaintIndex::at(double px, double py, double fp) const {
    const std::vector<int>* ids = cells_.at(px, py);
    Sample best;
    if (!ids) return best;
    if (gone_below_ > -1e300 && paint_stretch_field(px, py, seed_) < gone_below_) return best;
    const double period = dashes_.dash + dashes_.gap;
    for (int i : *ids) {
        const auto& s = segs_[static_cast<std::size_t>(i)];
        const auto o = on_segment(s.a, s.b, px, py);
        if (!o || o->t < 0 || o->t > 1) continue;
        const double along = s.s0 + o->t * o->length;
        double n = o->left - s.offset;
        // The line's own error: half of it fixed, half wandering over 80 m (value noise: RMS 0.4).
        if (line_error_ > 0) n -= line_error_ * (0.7 * gauss(s.key, seed_ + 41) + 0.7 / 0.4 * value_noise(along / 80.0, 0.5, s.key + 42));
        double c = std::clamp(0.5 + (0.5 * s.width - std::fabs(n)) / fp, 0.0, 1.0);
        if (c <= 0) continue;
        if (s.dashed) {
            const double dash = s.dash > 0 ? s.dash : dashes_.dash;
            const double in = std::fmod(along, s.dash > 0 ? s.dash + s.gap : period);
            c *= std::clamp(std::min(in, dash - in) / fp + 0.5, 0.0, 1.0);
            if (c <= 0) continue;
        }
        if (worn_ && s.look.wear > 0) {
            // Worn paint goes in patches (tyres, snow ploughs, traffic along the wheel paths): a blotchy
            // field of 0.3-1.5 m along the line; where it falls below the line's wear the paint is gone,
            // elsewhere it is thinned by fine grain.
            const double blot = 0.5 + 0.5 * (0.7 * value_noise(along / 1.2, n / 0.4, s.key) + 0.3 * value_noise(along / 0.3, n / 0.1, s.key + 1));
            const double keep = std::clamp((blot - s.look.wear) / 0.15, 0.0, 1.0);
            c *= keep * (0.85 + 0.15 * texture(along, n, 0.05, fp, s.key + 2));
        }
        if (c > best.cover) best = {c, s.look.tone};
    }
    return best;
}

PaintIndex paint_from(const Store& store, const LocalProjection& proj, bool worn, std::uint64_t seed, double line_error_m, double present_share) {
    std::vector<PaintSeg> segs;
    store.for_each_marking([&](const Marking& m) {
        if (m.style == MarkingStyle::none || m.geometry.size() < 2) return;
        const double width = m.kind == MarkingKind::border ? 0.15 : 0.12;
        std::vector<std::pair<double, bool>> parts; // offset, dashed
        switch (m.style) {
        case MarkingStyle::solid: parts = {{0, false}}; break;
        case MarkingStyle::dashed: parts = {{0, true}}; break;
        case MarkingStyle::double_solid: parts = {{-0.1, false}, {0.1, false}}; break;
        case MarkingStyle::solid_dashed: parts = {{0.1, false}, {-0.1, true}}; break;
        case MarkingStyle::dashed_solid: parts = {{0.1, true}, {-0.1, false}}; break;
        case MarkingStyle::none: break;
        }
        PaintLook look;
        const std::uint64_t key = mix64(static_cast<std::uint64_t>(m.id) ^ (seed * 0x9E3779B97F4A7C15ull));
        if (worn) {
            // Most lines fresh to somewhat worn, one in five faded, with 5-35 % of its paint gone.
            const bool faded = unit(key, 1) < 0.2;
            look.tone = faded ? 140 + 30 * unit(key, 2) : 180 + 45 * unit(key, 3);
            look.wear = faded ? 0.25 + 0.15 * unit(key, 4) : 0.1 * unit(key, 5);
        }
        double s = 0;
        Point2 prev = proj.forward(m.geometry[0]);
        for (std::size_t i = 1; i < m.geometry.size(); ++i) {
            const Point2 cur = proj.forward(m.geometry[i]);
            for (const auto& [off, dashed] : parts) segs.push_back({prev, cur, s, width, dashed, 0.0, 0.0, off, look, key});
            s += std::hypot(cur.x - prev.x, cur.y - prev.y);
            prev = cur;
        }
    });
    // Paint across the road. Its segments run across (left to right); along them a give-way line's
    // dashes, a zebra's stripes.
    store.for_each_transverse([&](const TransverseMarking& t) {
        if (t.geometry.size() < 2) return;
        PaintLook look;
        const std::uint64_t key = mix64(static_cast<std::uint64_t>(t.id) ^ (seed * 0x9E3779B97F4A7C15ull) ^ 0x7A3Eull);
        if (worn) {
            look.tone = 175 + 45 * unit(key, 3);
            look.wear = 0.15 * unit(key, 5); // across the wheel paths: worn more than lane lines
        }
        auto add = [&](const std::vector<LonLat>& g, double width, bool dashed, double dash, double gap) {
            double s = 0;
            Point2 prev = proj.forward(g[0]);
            for (std::size_t i = 1; i < g.size(); ++i) {
                const Point2 cur = proj.forward(g[i]);
                PaintSeg seg{prev, cur, s, width, dashed, dash, gap, 0.0, look, key};
                segs.push_back(seg);
                s += std::hypot(cur.x - prev.x, cur.y - prev.y);
                prev = cur;
            }
        };
        switch (t.style) {
        case TransverseStyle::solid: add(t.geometry, t.depth, false, 0, 0); break;
        case TransverseStyle::dashed: add(t.geometry, t.depth, true, 0.5, 0.25); break;
        case TransverseStyle::zebra: add(t.geometry, t.depth, true, 0.5, 0.5); break;
        case TransverseStyle::lines:
            for (const auto& g : seen_lines(t)) add(g, 0.12, true, 0.5, 0.2);
            break;
        }
    });
    return PaintIndex(std::move(segs), worn ? dash_pattern_for(seed) : DashPattern{3.0, 9.0}, worn, seed, line_error_m, present_share);
}

} // namespace lanemap::loc::sim
