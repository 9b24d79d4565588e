// Where a two-way road splits into two one-way carriageways (a dual carriageway begins), the lanes run
// on: the node is no junction, and the lines of each carriageway start where the two-way road's end.
#include "network_parts.hpp"

#include <algorithm>
#include <cmath>

namespace lanemap::gen::net {
namespace {

// True where traffic on the edge leaves the node at this end.
bool leaves(const Graph& g, const End& e) {
    const int ow = g.layout_of(e.edge).oneway;
    return ow != 0 && (ow == 1) == e.at_start;
}

Point2 direction(const Graph& g, const End& e, const LocalProjection& proj) {
    const Polyline o = outward_line(g.edges[e.edge], e.at_start, proj, 10.0);
    if (o.size() < 2) return {0, 0};
    const double l = std::hypot(o.back().x, o.back().y);
    return l > 0 ? Point2{o.back().x / l, o.back().y / l} : Point2{0, 0};
}

double cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }

// Where segments a0-a1 and b0-b1 cross strictly inside both (beyond `eps` of either's ends); touching
// and parallel segments do not count.
std::optional<Point2> proper_crossing(Point2 a0, Point2 a1, Point2 b0, Point2 b1, double eps) {
    const double den = cross({a1.x - a0.x, a1.y - a0.y}, {b1.x - b0.x, b1.y - b0.y});
    if (std::fabs(den) < 1e-12) return std::nullopt;
    const double ta = cross({b0.x - a0.x, b0.y - a0.y}, {b1.x - b0.x, b1.y - b0.y}) / den;
    const double tb = cross({b0.x - a0.x, b0.y - a0.y}, {a1.x - a0.x, a1.y - a0.y}) / den;
    if (ta <= eps || ta >= 1 - eps || tb <= eps || tb >= 1 - eps) return std::nullopt;
    return Point2{a0.x + ta * (a1.x - a0.x), a0.y + ta * (a1.y - a0.y)};
}

// The two carriageways seen from the split node: their centrelines outward (the node first), on
// which side each has the other, how far each one's inner line lies from its way, and their sum.
struct Parting {
    Polyline line[2];
    double other_left[2] = {1, 1}; ///< +1 when the other carriageway lies to its left, looking away
    double inner[2] = {0, 0};
    double apart = 0;
    int inner_line[2] = {0, 0}; ///< index of the inner line in each layout's markings
};

// `split_at`: where across the stem (left positive, looking along it into the node) the two parts'
// inner lines start (0: on the stem's way, as where a two-way road splits).
Parting parting_of(const Graph& g, const End ends[2], const LocalProjection& proj, double split_at) {
    Parting p;
    for (int k = 0; k < 2; ++k) {
        p.line[k] = outward_line(g.edges[ends[k].edge], ends[k].at_start, proj, 1e9);
        if (p.line[k].empty() || std::hypot(p.line[k].front().x, p.line[k].front().y) > 1e-6) p.line[k].insert(p.line[k].begin(), Point2{0, 0});
    }
    const Point2 d0 = direction(g, ends[0], proj), d1 = direction(g, ends[1], proj);
    p.other_left[0] = cross(d0, d1) > 0 ? 1.0 : -1.0, p.other_left[1] = cross(d1, d0) > 0 ? 1.0 : -1.0;
    for (int k = 0; k < 2; ++k) {
        double most = -1e300;
        const auto& marks = g.layout_of(ends[k].edge).markings;
        for (std::size_t i = 0; i < marks.size(); ++i) {
            const double outward = ends[k].at_start ? marks[i].offset : -marks[i].offset; // negative: left
            if (-outward * p.other_left[k] > most) most = -outward * p.other_left[k], p.inner_line[k] = static_cast<int>(i);
        }
        p.inner[k] = std::max(0.0, most);
    }
    p.apart = p.inner[0] + p.inner[1];
    for (int k = 0; k < 2; ++k) p.inner[k] -= split_at * p.other_left[k];
    return p;
}

// How far the carriageway's centreline at p lies from the other's.
double separation(const Parting& pt, int k, Point2 p) { return distance_to_polyline(pt.line[1 - k], p); }

// The point at arclength u and the line's left normal there.
Point2 point_and_left_at(const Polyline& line, double u, Point2* left) {
    double acc = 0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const double dx = line[i + 1].x - line[i].x, dy = line[i + 1].y - line[i].y, l = std::hypot(dx, dy);
        if (l < 1e-9) continue;
        if (acc + l >= u || i + 2 == line.size()) {
            const double t = std::clamp((u - acc) / l, 0.0, 1.0);
            *left = {-dy / l, dx / l};
            return {line[i].x + t * dx, line[i].y + t * dy};
        }
        acc += l;
    }
    *left = {0, 1};
    return line.empty() ? Point2{0, 0} : line.back();
}

