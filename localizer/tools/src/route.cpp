#include "lanemap/localizer/route.hpp"

#include "lanemap/localizer/angles.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/layout_json.hpp"
#include "lanemap/map/store.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <random>

namespace lanemap::loc {
namespace {


struct LaneRef {
    double offset; ///< centre offset from the way, metres, negative left
    double width;
};

struct Edge {
    std::int64_t road_id;
    std::int64_t from, to;             ///< nodes in the driving direction
    std::vector<Point2> line;          ///< the way's line in the driving direction
    std::vector<LaneRef> lanes;        ///< right to left in the driving direction; offsets for `line`
    double length;
};

double polyline_length(const std::vector<Point2>& l) {
    double s = 0;
    for (std::size_t i = 1; i < l.size(); ++i) s += std::hypot(l[i].x - l[i - 1].x, l[i].y - l[i - 1].y);
    return s;
}

std::vector<Edge> build_edges(const Store& store, const LocalProjection& proj) {
    std::vector<Edge> edges;
    store.for_each_road([&](const Road& r) {
        if (r.geometry.size() < 2) return;
        const LaneLayout lay = r.layout_json.empty() ? r.layout : layout_from_json(r.layout_json);
        if (lay.markings.size() != lay.lanes.size() + 1) return;
        std::vector<Point2> line;
        for (const auto& p : r.geometry) line.push_back(proj.forward(p));
        const double len = polyline_length(line);
        if (len < 1.0) return;
        Edge fwd{r.id, r.from_node, r.to_node, line, {}, len}, bwd{r.id, r.to_node, r.from_node, line, {}, len};
        std::reverse(bwd.line.begin(), bwd.line.end());
        // Lanes are listed left to right along the way; keep them right to left per direction.
        for (std::size_t i = lay.lanes.size(); i-- > 0;) {
            const auto& lane = lay.lanes[i];
            if (lane.type != LaneType::travel) continue;
            const double off = 0.5 * (lay.markings[i].offset + lay.markings[i + 1].offset);
            if (lane.direction == Direction::forward || lane.direction == Direction::both) fwd.lanes.push_back({off, lane.width});
        }
        for (std::size_t i = 0; i < lay.lanes.size(); ++i) {
            const auto& lane = lay.lanes[i];
            if (lane.type != LaneType::travel) continue;
            // Reversed, left becomes right: the offset changes sign.
            const double off = -0.5 * (lay.markings[i].offset + lay.markings[i + 1].offset);
            if (lane.direction == Direction::backward || lane.direction == Direction::both) bwd.lanes.push_back({off, lane.width});
        }
        if (!fwd.lanes.empty()) edges.push_back(std::move(fwd));
        if (!bwd.lanes.empty()) edges.push_back(std::move(bwd));
    });
    if (edges.empty()) throw InputError("the map has no drivable lanes to simulate on");
    return edges;
}

double edge_heading_at(const Edge& e, bool start) {
    const auto& l = e.line;
    const Point2 a = start ? l[0] : l[l.size() - 2], b = start ? l[1] : l.back();
    return std::atan2(b.y - a.y, b.x - a.x);
}

// Points of an edge at lane offsets varying along it (lane changes), every step metres.
void sample_edge(const Edge& e, double off0, double off1, double change_at, double change_len, double step, std::vector<Point2>& out,
                 std::vector<double>& widths, double w0, double w1, std::vector<int>& lanes, int lane0, int lane1) {
    const auto& l = e.line;
    double s0 = 0;
    for (std::size_t i = 1; i < l.size(); ++i) {
        const double dx = l[i].x - l[i - 1].x, dy = l[i].y - l[i - 1].y, len = std::hypot(dx, dy);
        if (len <= 0) continue;
        const double nx = -dy / len, ny = dx / len; // left normal
        for (double t = std::fmod(step - std::fmod(s0, step), step); t < len; t += step) {
            const double s = s0 + t;
            double a = change_len > 0 ? std::clamp((s - change_at) / change_len, 0.0, 1.0) : 0.0;
            a = a * a * (3 - 2 * a);
            const double off = off0 + a * (off1 - off0);
            out.push_back({l[i - 1].x + dx * t / len - off * nx, l[i - 1].y + dy * t / len - off * ny});
            widths.push_back(a < 0.5 ? w0 : w1);
            lanes.push_back(a < 0.5 ? lane0 : lane1);
        }
        s0 += len;
    }
}

std::vector<std::size_t> shortest_edges(const std::vector<Edge>& edges, std::int64_t from, std::int64_t to) {
    std::map<std::int64_t, std::vector<std::size_t>> out_of;
    for (std::size_t i = 0; i < edges.size(); ++i) out_of[edges[i].from].push_back(i);
    std::map<std::int64_t, double> dist;
    std::map<std::int64_t, std::size_t> via;
    using Item = std::pair<double, std::int64_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    dist[from] = 0;
    q.push({0, from});
    while (!q.empty()) {
        const auto [d, n] = q.top();
        q.pop();
        if (d > dist[n]) continue;
        if (n == to) break;
        for (std::size_t i : out_of[n]) {
            const double nd = d + edges[i].length;
            const auto it = dist.find(edges[i].to);
            if (it == dist.end() || nd < it->second) dist[edges[i].to] = nd, via[edges[i].to] = i, q.push({nd, edges[i].to});
        }
    }
    if (!dist.count(to)) return {};
    std::vector<std::size_t> path;
    for (std::int64_t n = to; n != from; n = edges[via[n]].from) path.push_back(via[n]);
    std::reverse(path.begin(), path.end());
    return path;
}

} // namespace

RouteSample route_at(const std::vector<RouteSample>& route, double s) {
    if (route.empty()) return {};
    if (s <= route.front().s) return route.front();
    if (s >= route.back().s) return route.back();
    const auto it = std::lower_bound(route.begin(), route.end(), s, [](const RouteSample& r, double v) { return r.s < v; });
    const auto& b = *it;
    const auto& a = *(it - 1);
    const double t = (s - a.s) / std::max(b.s - a.s, 1e-9);
    RouteSample r = t < 0.5 ? a : b;
    r.p = {a.p.x + t * (b.p.x - a.p.x), a.p.y + t * (b.p.y - a.p.y)};
    r.s = s;
    r.heading = a.heading + t * wrap_pi(b.heading - a.heading);
    r.speed = a.speed + t * (b.speed - a.speed);
    r.curvature = a.curvature + t * (b.curvature - a.curvature);
    return r;
}

std::vector<RouteSample> plan_route(const Store& store, const LocalProjection& proj, const RouteOptions& o) {
    const auto edges = build_edges(store, proj);
    std::mt19937_64 rng(o.seed);
    std::vector<std::size_t> seq;
    if (!o.waypoints.empty()) {
        if (o.waypoints.size() < 2) throw InputError("--route needs at least two points");
        // Nearest node to each waypoint, then shortest paths between them.
        std::vector<std::int64_t> nodes;
        for (const auto& w : o.waypoints) {
            const Point2 p = proj.forward(w);
            double best = std::numeric_limits<double>::max();
            std::int64_t node = 0;
            for (const auto& e : edges)
                for (const auto& [n, q] : {std::pair{e.from, e.line.front()}, std::pair{e.to, e.line.back()}})
                    if (const double d = std::hypot(q.x - p.x, q.y - p.y); d < best) best = d, node = n;
            if (best > 200) throw InputError("route point " + std::to_string(w.lat) + "," + std::to_string(w.lon) + " is " + std::to_string(static_cast<int>(best)) + " m from any road");
            nodes.push_back(node);
        }
        for (std::size_t i = 1; i < nodes.size(); ++i) {
            if (nodes[i] == nodes[i - 1]) continue;
            const auto part = shortest_edges(edges, nodes[i - 1], nodes[i]);
            if (part.empty()) throw InputError("no drivable path between route points " + std::to_string(i) + " and " + std::to_string(i + 1));
            seq.insert(seq.end(), part.begin(), part.end());
        }
        if (seq.empty()) throw InputError("the route points lie at one junction");
    } else {
        // A random drive: start on a long road, at each node prefer going straight on and avoid roads
        // already driven. Maps with dead ends (a clipped extract, an HD map of a few streets) get
        // several tries and the longest drive.
        std::vector<std::size_t> order(edges.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return edges[a].length > edges[b].length; });
        std::map<std::int64_t, std::vector<std::size_t>> out_of;
        for (std::size_t i = 0; i < edges.size(); ++i) out_of[edges[i].from].push_back(i);
        double best_total = -1;
        for (int attempt = 0; attempt < 30 && best_total < o.length_m + 50; ++attempt) {
            std::vector<std::size_t> walk;
            std::vector<int> used(edges.size(), 0);
            std::size_t cur = attempt == 0 ? order[rng() % std::min<std::size_t>(order.size(), 5)] : static_cast<std::size_t>(rng() % edges.size());
            double total = 0;
            while (total < o.length_m + 50 && walk.size() < 10000) {
                walk.push_back(cur);
                ++used[cur];
                total += edges[cur].length;
                std::vector<std::size_t> next;
                std::vector<double> weight;
                for (std::size_t i : out_of[edges[cur].to]) {
                    if (edges[i].road_id == edges[cur].road_id && out_of[edges[cur].to].size() > 1) continue; // no U-turn unless dead end
                    const double turn = wrap_pi(edge_heading_at(edges[i], true) - edge_heading_at(edges[cur], false));
                    next.push_back(i);
                    weight.push_back(std::exp(-2.0 * std::fabs(turn)) / (1.0 + 4.0 * used[i]));
                }
                if (next.empty()) break;
                std::discrete_distribution<std::size_t> pick(weight.begin(), weight.end());
                cur = next[pick(rng)];
            }
            if (total > best_total) best_total = total, seq = walk;
        }
    }
    // Lane centre points along the sequence, lane changes on multi-lane edges.
    std::vector<Point2> pts;
    std::vector<double> widths;
    std::vector<int> lanes;
    std::vector<std::int64_t> roads;
    int rank = 0;
    std::uniform_real_distribution<double> u01(0, 1);
    for (std::size_t k : seq) {
        const auto& e = edges[k];
        const int n = static_cast<int>(e.lanes.size());
        int r0 = std::min(rank, n - 1), r1 = r0;
        double at = 0, len = 0;
        if (n >= 2 && e.length > 80 && u01(rng) < o.lane_change_probability) {
            r1 = r0 == 0 ? 1 : r0 - 1;
            len = 40, at = 0.5 * (e.length - len);
        }
        sample_edge(e, e.lanes[static_cast<std::size_t>(r0)].offset, e.lanes[static_cast<std::size_t>(r1)].offset, at, len, 0.5, pts, widths,
                    e.lanes[static_cast<std::size_t>(r0)].width, e.lanes[static_cast<std::size_t>(r1)].width, lanes, r0, r1);
        roads.resize(pts.size(), e.road_id);
        rank = r1;
    }
    if (pts.size() < 10) throw InputError("the drive is too short");
    // Smooth through junction corners (a 6 m moving average), then resample at 0.5 m.
    std::vector<Point2> sm(pts.size());
    const int half = 6;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        double x = 0, y = 0;
        int c = 0;
        for (int k = -half; k <= half; ++k) {
            const long j = static_cast<long>(i) + k;
            if (j < 0 || j >= static_cast<long>(pts.size())) continue;
            x += pts[static_cast<std::size_t>(j)].x, y += pts[static_cast<std::size_t>(j)].y, ++c;
        }
        sm[i] = {x / c, y / c};
    }
    std::vector<RouteSample> route;
    double s = 0;
    for (std::size_t i = 0; i < sm.size(); ++i) {
        if (i > 0) {
            const double d = std::hypot(sm[i].x - sm[i - 1].x, sm[i].y - sm[i - 1].y);
            if (d < 1e-3) continue;
            s += d;
        }
        RouteSample r;
        r.p = sm[i], r.s = s, r.lane_width = widths[i], r.lane = lanes[i], r.road_id = roads[i];
        route.push_back(r);
    }
    for (std::size_t i = 0; i < route.size(); ++i) {
        const auto& a = route[i == 0 ? 0 : i - 1].p;
        const auto& b = route[std::min(i + 1, route.size() - 1)].p;
        route[i].heading = std::atan2(b.y - a.y, b.x - a.x);
    }
    for (std::size_t i = 1; i + 1 < route.size(); ++i) {
        route[i].curvature = wrap_pi(route[i + 1].heading - route[i - 1].heading) / std::max(route[i + 1].s - route[i - 1].s, 1e-6);
    }
    // Speed: cruise, slower in curves (smoothed curvature), accel limits both ways.
    for (auto& r : route) r.speed = std::min(o.cruise_speed, std::sqrt(o.max_lateral_accel / std::max(std::fabs(r.curvature), 1e-6)));
    route.front().speed = std::min(route.front().speed, 6.0);
    for (std::size_t i = 1; i < route.size(); ++i)
        route[i].speed = std::min(route[i].speed, std::sqrt(route[i - 1].speed * route[i - 1].speed + 2 * o.max_accel * (route[i].s - route[i - 1].s)));
    for (std::size_t i = route.size() - 1; i-- > 0;)
        route[i].speed = std::min(route[i].speed, std::sqrt(route[i + 1].speed * route[i + 1].speed + 2 * o.max_accel * (route[i + 1].s - route[i].s)));
    for (auto& r : route) r.speed = std::max(r.speed, 2.0);
    return route;
}

} // namespace lanemap::loc
