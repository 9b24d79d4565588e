#pragma once
// The runtime localizer: per frame, odometry predicts the pose, GNSS and the prediction form the prior,
// the detector finds marking points and the ICP registers them to the map around the prior. Lane
// ambiguity: the ICP also starts one lane to each side and the lowest cost (matches plus the prior,
// which carries the previous frames' lane) wins, so the estimate does not jump lanes on one frame's
// evidence.
#include "lanemap/localizer/detector.hpp"
#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/icp.hpp"
#include "lanemap/localizer/image_io.hpp"
#include "lanemap/localizer/map_source.hpp"
#include "lanemap/localizer/pose_bias.hpp"

#include <Eigen/Core>

#include <array>
#include <deque>
#include <string>
#include <vector>

#include <limits>
#include <memory>
#include <optional>

namespace lanemap::loc {

struct LocalizeOptions {
    DetectorOptions detector;
    IcpOptions icp;
    double gnss_sigma = 0;        ///< metres per axis; 0: from the OXTS pos_accuracy field
    double heading_sigma = 0.005; ///< of the OXTS heading, radians
    /// How long GNSS errors stay alike, seconds (the fast bias of the fit to the comma2k19 drive:
    /// 5.8 s); 0: every fix independent.
    double gnss_correlation_s = 5.0;
    /// Most of a receiver's error is a slow bias (the comma2k19 fit: 1.02 m of a stated 1.17 m, over
    /// 300 s or more; a fast part of 0.15 m over 5.8 s and 0.08 m of white noise). With a slow share
    /// above 0 it is a state of its own, learnt across the road where a strong registration holds the
    /// pose, so that where nothing does (paint gone, an outage's end) the fixes count less the bias.
    /// Its stationary sigma and the rest's, as shares of the stated accuracy (`lanemap localize
    /// --gnss-bias`: 0.87 and 0.15, from the fit), and its correlation time, seconds (> 0). Off by
    /// default (0 and 1: every fix taken whole, its error counted as correlated over
    /// gnss_correlation_s): on the fault table it helps the town's drives and costs the surveyed
    /// map's a little (localizer/README.md).
    double gnss_slow_share = 0.0, gnss_rest_share = 1.0, gnss_slow_tau_s = 300.0;
    /// The bias state on, with the fit's shares (`lanemap localize --gnss-bias`).
    void use_gnss_bias() { gnss_slow_share = 0.87, gnss_rest_share = 0.15; }
    bool gnss_bias_state() const { return gnss_slow_share > 0; }
    /// Odometry: speed scale error (fraction of the distance), speed noise (m/s), yaw-rate noise and
    /// gyro bias (rad/s), yaw-rate error (fraction), and how long the scale error and the bias stay
    /// alike (seconds). None lower than the real drive's fit (odometry_model.hpp: 0.8 %, 0.05 m/s,
    /// 0.011 rad/s, 0.0006 rad/s; test_gnss checks).
    double speed_error = 0.01, speed_noise = 0.06, yaw_rate_noise = 0.015, gyro_bias = 0.001, yaw_rate_error = 0.02;
    double odometry_correlation_s = 10.0;
    /// The car moves a little off the heading the INS reports, for long (the IMU's mounting, side
    /// slip): radians, a lasting error like the speed scale. The real KITTI drive: its OXTS yaw and
    /// its course over ground differ by 0.36 deg (0.15-0.58 deg over 107 m).
    double course_offset = 0.007;
    /// Error the ICP's covariance does not see, shared by consecutive frames (metres, radians).
    double model_sigma = 0.02, model_heading_sigma = 0.001;
    /// The map's own error, one draw shared by every point of a frame (and the next frames): a map
    /// derived from OpenStreetMap lies decimetres off the paint and bends away from it by a degree over
    /// tens of metres (KITTI 0001: 0.36 m, 0.5-0.7 m over 107 m). The registration is a measurement of
    /// the pose with its own covariance plus this one before it is fused with the prior, so that the
    /// IMU's heading is not traded for the map's. `lanemap localize` takes it from the map's meta
    /// (MapSource::accuracy); a value not above 0 takes the registration as it is.
    LineAccuracy map_accuracy = LineAccuracy::osm();
    /// Metres of road over which the map's error stays alike (a line drawn off the paint, a bend the
    /// road does not have): consecutive registrations of it are not independent, so each counts as
    /// distance moved / map_correlation_m of one (KITTI 0001: the OSM lines lie 0.2-0.5 m off the paint
    /// for the whole 107 m).
    double map_correlation_m = 20.0;
    /// The fit test a registration must pass to move the pose: matched points and residual RMS (m).
    int min_matches = 15;
    double min_matched_share = 0.25; ///< ... and at least this share of the points given to the ICP
    /// The residual gate is the larger of this and twice hypot(icp.point_sigma, map_accuracy.across_m).
    double max_residual_rms = 0.15;
    /// ... and a move along the heading of at most this many prior sigmas (at least min_along_gate_m).
    double along_gate_sigmas = 4.0, min_along_gate_m = 1.0;
    /// ... and across it at most this many prior sigmas (at least min_across_gate_m).
    double across_gate_sigmas = 3.0, min_across_gate_m = 1.0;
    /// A fix that leaps this far (metres) from where the last fix lay against the prediction is a
    /// multipath jump: not used until the fixes come back (gnss_rejected in TRAJ.csv). Consecutive
    /// fixes of the fitted model differ by a few decimetres.
    double gnss_jump_m = 2.0;
    /// The most GNSS may move the pose per second beyond what odometry says, metres: after an outage
    /// the drift comes back smoothly instead of in one jump.
    double gnss_max_rate = 0.5;
    /// A jump's fixes are refused for at most this long (seconds; a multipath jump lasts a few): then
    /// the pose is what is wrong.
    double gnss_reject_max_s = 10.0;
    /// The map disagrees with the paint when registrations that fit well, on many points, would move
    /// the car across the road by more than the larger of these (metres, sigmas of where odometry can
    /// have taken the car since the last registration) but less than
    /// half a lane, alike on map_disagree_frames frames in a row (within map_consistent_m): the pose
    /// keeps to the prior, and each frame says how far off the map lies (map_offset); registrations
    /// that find the lines as far off (within twice map_consistent_m) are used less that offset, others
    /// not. It agrees again when the move falls below map_agree_m. A few points, or moves that do not
    /// repeat, are a registration gone wrong (worn paint, one line matched to another), not a map.
    double map_disagree_m = 0.4, map_disagree_sigmas = 3.0, map_agree_m = 0.2, map_consistent_m = 0.2;
    /// A registration vouches for the pose (the anchor of the tests above and of Fallback::weak_off)
    /// on map_disagree_matches points or more with a residual RMS within this share of the fit gate.
    double vouch_residual_share = 0.5;
    /// ... or when the lines crept off (a map off from a point along the road: the lines ahead lie off
    /// before those beside the car, a few decimetres a frame, each frame's prior holding the last
    /// frame's share): where the lines put the car, against the INS's dead reckoning, has moved by
    /// more than map_disagree_m and map_disagree_sigmas x course_offset x the road since an anchor,
    /// alike (within twice map_consistent_m) on map_disagree_frames frames in a row. The anchor: a
    /// frame about map_creep_window_m back (metres) that settled the pose (map_creep_settled used
    /// registrations in a row that moved it under map_consistent_m), on the prior's heading within
    /// map_creep_turn (radians); when none is that recent, the newest up to map_creep_max_m back.
    /// Frames on under a third of the anchor's matched points do not count. Over the next
    /// map_creep_window_m the offset follows the median of what the lines show.
    double map_creep_window_m = 15.0, map_creep_turn = 0.05, map_creep_max_m = 40.0;
    /// While the map disagrees (its offset held), the same test against the newest anchor at least
    /// this far back (metres): lines back nearer the paint than the offset, in a step, end it.
    double map_creep_end_m = 3.0;
    int map_creep_settled = 5;
    /// A restriped road (Fallback::restriped): seen from the prior, a line inside the road on no map
    /// line while at least this many points lie on the map's lines.
    int restriped_on_lines = 25;
    double restriped_hold_m = 50.0; ///< ... and for this much road after, wherever such a line is in view
    int map_disagree_matches = 150, map_disagree_frames = 3;
    double map_disagree_turn = 0.17; ///< radians (10 deg) of turn from where the offset was seen: a turn, no registration used
    double map_unconfirmed_m = 100.0; ///< the offset ends after this much road without lines that confirm it
    double lane_width = 3.5;      ///< hypothesis spacing, metres
    /// Seconds over which the fixes' mean offset across the road, beyond lane_watch_share of a lane,
    /// moves the pose a lane: above half, so that a GNSS bias of a little more than half a lane (2 m
    /// in a street canyon) does not move a right pose.
    double lane_watch_s = 10.0, lane_watch_share = 0.7;
    /// ... unless the lines say otherwise: on a frame of that window the registration in the pose's
    /// lane was a fit and the one started a lane towards the fixes cost more than this above it, or
    /// settled back in the pose's lane (IcpResult::cost; all of a frame's points unmatched cost
    /// about 8.5, so 1.0 is about an eighth of them explained worse). A bias does not move the car
    /// out of a lane its lines hold it in.
    double lane_watch_cost_margin = 1.0;
    /// The lines' own watch: where for lines_watch_s (seconds) lines_watch_share of the frames had a
    /// strong registration (map_disagree_matches points or more, a fit) a lane over on one side,
    /// refused only as a jump across, while in the pose's lane nothing fitted or the fit cost more by
    /// lane_watch_cost_margin, and the fixes over that time lie on that side (their mean offset a
    /// quarter lane or more), the pose moves there (Fallback::lane_from_lines). A pose locked a lane
    /// over (a first fix half a lane off, its neighbour's lines taken where paint was missing) is
    /// otherwise held there by the covariance its own registrations shrank, for as long as it takes
    /// the prior's sigma to grow past the gate (22 s on a town drive with 30 % of its paint). The
    /// lines alone do not move it: ahead of a road restriped, its lines fit a lane over as well.
    double lines_watch_s = 1.5, lines_watch_share = 0.9;
    int lane_change_frames = 3;   ///< frames in a row a neighbouring lane must fit before the pose moves there
    bool hypotheses = true;
    /// Where the prior's sigma along the road exceeds this (metres; with GNSS about 1 m, after 12 s
    /// or so of an outage more), the registration also starts one and two lane widths ahead and
    /// behind the prior (hypotheses on).
    double along_search_sigma_m = 1.5;
    /// Register to the lines across the road too (stop and give-way lines, signalled crossings'
    /// edges): they fix the position along the road, which lane lines cannot.
    bool across_lines = true;
    std::size_t max_points = 2000; ///< points given to the ICP (evenly thinned)
    /// Points farther than this (metres) weigh less, as (range / distance)^2: their place on the
    /// ground is known worse in proportion to the distance (on curves and oblique lines, where the
    /// error along the view shows, it matters most).
    double full_weight_range_m = 15.0;
    /// A run of paint seen unbroken over more than this (metres, its chain's extent on the ground) is
    /// no dash: the longest dashes painted are 9 m (the Netherlands' 9-3 motorway lines; Germany 6 m,
    /// the United States 3 m). Its points do not match a line the map draws dashed, so that a lane a
    /// width over, where the car's solid edge line would lie on the dashed line between two lanes, is
    /// no longer as good a fit as the car's own. Gaps prove nothing (worn or hidden paint), runs do.
    /// 0 turns it off.
    double solid_run_m = 10.0;
};

/// Why a frame's pose is the prior and not the registration (TRAJ.csv column `fallback`).
enum class Fallback {
    none,        ///< the registration was used
    no_map,      ///< no map lines around (a junction area, the edge of the map)
    few_matches, ///< too few detections near the map's lines
    residual,    ///< they match, but do not lie on the lines: map and paint disagree
    jump_along,  ///< the registration moved the pose along the road beyond the prior's gate
    jump_across, ///< ... or across it: another line was taken for the one the car is beside
    lane_unconfirmed, ///< a neighbouring lane fitted, on fewer frames in a row than lane_change_frames
    map_disagrees,    ///< the lines fit, but lie off where odometry and the prior put the car (map_offset)
    no_fix,           ///< no GNSS fix yet to start from: the row holds the record's position
    lane_from_gnss,   ///< the fixes lay more than lane_watch_share of a lane to one side for lane_watch_s: the pose moved a lane over
    restriped,        ///< seen from the prior, some lines lie on the map's and another inside the road on none (a road
                      ///< restriped, a line the map lacks): a registration that moves the car across is not used
    weak_off,         ///< a registration on fewer than map_disagree_matches points puts the car further across from
                      ///< where dead reckoning from the last strong one has it than the reckoning can have drifted
    lane_from_lines,  ///< used: strong registrations a lane over, refused as jumps for lines_watch_s, moved the pose there
};
const char* to_string(Fallback f);

/// A registration `r` made with the prior (prior, its information) in its cost, re-fused with the
/// measurement's covariance grown by the map's own error (map_covariance, of x, y, theta in the local
/// frame; invertible): r.pose and r.covariance are replaced.
void fuse_with_map_error(IcpResult& r, const Pose2& prior, const Eigen::Matrix3d& prior_information, const Eigen::Matrix3d& map_covariance);

struct TrajRow {
    int frame = 0;
    double time = 0, lat = 0, lon = 0, heading = 0;
    double x = 0, y = 0; ///< local frame (origin: the first GNSS fix), metres
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
    int points = 0, matched = 0, iterations = 0, hypothesis = 0;
    double residual_rms = 0, range = 0, weak_ratio = 0;
    Eigen::Vector2d weak_direction = Eigen::Vector2d::UnitX();
    bool map_error = false;
    bool icp_used = false; ///< the registration passed the fit test (else the pose is the prior)
    Fallback fallback = Fallback::none;
    double gnss_lat = 0, gnss_lon = 0;
    bool gnss_fix = true;       ///< the record had a position solution
    bool gnss_rejected = false; ///< ... which leapt away from the fixes before (a multipath jump) and was not used
    /// Where the map disagrees (Fallback::map_disagrees): how far the map's lines lie to the left of
    /// the paint across the road, metres (the move the registration asked for); NaN elsewhere.
    double map_offset = std::numeric_limits<double>::quiet_NaN();
    /// A line of paint seen inside the carriageway that no map line explains (unmapped_line): its
    /// offset across the car, metres, left positive; NaN where there is none.
    double unmapped_line = std::numeric_limits<double>::quiet_NaN();
};

/// What counts as a line the map lacks (unmapped_line).
struct UnmappedLineOptions {
    double near_m = 3.0, far_m = 30.0;  ///< the stretch ahead looked at, metres (vehicle frame x)
    double half_width_m = 8.0;          ///< ... and across, metres each side
    double max_angle_rad = 0.26;        ///< points along the heading only (15 degrees)
    double min_distance_m = 0.8;        ///< farther than this from every map line
    double line_width_m = 0.15;         ///< points of one line lie this close across (sorted by offset)
    int min_points = 25;                ///< a line has this many points ...
    double min_length_m = 3.0;          ///< ... over this many metres ahead (a dash)
    double on_line_m = 0.3;             ///< a point this close to a map line lies on it (on_lines)
};

/// A line of paint inside the carriageway that the map does not have: among a frame's detections
/// (their vehicle-frame x, y and angle), those along the heading that lie farther
/// than min_distance from every segment (local frame) seen from `pose`, and lie together across the
/// road over min_length ahead, with map lines both to their left and right (so not a kerb, a rail or
/// parked cars beside the road). @return its offset across, metres (left positive; the nearest of
/// several), NaN when there is none
/// @param[out] on_lines optional: how many of the points along the heading lie within on_line_m of a
///             map line (the lines the map does have, seen from `pose`)
double unmapped_line(const std::vector<Detection>& detections, const std::vector<IcpSegment>& segments, const Pose2& pose,
                     const UnmappedLineOptions& options = {}, int* on_lines = nullptr);

class Localizer {
public:
    Localizer(MapSource& map, const CameraModel& camera, LocalizeOptions options = {});
    TrajRow step(const RasterImage& frame, const Oxts& oxts, double time);
    const LocalMap* local_map() const { return local_map_.get(); }
    const Detector& detector() const { return detector_; }

private:
    /// The pose moved a lane over (Fallback::lane_from_gnss, lane_from_lines): forget what was learnt
    /// in the old lane.
    void moved_a_lane();
    MapSource& map_;
    LocalizeOptions o_;
    Detector detector_;
    std::optional<LocalProjection> proj_;
    std::unique_ptr<LocalMap> local_map_;
    bool started_ = false;
    Pose2 pose_;
    Eigen::Matrix3d cov_ = Eigen::Matrix3d::Identity();
    GnssBias bias_; ///< the GNSS's slow bias beside the pose (all zero unless LocalizeOptions::gnss_slow_share > 0)
    double last_time_ = 0;
    double since_registration_m_ = -1; ///< metres driven since the last registration that moved the pose; -1 before the first
    Oxts last_oxts_;
    int pending_lane_ = 0, pending_lane_count_ = 0; ///< the side (+1 left, -1 right) a lane over that fitted, on how many frames in a row
    /// When the lines last held the pose in its lane against a lane to the left [0] and to the right [1]
    /// (seconds; see LocalizeOptions::lane_watch_cost_margin).
    std::array<double, 2> lane_objected_{-1e300, -1e300};
    std::deque<std::array<double, 2>> lane_watch_; ///< time, fix minus pose across the heading (metres)
    std::deque<std::array<double, 2>> lines_watch_; ///< time, the side (+1 left, -1 right, 0 none) strong lines a lane over showed
    bool map_disagrees_ = false; ///< the last frames' lines lay off the prior: the map is wrong there
    Eigen::Vector2d map_offset_ = Eigen::Vector2d::Zero(); ///< while the map disagrees: where its lines lie from the paint, metres
    double unconfirmed_m_ = 0; ///< metres driven since lines confirmed the offset
    double disagree_heading_ = 0; ///< ... and the heading where that was seen, radians
    double last_prior_heading_ = 0;
    int steady_frames_ = 0; ///< frames in a row the heading changed by under 0.01 rad
    Eigen::Vector2d fix_offset_ = Eigen::Vector2d::Zero(); ///< the last used fix minus the prediction, metres
    bool has_fix_offset_ = false;
    bool in_jump_ = false; ///< fixes leapt away: refused until they come back
    Eigen::Vector2d jump_base_ = Eigen::Vector2d::Zero();
    double jump_size_ = 0, jump_since_ = 0;
    double sigma_across_at_registration_ = 0; ///< the pose's sigma across the heading after the last strong registration, metres
    double since_strong_m_ = -1; ///< metres driven since a registration on map_disagree_matches points or more; -1 before one
    double weak_moves_m_ = 0;    ///< how far registrations on fewer points moved the pose across since, metres
    Eigen::Vector2d strong_rel_ = Eigen::Vector2d::Zero(); ///< the pose after the last strong registration, from track_ (metres)
    double strong_heading_ = 0;  ///< ... and its heading, radians
    std::vector<double> disagree_moves_; ///< the moves across of the frames in a row that would have the map off, before it is taken so
    /// An anchor of the creep test: where (odometer, metres), the prior's heading (radians), the pose
    /// from track_ (metres), the map's offset taken then (metres; zero where it agreed) and the
    /// registration's matched points.
    struct CreepStep {
        double at_m, heading;
        Eigen::Vector2d pose, offset;
        int matched;
    };
    std::deque<CreepStep> creep_;
    bool creep_disagrees_ = false; ///< the map's state the anchors in creep_ were taken in
    double odometer_m_ = 0; ///< metres driven since the first frame
    Eigen::Vector2d track_ = Eigen::Vector2d::Zero(); ///< the INS's dead reckoning (speed, yaw) from the first frame, metres
    int settled_frames_ = 0; ///< used registrations in a row that moved the pose under map_consistent_m
    std::vector<double> crept_run_; ///< the creep across (metres) of the last frames in a row that had the lines off
    double disagree_since_m_ = 0; ///< metres driven since the map's offset was taken
    Eigen::Vector2d disagree_ref_ = Eigen::Vector2d::Zero(); ///< ... and the pose then, from track_ (metres)
    std::vector<double> disagree_seen_; ///< ... and the offsets across seen since, over map_creep_window_m (metres)
    double restriped_since_m_ = -1; ///< metres driven since a restriped road was seen (Fallback::restriped); -1: none within restriped_hold_m
};

/// A place where the map and what the camera saw disagree, from consecutive frames of a trajectory:
/// `map_offset` (the lines fit, but off to one side: offset_m, the median of the frames) or
/// `line_not_in_map` (a line of paint inside the road where the map has none: offset_m, its median
/// offset across the car, left positive).
struct MapFinding {
    std::string kind;
    int from_frame = 0, to_frame = 0, frames = 0;
    double from_time = 0, to_time = 0, length_m = 0;
    double offset_m = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::array<double, 2>> path; ///< lon, lat of the frames
};
/// Findings over frames in order; a stretch survives gaps of up to `gap` frames and needs `min_frames`.
std::vector<MapFinding> map_findings(const std::vector<TrajRow>& rows, int min_frames = 5, int gap = 3);
/// GeoJSON FeatureCollection of the findings (LineStrings along the drive), with `credit` as its
/// attribution (the map's source).
std::string findings_geojson(const std::vector<MapFinding>& findings, const std::string& credit);

/// TRAJ.csv: the header and one row per frame.
std::string traj_header();
std::string traj_line(const TrajRow& r);

} // namespace lanemap::loc
