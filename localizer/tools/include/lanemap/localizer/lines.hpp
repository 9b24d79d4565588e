#pragma once
// Straight lines through oriented points (a Hough vote restricted to each point's own direction, then a
// least-squares refit on the inliers). Used to find lane lines for the ground calibration and to check
// a bird's-eye view.
#include <cstddef>
#include <vector>

namespace lanemap::loc {

struct OrientedPoint {
    double x = 0, y = 0; ///< any planar frame (pixels, metres)
    double angle = 0;    ///< direction of the line through it, radians
    double weight = 1;   ///< > 0
};

struct Line2 {
    double px = 0, py = 0; ///< a point on the line (the inliers' centroid)
    double dx = 1, dy = 0; ///< unit direction
    double weight = 0;     ///< summed weight of the inliers
    std::size_t inliers = 0;
    double extent = 0;     ///< length covered by the inliers along the line

    /// Signed distance of (x, y) from the line (positive to the left of the direction).
    double distance(double x, double y) const { return -(x - px) * dy + (y - py) * dx; }
};

struct HoughOptions {
    double rho_step = 2.0;        ///< accumulator resolution across lines, frame units
    double angle_tolerance = 3.0; ///< a point votes for directions within this of its own, degrees
    double inlier_distance = 3.0; ///< refit on points this close, frame units
    int max_lines = 6;
    std::size_t min_inliers = 10;
};

/// The strongest lines, strongest first; each line's inliers are removed before the next is sought.
std::vector<Line2> hough_lines(std::vector<OrientedPoint> points, const HoughOptions& options = {});

/// Intersection of two lines; false when they are parallel.
bool intersect(const Line2& a, const Line2& b, double* x, double* y);

} // namespace lanemap::loc
