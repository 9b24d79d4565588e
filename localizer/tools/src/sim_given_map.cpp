#include "sim_given_map.hpp"

#include "lanemap/map/geometry.hpp"
#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/store.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace lanemap::loc::sim {
namespace {

constexpr double kReach = 25.0;  ///< lines this close to the route belong to its road
constexpr double kRamp = 3.0;    ///< a shifted stretch leans in over this many metres each end
constexpr double kPaintedShare = 0.7; ///< a shifted stretch has lines along the drive on this share of its metres at least

// The route sample nearest to p (within kReach), through a grid of the route's steps.
class RouteIndex {
public:
    explicit RouteIndex(const std::vector<RouteSample>& route) : route_(route), cells_(10.0, kReach) {
        for (std::size_t i = 0; i + 1 < route.size(); ++i) cells_.insert(route[i].p.x, route[i].p.y, route[i + 1].p.x, route[i + 1].p.y, static_cast<int>(i));
    }
    const RouteSample* nearest(Point2 p) const {
        const std::vector<int>* ids = cells_.at(p.x, p.y);
        if (!ids) return nullptr;
        const RouteSample* best = nullptr;
        double bd = kReach * kReach;
        for (int i : *ids) {
            const auto& r = route_[static_cast<std::size_t>(i)];
            const double d = (r.p.x - p.x) * (r.p.x - p.x) + (r.p.y - p.y) * (r.p.y - p.y);
            if (d < bd) bd = d, best = &r;
        }
        return best;
    }

private:
    const std::vector<RouteSample>& route_;
    SegmentCells cells_;
};

constexpr double kLaneGap = 5.0;   ///< lines of one carriageway lie closer than this across the road
constexpr double kInnerTol = 0.3;  ///< a point this close to an inner line's offset belongs to it

// The road's lines across the drive at one metre of the restriped stretch: the outer lines of the
// carriageway the car is on (the lines around it, each within kLaneGap of the next) and the ones
// between them, as offsets from the car's lane centre (left positive).
struct CrossSection {
    double right = 0, left = 0;
    std::vector<double> inner; ///< the world's (and the map's before) inner lines
    int lanes = 0;             ///< the given map's lanes here; 0 where it is not restriped
};

CrossSection cross_section(std::vector<double> d, int delta) {
    CrossSection c;
    std::sort(d.begin(), d.end());
    std::vector<double> lines; // one offset per line: points of a line in one metre lie together
    for (double v : d)
        if (lines.empty() || v - lines.back() > 0.2) lines.push_back(v);
    const auto up = std::upper_bound(lines.begin(), lines.end(), 0.0);
    if (up == lines.begin() || up == lines.end()) return c; // no line on one side
    auto lo = up - 1, hi = up;
    if (*hi - *lo > kLaneGap) return c;
    while (lo != lines.begin() && *lo - *(lo - 1) <= kLaneGap) --lo;
    while (hi + 1 != lines.end() && *(hi + 1) - *hi <= kLaneGap) ++hi;
    const int world_lanes = static_cast<int>(hi - lo);
    if (world_lanes - delta < 1) return c;
    c.right = *lo, c.left = *hi;
    c.inner.assign(lo + 1, hi);
    c.lanes = world_lanes - delta;
    return c;
}

nlohmann::ordered_json stretch_json(const Stretch& s, const LocalProjection& proj, const std::vector<RouteSample>& route) {
    const LonLat a = proj.reverse(route_at(route, s.from).p), b = proj.reverse(route_at(route, s.to).p);
    return {{"from_m", s.from}, {"to_m", s.to}, {"from", {a.lon, a.lat}}, {"to", {b.lon, b.lat}}};
}

} // namespace

