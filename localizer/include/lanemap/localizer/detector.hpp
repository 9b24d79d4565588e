#pragma once
// The marking detector a user calls: a camera image in, marking points out. With a camera model it
// searches the bird's-eye view and reports metres in the vehicle frame; without one it searches the
// image plane below the horizon.
#include "lanemap/localizer/birdseye.hpp"
#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/ridge.hpp"
#include "lanemap/localizer/ridge_engine.hpp"

#include <memory>
#include <string>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace lanemap::loc {

struct Detection {
    float u = 0, v = 0;        ///< camera image pixel (distorted, as in the file)
    float x = NAN, y = NAN;    ///< vehicle frame, metres (NaN without a calibration)
    float angle = 0;           ///< line direction, radians: in the vehicle frame (0 = ahead, positive to the left)
                               ///< with a calibration, else in the image (x right, y down)
    float strength = 0;        ///< ridge strength, grey levels per px^2 at its level
    int chain = -1;            ///< the linked line it belongs to
    int level = 0;             ///< pyramid level it was found at (its width class)
};

struct DetectorOptions {
    RidgeOptions ridge;
    /// Where the pixel work runs (ridge_engine.hpp); the results are the same.
    Device device = Device::cpu;
    BirdsEyeSpec birdseye;
    /// Image plane only: rows above this are sky and scenery; negative means estimate it from the lines.
    int horizon_row = -1;
    /// Image plane: pyramid levels searched (1..5; 5 finds lines up to about 64 px wide).
    int image_plane_levels = 5;
    /// Image plane: chains must start this far below the horizon, pixels.
    double horizon_margin_px = 8.0;
    /// Image plane: the shortest chain, as a share of its distance below the horizon (ground features
    /// shrink towards the horizon in proportion).
    double perspective_length = 0.08;
    /// Image plane: a chain's points' directions (median) must point at the vanishing point within
    /// this, degrees; or its axis must, where the chain is long against its points' scale (below).
    double max_vp_angle_deg = 12.0;
    /// Image plane: a chain at least this many times 2^level pixels long (level: its points' median
    /// pyramid level, 1 or more, which sees lines 2^level to 2^(level+2) px wide: at least four times
    /// its widest) has an axis good enough to stand for its points' directions, if that axis points
    /// at the vanishing point within max_vp_axis_angle_deg.
    double axis_length_scales = 16.0;
    double max_vp_axis_angle_deg = 6.0;
    /// Image plane: the road corridor, in camera heights each side of the vanishing point's column
    /// (on flat ground |y| = height * |u - u_vp| / (v - v_vp)). 5 is about three lanes for a car.
    double corridor_heights = 5.0;
    /// Image plane: the median ridge strength a chain needs (see ridge::Params::min_strength, which
    /// applies to single points and is kept lower so faint stretches of a strong line stay).
    float min_chain_strength = 10.0f;
    /// Image plane: widths of paint per pixel below the horizon (on flat ground a width W seen from a
    /// height h spans W / h * (v - v_horizon) px): 0.02..0.12 covers 10-30 cm lines from 1.2-3 m.
    std::array<double, 2> width_per_row{0.02, 0.12};
    /// Bird's-eye only: the shortest line kept, metres (turned into pixels at the grid resolution).
    double min_length_m = 0.6;
    /// Bird's-eye only: upright things (poles, posts, sign legs) stand on the ground at one point and
    /// their image runs up from it, so on the ground plane they become a streak along the ray from the
    /// camera's foot point. A chain at least 3 m long whose axis passes within this of that point
    /// (metres, plus 1 % of its distance) and which starts beyond the view's near edge is dropped; a
    /// lane line passing right under the camera (a lane change) is seen again once it reaches the
    /// near edge. 0 keeps them.
    double upright_tolerance_m = 0.15;
    /// Bird's-eye only: paint lies on the road, the ground either side of it is alike and smooth (in
    /// the image plane a level's 3-4 px are not a fixed distance on the ground). Per point the line's
    /// grey c and its two flanks lo <= hi (RidgePoint::flank_*); a chain's median of
    /// (c - hi) / (c - lo) must reach this (1: both flanks alike; a kerb, a shadow's edge, the bright
    /// side of a rail has one bright flank). 0 turns the test off.
    double min_flank_symmetry = 0.75;
    /// ... unless the line stands out from even its brighter flank by this share of its own grey
    /// (median (c - hi) / c): paint beside a shadow (a parked car's, a tree's along the line) has one
    /// dark flank but is still far brighter than the lit asphalt on its other side; the top of a kerb
    /// or a shadow's lit edge is not. Above 1 turns the exception off.
    double min_paint_contrast = 0.35;
    /// And the flanks must not vary from point to point along the chain more than this share of the
    /// line's contrast (median |change| over median (c - hi)): ballast, gravel, foliage, car bodies
    /// vary; asphalt and concrete beside paint do not. Large turns it off.
    double max_flank_roughness = 0.10;
    /// Marking widths searched, metres (bird's-eye) — they choose the pyramid levels.
    double min_width_m = 0.08, max_width_m = 0.40;
    /// Bird's-eye only: paint across the road is wider (stop lines 0.3-0.6 m: Germany 0.5 m, the United
    /// States 12-24 in, the United Kingdom 0.2-0.3 m): the levels beyond max_width_m's are searched too,
    /// and keep only points whose line runs across the car's heading within max_across_angle_deg (a
    /// wide bright streak along the road is a kerb's top or a car, not paint). 0: not searched.
    double max_across_width_m = 0.60;
    double max_across_angle_deg = 30.0;
};

class Detector {
public:
    /// Throws InputError when options.device is cuda and no GPU can be used.
    explicit Detector(DetectorOptions options, std::optional<CameraModel> camera = std::nullopt);
    ~Detector();
    Detector(Detector&&) noexcept;
    Detector& operator=(Detector&&) noexcept;

    /// Detect in one BGR image (8-bit, 3 channels). roll/pitch: the vehicle's of the moment (IMU), radians.
    std::vector<Detection> detect(const std::uint8_t* bgr, int width, int height, int stride, double roll = 0.0, double pitch = 0.0);

    bool has_camera() const { return camera_.has_value(); }
    /// The engine in use: "cpu" or "cuda:N (GPU)".
    std::string device_name() const;
    const DetectorOptions& options() const { return options_; }
    /// The horizon row used for the last image (image-plane mode).
    int last_horizon() const { return last_horizon_; }

private:
    std::vector<Detection> detect_image_plane(const std::uint8_t* bgr, int width, int height, int stride);

    DetectorOptions options_;
    std::optional<CameraModel> camera_;
    BirdsEye birdseye_;
    std::vector<RidgePoint> points_; ///< a frame's points, the buffer kept from frame to frame
    std::unique_ptr<RidgeEngine> engine_;
    int last_horizon_ = -1;
};

/// The vanishing point of the lane lines (u, v), pixels: the weighted median of the pairwise
/// intersections of long left- and right-leaning chains; nullopt when they do not tell.
std::optional<std::array<double, 2>> estimate_vanishing_point(const std::vector<RidgePoint>& points, int width, int height);

} // namespace lanemap::loc
