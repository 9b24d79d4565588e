// The localizer under sensor faults, on a drive with known truth and no paint in view (so odometry,
// GNSS and their gates are all there is): a multipath jump is refused, an outage is carried through
// on odometry and the drift it gathered comes back smoothly; the simulator's fault specs; the map
// findings of a trajectory.
#include "lanemap/localizer/localizer.hpp"
#include "lanemap/localizer/sim_faults.hpp"
#include "lanemap/localizer/simulator.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

using namespace lanemap;
using namespace lanemap::loc;

namespace {

struct Drive {
    std::vector<TrajRow> rows;
    std::vector<double> truth_x; ///< the car drives east along y = 0 at 10 m/s
};

// 10 Hz records of a car driving east at 10 m/s; `fix(k, x)` gives frame k's fix offset (or nullopt
// for no fix); odometry reads `speed_scale` times the true speed.
Drive drive(int frames, const std::function<std::optional<Point2>(int)>& fix, double speed_scale = 1.0) {
    const auto dir = std::filesystem::temp_directory_path() / ("lanemap-faults-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string map = (dir / "empty.sqlite").string();
    std::filesystem::remove(map);
    { Store::create(map); }
    auto source = open_map_source(map);
    const CameraModel cam = default_sim_camera();
    Localizer loc(*source, cam);
    RasterImage grey;
    grey.width = cam.image_width, grey.height = cam.image_height;
    grey.pixels.assign(static_cast<std::size_t>(grey.stride()) * grey.height, 100);
    const LocalProjection proj(LonLat{8.4, 49.0});
    Drive d;
    LonLat last{8.4, 49.0};
    for (int k = 0; k < frames; ++k) {
        const double x = 10.0 * 0.1 * k;
        Oxts ox;
        const auto off = fix(k);
        if (off) last = proj.reverse({x + off->x, off->y});
        ox.f[0] = last.lat, ox.f[1] = last.lon, ox.f[5] = 0.0, ox.f[8] = 10.0 * speed_scale, ox.f[23] = 0.5;
        ox.f[26] = off ? 10 : 0, ox.f[27] = off ? 5 : 0;
        TrajRow r = loc.step(grey, ox, 0.1 * k);
        r.frame = k;
        d.rows.push_back(r);
        d.truth_x.push_back(x);
    }
    std::filesystem::remove_all(dir);
    return d;
}

} // namespace

TEST(Faults, SpecsParseAndBadOnesAreRefused) {
    SimFaults f;
    for (const char* s : {"gnss_outage=10:40", "gnss_jump=20:15", "gnss_bias=2", "paint=0.3", "occlusion=0.2", "map_shift=-1", "map_missing=0.2",
                          "frames_dropped=0.3", "frame_jitter=20", "imu_bias=0.001", "restriped=-1"})
        add_fault(f, s);
    EXPECT_EQ(f.specs.size(), 11u);
    EXPECT_EQ(f.restriped_lanes, -1);
    SimFaults r;
    add_fault(r, "restriped");
    EXPECT_EQ(r.restriped_lanes, 1);
    EXPECT_TRUE(r.map_faults());
    EXPECT_TRUE(f.no_fix_at(10.0) && f.no_fix_at(39.9) && !f.no_fix_at(40.0) && !f.no_fix_at(9.9));
    EXPECT_DOUBLE_EQ(f.gnss_jumps.at(0).metres, 15.0);
    EXPECT_DOUBLE_EQ(f.map_shift_m, -1.0);
    EXPECT_TRUE(f.map_faults());
    for (const char* bad : {"gnss_outage=40:10", "gnss_outage=10", "paint=1.5", "paint=x", "tunnel=1", "imu_bias=1", "occlusion=0.9", "map_shift", "restriped=2", "restriped=0",
                            "restriped=0.5"}) {
        SimFaults g;
        EXPECT_THROW(add_fault(g, bad), InputError) << bad;
    }
}

TEST(Faults, AGnssJumpIsRefusedAndFlaggedAtOnce) {
    // Fixes are exact but for a 15 m jump north from frame 100 to 149.
    const auto d = drive(250, [](int k) { return std::optional<Point2>(Point2{0, k >= 100 && k < 150 ? 15.0 : 0.0}); });
    for (int k = 0; k < 250; ++k) {
        const auto& r = d.rows[static_cast<std::size_t>(k)];
        EXPECT_EQ(r.gnss_rejected, k >= 100 && k < 150) << "frame " << k;
        EXPECT_LT(std::hypot(r.x - d.truth_x[static_cast<std::size_t>(k)], r.y), 0.05) << "frame " << k;
    }
}

TEST(Faults, AnOutageIsCarriedOnOdometryAndItsDriftComesBackSmoothly) {
    // Odometry reads 2 % fast; no fixes for 30 s from frame 50: the pose runs 6 m ahead by the end.
    const auto d = drive(650, [](int k) { return k >= 50 && k < 350 ? std::nullopt : std::optional<Point2>(Point2{0, 0}); }, 1.02);
    const auto& before = d.rows[49];
    const auto& late = d.rows[349];
    EXPECT_FALSE(late.gnss_fix);
    EXPECT_GT(late.covariance(0, 0), 10 * before.covariance(0, 0)); // uncertain along the road, as it should be
    EXPECT_GT(late.x - d.truth_x[349], 4.0);
    // Back with fixes: the error shrinks, never by more than 0.5 m/s beyond odometry.
    double worst = 0;
    for (std::size_t k = 351; k < d.rows.size(); ++k) {
        const double e0 = d.rows[k - 1].x - d.truth_x[k - 1], e1 = d.rows[k].x - d.truth_x[k];
        worst = std::max(worst, std::fabs((e1 - e0) - 0.02 * 1.0)); // less the odometry's own 2 cm a frame
    }
    EXPECT_LE(worst, 0.5 * 0.1 + 1e-6);
    EXPECT_LT(std::fabs(d.rows.back().x - d.truth_x.back()), std::fabs(late.x - d.truth_x[349]) / 2);
}

TEST(Faults, FindingsAreStretchesOfAMapThatDisagrees) {
    std::vector<TrajRow> rows(40);
    for (int k = 0; k < 40; ++k) {
        auto& r = rows[static_cast<std::size_t>(k)];
        r.frame = k, r.time = 0.1 * k, r.x = k, r.lon = 8.4 + 1e-5 * k, r.lat = 49.0;
        if ((k >= 5 && k < 15) || k == 17 || (k >= 30 && k < 32)) r.fallback = Fallback::map_disagrees, r.map_offset = 1.0 + 0.01 * (k % 3);
    }
    rows[10].fallback = Fallback::few_matches, rows[10].map_offset = std::nan(""); // a gap of a frame is bridged
    const auto f = map_findings(rows);
    ASSERT_EQ(f.size(), 1u); // 30-31 is too short
    EXPECT_EQ(f[0].from_frame, 5);
    EXPECT_EQ(f[0].to_frame, 17);
    EXPECT_EQ(f[0].frames, 10);
    EXPECT_NEAR(f[0].offset_m, 1.01, 0.011);
    EXPECT_NEAR(f[0].length_m, 12.0, 1e-9);
    const std::string g = findings_geojson(f, "© OpenStreetMap contributors");
    EXPECT_NE(g.find("\"map_offset\""), std::string::npos);
    EXPECT_NE(g.find("OpenStreetMap"), std::string::npos);
}

// A line the map lacks: the map draws a road's two borders 7 m apart, the camera sees them and a
// dashed line between them. The dashes are found with their offset; a kerb line outside the borders,
// a line the map has, a few stray points and lines across the heading are not.
TEST(Faults, ALineInsideTheRoadThatTheMapLacksIsFound) {
    const Pose2 pose{100, 50, 0.3};
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    auto local = [&](double x, double y) { return Eigen::Vector2d(pose.x + c * x - s * y, pose.y + s * x + c * y); };
    // Borders at y = -1.7 and +5.3 in the vehicle frame, as the map's segments in the local frame.
    std::vector<IcpSegment> map{{local(-10, -1.7), local(40, -1.7)}, {local(-10, 5.3), local(40, 5.3)}};
    auto at = [](double x, double y, double angle) {
        Detection d;
        d.x = static_cast<float>(x), d.y = static_cast<float>(y), d.angle = static_cast<float>(angle);
        return d;
    };
    auto line = [&](std::vector<Detection>& pts, double y, double from, double to, double dash, double gap, double angle = 0.0) {
        for (double x = from; x < to; x += 0.1)
            if (std::fmod(x - from, dash + gap) < dash) pts.push_back(at(x, y + 0.02 * std::sin(7 * x), angle));
    };
    std::vector<Detection> pts;
    line(pts, -1.7, 4, 30, 100, 0);     // the right border: on the map
    line(pts, 5.3, 4, 30, 100, 0);      // the left border: on the map
    line(pts, -3.2, 4, 30, 100, 0);     // a kerb outside the road
    EXPECT_TRUE(std::isnan(unmapped_line(pts, map, pose))) << "kerb or borders taken for a missing line";
    line(pts, 1.8, 4, 30, 3, 6);        // the centre line's dashes, which the map lacks
    EXPECT_NEAR(unmapped_line(pts, map, pose), 1.8, 0.05);
    // Without the dashes: stray points and a stop line across the heading are no line.
    std::vector<Detection> other;
    line(other, 1.0, 10, 11, 100, 0);                   // 10 points
    for (double y = -1.5; y < 5.0; y += 0.1) other.push_back(at(12.0, y, 1.5708)); // across
    EXPECT_TRUE(std::isnan(unmapped_line(other, map, pose)));
    // The map with the centre line: nothing missing.
    map.push_back({local(-10, 1.8), local(40, 1.8)});
    EXPECT_TRUE(std::isnan(unmapped_line(pts, map, pose)));
}