Stretch shift_stretch(const std::vector<RouteSample>& route, double drive_m, const std::vector<char>& painted) {
    // It starts on a straight road the car has driven for a while (40 m of one road within 5
    // degrees): part of a way drawn off the paint, met along the road. Entered through a junction's turn it could not be
    // told from where the car is, by anything the car has. And it shifts lines: the map has lines
    // along the drive on its first 10 m and on most (kPaintedShare) of it. A stretch of road the map
    // draws without lines (a surveyed map's kerb-only edges) moves nothing, and the localizer would be
    // asked to find an offset where there is nothing to see.
    const double length = 0.3 * drive_m;
    auto painted_share = [&](double from, double to) {
        int n = 0, on = 0;
        for (double s = from; s < to; s += 1.0, ++n) {
            const auto k = static_cast<std::size_t>(std::max(0.0, s));
            on += k < painted.size() && painted[k];
        }
        return n > 0 ? static_cast<double>(on) / n : 0.0;
    };
    // Between 40 and 70 % of the drive; where none such is painted, anywhere it fits from a tenth on.
    std::vector<double> starts;
    for (double s = 0.4 * drive_m; s <= 0.7 * drive_m; s += 2.0) starts.push_back(s);
    for (double s = 0.1 * drive_m; s + length <= drive_m; s += 2.0)
        if (s < 0.4 * drive_m || s > 0.7 * drive_m) starts.push_back(s);
    for (const double s : starts) {
        const RouteSample here = route_at(route, s);
        bool straight = true;
        for (double b = std::max(0.0, s - 40); b <= s + 10 && straight; b += 2.0) {
            const RouteSample r = route_at(route, b);
            straight = r.road_id == here.road_id && std::fabs(std::remainder(r.heading - here.heading, 2 * std::numbers::pi)) < 5.0 * std::numbers::pi / 180;
        }
        if (straight && painted_share(s, s + 10) >= 1.0 && painted_share(s, s + length) >= kPaintedShare) return {s, s + length};
    }
    // No such stretch (a drive whose painted road is all entered through a turn): nothing is shifted.
    return {};
}

std::vector<Stretch> missing_stretches(double drive_m, double share) {
    // 30 m gaps, spaced so that they take `share` of the drive; the first after a tenth of it.
    std::vector<Stretch> out;
    if (!(share > 0)) return out;
    const double gap = 30.0, period = gap / share;
    for (double s = 0.1 * drive_m; s + gap <= drive_m; s += period) out.push_back({s, s + gap});
    return out;
}

