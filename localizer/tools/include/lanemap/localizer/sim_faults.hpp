#pragma once
// Faults the simulator builds into a drive (`lanemap simulate --fault KIND=ARGS`, repeatable), each
// acting on the sensors, the world or the map the localizer is given; the truth stays the truth.
//   gnss_outage=FROM:TO   no fixes from FROM to TO seconds (a tunnel): the records say posmode 0
//   gnss_jump=AT:METRES   from AT seconds the fixes lie METRES across the road for kJumpSeconds
//   gnss_bias=METRES      a slow bias of that size, its direction turning once in kBiasPeriodS
//   paint=SHARE           only that share of the paint is there, in stretches of tens of metres
//   occlusion=SHARE       vehicles ahead hide that share of the road the camera would see
//   map_shift=METRES      the given map's lines shifted across the road on a stretch of the drive
//   map_missing=SHARE     stretches of the given map's lines missing, that share of the drive
//   restriped[=LANES]     on a stretch of the drive the world has LANES (1 or -1; default 1) lanes more
//                         than the given map: the map's lines between the carriageway's outer lines
//                         are drawn for that many lanes fewer (or more), evenly over the same width
//   frames_dropped=SHARE  that share of frames (image and record) missing from the log
//   frame_jitter=MS       frames taken up to MS milliseconds off their timestamps
//   imu_bias=RAD_S        a gyro bias added to the yaw rate
// Map faults write the given map into the log (LOGDIR/given_map.sqlite); where each fault acts (its
// stretch along the drive, the offset) is in the log's lanemap-log.json under "faults".
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lanemap::loc {

inline constexpr double kJumpSeconds = 5.0;    ///< how long a GNSS jump lasts
inline constexpr double kBiasPeriodS = 300.0;  ///< the slow bias turns once in this time

struct SimFaults {
    struct Window {
        double from = 0, to = 0; ///< seconds
    };
    struct Jump {
        double at = 0, metres = 0;
    };
    std::vector<Window> gnss_outages;
    std::vector<Jump> gnss_jumps;
    double gnss_bias_m = 0;
    double paint_share = 1.0;       ///< 0..1, share of the paint present
    double occlusion_share = 0.0;   ///< 0..0.8
    double map_shift_m = 0.0;       ///< -5..5, positive to the left of the drive
    double map_missing_share = 0.0; ///< 0..0.8
    int restriped_lanes = 0;        ///< -1, 0 or 1: lanes the world has more than the given map on a stretch
    double frames_dropped = 0.0;    ///< 0..0.9
    double frame_jitter_ms = 0.0;   ///< 0..200
    double imu_bias = 0.0;          ///< rad/s, |b| <= 0.1
    std::vector<std::string> specs; ///< as given, in order

    bool any() const { return !specs.empty(); }
    bool map_faults() const { return map_shift_m != 0 || map_missing_share > 0 || restriped_lanes != 0; }
    bool no_fix_at(double t) const;
};

/// Adds one `KIND=ARGS` to `faults`; InputError naming the spec when the kind is
/// unknown or an argument is not a number in its range.
void add_fault(SimFaults& faults, const std::string& spec);

} // namespace lanemap::loc
