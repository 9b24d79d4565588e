#pragma once
// Drives for the simulator: paths along lane centres through a lane map's road graph, with lane
// changes, smoothed through junctions, and a speed profile.
#include "lanemap/map/model.hpp"
#include "lanemap/map/projection.hpp"

#include <cstdint>
#include <vector>

namespace lanemap {
class Store;
}

namespace lanemap::loc {

struct RouteSample {
    Point2 p;            ///< local frame, metres
    double s = 0;        ///< arclength, metres
    double heading = 0;  ///< radians, counter-clockwise from east
    double curvature = 0; ///< 1/m, positive turning left
    double speed = 0;    ///< m/s, from the speed profile
    double lane_width = 3.5; ///< of the lane being driven, metres
    int lane = 0;        ///< lane rank from the right in the driving direction (0 = rightmost)
    std::int64_t road_id = 0;
};

struct RouteOptions {
    std::uint64_t seed = 1;
    double length_m = 400;       ///< at least this long (a random drive)
    std::vector<LonLat> waypoints; ///< shortest lane paths through these instead, when given
    double cruise_speed = 12.0;  ///< m/s
    double max_lateral_accel = 2.0, max_accel = 1.5; ///< m/s^2
    double lane_change_probability = 0.5; ///< per road with two or more lanes our way
};

/// A drive on the map in `store`, in the frame of `projection`, sampled every 0.5 m.
/// Throws InputError when the map has no drivable lanes or waypoints cannot be joined.
std::vector<RouteSample> plan_route(const Store& store, const LocalProjection& projection, const RouteOptions& options);

/// The sample at arclength s (linear interpolation).
RouteSample route_at(const std::vector<RouteSample>& route, double s);

} // namespace lanemap::loc
