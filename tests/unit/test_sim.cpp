// The simulator's scene pieces on cases with known answers: shadows thrown by the sun, the map-error
// field's size, paint with its dash pattern and its wear; where a given map's shifted stretch lies.
#include "sim_given_map.hpp"
#include "sim_noise.hpp"
#include "sim_paint.hpp"
#include "sim_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace lanemap;
using namespace lanemap::loc::sim;

TEST(Sim, ABoxThrowsItsShadowAwayFromTheSun) {
    Sun sun;
    const double up = 45 * 3.14159265358979323846 / 180;
    sun.dir = {std::cos(up), 0, std::sin(up)}; // in the east, 45 degrees up: shadows fall west, as long as tall
    const Solid pole{Solid::Kind::pole, {0, 0}, 0, 0.2, 0.2, 5.0, 0, 150, 0};
    EXPECT_TRUE(in_shadow(pole, sun, {-0.05, 0}));
    EXPECT_TRUE(in_shadow(pole, sun, {-4.9, 0.05}));
    EXPECT_FALSE(in_shadow(pole, sun, {-5.3, 0}));  // beyond the top's shadow
    EXPECT_FALSE(in_shadow(pole, sun, {1.0, 0}));   // on the sun's side
    EXPECT_FALSE(in_shadow(pole, sun, {-2.0, 0.3})); // beside the streak
    const Point2 off = sun.shadow_of_height(2.0);
    EXPECT_NEAR(off.x, -2.0, 1e-9);
    EXPECT_NEAR(off.y, 0.0, 1e-9);
}

TEST(Sim, MapErrorFieldHasTheRmsAskedForAndIsSmooth) {
    const DisplacementField f(0.3, 60.0, 7);
    double ss = 0, step = 0;
    int n = 0;
    for (int i = 0; i < 200; ++i)
        for (int j = 0; j < 200; ++j) {
            const Point2 p{i * 13.7, j * 11.3};
            const Point2 d = f(p), e = f(Point2{p.x + 1.0, p.y});
            ss += d.x * d.x + d.y * d.y, ++n;
            step = std::max(step, std::hypot(e.x - d.x, e.y - d.y));
        }
    EXPECT_NEAR(std::sqrt(ss / n), 0.3, 0.06);
    EXPECT_LT(step, 0.05); // a metre further it has moved by centimetres: a bend, not noise
    const DisplacementField none(0.0, 60.0, 7);
    EXPECT_EQ(none(Point2{5, 5}).x, 0.0);
}

TEST(Sim, DashedPaintFollowsItsPatternAndWearTakesPatches) {
    // One dashed line along x, 200 m, 0.12 m wide, in Germany's town pattern (3 m of paint, 6 m gap).
    PaintSeg seg;
    seg.a = {0, 0}, seg.b = {200, 0}, seg.width = 0.12, seg.dashed = true, seg.key = 3;
    PaintIndex fresh({seg}, DashPattern{3.0, 6.0}, false, 1);
    EXPECT_GT(fresh.at(1.5, 0, 0.01).cover, 0.99);  // in the first dash
    EXPECT_LT(fresh.at(6.0, 0, 0.01).cover, 0.01);  // in the gap after it
    EXPECT_GT(fresh.at(10.5, 0, 0.01).cover, 0.99); // the next dash, 9 m on
    EXPECT_LT(fresh.at(1.5, 0.2, 0.01).cover, 0.01); // beside the line
    // A much worn line keeps some of its paint and loses some, in patches.
    seg.dashed = false, seg.look.wear = 0.35;
    PaintIndex worn({seg}, DashPattern{3.0, 6.0}, true, 1);
    int kept = 0, n = 0;
    for (double x = 0.5; x < 199.5; x += 0.25, ++n) kept += worn.at(x, 0, 0.01).cover > 0.5;
    EXPECT_GT(kept, n / 4);
    EXPECT_LT(kept, n);
}

TEST(Sim, LineErrorMovesEachLineOffItsMapLine) {
    PaintSeg seg;
    seg.a = {0, 0}, seg.b = {200, 0}, seg.width = 0.12, seg.key = 11;
    // The middle of the painted strip across the line at x, metres from the map line.
    auto centre = [](const PaintIndex& p, double x) {
        double sum = 0;
        int n = 0;
        for (double y = -1.5; y <= 1.5; y += 0.005)
            if (p.at(x, y, 0.01).cover > 0.99) sum += y, ++n;
        return n ? sum / n : 1e9;
    };
    const PaintIndex exact({seg}, DashPattern{}, false, 1, 0.0);
    EXPECT_NEAR(centre(exact, 100), 0.0, 0.005);
    const PaintIndex off({seg}, DashPattern{}, false, 1, 0.3);
    const double c0 = centre(off, 20), c1 = centre(off, 180);
    EXPECT_LT(std::fabs(c0), 1.0);
    EXPECT_GT(std::fabs(c0), 0.01);
    EXPECT_GT(std::fabs(c1 - c0), 0.005); // part of the error wanders along the line
}

namespace {
// A straight drive east along one road, a sample every metre.
std::vector<lanemap::loc::RouteSample> straight_route(double metres) {
    std::vector<lanemap::loc::RouteSample> r;
    for (double s = 0; s <= metres; s += 1.0) {
        lanemap::loc::RouteSample q;
        q.p = {s, 0}, q.s = s, q.road_id = 7;
        r.push_back(q);
    }
    return r;
}
} // namespace

TEST(Sim, ShiftedStretchLiesWhereTheMapHasLines) {
    const auto route = straight_route(250);
    // Painted everywhere: between 40 and 70 % of the drive, 30 % of it long.
    const std::vector<char> all(250, 1);
    const Stretch a = shift_stretch(route, 250, all);
    EXPECT_GE(a.from, 100.0);
    EXPECT_LE(a.from, 175.0);
    EXPECT_NEAR(a.to - a.from, 75.0, 1e-9);
    // Lines only over the last 90 m (a surveyed map whose first streets are drawn with kerbs only):
    // the stretch starts where they do, not on the unpainted road where it would shift nothing.
    std::vector<char> late(250, 0);
    for (std::size_t k = 160; k < late.size(); ++k) late[k] = 1;
    const Stretch b = shift_stretch(route, 250, late);
    EXPECT_GE(b.from, 160.0);
    EXPECT_LE(b.to, 250.0);
    // No lines anywhere: no stretch (nothing is shifted, and the log says so with "lines": 0).
    const Stretch c = shift_stretch(route, 250, std::vector<char>(250, 0));
    EXPECT_EQ(c.from, c.to);
}
