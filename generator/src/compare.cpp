#include "lanemap/generator/compare.hpp"

#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace lanemap::gen {
namespace {

struct Seg {
    Point2 a, b;
};

// Segments on a hash grid; distance queries up to a bound.
class Index {
public:
    explicit Index(double cell) : cells_(cell) {}
    void add(Point2 a, Point2 b) {
        cells_.insert(a.x, a.y, b.x, b.y, static_cast<int>(segs_.size()));
        segs_.push_back({a, b});
    }
    double distance(Point2 p, double bound) const {
        double best = bound;
        cells_.for_each_near(p.x, p.y, bound, [&](const std::vector<int>& ids) {
            for (int i : ids) best = std::min(best, distance_to_segment(p, segs_[static_cast<std::size_t>(i)].a, segs_[static_cast<std::size_t>(i)].b));
        });
        return best;
    }
    bool empty() const { return segs_.empty(); }

private:
    SegmentCells cells_;
    std::vector<Seg> segs_;
};

struct Side {
    std::vector<Polyline> markings;
    Index markings_index{5.0}, roads_index{15.0};
};

Side load(const Store& s, const LocalProjection& proj) {
    Side side;
    s.for_each_marking([&](const Marking& m) {
        if (m.style == MarkingStyle::none || m.geometry.size() < 2) return;
        Polyline l;
        for (const auto& p : m.geometry) l.push_back(proj.forward(p));
        for (std::size_t i = 1; i < l.size(); ++i) side.markings_index.add(l[i - 1], l[i]);
        side.markings.push_back(std::move(l));
    });
    s.for_each_road([&](const Road& r) {
        for (std::size_t i = 1; i < r.geometry.size(); ++i) side.roads_index.add(proj.forward(r.geometry[i - 1]), proj.forward(r.geometry[i]));
    });
    return side;
}

CompareStats measure(const Side& sampled, const Side& other, double coverage) {
    CompareStats st;
    std::vector<double> d;
    for (const auto& l : sampled.markings) {
        const double len = length(l);
        for (double s = 0; s <= len; s += 1.0) {
            const Point2 p = point_at(l, s);
            if (other.roads_index.distance(p, coverage) >= coverage) {
                ++st.outside;
                continue;
            }
            d.push_back(other.markings_index.distance(p, 50.0));
        }
    }
    st.samples = static_cast<long>(d.size());
    if (d.empty()) return st;
    std::sort(d.begin(), d.end());
    st.median = d[d.size() / 2];
    st.p90 = d[std::min(d.size() - 1, d.size() * 9 / 10)];
    st.within_half_metre = static_cast<double>(std::upper_bound(d.begin(), d.end(), 0.5) - d.begin()) / static_cast<double>(d.size());
    return st;
}

} // namespace

CompareResult compare_maps(const Store& map, const Store& reference, double coverage_m) {
    const Box b = reference.bounds();
    if (!b.valid()) throw InputError("the reference map is empty");
    const LocalProjection proj(LonLat{0.5 * (b.min_lon + b.max_lon), 0.5 * (b.min_lat + b.max_lat)});
    const Side m = load(map, proj), r = load(reference, proj);
    if (m.markings.empty()) throw InputError("the map has no painted markings");
    CompareResult res;
    res.map_to_reference = measure(r, m, coverage_m);
    res.reference_to_map = measure(m, r, coverage_m);
    return res;
}

} // namespace lanemap::gen
