#pragma once
// Trajectory against truth: lateral, longitudinal and heading error (in the frame of the true pose),
// the share of frames in the right lane, the same for the raw GNSS fixes, and a plot.
#include "lanemap/localizer/localizer.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace lanemap::loc {

struct ErrorStats {
    double rms = 0, p95 = 0, max = 0;
    int n = 0;
};

struct Evaluation {
    int frames = 0;
    double distance_m = 0;
    ErrorStats lateral, longitudinal, heading_deg;
    /// Longitudinal error where the map constrained it (the ICP's weak ratio above 0.05: curves,
    /// crossings) and where it did not (straight roads: GNSS and odometry alone).
    ErrorStats longitudinal_constrained, longitudinal_unconstrained;
    double right_lane = 0; ///< share of frames with |lateral error| under half the lane width
    ErrorStats gnss_lateral, gnss_longitudinal;
    double gnss_right_lane = 0;
    double icp_used = 0;     ///< share of frames whose pose is the registration (not the prior)
    int diverged = 0;        ///< frames with |lateral error| over 1 m
    std::map<std::string, int> fallbacks; ///< why the prior stood, frames by reason (TRAJ.csv `fallback`)
    /// frames where the pose moved a lane over by a watch: `lane_from_gnss` (the fixes) and
    /// `lane_from_lines` (the lines, used), by kind
    std::map<std::string, int> lane_moves;
    std::vector<double> s, lat_err, lon_err, gnss_lat_err, gnss_lon_err; ///< per frame, for plots
    /// Per frame (the same order): number, time (s), whether the record had a fix and it was used,
    /// why the prior stood. GNSS figures count only frames with a fix.
    std::vector<int> frame;
    std::vector<double> time;
    std::vector<char> gnss_fix, gnss_rejected;
    std::vector<std::string> fallback;
    int gnss_without_fix = 0, gnss_rejected_frames = 0, map_disagrees = 0;
    /// Where the trajectory says the map disagrees with the paint (map_findings of its rows).
    std::vector<MapFinding> findings;
};

/// How the trajectory held up under the faults of a simulated log (its lanemap-log.json "faults",
/// sim_faults.hpp): per GNSS outage the lateral error through it and the largest step of the error
/// in the 10 s after fixes return; per jump its lateral error and how soon a fix was refused; for a
/// shifted map the finding over the stretch, its offset against the shift, and the lateral error
/// there. Empty when `faults` holds none of these.
nlohmann::ordered_json fault_figures(const Evaluation& e, const nlohmann::ordered_json& faults);

/// Reads TRAJ.csv (traj_header columns) and ground_truth.csv; frames are matched by number.
/// Throws InputError.
Evaluation evaluate_trajectory(const std::string& traj_csv, const std::string& truth_csv);

/// The detector and the map seen with the true pose: each frame's marking points placed on the ground
/// with the truth, against the map's lines. Tells how much of what the detector finds is paint the
/// map has (the simulator is as hard as reality when this agrees between a real and a simulated
/// drive), and how far, and which way, the map's lines lie from the paint.
struct DetectionCheck {
    int frames = 0;               ///< frames looked at
    double points_per_frame = 0;  ///< detections per frame (on the ground)
    double share_within = 0;      ///< of all points, the share within `within_m` of a map line
    /// The same over the frames with a map line within 15 m only (a junction area without lines, or
    /// a road the map lacks, is left out): the share that tells the detector's precision apart.
    double share_within_mapped = 0;
    double within_m = 0.25;
    /// The same share with each frame's points moved across by that frame's median offset (map minus
    /// paint), over the frames with a line within 1.5 m: the detector's precision without the map's
    /// offset, which a simulated drive of the same map does not have.
    double share_within_map_offset = 0;
    int offset_points = 0;        ///< points within 1.5 m of a line, where the offset is measured
    /// The map line minus the paint across the heading, metres, left positive: median and quartiles.
    double offset_median = 0, offset_p25 = 0, offset_p75 = 0;
    double offset_abs_median = 0; ///< median distance of those points to their line
    int frames_without_map = 0;   ///< frames with no map line within 15 m
    /// Per frame looked at: where the car truly was and how the map lies against the paint there
    /// (median of map minus paint across the heading over the points within 1.5 m of a line, left
    /// positive; NaN where fewer than 20 points are), for a report of the places the map is off.
    struct FrameOffset {
        int frame = 0;
        double lat = 0, lon = 0, s = 0; ///< true position, degrees; metres along the drive
        int points = 0;                 ///< points within 1.5 m of a line
        double offset = 0;              ///< metres
    };
    std::vector<FrameOffset> frame_offsets;
    /// Frames (with 20 points or more near a line) whose map lies more than `off_m` from the paint.
    int frames_off(double off_m) const;
};

/// One detection of check_detections, for a closer look (evaluate --points).
struct CheckedPoint {
    int frame = 0;
    double u = 0, v = 0;      ///< image pixel
    double x = 0, y = 0;      ///< vehicle frame with the true pose, metres (forward, left)
    double strength = 0;
    double distance = -1;     ///< to the nearest map line, metres; -1 when none is near
    double offset = 0;        ///< map line minus paint across the heading, metres, left positive
};

/// Runs the detector over every `every`-th frame of the log at `log_dir` with the poses of
/// `truth_csv` against the map at `map_path`. Throws InputError.
/// With `points`, every detection is added to it.
DetectionCheck check_detections(const std::string& map_path, const std::string& log_dir, const std::string& truth_csv, int every = 1,
                                double within_m = 0.25, std::vector<CheckedPoint>* points = nullptr);

/// The longitudinal error on the frames that had a line across the road (a stop or give-way line, a
/// signalled crossing's edge) of the map at `map_path` in view within the last `window_m` metres
/// driven: in view is 3-20 m ahead of the true pose and within 5 m of its line, running across the
/// heading within 30 degrees. Frames of `e` (evaluate_trajectory of the same truth). Throws InputError.
ErrorStats longitudinal_after_across(const Evaluation& e, const std::string& map_path, const std::string& truth_csv, double window_m = 20.0);

/// Error over distance: lateral and longitudinal panels, localizer and GNSS. Writes a PNG atomically.
void plot_evaluation(const Evaluation& e, const std::string& png, const std::string& title);

ErrorStats error_stats(std::vector<double> abs_errors);

} // namespace lanemap::loc
