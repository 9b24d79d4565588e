// Projection and polyline geometry.
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <algorithm>

using namespace lanemap;

namespace {
double dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

double min_distance(const Polyline& line, Point2 p) {
    double d = 1e18;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) d = std::min(d, distance_to_segment(p, line[i], line[i + 1]));
    return d;
}

bool segments_cross(Point2 a, Point2 b, Point2 c, Point2 d) {
    auto orient = [](Point2 p, Point2 q, Point2 r) { return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x); };
    const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
    return ((d1 > 1e-9 && d2 < -1e-9) || (d1 < -1e-9 && d2 > 1e-9)) && ((d3 > 1e-9 && d4 < -1e-9) || (d3 < -1e-9 && d4 > 1e-9));
}

int self_crossings(const Polyline& l) {
    int n = 0;
    for (std::size_t i = 0; i + 1 < l.size(); ++i)
        for (std::size_t j = i + 2; j + 1 < l.size(); ++j) n += segments_cross(l[i], l[i + 1], l[j], l[j + 1]);
    return n;
}
} // namespace

TEST(Projection, RoundTripAndTrueDistances) {
    const LocalProjection proj({9.52, 47.14});
    const LonLat a{9.53, 47.15}, b{9.5312, 47.1503};
    const auto pa = proj.forward(a), pb = proj.forward(b);
    const auto ra = proj.reverse(pa);
    EXPECT_NEAR(ra.lon, a.lon, 1e-10);
    EXPECT_NEAR(ra.lat, a.lat, 1e-10);
    double s12 = 0;
    GeographicLib::Geodesic::WGS84().Inverse(a.lat, a.lon, b.lat, b.lon, s12);
    EXPECT_NEAR(dist(pa, pb), s12, s12 * 2e-6);
    const auto o = proj.forward({9.52, 47.14});
    EXPECT_NEAR(o.x, 0.0, 1e-9);
    EXPECT_NEAR(o.y, 0.0, 1e-9);
}

