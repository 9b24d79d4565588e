#include "sim_given_map.hpp"

#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/store.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace lanemap::loc::sim {
namespace {

constexpr double kReach = 25.0;  ///< lines this close to the route belong to its road
constexpr double kRamp = 3.0;    ///< a shifted stretch leans in over this many metres each end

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

nlohmann::ordered_json stretch_json(const Stretch& s, const LocalProjection& proj, const std::vector<RouteSample>& route) {
    const LonLat a = proj.reverse(route_at(route, s.from).p), b = proj.reverse(route_at(route, s.to).p);
    return {{"from_m", s.from}, {"to_m", s.to}, {"from", {a.lon, a.lat}}, {"to", {b.lon, b.lat}}};
}

} // namespace

Stretch shift_stretch(const std::vector<RouteSample>& route, double drive_m) {
    // It starts on a straight road the car has driven for a while (40 m of one road within 5
    // degrees): part of a way drawn off the paint, met along the road. Entered through a junction's turn it could not be
    // told from where the car is, by anything the car has.
    const double length = 0.3 * drive_m;
    for (double s = 0.4 * drive_m; s <= 0.7 * drive_m; s += 2.0) {
        const RouteSample here = route_at(route, s);
        bool straight = true;
        for (double b = std::max(0.0, s - 40); b <= s + 10 && straight; b += 2.0) {
            const RouteSample r = route_at(route, b);
            straight = r.road_id == here.road_id && std::fabs(std::remainder(r.heading - here.heading, 2 * 3.141592653589793)) < 5.0 * 3.141592653589793 / 180;
        }
        if (straight) return {s, s + length};
    }
    return {0.4 * drive_m, 0.4 * drive_m + length};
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
    const Stretch shift = shift_stretch(route, drive_m);
    const auto missing = missing_stretches(drive_m, faults.map_missing_share);
    int shifted = 0, cut = 0;
    Transaction tx(store);
    for (Marking& m : markings) {
        bool moved = false;
        std::vector<std::vector<LonLat>> runs(1);
        // Vertices every metre at most, so that the fault starts and ends where its stretch does (a
        // long straight line has two vertices, and moving one would tilt it all).
        std::vector<Point2> dense;
        for (std::size_t i = 0; i < m.geometry.size(); ++i) {
            const Point2 q = proj.forward(m.geometry[i]);
            if (i > 0) {
                const Point2 a = dense.back();
                const int steps = static_cast<int>(std::ceil(std::hypot(q.x - a.x, q.y - a.y) / 1.0));
                for (int k = 1; k < steps; ++k) dense.push_back({a.x + (q.x - a.x) * k / steps, a.y + (q.y - a.y) * k / steps});
            }
            dense.push_back(q);
        }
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
            if (gone) {
                if (!runs.back().empty()) runs.emplace_back();
                continue;
            }
            runs.back().push_back(moved ? proj.reverse(p) : ll);
        }
        std::erase_if(runs, [](const auto& run) { return run.size() < 2; });
        const bool split = runs.size() != 1 || runs[0].size() != dense.size();
        if (split) ++cut;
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
    tx.commit();
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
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