// A line offset by samples folds over itself on the inside of a sharp bend of its centreline: each
// small loop (two segments within a few of each other crossing) is cut out at the crossing.
void remove_loops(std::vector<Point2>& l) {
    for (std::size_t i = 0; i + 1 < l.size(); ++i)
        for (std::size_t j = i + 2; j + 1 < l.size() && j < i + 24; ++j) {
            const auto x = proper_crossing(l[i], l[i + 1], l[j], l[j + 1], 0.0);
            if (!x) continue;
            l.erase(l.begin() + static_cast<long>(i) + 1, l.begin() + static_cast<long>(j) + 1);
            l.insert(l.begin() + static_cast<long>(i) + 1, *x);
            break;
        }
}

// The two parts of a split leave each other cleanly: apart enough to move, and back in place where
// they run on into another way (a way split); at a junction or a dead end they stop anyway.
// `whole`: both parts have parted 30 m before their far end where that is no way split (a lane split:
// the junction there trims lines that do not move, and a short part would still be moving).
bool parts_cleanly(const Graph& g, const CarriagewaySplit& s, const LocalProjection& at, bool whole) {
    const End parts[2] = {s.away, s.towards};
    const Parting pt = parting_of(g, parts, at, s.split_at);
    if (pt.apart < 0.5) return false;
    for (int k = 0; k < 2; ++k) {
        if (pt.line[k].size() < 2) return false;
        const Edge& e = g.edges[parts[k].edge];
        const auto far = g.at_node.find(parts[k].at_start ? e.to : e.from);
        const bool runs_on = far != g.at_node.end() && far->second.size() == 2;
        if (runs_on && separation(pt, k, pt.line[k].back()) < pt.apart + 0.5) return false;
        if (whole && !runs_on && separation(pt, k, point_at(pt.line[k], std::max(0.0, length(pt.line[k]) - 30.0))) < pt.apart + 0.5) return false;
    }
    return true;
}

// A line's points in the node's frame, outward from the node (`at_start`: its road starts there;
// pass the opposite to get them towards the node).
std::vector<Point2> outward_points(const Marking& m, bool at_start, const LocalProjection& proj) {
    std::vector<Point2> l;
    for (const LonLat& ll : m.geometry) l.push_back(proj.forward(ll));
    if (!at_start) std::reverse(l.begin(), l.end());
    return l;
}

// The line's geometry from points in the node's frame ordered as outward_points gave them.
void set_outward(Marking& m, std::vector<Point2> pts, bool at_start, const LocalProjection& proj) {
    if (!at_start) std::reverse(pts.begin(), pts.end());
    m.geometry.clear();
    for (const Point2& p : pts) m.geometry.push_back(proj.reverse(p));
}

// The stem's lines beyond the parts' at a widening split start, at the node, from the outermost line
// that goes on from the parts on their side, and reach their own place across the stem in a taper
// (taper_length of the distance between the two), as the lines at a way split that adds lanes do.
void widen_stem(const Graph& g, const CarriagewaySplit& s, std::vector<Marking>& stem, const LocalProjection& proj) {
    const End& t = s.two_way;
    auto lateral_of = [&](const Marking& m) { return t.at_start ? m.offset : -m.offset; };
    auto local_line = [&](const Marking& m) { return outward_points(m, t.at_start, proj); };
    std::optional<Point2> from_left, from_right; // where the outermost lines that go on start
    for (const Marking& m : stem) {
        if (m.geometry.size() < 2) continue;
        if (std::fabs(lateral_of(m) - s.outer_left) < 0.01) from_left = local_line(m).front();
        if (std::fabs(lateral_of(m) - s.outer_right) < 0.01) from_right = local_line(m).front();
    }
    const double stem_length = edge_length(g.edges[t.edge]);
    for (Marking& m : stem) {
        const double l = lateral_of(m);
        const bool left = l > s.outer_left + 0.01, right = l < s.outer_right - 0.01;
        const std::optional<Point2>& from = left ? from_left : from_right;
        if ((!left && !right) || !from || m.geometry.size() < 2) continue;
        const double reach = std::min(taper_length(std::fabs(l - (left ? s.outer_left : s.outer_right))), 0.4 * stem_length);
        const std::vector<Point2> line = local_line(m);
        if (length(line) <= reach) continue;
        std::vector<Point2> tapered{*from, point_at(line, reach)};
        for (const Point2& p : line)
            if (arclength_of(line, p) > reach + 0.01) tapered.push_back(p);
        set_outward(m, std::move(tapered), t.at_start, proj);
    }
}

} // namespace

