#pragma once
// Point-to-line ICP with Levenberg-Marquardt over (tx, ty, theta): detected marking points in the
// vehicle frame registered to map segments in a local metric frame, with a prior (GNSS and odometry)
// so that the solution falls back to it where the map says nothing.
#include "lanemap/localizer/angles.hpp"

#include <Eigen/Core>

#include <cmath>

#include <vector>

namespace lanemap::loc {

/// A vehicle pose in a local metric frame: x east, y north (metres), heading counter-clockwise from
/// east (radians).
struct Pose2 {
    double x = 0, y = 0, theta = 0;
};

struct IcpPoint {
    Eigen::Vector2d p;   ///< vehicle frame (x ahead, y left), metres
    Eigen::Vector2d dir; ///< unit direction of the marking at p, vehicle frame (sign irrelevant)
    double weight = 1;   ///< > 0, e.g. the ridge strength over its median
    /// Seen as part of a solid line: its run of paint is longer than any dash (see
    /// LocalizeOptions::solid_run_m). It does not match a dashed line of the map.
    bool solid = false;
    /// From the marking's direction as an angle, radians counter-clockwise from x.
    static IcpPoint at(Eigen::Vector2d p, double angle, double weight = 1, bool solid = false) {
        return {p, {std::cos(angle), std::sin(angle)}, weight, solid};
    }
};

struct IcpSegment {
    Eigen::Vector2d a, b; ///< local frame, metres
    bool dashed = false;  ///< of a line the map draws dashed (style dashed only: a double line has a solid half)
};

struct IcpOptions {
    /// Matching range, metres: it starts at half a lane (the farthest the nearest line is unambiguous)
    /// and doubles up to max_range while fewer than min_matches points match.
    double initial_range = 1.75, max_range = 7.0;
    int min_matches = 20;
    /// A point matches a segment only when their directions agree within this, degrees.
    double angle_tolerance_deg = 15.0;
    /// Huber threshold on the point-to-line distance, metres.
    double huber = 0.10;
    /// Expected residual of a good match, metres (scales the covariance).
    double point_sigma = 0.05;
    /// Detections along one line are not independent (one paint line, one calibration): the points'
    /// weights are scaled so that they count as at most this many independent measurements against
    /// the prior.
    double effective_points = 50.0;
    int max_iterations = 15;
    double tolerance = 1e-4; ///< stop when the step is below this, metres (a tenth of it in radians)
};

struct IcpResult {
    Pose2 pose;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity(); ///< of (x, y, theta)
    int matched = 0;          ///< points matched in the last iteration
    double residual_rms = 0;  ///< metres, matched points
    int iterations = 0;
    double range = 0;         ///< matching range used, metres
    /// The direction (unit, local frame) the matches constrain least, and how weakly:
    /// lambda_min / lambda_max of the translation block of J^T W J (0: the map says nothing along it).
    Eigen::Vector2d weak_direction = Eigen::Vector2d::UnitX();
    double weak_ratio = 0;
    /// Final cost: the robust cost of the matches, plus the prior, plus for every point that matched
    /// nothing the cost of a match at the initial range. The last term is what tells lanes apart: the
    /// lines of a wrong lane leave some detections (the far border) without a line.
    double cost = 0;
};

/// Registers `points` to `segments` starting from `initial`.
/// @param prior pose the solution is pulled towards, with its information matrix (inverse covariance
///        of x, y, theta); with no matches the result is the prior.
IcpResult icp_register(const std::vector<IcpPoint>& points, const std::vector<IcpSegment>& segments, const Pose2& initial,
                       const Pose2& prior, const Eigen::Matrix3d& prior_information, const IcpOptions& options = {});


} // namespace lanemap::loc