// LocalProjection computes GeographicLib's transverse Mercator itself near the meridian (fast) and
// hands the rest to GeographicLib: both must agree everywhere, across the antimeridian, near the
// poles and far off the meridian where the hand-over happens.
TEST(Projection, AgreesWithGeographicLib) {
    const GeographicLib::TransverseMercator tm(GeographicLib::Constants::WGS84_a(), GeographicLib::Constants::WGS84_f(), 1.0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_fwd = 0, worst_rev = 0, worst_rev_far = 0;
    for (int i = 0; i < 20000; ++i) {
        const LonLat o{180.0 * u(rng), 89.9 * u(rng)};
        const double reach = i % 3 == 0 ? 0.2 : (i % 3 == 1 ? 5.0 : 60.0); // a city, a country, beyond the hand-over
        LonLat p{o.lon + reach * u(rng), std::clamp(o.lat + reach * u(rng), -89.99, 89.99)};
        if (p.lon > 180) p.lon -= 360;
        if (p.lon < -180) p.lon += 360;
        const LocalProjection proj(o);
        double x0 = 0, y0 = 0, x = 0, y = 0;
        tm.Forward(o.lon, o.lat, o.lon, x0, y0);
        tm.Forward(o.lon, p.lat, p.lon, x, y);
        const Point2 q = proj.forward(p);
        worst_fwd = std::max(worst_fwd, std::hypot(q.x - x, q.y - (y - y0)));
        const LonLat r = proj.reverse(q);
        double dlon = std::fabs(r.lon - p.lon);
        dlon = std::min(dlon, 360.0 - dlon);
        double& w = i % 3 == 2 ? worst_rev_far : worst_rev;
        w = std::max({w, std::fabs(r.lat - p.lat), dlon * std::cos(p.lat * std::numbers::pi / 180)});
    }
    EXPECT_LT(worst_fwd, 1e-8);  // metres
    EXPECT_LT(worst_rev, 1e-12); // degrees (about 0.1 um)
    // Far beyond the hand-over GeographicLib's own round trip is off by up to 4e-11 degrees (4 um).
    EXPECT_LT(worst_rev_far, 1e-9);
}

TEST(Projection, RejectsBadOrigin) {
    EXPECT_THROW(LocalProjection({0, 90}), InputError);
    EXPECT_THROW(LocalProjection({200, 0}), InputError);
}

TEST(Geometry, RemoveDuplicates) {
    const auto out = remove_duplicates({{0, 0}, {0, 0}, {1, 0}, {1, 0.0001}, {2, 0}});
    ASSERT_EQ(out.size(), 3u);
}

TEST(Geometry, OffsetStraightLine) {
    const auto r = offset_polyline({{0, 0}, {10, 0}}, 2.0);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_NEAR(r[0].y, -2.0, 1e-12); // positive offset: to the right of the direction of travel
    const auto l = offset_polyline({{0, 0}, {10, 0}}, -2.0);
    EXPECT_NEAR(l[0].y, 2.0, 1e-12);
}

TEST(Geometry, MiterJoinAtRightAngle) {
    const auto r = offset_polyline({{0, 0}, {10, 0}, {10, 10}}, -1.0); // left side = outside of a left turn? no: inside
    ASSERT_EQ(r.size(), 3u);
    EXPECT_NEAR(r[1].x, 9.0, 1e-9);
    EXPECT_NEAR(r[1].y, 1.0, 1e-9);
    const auto o = offset_polyline({{0, 0}, {10, 0}, {10, 10}}, 1.0);
    EXPECT_NEAR(o[1].x, 11.0, 1e-9);
    EXPECT_NEAR(o[1].y, -1.0, 1e-9);
}

TEST(Geometry, SharpBendIsBevelledAndStaysAtDistance) {
    // A hairpin: 170 degree turn; the outer miter would be ~11x the offset.
    const Polyline line{{0, 0}, {50, 0}, {0, 8}};
    const auto o = offset_polyline(line, -3.0); // outside of the (right) turn is to the left
    for (const auto& p : o) EXPECT_LE(min_distance(line, p), 3.0 * 2.0 + 1e-9);
    EXPECT_EQ(self_crossings(o), 0);
}

TEST(Geometry, NoLoopsOnInnerSideOfTightCurve) {
    // A curve of radius 5 m offset by 8 m to its inside: the raw offset forms a loop.
    Polyline arc;
    for (int i = 0; i <= 36; ++i) {
        const double a = std::numbers::pi * i / 36.0;
        arc.push_back({5 * std::cos(a), 5 * std::sin(a)});
    }
    Polyline line{{20, 0}};
    line.insert(line.end(), arc.begin(), arc.end());
    line.push_back({-20, 0});
    // Counter-clockwise arc: the inside is on the left (negative offset).
    const auto o = offset_polyline(remove_duplicates(line), -8.0);
    EXPECT_EQ(self_crossings(o), 0);
    for (const auto& p : o) EXPECT_GE(min_distance(line, p), 8.0 - 1e-6);
}

TEST(Geometry, ClosedRingStaysClosed) {
    Polyline ring;
    for (int i = 0; i <= 24; ++i) {
        const double a = 2 * std::numbers::pi * (i % 24) / 24.0;
        ring.push_back({25 * std::cos(a), 25 * std::sin(a)});
    }
    const auto o = offset_polyline(ring, 3.0); // counter-clockwise: right is outside
    EXPECT_NEAR(dist(o.front(), o.back()), 0.0, 1e-9);
    for (const auto& p : o) EXPECT_NEAR(std::hypot(p.x, p.y), 28.0, 0.2);
}

TEST(Geometry, LongWayWithZeroLengthSegments) {
    Polyline line;
    for (int i = 0; i < 2000; ++i) {
        // A wiggle whose bends (radius down to ~2 m) are tighter than the offset.
        line.push_back({i * 0.5, 20 * std::sin(i * 0.1)});
        if (i % 7 == 0) line.push_back(line.back()); // duplicate nodes
    }
    const auto clean = remove_duplicates(line);
    const auto o = offset_polyline(clean, 5.25);
    EXPECT_GE(o.size(), 1000u); // inner-side vertices of tight bends go
    EXPECT_EQ(self_crossings(o), 0);
    // Where a fold was cut, the corner may sit up to 10 % inside the offset (the true parallel curve
    // has a cusp there).
    for (const auto& p : o) EXPECT_GE(min_distance(clean, p), 0.9 * 5.25);
}

TEST(Geometry, TwoNodeWay) {
    const auto o = offset_polyline({{0, 0}, {0, 1}}, 1.0);
    ASSERT_EQ(o.size(), 2u);
    EXPECT_NEAR(o[0].x, 1.0, 1e-12);
}

TEST(Geometry, ClipToRect) {
    const auto parts = clip_to_rect({{-5, 5}, {5, 5}, {15, 5}, {15, 6}, {5, 6}, {-5, 6}}, {0, 0}, {10, 10});
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_NEAR(parts[0].front().x, 0.0, 1e-12);
    EXPECT_NEAR(parts[0].back().x, 10.0, 1e-12);
    EXPECT_TRUE(clip_to_rect({{20, 20}, {30, 30}}, {0, 0}, {10, 10}).empty());
}

TEST(Geometry, ShortReversalsRemoved) {
    // A 12 cm step back, as offsetting a 10 cm segment on the inside of a bend leaves.
    const auto out = remove_reversals({{0, 0}, {5, 0}, {4.9, 0.05}, {10, 0}});
    ASSERT_EQ(out.size(), 3u);
    for (std::size_t k = 1; k < out.size(); ++k) EXPECT_GT(out[k].x, out[k - 1].x); // runs on, no step back
    // A real hairpin (long legs) stays.
    EXPECT_EQ(remove_reversals({{0, 0}, {10, 0}, {0, 1}}).size(), 3u);
}

#include "lanemap/map/grid_cells.hpp"

#include <random>
#include <set>

// The grids' cells along a segment: every point of the segment, moved by up to the margin, lies in a
// cell reported once; and a segment across a continent costs cells along it, not its bounding box.
TEST(GridCells, EveryCellWithinTheMarginOnce) {
    std::mt19937 r(1);
    std::uniform_real_distribution<double> u(-50, 50);
    for (int k = 0; k < 3000; ++k) {
        const double ax = u(r), ay = u(r), cell = 0.5 + std::fabs(u(r)) / 10, m = (k % 2) * std::fabs(u(r)) / 20;
        const double bx = k % 7 == 0 ? ax : u(r), by = k % 11 == 0 ? ay : u(r);
        std::set<std::pair<std::int64_t, std::int64_t>> got;
        bool dup = false;
        lanemap::for_each_cell_along(ax, ay, bx, by, cell, m, [&](std::int64_t x, std::int64_t y) { dup |= !got.insert({x, y}).second; });
        ASSERT_FALSE(dup) << k;
        for (int i = 0; i <= 100; ++i)
            for (double ox : {-m, 0.0, m})
                for (double oy : {-m, 0.0, m}) {
                    const double t = i / 100.0, x = ax + t * (bx - ax) + 0.999 * ox, y = ay + t * (by - ay) + 0.999 * oy;
                    ASSERT_TRUE(got.count({lanemap::grid_key(x, cell), lanemap::grid_key(y, cell)})) << k;
                }
    }
    long n = 0;
    lanemap::for_each_cell_along(0, 0, 5e6, 3e6, 2.0, 0.0, [&](std::int64_t, std::int64_t) { ++n; });
    EXPECT_LT(n, 5'000'000); // about (5e6 + 3e6) / 2 cells, not 4e12
}

// The tiles' low zooms: a ring cut to a tile stays closed and inside it, with its area the part inside.
TEST(Geometry, ClipRingToRect) {
    const Polyline square{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
    const auto half = clip_ring_to_rect(square, {0, -5}, {5, 5});
    ASSERT_GE(half.size(), 4u);
    EXPECT_EQ(half.front().x, half.back().x);
    EXPECT_EQ(half.front().y, half.back().y);
    for (const auto& p : half) EXPECT_GE(p.x, 0.0);
    EXPECT_NEAR(twice_signed_area(half) / 2, 2.0, 1e-12) << "the right half of a 2 x 2 square";
    EXPECT_NEAR(twice_signed_area(square) / 2, 4.0, 1e-12) << "counter-clockwise is positive";
    EXPECT_TRUE(clip_ring_to_rect(square, {5, 5}, {6, 6}).empty());
    // An L (concave): cut across both arms, one ring whose area is what lies inside.
    const Polyline ell{{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}, {0, 0}};
    EXPECT_NEAR(std::abs(twice_signed_area(clip_ring_to_rect(ell, {0, 0}, {2, 2}))) / 2, 3.0, 1e-12);
}

TEST(Geometry, SimplifyKeepsTheShapeWithinTheTolerance) {
    Polyline wiggle;
    for (int i = 0; i <= 100; ++i) wiggle.push_back({i * 1.0, 0.05 * std::sin(i * 1.3)});
    const auto flat = simplify(wiggle, 0.1);
    ASSERT_EQ(flat.size(), 2u) << "wiggles under the tolerance go";
    EXPECT_EQ(flat.front().x, 0.0);
    EXPECT_EQ(flat.back().x, 100.0);
    const Polyline corner{{0, 0}, {5, 0.01}, {10, 0}, {10, 5}, {10, 10}};
    const auto kept = simplify(corner, 0.1);
    ASSERT_EQ(kept.size(), 3u);
    EXPECT_EQ(kept[1].x, 10.0);
    EXPECT_EQ(kept[1].y, 0.0);
    for (const auto& p : corner) {
        double d = 1e9;
        for (std::size_t i = 0; i + 1 < kept.size(); ++i) d = std::min(d, distance_to_segment(p, kept[i], kept[i + 1]));
        EXPECT_LE(d, 0.1);
    }
    const Polyline ring{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}};
    const auto r = simplify(ring, 0.5);
    EXPECT_EQ(r.size(), 5u) << "a ring keeps its corners and stays closed";
}