std::optional<CarriagewaySplit> carriageway_split(const Graph& g, std::int64_t node, const std::vector<End>& ends) {
    if (ends.size() != 3) return std::nullopt;
    int two_way = -1;
    for (int k = 0; k < 3; ++k) {
        const End& e = ends[static_cast<std::size_t>(k)];
        if (g.ways[g.edges[e.edge].way].roundabout) return std::nullopt;
        if (g.layout_of(e.edge).oneway == 0) {
            if (two_way >= 0) return std::nullopt;
            two_way = k;
        }
    }
    if (two_way < 0) return std::nullopt;
    const End& t = ends[static_cast<std::size_t>(two_way)];
    const End& a = ends[static_cast<std::size_t>((two_way + 1) % 3)];
    const End& b = ends[static_cast<std::size_t>((two_way + 2) % 3)];
    const LaneLayout& tl = g.layout_of(t.edge);
    if (tl.forward < 1 || tl.backward < 1 || leaves(g, a) == leaves(g, b)) return std::nullopt;
    CarriagewaySplit s{node, t, leaves(g, a) ? a : b, leaves(g, a) ? b : a};
    // The lanes run on: the two-way road's lanes towards the node are the leaving carriageway's, its
    // lanes away from it the arriving one's (a split that adds or drops lanes stays a junction).
    auto motor = [](const LaneLayout& l) { return l.forward + l.backward + l.both_ways; };
    const int toward_node = t.at_start ? tl.backward : tl.forward, from_node = t.at_start ? tl.forward : tl.backward;
    if (tl.both_ways != 0 || motor(g.layout_of(s.away.edge)) != toward_node || motor(g.layout_of(s.towards.edge)) != from_node) return std::nullopt;
    const Edge& te = g.edges[t.edge];
    const LocalProjection at(t.at_start ? te.coords.front() : te.coords.back());
    const Point2 dt = direction(g, t, at), d_out = direction(g, s.away, at), d_in = direction(g, s.towards, at);
    const Point2 travel{-dt.x, -dt.y}; // through the node, coming from the two-way road
    // Both carriageways carry the road on (within 45 degrees) and part at a fine angle.
    if (degrees_between(travel, d_out) > 45.0 || degrees_between(travel, d_in) > 45.0 || degrees_between(d_out, d_in) > 60.0) return std::nullopt;
    // The carriageway going on lies on the side where the two-way road's lanes towards the node are
    // (the right where traffic keeps right): otherwise this is no split but two roads crossing over.
    double side = 0;
    int n = 0;
    const Direction toward = t.at_start ? Direction::backward : Direction::forward;
    for (std::size_t i = 0; i < tl.lanes.size() && i + 1 < tl.markings.size(); ++i)
        if (tl.lanes[i].direction == toward && tl.lanes[i].type != LaneType::parking)
            side += 0.5 * (tl.markings[i].offset + tl.markings[i + 1].offset), ++n;
    if (n == 0) return std::nullopt;
    const double right_of_travel = (side / n) * (t.at_start ? -1.0 : 1.0); // > 0: on the right
    const bool away_is_right = cross(travel, d_out) < cross(travel, d_in);
    if ((right_of_travel > 0) != away_is_right) return std::nullopt;
    return parts_cleanly(g, s, at, false) ? std::optional(s) : std::nullopt;
}

