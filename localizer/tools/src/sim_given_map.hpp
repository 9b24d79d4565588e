#pragma once
// The map the localizer is given when the simulator's faults say it is wrong (sim_faults.hpp): the
// world's map with its lines shifted across the road on a stretch of the drive, with stretches of
// lines missing, or restriped for a lane fewer or more on a stretch. The world (what the camera sees)
// stays the map it was simulated on.
#include "lanemap/localizer/route.hpp"
#include "lanemap/localizer/sim_faults.hpp"
#include "lanemap/map/projection.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lanemap::loc::sim {

/// Where along the drive (metres of the route, from..to) a map fault acts, for `drive_m` metres driven.
struct Stretch {
    double from = 0, to = 0;
};
/// The shifted stretch: 30 % of the drive, starting between 40 and 70 % of it where the car has
/// driven straight along one road for 40 m and the map has lines along the drive (painted[k]: at
/// metre k of the route) on its first 10 m and on 70 % of it; where no such start lies in that
/// window, the first such from a tenth of the drive on; none (from == to: nothing is shifted) where
/// the drive has no such stretch at all.
Stretch shift_stretch(const std::vector<RouteSample>& route, double drive_m, const std::vector<char>& painted);
std::vector<Stretch> missing_stretches(double drive_m, double share);

/// Copies `world` to `out` and applies the map faults of `faults` to the copy's markings near the
/// route (within 25 m of it). Returns what was done, for the log's metadata: per fault its stretches
/// (route metres and their end points in degrees), the shift, the lines touched; for `restriped` the
/// metres restriped, the world's and the map's lanes there, the lines cut and added.
nlohmann::ordered_json write_given_map(const std::string& world, const std::string& out, const LocalProjection& proj,
                                       const std::vector<RouteSample>& route, double drive_m, const SimFaults& faults);

} // namespace lanemap::loc::sim