nlohmann::ordered_json write_given_map(const std::string& world, const std::string& out, const LocalProjection& proj,
                                       const std::vector<RouteSample>& route, double drive_m, const SimFaults& faults) {
    std::filesystem::copy_file(world, out, std::filesystem::copy_options::overwrite_existing);
    Store store = Store::open(out, Store::Mode::read_write);
    std::vector<Marking> markings;
    store.for_each_marking([&](const Marking& m) { markings.push_back(m); });
    const RouteIndex index(route);
    const auto missing = missing_stretches(drive_m, faults.map_missing_share);
    // Vertices every metre at most, so that the fault starts and ends where its stretch does (a
    // long straight line has two vertices, and moving one would tilt it all).
    auto densify = [&](const Marking& m, double step) {
        std::vector<Point2> dense;
        for (std::size_t i = 0; i < m.geometry.size(); ++i) {
            const Point2 q = proj.forward(m.geometry[i]);
            if (i > 0) {
                const Point2 a = dense.back();
                const int steps = static_cast<int>(std::ceil(std::hypot(q.x - a.x, q.y - a.y) / step));
                for (int k = 1; k < steps; ++k) dense.push_back({a.x + (q.x - a.x) * k / steps, a.y + (q.y - a.y) * k / steps});
            }
            dense.push_back(q);
        }
        return dense;
    };
    auto across = [](const RouteSample& r, Point2 p) { return -std::sin(r.heading) * (p.x - r.p.x) + std::cos(r.heading) * (p.y - r.p.y); };
    // Where the drive's normal crosses the map's lines at every metre of the drive (those along it,
    // within 12 m, offsets left positive): where the map has paint along the drive (the shifted
    // stretch lies there) and the road's cross-section (for restriped).
    const int metres = static_cast<int>(drive_m);
    std::vector<std::vector<double>> crossings;
    if (faults.map_shift_m != 0 || faults.restriped_lanes != 0) {
        SegmentCells segments(10.0, 12.0);
        std::vector<std::pair<Point2, Point2>> segs;
        for (const Marking& m : markings)
            for (std::size_t i = 0; i + 1 < m.geometry.size(); ++i) {
                const Point2 a = proj.forward(m.geometry[i]), b = proj.forward(m.geometry[i + 1]);
                segments.insert(a.x, a.y, b.x, b.y, static_cast<int>(segs.size()));
                segs.emplace_back(a, b);
            }
        crossings.resize(static_cast<std::size_t>(std::max(0, metres)));
        for (int k = 0; k < metres; ++k) {
            const RouteSample r = route_at(route, k + 0.5);
            const double nx = -std::sin(r.heading), ny = std::cos(r.heading);
            // The drive's normal here, 12 m each side.
            const Point2 from{r.p.x - 12.0 * nx, r.p.y - 12.0 * ny}, to{r.p.x + 12.0 * nx, r.p.y + 12.0 * ny};
            std::vector<double>& d = crossings[static_cast<std::size_t>(k)];
            if (const std::vector<int>* ids = segments.at(r.p.x, r.p.y))
                for (int id : *ids) {
                    const auto& [a, b] = segs[static_cast<std::size_t>(id)];
                    const double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
                    // Lines along the drive only (within 45 degrees): not a side road's.
                    if (len <= 0 || std::fabs(ex * ny - ey * nx) < len * std::cos(std::numbers::pi / 4)) continue;
                    if (const auto hit = segment_intersection(from, to, a, b)) d.push_back((hit->x - r.p.x) * nx + (hit->y - r.p.y) * ny);
                }
        }
    }
    std::vector<char> painted(crossings.size());
    for (std::size_t k = 0; k < crossings.size(); ++k) painted[k] = !crossings[k].empty();
    const Stretch shift = faults.map_shift_m != 0 ? shift_stretch(route, drive_m, painted) : Stretch{};
    // Restriped: the stretch is the longest run of metres with a carriageway of the same lanes (gaps
    // of 3 m bridged), at most 30 % of the drive.
    Stretch restripe;
    std::vector<CrossSection> sections;
    std::vector<RouteSample> stretch_route;
    if (faults.restriped_lanes != 0) {
        std::vector<CrossSection> all(static_cast<std::size_t>(std::max(0, metres)));
        for (int k = 0; k < metres; ++k) all[static_cast<std::size_t>(k)] = cross_section(crossings[static_cast<std::size_t>(k)], faults.restriped_lanes);
        int best_from = 0, best_len = 0;
        for (int k = std::max(0, metres / 10); k < metres;) {
            if (all[static_cast<std::size_t>(k)].lanes <= 0) {
                ++k;
                continue;
            }
            const int lanes = all[static_cast<std::size_t>(k)].lanes;
            int end = k + 1, last = k;
            for (; end < metres && end - last <= 3; ++end) {
                const int l = all[static_cast<std::size_t>(end)].lanes;
                if (l > 0 && l != lanes) break;
                if (l > 0) last = end;
            }
            if (last + 1 - k > best_len) best_len = last + 1 - k, best_from = k;
            k = last + 1;
        }
        best_len = std::min(best_len, static_cast<int>(0.3 * drive_m));
        // Under 20 m of one painted carriageway (a road drawn with kerbs only): nothing is restriped.
        if (best_len >= 20) {
            restripe = {static_cast<double>(best_from), static_cast<double>(best_from + best_len)};
            sections.assign(all.begin() + best_from, all.begin() + best_from + best_len);
        }
        for (const RouteSample& r : route)
            if (r.s >= restripe.from - 1 && r.s <= restripe.to + 1) stretch_route.push_back(r);
    }
    // A marking's point belongs to the stretch's nearest sample (not the whole drive's: a road driven
    // twice, the other way too, is the same paint).
    const RouteIndex stretch_index(stretch_route);
    auto section_at = [&](double s) -> const CrossSection* {
        if (sections.empty() || s < restripe.from || s >= restripe.to) return nullptr;
        const CrossSection& c = sections[std::min(sections.size() - 1, static_cast<std::size_t>(s - restripe.from))];
        return c.lanes > 0 ? &c : nullptr;
    };
    int shifted = 0, cut = 0, restriped_cut = 0;
    const Marking* inner_template = nullptr;
    Transaction tx(store);
    for (Marking& m : markings) {
        bool moved = false;
        std::vector<std::vector<LonLat>> runs(1);
        const std::vector<Point2> dense = densify(m, sections.empty() ? 1.0 : 0.5);
        bool restriped = false;
        for (Point2 p : dense) {
            const LonLat ll = proj.reverse(p);
            const RouteSample* r = index.nearest(p);
            bool gone = false;
            if (r) {
                if (faults.map_shift_m != 0) {
                    const double w = std::clamp(std::min(r->s - shift.from, shift.to - r->s) / kRamp, 0.0, 1.0);
                    if (w > 0) {
                        p.x -= std::sin(r->heading) * faults.map_shift_m * w, p.y += std::cos(r->heading) * faults.map_shift_m * w;
                        moved = true;
                    }
                }
                for (const auto& g : missing) gone = gone || (r->s >= g.from && r->s < g.to);
            }
            if (const RouteSample* q = sections.empty() ? nullptr : stretch_index.nearest(p)) {
                if (const CrossSection* c = section_at(q->s)) {
                    const double d = across(*q, p);
                    for (double o : c->inner)
                        if (std::fabs(d - o) < kInnerTol) gone = restriped = true;
                }
            }
            if (gone) {
                if (!runs.back().empty()) runs.emplace_back();
                continue;
            }
            runs.back().push_back(moved ? proj.reverse(p) : ll);
        }
        std::erase_if(runs, [](const auto& run) { return run.size() < 2; });
        const bool split = runs.size() != 1 || runs[0].size() != dense.size();
        if (restriped) {
            ++restriped_cut;
            if (!inner_template) inner_template = &m;
        } else if (split) {
            ++cut;
        }
        if (moved) ++shifted;
        if (!split && !moved) continue;
        if (runs.empty()) {
            store.delete_marking(m.id);
            continue;
        }
        m.geometry = runs[0];
        store.update_marking(m);
        for (std::size_t i = 1; i < runs.size(); ++i) {
            Marking extra = m;
            extra.id = 0, extra.geometry = runs[i];
            store.insert_marking(extra);
        }
    }
    // The given map's inner lines on the restriped stretch: evenly between the outer ones, one line a
    // metre of the drive, a run wherever the number of lanes stays the same.
    int restriped_added = 0, restriped_m = 0, lanes_before = 0, lanes_after = 0;
    if (!sections.empty()) {
        Marking line;
        if (inner_template) line = *inner_template;
        line.kind = MarkingKind::middle, line.style = MarkingStyle::dashed;
        std::vector<std::vector<LonLat>> open;
        auto flush = [&] {
            for (auto& g : open)
                if (g.size() >= 2) {
                    Marking extra = line;
                    extra.id = 0, extra.geometry = std::move(g);
                    store.insert_marking(extra);
                    ++restriped_added;
                }
            open.clear();
        };
        for (std::size_t k = 0; k < sections.size(); ++k) {
            const CrossSection& c = sections[k];
            if (c.lanes <= 0 || static_cast<int>(open.size()) != c.lanes - 1) flush();
            if (c.lanes <= 0) continue;
            ++restriped_m;
            lanes_before = static_cast<int>(c.inner.size()) + 1, lanes_after = c.lanes;
            const RouteSample r = route_at(route, restripe.from + static_cast<double>(k) + 0.5);
            if (!line.road_id) line.road_id = r.road_id;
            open.resize(static_cast<std::size_t>(c.lanes - 1));
            for (int i = 1; i < c.lanes; ++i) {
                const double o = c.right + (c.left - c.right) * i / c.lanes;
                open[static_cast<std::size_t>(i - 1)].push_back(proj.reverse({r.p.x - std::sin(r.heading) * o, r.p.y + std::cos(r.heading) * o}));
            }
        }
        flush();
    }
    tx.commit();
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    if (faults.restriped_lanes != 0) {
        j["restriped"] = stretch_json(restripe, proj, route);
        j["restriped"]["lanes"] = faults.restriped_lanes;
        j["restriped"]["restriped_m"] = restriped_m;
        j["restriped"]["world_lanes"] = lanes_before, j["restriped"]["map_lanes"] = lanes_after;
        j["restriped"]["lines_cut"] = restriped_cut, j["restriped"]["lines_added"] = restriped_added;
    }
    if (faults.map_shift_m != 0) {
        j["map_shift"] = stretch_json(shift, proj, route);
        j["map_shift"]["metres"] = faults.map_shift_m;
        j["map_shift"]["lines"] = shifted;
    }
    if (!missing.empty()) {
        auto& a = j["map_missing"] = {{"share", faults.map_missing_share}, {"lines", cut}, {"stretches", nlohmann::ordered_json::array()}};
        for (const auto& g : missing) a["stretches"].push_back(stretch_json(g, proj, route));
    }
    return j;
}

} // namespace lanemap::loc::sim