std::optional<CarriagewaySplit> lane_split(const Graph& g, std::int64_t node, const std::vector<End>& ends) {
    if (ends.size() != 3) return std::nullopt;
    bool leaving[3];
    for (int k = 0; k < 3; ++k) {
        const End& e = ends[static_cast<std::size_t>(k)];
        if (g.ways[g.edges[e.edge].way].roundabout || g.layout_of(e.edge).oneway == 0) return std::nullopt;
        leaving[k] = leaves(g, e);
    }
    // The stem: the end whose traffic flows the other way from the two parts' (in where they leave).
    int stem = -1;
    for (int k = 0; k < 3; ++k)
        if (leaving[k] != leaving[(k + 1) % 3] && leaving[k] != leaving[(k + 2) % 3]) stem = k;
    if (stem < 0) return std::nullopt;
    const End& t = ends[static_cast<std::size_t>(stem)];
    const End& a = ends[static_cast<std::size_t>((stem + 1) % 3)];
    const End& b = ends[static_cast<std::size_t>((stem + 2) % 3)];
    const LaneLayout& tl = g.layout_of(t.edge);
    const LaneLayout& al = g.layout_of(a.edge);
    const LaneLayout& bl = g.layout_of(b.edge);
    // The lanes run on: the parts' lanes side by side are the stem's, or the middle ones of a wider stem.
    if (al.lanes.empty() || bl.lanes.empty() || al.lanes.size() + bl.lanes.size() > tl.lanes.size()) return std::nullopt;
    const std::size_t extra = tl.lanes.size() - al.lanes.size() - bl.lanes.size();
    // Only two roads of one kind widen into the stem (a motorway's two halves at a toll plaza); a link
    // beside a wider road is a slip road, which a junction or the fork rule takes.
    if (extra > 0 && g.ways[g.edges[a.edge].way].proto.highway != g.ways[g.edges[b.edge].way].proto.highway) return std::nullopt;
    if (tl.markings.size() != tl.lanes.size() + 1) return std::nullopt;
    // Lines placed off the way (placement=*) are not moved here: such a node stays a junction.
    for (const End* e : {&t, &a, &b}) {
        const Edge& ed = g.edges[e->edge];
        if (std::fabs(placement_shift(g.layout_of(e->edge), e->at_start ? ed.way_s0 : ed.way_s1, g.way_length[ed.way])) > 0.01) return std::nullopt;
    }
    const Edge& te = g.edges[t.edge];
    const LocalProjection at(t.at_start ? te.coords.front() : te.coords.back());
    const Point2 dt = direction(g, t, at), da = direction(g, a, at), db = direction(g, b, at);
    const Point2 travel{-dt.x, -dt.y}; // through the node, coming from the stem
    if (degrees_between(travel, da) > 45.0 || degrees_between(travel, db) > 45.0 || degrees_between(da, db) > 45.0) return std::nullopt;
    const bool a_left = cross(travel, da) > cross(travel, db);
    const End& left = a_left ? a : b;
    const End& right = a_left ? b : a;
    // The left part takes the stem's left lanes: its inner line starts on the stem's line after them.
    std::vector<double> lateral; // the stem's lines, left positive looking into the node, left first
    for (const auto& m : tl.markings) lateral.push_back(t.at_start ? m.offset : -m.offset);
    std::sort(lateral.rbegin(), lateral.rend());
    const std::size_t n_left = g.layout_of(left.edge).lanes.size();
    // A stem with lanes more than the parts' (a toll plaza's booths): the parts' lines go on in its
    // middle, the lanes beyond them widen out on both sides (half each, the odd one on the right).
    const std::size_t n_right = g.layout_of(right.edge).lanes.size(), first = extra / 2;
    CarriagewaySplit s{node, t, left, right, lateral[first + n_left], false};
    s.widens = extra > 0;
    s.outer_left = lateral[first], s.outer_right = lateral[first + n_left + n_right];
    return parts_cleanly(g, s, at, true) ? std::optional(s) : std::nullopt;
}

void open_carriageway_splits(const Graph& g, const std::vector<int>& built_of, BuiltNetwork& out) {
    for (const CarriagewaySplit& s : g.splits) {
        const Edge& te = g.edges[s.two_way.edge];
        const LocalProjection proj(s.two_way.at_start ? te.coords.front() : te.coords.back());
        const End ends[2] = {s.away, s.towards};
        if (built_of[ends[0].edge] < 0 || built_of[ends[1].edge] < 0) continue;
        const Parting pt = parting_of(g, ends, proj, s.split_at);
        auto& two_way_marks = out.roads[static_cast<std::size_t>(built_of[s.two_way.edge])].markings;
        for (int k = 0; k < 2; ++k) {
            const Polyline& own = pt.line[k];
            auto& marks = out.roads[static_cast<std::size_t>(built_of[ends[k].edge])].markings;
            // Where the lines move: from the node to where the ways have parted.
            double zone = 0;
            const double own_length = length(own);
            for (double u = 0; u < own_length; u += 1.0) {
                if (separation(pt, k, point_at(own, u)) >= pt.apart) break;
                zone = u + 1.0;
            }
            // Both inner lines would run on one another until the ways part: the second carriageway's
            // starts where they have.
            auto second_inner = [&](const Marking& m) { return k == 1 && m.position == pt.inner_line[1]; };
            for (Marking& m : marks) {
                if (m.geometry.size() < 2) continue;
                // Outward from the node; lateral position left positive, as the layout puts it.
                const std::vector<Point2> line = outward_points(m, ends[k].at_start, proj);
                const double lateral = ends[k].at_start ? -m.offset : m.offset;
                const double from = arclength_of(own, line.front()), to = std::min(arclength_of(own, line.back()), zone);
                const bool starts_late = second_inner(m);
                std::vector<Point2> out_line;
                for (int step = 0; from + 2.0 * (step - 1) < to; ++step) {
                    const double u = std::min(from + 2.0 * step, to); // the last at the zone's end, where the second inner line starts
                    Point2 n;
                    const Point2 c = point_and_left_at(own, u, &n);
                    const double shift = pt.inner[k] * std::max(0.0, 1.0 - separation(pt, k, c) / pt.apart);
                    if (starts_late && shift > 0) continue;
                    const double l = lateral - shift * pt.other_left[k];
                    out_line.push_back({c.x + n.x * l, c.y + n.y * l});
                }
                for (const Point2& q : line)
                    if (arclength_of(own, q) > to + 0.01) out_line.push_back(q);
                if (out_line.size() < 2) {
                    m.geometry.clear();
                    continue;
                }
                remove_loops(out_line);
                set_outward(m, std::move(out_line), ends[k].at_start, proj);
            }
            marks.erase(std::remove_if(marks.begin(), marks.end(), [](const Marking& m) { return m.geometry.empty(); }), marks.end());
            // A line that goes on from one of the two-way road's starts where that one ends: on the
            // inside of a bend the two would overlap, so both end where they cross; outside it the
            // line starts at the other's end.
            for (Marking& m : marks) {
                if (m.geometry.size() < 2 || second_inner(m)) continue; // starts where the ways part
                std::vector<Point2> bl = outward_points(m, ends[k].at_start, proj);
                // The two-way road's line that this one continues: the same place across the road at
                // the node (left positive, looking along the traffic through the split), within a metre.
                const double here = (ends[k].at_start ? -m.offset : m.offset) - pt.inner[k] * pt.other_left[k];
                double best = 1.0;
                Marking* match = nullptr;
                for (Marking& t : two_way_marks) {
                    if (t.geometry.size() < 2) continue;
                    const double there = s.two_way.at_start ? t.offset : -t.offset;
                    if (std::fabs(there - here) < best) best = std::fabs(there - here), match = &t;
                }
                if (!match) continue;
                std::vector<Point2> tl = outward_points(*match, !s.two_way.at_start, proj); // towards the node
                bool cut = false;
                for (std::size_t i = tl.size() - 1; i-- > 0 && i + 4 > tl.size() && !cut;)
                    for (std::size_t j = 0; j + 1 < bl.size() && j < 3 && !cut; ++j) {
                        const auto x = proper_crossing(tl[i], tl[i + 1], bl[j], bl[j + 1], 1e-9);
                        if (!x) continue;
                        tl.resize(i + 1), tl.push_back(*x);
                        bl.erase(bl.begin(), bl.begin() + static_cast<long>(j) + 1), bl.insert(bl.begin(), *x);
                        cut = true;
                    }
                if (!cut) bl.front() = tl.back(); // outside a bend: a bevel from the one end to the other
                set_outward(*match, std::move(tl), !s.two_way.at_start, proj);
                set_outward(m, std::move(bl), ends[k].at_start, proj);
            }
        }
        if (s.widens) widen_stem(g, s, two_way_marks, proj);
        ++(s.two_way_stem ? out.carriageway_splits : out.lane_splits);
    }
}

} // namespace lanemap::gen::net
